"""Model error (scenario ``model_error``): what the controller believes about the robot.

The simulated robot is unchanged; the controller gets a LIPM with ``mass_scale`` x m and
``com_height_scale`` x h (:func:`believed_params`), and a CoM model biased by ``com_offset_m``:
every CoM it is told (the initial one in its context and each measured one) is shifted by the
offset (:func:`biased_state`), as a CoM computed from a mis-identified mass distribution would be;
the IK shares that model, so a CoM target c the controller sends puts the true CoM at c - offset
(:func:`true_com_target`).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ..control.interface import ControllerContext, MeasuredState
from ..params import RobotParams


def believed_params(params: RobotParams, mass_scale: float, com_height_scale: float) -> RobotParams:
    """The controller's LIPM parameters (sigma and T unchanged: they are the feet and the clock)."""
    if mass_scale == 1.0 and com_height_scale == 1.0:
        return params
    return replace(params, mass_kg=params.mass_kg * mass_scale, com_height_m=params.com_height_m * com_height_scale)


def _offset3(offset_m: Any) -> np.ndarray:
    return np.array([float(offset_m[0]), float(offset_m[1]), 0.0])


def believed_context(context: ControllerContext, model_error: Any, delay_s: float = 0.0) -> ControllerContext:
    """The context with the believed params, the biased initial CoM and the known latency."""
    params = believed_params(context.params, model_error.mass_scale, model_error.com_height_scale)
    offset = _offset3(model_error.com_offset_m)
    if params is context.params and not offset.any() and delay_s == context.sensing_delay_s:
        return context
    return replace(context, params=params, com_init_in_world_m=context.com_init_in_world_m + offset,
                   sensing_delay_s=float(delay_s))


def biased_state(state: MeasuredState, com_offset_m: Any) -> MeasuredState:
    """``state`` with its CoM shifted by the controller's CoM model bias (unchanged if zero)."""
    if com_offset_m[0] == 0.0 and com_offset_m[1] == 0.0:  # every step of a default run: no allocation
        return state
    return replace(state, com_in_world_m=np.asarray(state.com_in_world_m) + _offset3(com_offset_m))


def true_com_target(com_in_world_m: np.ndarray, com_offset_m: Any) -> np.ndarray:
    """Where a CoM target ``com_in_world_m`` of the controller puts the true CoM: the IK uses the
    same biased CoM model, so c - offset (``com_in_world_m`` itself if the offset is zero)."""
    if com_offset_m[0] == 0.0 and com_offset_m[1] == 0.0:
        return com_in_world_m
    return np.asarray(com_in_world_m, dtype=float) - _offset3(com_offset_m)
