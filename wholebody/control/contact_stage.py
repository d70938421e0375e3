"""The contact stage of the controller (issue 10): everything between the inner ZMP loop and the
sole targets, in one object.

:class:`~wholebody.control.tracking_controller.TrackingController` runs, per 1 ms step,
reference -> tracking law (6) -> inner ZMP loop (:mod:`.inner_loop`) -> this stage -> body
targets. The stage holds six parts, each in its own module with its own frozen option dataclass
(the fields are the scenario's ``controller_options`` keys, :data:`PART_CONFIGS`):

- :mod:`.stance_anchor`: the stance soles' targets at their measured poses (start, touch-downs);
- :mod:`.zmp_filter`: the low-pass on the measured ZMP the inner loop sees (after a capture step);
- :mod:`.foot_admittance`: horizontal sole offsets driving the tangential internal force to zero;
- :mod:`.force_difference`: vertical sole offsets tracking a normal-force split (Kajita 2010);
- :mod:`.wrench_distribution`: the commanded ZMP and the LIPM's contact force distributed to the
  feet (share limits ramping down before each planned lift-off; optionally the polygon the inner
  loop clamps into shrunk toward the loaded foot while unloading; the release: the sole target of
  a foot the ramp has emptied raised by ``distribution_release_m``, :meth:`ContactStage._update_release`);
- :mod:`.cop_admittance`: per-foot sole rotations tracking the distributed CoPs.

The stage never changes the inner loop's job (the total ZMP); it only turns the planned sole
poses into sole targets. On walks without sensing delay the controller turns the distribution,
the force difference control and the release on by default (``walk_unloading``,
:data:`.wrench_distribution.WALK_UNLOADING`). Pure numpy: no simulator import.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .cop_admittance import CopAdmittance, CopAdmittanceConfig
from .foot_admittance import FootAdmittance, FootAdmittanceConfig
from .force_difference import ForceDifferenceConfig, ForceDifferenceControl
from .interface import MeasuredState
from .options import pop_config
from .reference_cache import ReferenceCache
from .stance_anchor import StanceAnchor, StanceAnchorConfig
from .wrench_distribution import (Distribution, FootRectangle, WrenchDistributionConfig, distribute,
                                  release_height_m, share_limits, unloading_polygon)
from .zmp_filter import ZmpFilterConfig, ZmpLowPass

SIDES = ("left", "right")

PART_CONFIGS = (StanceAnchorConfig, ZmpFilterConfig, FootAdmittanceConfig, ForceDifferenceConfig,
                WrenchDistributionConfig, CopAdmittanceConfig)
"""The option dataclasses of the controller parts after the inner loop; their fields are options."""

GRAVITY_MPS2 = 9.81
"""The g of the parts' weight m g (the controller's model, not the simulator's)."""


@dataclass(frozen=True)
class ContactStageConfig:
    """The six parts' option dataclasses (:data:`PART_CONFIGS`, in that order)."""

    stance_anchor: StanceAnchorConfig = field(default_factory=StanceAnchorConfig)
    zmp_filter: ZmpFilterConfig = field(default_factory=ZmpFilterConfig)
    foot_admittance: FootAdmittanceConfig = field(default_factory=FootAdmittanceConfig)
    force_difference: ForceDifferenceConfig = field(default_factory=ForceDifferenceConfig)
    distribution: WrenchDistributionConfig = field(default_factory=WrenchDistributionConfig)
    cop_admittance: CopAdmittanceConfig = field(default_factory=CopAdmittanceConfig)

    @classmethod
    def pop_from(cls, options: dict[str, Any]) -> "ContactStageConfig":
        """The config from the options that are fields of a part (removed from ``options``);
        each part validates its own fields (one-line ``controller_options.KEY`` errors), in the
        order of :data:`PART_CONFIGS`."""
        return cls(*(pop_config(part, options) for part in PART_CONFIGS))


