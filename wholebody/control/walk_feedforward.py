"""Walking with sensing delay: a plan lead on the commanded CoM, a double-support gain, soft swing
ends and a swing-sole roll correction (issue 12; docs/realism.md "Walking under realistic sensing").

With d >= 1 ms of delay the inner loop runs the delay schedule (:mod:`.delay_schedule`): no ZMP
servo in y, k_z = 3.5 / (2d + 1) /s, the actuator lead tau_a. That keeps the standing worst
cases, but the 8-step walk broke the peak <= sigma_y bound at 3 ms (1.36 sigma_y oracle,
PyBullet). Measured on the walk's time series (docs/realism.md), two things the walk asks of the
loop that standing does not:

* **the measured ZMP follows the plan late.** mu crosses 0.17 m between the feet in 0.2 s;
  against mu the measured ZMP in double support is best matched ~10 ms late in y (PyBullet;
  MuJoCo ~18 ms), ~20 ms in x: the law (6) lags the plan and, without the servo, so does the
  body. The transfer is known in advance, so the plan's part of the commanded CoM can be sent
  early without a measurement in the path (no delay margin spent): the CoM target sent to the
  IK is the inner loop's c_cmd plus

      phi(t + lead) - phi(t)        (phi: the planned CoM of (5), ``walk_plan_lead_s``)

  i.e. the planned CoM motion advanced by ``lead`` on top of the actuator lead tau_a, which
  the schedule applies to the whole commanded velocity (feedback included, where a larger lead
  oscillates, docs/realism.md). Alone it makes PyBullet worse (the second point);
* **the loop rings in the walk's double support** (PyBullet): the ZMP error's content above
  ~50 Hz is ~10x larger in double support than in single support (9.4 / 6.8 mm vs 0.6 / 0.4 mm
  RMS in x / y), at 69-70 Hz, the d = 3 oscillation frequency of the k_z integrator: the loop
  gain through two feet that share the load is higher than standing's. ``walk_double_support_gain_scale``
  multiplies the inner loop's k_z and k_zmp (as scheduled or given) while the plan has both
  feet down, during a walk only.

Those two left the contact events, over before the delayed loop can answer (docs/realism.md
"Landing and lift-off"):

* **a touch-down loads the landing foot with ~ M v in 3 ms** (PyBullet: ~25 N per mm/s of the
  sole's descent speed at contact; 341-369 N when a sole 0.05 mm low meets the floor at 13 mm/s
  on the height bump's (1 - t)^3 approach). :meth:`WalkFeedforward.landing_reference` re-times
  every planned swing (:func:`~wholebody.gait.swing_foot.soft_landing`) to end in a straight
  descent at ``walk_landing_speed_mps`` over the last ``walk_landing_height_m``;
* **a loaded foot unloads as fast as its sole rises**: after the push the lifting foot still
  carries ~300 N at the planned lift-off and the measured ZMP jumps 42 mm to the stance foot
  within 16 ms, then overshoots u by 20 mm (MuJoCo's 1.00002 sigma_y). The swing starts with a
  straight rise at ``walk_liftoff_speed_mps`` to ``walk_liftoff_height_m``;
* **every sole lands on an edge** (the swing sole is rolled 0.4 mrad on PyBullet, 1.3-1.6 on
  MuJoCo; after the push on the outer edge), and PyBullet's foot snaps flat 30-60 ms later
  (20-47 mm ZMP jumps). :meth:`update_roll` integrates each swing sole's measured roll error
  (about the world x axis; ``walk_swing_roll_gain_per_s``) into a roll added to its target
  (:meth:`correct_soles`); a foot the plan has on the ground lets it decay
  (``walk_swing_roll_decay_s``). The pitch is left alone: a heel-first landing moves the CoP in
  x, where the margin is (correcting both landed the soles on random corners, 20-33 ms late).

All act only on a walking reference and only with sensing delay (default: on from d >= 1 ms,
lead 20 ms, scale 0.7, landing 4 mm/s over 0.1 mm, lift-off 3 mm/s over 0.2 mm, roll gain
20 /s; a lead, speed or gain of 0 and a scale of 1 turn a part off); at d = 0 and for standing
nothing changes. Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..gait.swing_foot import soft_landing
from .options import check_lower_bounds

DEFAULT_PLAN_LEAD_S = 0.02
"""The plan lead with delay: of 15, 17.5 and 20 ms the one with the fewest 3 ms walks above
sigma_y over both engines and both PyBullet contact settings (20 ms: 2 of 12, the largest peak
1.023; 15 ms: 3 of 12, up to 1.634; the first touch-down after the push decides: docs/realism.md)."""
DEFAULT_LANDING_SPEED_MPS = 0.004
"""The swing sole's final descent speed with delay (docs/realism.md "Landing and lift-off"):
~100 N of touch-down load on PyBullet (~25 N per mm/s)."""
DEFAULT_LANDING_HEIGHT_M = 0.0001
"""The height of that final descent (25 ms at 4 mm/s): it covers the soles' height errors at
touch-down (0.05 mm decided between a 4 and a 13 mm/s contact on the bump's approach)."""
DEFAULT_LIFTOFF_SPEED_MPS = 0.003
"""The swing sole's first rise with delay: a loaded foot unloads over ~70 ms instead of ~16."""
DEFAULT_LIFTOFF_HEIGHT_M = 0.0002
"""The height of that first rise (67 ms at 3 mm/s)."""
DEFAULT_SWING_ROLL_GAIN_PER_S = 20.0
"""The rate at which the swing sole's measured roll error is integrated into its roll target
with delay (a 50 ms time constant; the sole lands on an edge otherwise)."""
DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE = 0.7
"""The double-support gain factor with delay (0.35 left the touch-down after the push 8 ms early,
1.52 sigma_y; 0.5-0.7 held on PyBullet; MuJoCo's lag favours the larger: docs/realism.md)."""


@dataclass(frozen=True)
class WalkFeedforwardConfig:
    """Scenario ``controller_options`` keys (module docstring).

    Attributes:
        walk_plan_lead_s: lead of the planned CoM in the CoM target [s]; None: the default
            with delay (:data:`DEFAULT_PLAN_LEAD_S`), 0 without; 0 = off.
        walk_double_support_gain_scale: factor on k_z and k_zmp in the walk's planned double
            support; None: the default with delay (:data:`DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE`), 1
            without; 1 = off.
        walk_landing_speed_mps, walk_landing_height_m: the swing's final straight descent [m/s],
            [m]; speed None: :data:`DEFAULT_LANDING_SPEED_MPS` with delay, 0 (off) without.
        walk_liftoff_speed_mps, walk_liftoff_height_m: the swing's first straight rise [m/s],
            [m]; speed None: :data:`DEFAULT_LIFTOFF_SPEED_MPS` with delay, 0 (off) without.
        walk_swing_roll_gain_per_s: rate of the swing-sole roll correction [1/s]; None:
            :data:`DEFAULT_SWING_ROLL_GAIN_PER_S` with delay, 0 (off) without.
        walk_swing_roll_decay_s: time constant of its decay while the plan has the foot down [s].
    """

    walk_plan_lead_s: float | None = None
    walk_double_support_gain_scale: float | None = None
    walk_landing_speed_mps: float | None = None
    walk_landing_height_m: float | None = None
    walk_liftoff_speed_mps: float | None = None
    walk_liftoff_height_m: float | None = None
    walk_swing_roll_gain_per_s: float | None = None
    walk_swing_roll_decay_s: float = 0.05

    def __post_init__(self) -> None:
        check_lower_bounds(self, [(name, 0.0) for name in ("walk_plan_lead_s", "walk_double_support_gain_scale",
                                                           "walk_landing_speed_mps", "walk_landing_height_m",
                                                           "walk_liftoff_speed_mps", "walk_liftoff_height_m",
                                                           "walk_swing_roll_gain_per_s", "walk_swing_roll_decay_s")
                                  if getattr(self, name) is not None])


class WalkFeedforward:
    """The two parts of the module docstring for one run (built at the controller's reset)."""

    def __init__(self, config: WalkFeedforwardConfig, delay_samples: int, is_walking: bool, dt_s: float) -> None:
        delayed = delay_samples > 0
        lead = config.walk_plan_lead_s
        scale = config.walk_double_support_gain_scale
        lead = (DEFAULT_PLAN_LEAD_S if delayed else 0.0) if lead is None else float(lead)
        scale = (DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE if delayed else 1.0) if scale is None else float(scale)
        self.lead_samples = int(round(lead / dt_s)) if is_walking else 0
        self.double_support_gain_scale = scale if is_walking else 1.0
        speed, height = config.walk_landing_speed_mps, config.walk_landing_height_m
        speed = (DEFAULT_LANDING_SPEED_MPS if delayed else 0.0) if speed is None else float(speed)
        height = DEFAULT_LANDING_HEIGHT_M if height is None else float(height)
        self.landing = (speed, height) if is_walking and speed > 0.0 and height > 0.0 else None
        up_speed, up_height = config.walk_liftoff_speed_mps, config.walk_liftoff_height_m
        up_speed = (DEFAULT_LIFTOFF_SPEED_MPS if delayed else 0.0) if up_speed is None else float(up_speed)
        up_height = DEFAULT_LIFTOFF_HEIGHT_M if up_height is None else float(up_height)
        self.liftoff = (up_speed, up_height) if is_walking and up_speed > 0.0 and up_height > 0.0 else None
        self.dt_s = float(dt_s)
        self._explicit_heights = (config.walk_landing_height_m is not None or config.walk_liftoff_height_m is not None)
        roll = config.walk_swing_roll_gain_per_s
        roll = (DEFAULT_SWING_ROLL_GAIN_PER_S if delayed else 0.0) if roll is None else float(roll)
        self.roll_gain_per_s = roll if is_walking else 0.0
        self.roll_decay = math.exp(-self.dt_s / max(float(config.walk_swing_roll_decay_s), 1e-6))
        self.roll_rad = {"left": 0.0, "right": 0.0}
        self._base: tuple[np.ndarray, np.ndarray] | None = None
        self._double: bool | None = None

    def landing_reference(self, ref: Any) -> Any:
        """``ref`` with every planned swing re-timed to start with a slow rise and end in a slow
        descent (:func:`~wholebody.gait.swing_foot.soft_landing`), or ``ref`` itself when off. A
        swing is a run of samples with the foot out of contact in the plan; it ends at the next
        sample's sole position (the touch-down). Where the default heights would take half a swing
        or more they are lowered to take a quarter (same speeds); heights given explicitly must fit."""
        if self.landing is None and self.liftoff is None:
            return ref
        speed, height = self.landing or (1.0, 0.0)
        up_speed, up_height = self.liftoff or (1.0, 0.0)
        soles = {}
        for side, pos in ref.sole_position_m.items():
            pos = np.array(pos, dtype=float)
            swing = ~np.asarray(ref.in_contact[side], dtype=bool)
            edges = np.flatnonzero(np.diff(np.concatenate(([0], swing.astype(int), [0]))))
            for k0, k1 in zip(edges[::2], edges[1::2]):
                if k1 >= pos.shape[0]:  # a swing past the end of the run: no touch-down to soften
                    continue
                duration = (k1 - k0) * self.dt_s
                ends_s = height / speed + up_height / up_speed
                scale = 1.0
                if ends_s >= 0.5 * duration:
                    if self._explicit_heights:
                        raise ParameterError("controller_options.walk_landing_height_m",
                                             f"the landing and lift-off ({ends_s:.3f} s) must be shorter than "
                                             f"half a swing ({duration:.3f} s)")
                    scale = 0.25 * duration / ends_s  # the defaults on a short swing: lower, same speeds
                pos[k0:k1] = soft_landing(pos[k0:k1], pos[k1], duration, scale * height, speed,
                                          scale * up_height, up_speed)
            soles[side] = pos
        return replace(ref, sole_position_m=soles)

    def update_roll(self, state: Any, ref: Any, k: int) -> None:
        """Integrate each swing sole's measured roll error (about the world x axis) into its roll
        correction; a foot the plan has on the ground lets its correction decay."""
        if self.roll_gain_per_s == 0.0:
            return
        kk = min(k, ref.n - 1)
        for side in ("left", "right"):
            if ref.in_contact[side][kk]:
                self.roll_rad[side] *= self.roll_decay
                continue
            measured = np.asarray(state.left_sole_in_world if side == "left" else state.right_sole_in_world)[:3, :3]
            error = ref.sole_rotation[side] @ measured.T  # measured -> planned, world frame
            self.roll_rad[side] += self.roll_gain_per_s * self.dt_s * 0.5 * float(error[2, 1] - error[1, 2])

    def correct_soles(self, soles: dict) -> dict:
        """The sole targets with each side's roll correction applied (about the world x axis)."""
        if self.roll_gain_per_s == 0.0:
            return soles
        out = {}
        for side, T in soles.items():
            a = self.roll_rad[side]
            if a == 0.0:
                out[side] = T
                continue
            c, s_ = math.cos(a), math.sin(a)
            T = np.array(T, dtype=float)
            T[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, c, -s_], [0.0, s_, c]]) @ T[:3, :3]
            out[side] = T
        return out

    @property
    def active(self) -> bool:
        return self.lead_samples > 0 or self.double_support_gain_scale != 1.0

    def set_gains(self, inner: Any, ref: Any, k: int) -> None:
        """Scale the inner loop's k_z and k_zmp while the plan has both feet down at sample k
        (the gains it had at the first call otherwise)."""
        if self.double_support_gain_scale == 1.0:
            return
        if self._base is None:
            self._base = (np.array(inner.k_z, dtype=float), np.array(inner.k_zmp, dtype=float))
        kk = min(k, ref.n - 1)
        double = bool(ref.in_contact["left"][kk] and ref.in_contact["right"][kk])
        if double is self._double:
            return
        self._double = double
        s = self.double_support_gain_scale if double else 1.0
        inner.k_z = self._base[0] * s
        inner.k_zmp = self._base[1] * s

    def com_lead(self, ref: Any, k: int) -> np.ndarray | None:
        """phi[k + lead] - phi[k] (x, y) [m], or None when off."""
        if self.lead_samples == 0:
            return None
        kk = min(k, ref.com_m.shape[0] - 1)
        return ref.com_m[min(kk + self.lead_samples, ref.com_m.shape[0] - 1)] - ref.com_m[kk]
