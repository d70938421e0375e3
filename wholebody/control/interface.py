"""The contract between the scenario runner and a balance controller (numpy only; the
controller never imports PyBullet).

Every 1 ms step the runner builds a :class:`MeasuredState` from the simulated sensors and calls
``controller.step(state) -> BodyTargets``. The runner maps the targets to joint positions with
the PlaCo IK (:mod:`wholebody.body.ik`) unless ``BodyTargets.joint_positions`` is given (then
the IK is bypassed, as the rigid controller does), and sends them to the joint position
controllers of the simulator.

Frames: world frame, z up, floor at z = 0. Poses are 4x4 homogeneous matrices; rotations 3x3.
Joint vectors are in pinocchio joint order (``ControllerContext.joint_names``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Protocol, runtime_checkable

import numpy as np

from ..params import RobotParams
from .fast_init import fast_init


@dataclass(frozen=True)
class ControllerContext:
    """What a controller may know before the run starts.

    Attributes:
        params: the robot's LIPM parameters (m, h, sigma_x, sigma_y, T) derived from its model.
        dt_s: control period (= physics step) [s].
        duration_s: scenario duration [s].
        joint_names: actuated joints, pinocchio order.
        q_init: initial pinocchio configuration (base xyz, quat xyzw, joints).
        com_init_in_world_m: initial whole-body CoM (3,).
        left_sole_init_in_world, right_sole_init_in_world: initial sole poses (4, 4).
        trunk_rotation_init_in_world: initial trunk orientation (3, 3).
        foot_corners_in_sole_m: per side ("left"/"right") the 4 sole-rectangle corners in the
            sole frame (4, 3), counter-clockwise.
        gait: the scenario's gait entry as a plain mapping (``{"type": "stand"}`` ...).
        seed: the scenario seed.
        options: controller-specific options (free-form).
        sensing_delay_s: the known sensing-to-actuation latency (scenario ``sensing.delay_ms``):
            every :class:`MeasuredState` the controller receives is this old.
        actuator_lag_s: the joint servos' ramp-following lag as the engine's actuator model
            gives it (PyBullet: dt / positionGain; MuJoCo servos: servo_time_constant_s), None if unknown.
        standing_push_settings: the delay schedule's standing push settings for this engine, per
            delay in samples (:class:`~wholebody.control.delay_schedule.StandingPushSettings`, the
            backend's ``standing_push_settings``), None if unknown (then none are applied).
    """

    params: RobotParams
    dt_s: float
    duration_s: float
    joint_names: tuple[str, ...]
    q_init: np.ndarray
    com_init_in_world_m: np.ndarray
    left_sole_init_in_world: np.ndarray
    right_sole_init_in_world: np.ndarray
    trunk_rotation_init_in_world: np.ndarray
    foot_corners_in_sole_m: Mapping[str, np.ndarray]
    gait: Mapping[str, Any] = field(default_factory=lambda: {"type": "stand"})
    seed: int = 0
    options: Mapping[str, Any] = field(default_factory=dict)
    sensing_delay_s: float = 0.0
    actuator_lag_s: float | None = None
    standing_push_settings: Mapping[int, Any] | None = None


@fast_init  # built every step: one dict update instead of a setattr per field
@dataclass(frozen=True)
class MeasuredState:
    """Sensor state at ``time_s`` (after the physics step), world frame.

    Attributes:
        time_s: time [s].
        q_pin, v_pin: pinocchio configuration and velocity (root frame, local velocities).
        com_in_world_m, com_vel_in_world_mps: whole-body CoM position (3,) and velocity (3,).
        zmp_in_world_m: measured ZMP from the contact points (2,) (NaN if airborne).
        zmp_ft_in_world_m: measured ZMP from the ankle F/T sensors (2,).
        contact_left, contact_right: foot in contact with the floor.
        force_left_n, force_right_n: floor force on each foot (3,).
        left_sole_in_world, right_sole_in_world: measured sole poses (4, 4).
        support_polygon_in_world_m: convex hull of the feet in contact (V, 2), counter-clockwise.
        support_margin_m: signed distance of the measured ZMP to it (> 0 inside).
        cop_left_in_world_m, cop_right_in_world_m: per-foot CoP (2,) (NaN off the floor), or None
            where the backend does not give it (used by :mod:`.cop_admittance`).
    """

    time_s: float
    q_pin: np.ndarray
    v_pin: np.ndarray
    com_in_world_m: np.ndarray
    com_vel_in_world_mps: np.ndarray
    zmp_in_world_m: np.ndarray
    zmp_ft_in_world_m: np.ndarray
    contact_left: bool
    contact_right: bool
    force_left_n: np.ndarray
    force_right_n: np.ndarray
    left_sole_in_world: np.ndarray
    right_sole_in_world: np.ndarray
    support_polygon_in_world_m: np.ndarray
    support_margin_m: float
    cop_left_in_world_m: np.ndarray | None = None
    cop_right_in_world_m: np.ndarray | None = None


@fast_init  # built every step: one dict update instead of a setattr per field
@dataclass(frozen=True)
class BodyTargets:
    """What the controller asks of the body for the next step.

    Attributes:
        com_in_world_m: CoM target (3,) for the IK (the commanded CoM, ``com_cmd_m``).
        left_sole_in_world, right_sole_in_world: sole pose targets (4, 4).
        trunk_rotation_in_world: trunk orientation target (3, 3).
        zmp_ref_in_world_m: reference ZMP mu[k] (2,).
        com_ref_in_world_m: reference CoM phi[k] (2,) (x, y).
        zmp_cmd_in_world_m: commanded ZMP u[k] (2,), or None (no ZMP command: rigid).
        joint_positions: joint targets (pinocchio order) bypassing the IK, or None.
            Return the SAME array object every step when it does not change: the runner then
            skips re-sending it (saves per-step overhead).
    """

    com_in_world_m: np.ndarray
    left_sole_in_world: np.ndarray
    right_sole_in_world: np.ndarray
    trunk_rotation_in_world: np.ndarray
    zmp_ref_in_world_m: np.ndarray
    com_ref_in_world_m: np.ndarray
    zmp_cmd_in_world_m: np.ndarray | None = None
    joint_positions: np.ndarray | None = None


@runtime_checkable
class BalanceController(Protocol):
    """A balance controller: ``reset`` once, then ``step`` every ``dt_s``."""

    name: str

    def reset(self, context: ControllerContext, state: MeasuredState) -> BodyTargets:
        """Prepare for a run starting at ``state``; return the targets for the first step."""
        ...

    def step(self, state: MeasuredState) -> BodyTargets:
        """One control step from the measured state."""
        ...
