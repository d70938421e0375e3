"""Walking with sensing delay: a plan lead on the commanded CoM and a double-support gain
(issue 12; docs/realism.md "Walking under realistic sensing").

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

What it does not fix: a touch-down that loads the landing foot at once (PyBullet, the first
landing after the walk's push, ~330 N in 3 ms: docs/realism.md), over before the delayed loop
can answer.

Both act only on a walking reference and only with sensing delay (default: on from d >= 1 ms,
lead 20 ms, scale 0.7; 0 and 1 turn them off); at d = 0 and for standing nothing changes.
Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .options import check_lower_bounds

DEFAULT_PLAN_LEAD_S = 0.02
"""The plan lead with delay: of 15, 17.5 and 20 ms the one with the fewest 3 ms walks above
sigma_y over both engines and both PyBullet contact settings (20 ms: 2 of 12, the largest peak
1.023; 15 ms: 3 of 12, up to 1.634; the first touch-down after the push decides: docs/realism.md)."""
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
    """

    walk_plan_lead_s: float | None = None
    walk_double_support_gain_scale: float | None = None

    def __post_init__(self) -> None:
        check_lower_bounds(self, [(name, 0.0) for name in ("walk_plan_lead_s", "walk_double_support_gain_scale")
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
        self._base: tuple[np.ndarray, np.ndarray] | None = None
        self._double: bool | None = None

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
