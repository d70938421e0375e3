"""Tangential internal force control (issue 10): per-foot admittance on the horizontal sole targets.

In double support the two legs and the floor close a loop; position-controlled legs whose sole
targets do not match the stress-free distance between the feet squeeze each other through the
floor (PyBullet, quiet standing: ~95 N after 10 s with CFM alone, growing as the feet creep; after
an 8-step walk ~140-280 N). The net horizontal force f_L + f_R is what the CoM dynamics need; the
internal part f_int = (f_nR f_L - f_nL f_R) / (f_nL + f_nR)
(:func:`wholebody.sim.contact_metrics.internal_force_n`) does nothing but use friction. It is
driven to zero by moving each loaded sole's horizontal target along the force the floor exerts
on it (an admittance, the tangential analogue of Kajita et al. 2010's foot force difference
control):

    d o_L / dt = +K f_int,   d o_R / dt = -K f_int,   in double support,

o the horizontal offset added to the sole target, K = ``internal_force_admittance_mps_per_n``,
|o| capped at ``internal_force_max_offset_m``. With the leg-floor loop stiffness k (~7e4 N/m)
f_int decays with the time constant 1 / (2 K k). A foot in swing lets its offset decay to zero
with ``swing_decay_s`` (it lands where the plan puts it). "Loaded" is a measured normal force
above ``loaded_fraction`` of the weight. Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .options import check_lower_bounds

SIDES = ("left", "right")


@dataclass(frozen=True)
class FootAdmittanceConfig:
    """Scenario ``controller_options`` keys (see the module docstring).

    Attributes:
        internal_force_admittance_mps_per_n: K [m / (N s)]; 0 turns the admittance off.
        internal_force_max_offset_m: cap of each sole's offset [m].
        swing_decay_s: time constant of the offset's decay in swing [s].
        loaded_fraction: a foot is loaded above this fraction of the weight.
    """

    internal_force_admittance_mps_per_n: float = 1e-4
    internal_force_max_offset_m: float = 0.005
    swing_decay_s: float = 0.05
    loaded_fraction: float = 0.1

    def __post_init__(self) -> None:
        check_lower_bounds(self, (("internal_force_admittance_mps_per_n", 0.0), ("internal_force_max_offset_m", 0.0),
                         ("swing_decay_s", 1e-6), ("loaded_fraction", 0.0)))


class FootAdmittance:
    """Offsets of the module docstring; :meth:`update` every step, :meth:`offset_m` per side."""

    def __init__(self, config: FootAdmittanceConfig, weight_n: float, dt_s: float) -> None:
        self.config = config
        self.dt_s = float(dt_s)
        self._loaded_n = config.loaded_fraction * float(weight_n)
        self._offset = {s: np.zeros(2) for s in SIDES}
        self._decay = math.exp(-self.dt_s / config.swing_decay_s)

    def update(self, k: int, ref: Any, state: Any) -> None:
        cfg = self.config
        if cfg.internal_force_admittance_mps_per_n == 0.0:
            return
        kk = min(k, ref.n - 1)
        planned_left, planned_right = bool(ref.in_contact["left"][kk]), bool(ref.in_contact["right"][kk])
        # on floats, element by element: the operations of the 2-vector code, without its cost
        fl0, fl1, fl2 = np.asarray(state.force_left_n, dtype=float)[:3].tolist()
        fr0, fr1, fr2 = np.asarray(state.force_right_n, dtype=float)[:3].tolist()
        if planned_left and planned_right and fl2 > self._loaded_n and fr2 > self._loaded_n:
            total = fl2 + fr2
            gain = cfg.internal_force_admittance_mps_per_n * self.dt_s
            s0, s1 = gain * ((fr2 * fl0 - fl2 * fr0) / total), gain * ((fr2 * fl1 - fl2 * fr1) / total)
            limit = cfg.internal_force_max_offset_m
            for side, sign in (("left", 1.0), ("right", -1.0)):
                a0, a1 = self._offset[side].tolist()
                o0, o1 = a0 + sign * s0, a1 + sign * s1
                # the norm is numpy's hypot (libm), as before: math.hypot differs from it in the last
                # bit for ~2 % of inputs, so it only rules out the clip when far enough below it
                if math.hypot(o0, o1) > limit * (1.0 - 1e-9) and (norm := float(np.hypot(o0, o1))) > limit:
                    scale = limit / norm
                    o0, o1 = o0 * scale, o1 * scale
                self._offset[side] = np.array((o0, o1))
        if not planned_left:
            self._offset["left"] *= self._decay
        if not planned_right:
            self._offset["right"] *= self._decay

    def offset_m(self, side: str) -> np.ndarray:
        """Horizontal offset (2,) to add to the ``side`` sole target [m]."""
        return self._offset[side]