class ContactStage:
    """The contact parts of the module docstring, for one run.

    Per step, in this order: :meth:`support_polygon` (the polygon the inner loop clamps into),
    :meth:`filter_zmp` (the measured ZMP it sees), then, with the inner loop's output,
    :meth:`update`, and :meth:`sole_targets`. :meth:`on_capture_step` when the controller inserts
    a capture step."""

    def __init__(self, config: ContactStageConfig, mass_kg: float, omega0_per_s: float, dt_s: float) -> None:
        self.config = config
        self.dt_s = float(dt_s)
        self._mass_kg = float(mass_kg)
        self._omega0 = float(omega0_per_s)
        weight_n = mass_kg * GRAVITY_MPS2
        self.stance_anchor = StanceAnchor(config.stance_anchor, self.dt_s)
        self.zmp_filter = ZmpLowPass(config.zmp_filter, self.dt_s)
        self.foot_admittance = FootAdmittance(config.foot_admittance, weight_n, self.dt_s)
        self.force_difference = ForceDifferenceControl(config.force_difference, weight_n, self.dt_s)
        self.cop_admittance = CopAdmittance(config.cop_admittance, weight_n, self.dt_s)
        self.last_distribution: Distribution | None = None
        self._rotate_soles = config.cop_admittance.cop_admittance_rad_per_m_s != 0.0
        self._cop_off = not self._rotate_soles
        self._force_difference_off = config.force_difference.force_difference_gain_mps_per_n == 0.0
        self._anchor_on = config.stance_anchor.stance_anchor
        self._release_on = config.distribution.wrench_distribution and config.distribution.distribution_release_m > 0.0
        self._plan_soles = not self._anchor_on and not self._rotate_soles and not self._release_on
        self._cache = ReferenceCache()
        self._liftoff_ref: Any = None
        self._liftoff: dict[str, np.ndarray] = {}
        self._last_liftoff: dict[str, np.ndarray] = {}
        self._release_start: dict[str, tuple[int, int]] = {}  # per side (its lift-off sample, release start)

    # ------------------------------------------------------------------ per run / per event
    def reset(self, ref: Any, state: MeasuredState) -> None:
        """At the start: the stance anchor takes the measured soles (the settled start)."""
        self.stance_anchor.reset(ref, state)

    def on_capture_step(self) -> None:
        """A capture step was inserted: the ZMP low-pass switches to its after-step cut-off."""
        self.zmp_filter.on_capture_step()

    # ------------------------------------------------------------------ per step
    def filter_zmp(self, zmp_in_world_m: np.ndarray) -> np.ndarray:
        """The measured ZMP (x, y) the inner loop sees (:mod:`.zmp_filter`)."""
        return self.zmp_filter(zmp_in_world_m)

    def support_polygon(self, k: int, ref: Any, polygon: np.ndarray) -> np.ndarray:
        """The polygon the inner loop clamps u into: ``polygon``, or with
        ``distribution_unload_polygon`` (and the distribution on) shrunk toward the loaded foot
        while the other unloads before a planned lift-off (:func:`.wrench_distribution.unloading_polygon`)."""
        cfg = self.config.distribution
        if not (cfg.distribution_unload_polygon and cfg.wrench_distribution):
            return polygon
        kk = min(k, ref.n - 1)
        limits = self._share_limits(kk, ref)
        if min(limits.values()) >= 1.0 or not (ref.in_contact["left"][kk] and ref.in_contact["right"][kk]):
            return polygon
        corners = {}
        for side in SIDES:
            T = ref.sole_pose(side, k)
            corners[side] = (ref.foot_corners_in_sole_m[side] @ T[:3, :3].T + T[:3, 3])[:, :2]
        return unloading_polygon(corners, limits)

    def update(self, k: int, ref: Any, state: MeasuredState, inner_output: Any) -> None:
        """Advance the parts at sample ``k`` with the measured state and the inner loop's output
        (commanded ZMP and CoM): anchor, internal-force admittance, distribution, force
        difference, CoP admittance."""
        if self._anchor_on:  # (its update returns at once when the anchor is off)
            self.stance_anchor.update(k, ref, state)
        self.foot_admittance.update(k, ref, state)
        kk = min(k, ref.n - 1)
        dist = self._distribute(kk, ref, inner_output) if self.config.distribution.wrench_distribution else None
        if self._release_on:
            self._update_release(kk, ref, state)
        if self._force_difference_off and self._cop_off:
            return  # both would return at once (gains 0, the default)
        double = bool(ref.in_contact["left"][kk] and ref.in_contact["right"][kk])
        centres = {side: self._sole_centre(ref, side, k) for side in SIDES}
        self.force_difference.update(double, inner_output.zmp_cmd_in_world_m, centres, state,
                                     None if dist is None else dist.feet["left"].normal_force_n
                                     / (dist.feet["left"].normal_force_n + dist.feet["right"].normal_force_n))
        self.cop_admittance.update(double, None if dist is None else
                                   {s: dist.feet[s].cop_in_world_m for s in SIDES}, state)

    def sole_targets(self, k: int, ref: Any) -> dict[str, np.ndarray]:
        """Per side the 4x4 sole target in the world at sample ``k``: the (anchored) plan, plus
        the admittance's horizontal and the force difference's vertical offsets, times the CoP
        admittance's rotation."""
        if self._plan_soles:  # no anchor, no rotation: the plan shifted by the offsets (same additions)
            fa, fd = self.foot_admittance, self.force_difference
            (l0, l1), (r0, r1) = fa.offset_m("left").tolist(), fa.offset_m("right").tolist()
            return {"left": ref.sole_pose_shifted("left", k, l0, l1, fd.offset_m("left")),
                    "right": ref.sole_pose_shifted("right", k, r0, r1, fd.offset_m("right"))}
        soles = {}
        for side in SIDES:
            T = self.stance_anchor.sole_target(side, k, ref)
            T[:2, 3] += self.foot_admittance.offset_m(side)
            T[2, 3] += self.force_difference.offset_m(side)
            if self._release_on:
                T[2, 3] += self._release_m(side, k, ref)
            if self._rotate_soles:
                T[:3, :3] = T[:3, :3] @ self.cop_admittance.rotation(side)
            soles[side] = T
        return soles

    # ------------------------------------------------------------------ helpers
    def _sole_centre(self, ref: Any, side: str, k: int) -> np.ndarray:
        """Centre of the ``side`` sole's corners in the world at sample ``k`` of the plan."""
        key = (side, ref.sole_position_m[side][min(k, ref.n - 1)].tobytes())
        cache = self._cache.of(ref)
        centre = cache.get(key)
        if centre is None:
            T = ref.sole_pose(side, k)
            centre = cache[key] = T[:3, :3] @ ref.foot_corners_in_sole_m[side].mean(axis=0) + T[:3, 3]
        return centre

    def _update_release(self, kk: int, ref: Any, state: MeasuredState) -> None:
        """Start a foot's release (``distribution_release_m``) once its share limit is 0 and its
        measured normal force below the threshold, or at its planned lift-off at the latest."""
        cfg = self.config.distribution
        self._liftoff_tables(ref)
        for side in SIDES:
            nxt = int(self._liftoff[side][kk])
            started = self._release_start.get(side)
            if started is not None and started[0] == nxt:
                continue
            if nxt < 0 or not ref.in_contact[side][kk]:
                continue
            if (nxt - kk) * self.dt_s > cfg.distribution_unload_lead_s + 1e-9:
                continue
            force_n = float((state.force_left_n if side == "left" else state.force_right_n)[2])
            if force_n < cfg.distribution_release_fraction * self._mass_kg * GRAVITY_MPS2 or kk >= nxt - 1:
                self._release_start[side] = (nxt, kk)

    def _release_m(self, side: str, k: int, ref: Any) -> float:
        """The release raise of the ``side`` sole at sample k (:func:`.wrench_distribution.release_height_m`)."""
        kk = min(k, ref.n - 1)
        self._liftoff_tables(ref)
        nxt = int(self._liftoff[side][kk])
        last = int(self._last_liftoff[side][kk])
        started = self._release_start.get(side)
        if started is None:
            return 0.0
        if ref.in_contact[side][kk]:  # before its lift-off: this lift-off's release only
            if started[0] != nxt or nxt < 0:
                return 0.0
            last_s = None
        else:  # in swing: the release of the lift-off that began it, decaying
            if started[0] != last:
                return 0.0
            last_s = last * self.dt_s
        return release_height_m(kk * self.dt_s, started[1] * self.dt_s, last_s, self.config.distribution)

    def _liftoff_tables(self, ref: Any) -> None:
        """Per side, per sample of ``ref``: the next planned lift-off sample (``_liftoff``) and the
        last one (``_last_liftoff``), -1 for none; built once per reference."""
        if self._liftoff_ref is not ref:
            self._liftoff_ref, self._liftoff, self._last_liftoff = ref, {}, {}
            for side in SIDES:
                c = np.asarray(ref.in_contact[side], dtype=bool)
                nxt = np.full(len(c), -1, dtype=int)
                j = -1
                for i in range(len(c) - 1, -1, -1):
                    if i + 1 < len(c) and c[i] and not c[i + 1]:
                        j = i + 1
                    nxt[i] = j if c[i] else -1
                self._liftoff[side] = nxt
                prev = np.full(len(c), -1, dtype=int)  # the last planned lift-off sample (-1: none)
                j = -1
                for i in range(len(c)):
                    if i > 0 and c[i - 1] and not c[i]:
                        j = i
                    prev[i] = j
                self._last_liftoff[side] = prev

    def _share_limits(self, kk: int, ref: Any) -> dict:
        """The distribution's share limits at sample kk (ramps before each planned lift-off)."""
        self._liftoff_tables(ref)
        contact = {s: bool(ref.in_contact[s][kk]) for s in SIDES}
        lo = {s: (None if self._liftoff[s][kk] < 0 else self._liftoff[s][kk] * self.dt_s) for s in SIDES}
        return share_limits(kk * self.dt_s, lo, contact, self.config.distribution)

    def _distribute(self, kk: int, ref: Any, out: Any) -> Distribution:
        """The wrench distribution (:mod:`.wrench_distribution`) of the commanded ZMP at sample kk:
        F_z = m g, F_t = m omega0^2 (c_cmd - u) (the LIPM's contact force), the planned feet, the
        share limits ramping to 0 before each foot's next planned lift-off."""
        limits = self._share_limits(kk, ref)
        rects = {s: FootRectangle.from_corners(ref.sole_pose(s, kk), ref.foot_corners_in_sole_m[s]) for s in SIDES}
        u = np.asarray(out.zmp_cmd_in_world_m, dtype=float)
        f_t = self._mass_kg * self._omega0**2 * (np.asarray(out.com_cmd_in_world_m, dtype=float)[:2] - u[:2])
        self.last_distribution = distribute(self._mass_kg * GRAVITY_MPS2, u, f_t, rects, limits,
                                            self.config.distribution)
        return self.last_distribution
