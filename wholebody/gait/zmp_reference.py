"""Reference ZMP mu of (5)-(6) from a footstep plan, and the support region at every instant.

mu is the stance-foot centre in single support and moves linearly between foot centres in double
support (over the whole double support, or over its first ``zmp_transfer_s`` and then stays), so it is inside the support region (the convex hull of the feet in contact) at every
sample. The support region is reported per axis as the interval [support_min_m, support_max_m]
(the projection of that hull on x and y), which is what Lemma 1 / Fig. 3 check per axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError
from .footsteps import FootstepPlan


@dataclass(frozen=True)
class ZmpReference:
    """Sampled reference ZMP and support region.

    Attributes:
        time_s: sample times k T [N] [s].
        zmp_m: reference ZMP mu (x, y) [N, 2] [m].
        support_min_m, support_max_m: per-axis bounds of the support region [N, 2] [m].
        n_feet: feet in contact [N] (1 or 2).
        dt_s: sampling period T [s].
    """

    time_s: np.ndarray
    zmp_m: np.ndarray
    support_min_m: np.ndarray
    support_max_m: np.ndarray
    n_feet: np.ndarray
    dt_s: float

    def axis_index(self, axis: str) -> int:
        if axis not in ("x", "y"):
            raise ParameterError("axis", f"must be 'x' or 'y', got {axis!r}")
        return 0 if axis == "x" else 1

    def inside(self, zmp_m: np.ndarray, axis: str) -> np.ndarray:
        """Boolean [N]: a ZMP trajectory of one axis inside the support interval."""
        i = self.axis_index(axis)
        z = np.asarray(zmp_m, dtype=float)
        return (z >= self.support_min_m[: z.size, i]) & (z <= self.support_max_m[: z.size, i])


def zmp_reference(plan: FootstepPlan, dt_s: float) -> ZmpReference:
    """Sample mu and the support region of ``plan`` every ``dt_s`` over [0, duration)."""
    if isinstance(dt_s, bool) or not isinstance(dt_s, (int, float)) or not math.isfinite(dt_s) or dt_s <= 0:
        raise ParameterError("dt_s", f"must be a finite positive number, got {dt_s!r}")
    n = int(round(plan.duration_s / dt_s))
    t = np.arange(n) * dt_s
    zmp = np.empty((n, 2))
    lo = np.empty((n, 2))
    hi = np.empty((n, 2))
    n_feet = np.empty(n, dtype=int)
    half = np.array([plan.foot_length_m, plan.foot_width_m]) / 2.0
    k = 0
    for j, phase in enumerate(plan.phases):
        end = n if j == len(plan.phases) - 1 else min(n, int(round(phase.end_s / dt_s)))
        if end <= k:
            continue
        ts = t[k:end]
        span = phase.end_s - phase.start_s if phase.zmp_transfer_s is None else phase.zmp_transfer_s
        frac = (ts - phase.start_s) / span
        a = np.array(phase.zmp_start_m)
        b = np.array(phase.zmp_end_m)
        zmp[k:end] = a + np.clip(frac, 0.0, 1.0)[:, None] * (b - a)
        centres = np.array([f.position_m for f in phase.feet])
        lo[k:end] = centres.min(axis=0) - half
        hi[k:end] = centres.max(axis=0) + half
        n_feet[k:end] = len(phase.feet)
        k = end
    return ZmpReference(time_s=t, zmp_m=zmp, support_min_m=lo, support_max_m=hi, n_feet=n_feet, dt_s=float(dt_s))
