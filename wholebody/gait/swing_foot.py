"""Swing-foot trajectory between lift-off and touch-down (single support).

Horizontal: quintic blend ``s5(t) = 10 t^3 - 15 t^4 + 6 t^5`` (zero velocity and acceleration at
both ends), so the foot leaves and lands without a velocity jump. Vertical: the bump
``h 64 t^3 (1 - t)^3`` (peak ``h`` at mid-swing, zero height, velocity and acceleration at both
ends). ``t`` is the normalised swing time in [0, 1]. Positions are sole-frame origins [m].
"""

from __future__ import annotations

import math

import numpy as np

from ..exceptions import ParameterError


def quintic_blend(t: np.ndarray) -> np.ndarray:
    """s(t) = 10 t^3 - 15 t^4 + 6 t^5 on t clipped to [0, 1]."""
    t = np.clip(np.asarray(t, dtype=float), 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t**2)


def quintic_blend_rates(t: np.ndarray, duration_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s, ds/dt [1/s] and d2s/dt2 [1/s^2] of :func:`quintic_blend` over ``duration_s``
    (t normalised; the rates are zero outside [0, 1))."""
    t = np.clip(np.asarray(t, dtype=float), 0.0, 1.0)
    moving = t < 1.0
    rate = np.where(moving, 30.0 * t**2 - 60.0 * t**3 + 30.0 * t**4, 0.0) / duration_s
    accel = np.where(moving, 60.0 * t - 180.0 * t**2 + 120.0 * t**3, 0.0) / duration_s**2
    return quintic_blend(t), rate, accel


def height_bump(t: np.ndarray) -> np.ndarray:
    """64 t^3 (1 - t)^3 on t clipped to [0, 1] (1 at t = 0.5)."""
    t = np.clip(np.asarray(t, dtype=float), 0.0, 1.0)
    return 64.0 * t**3 * (1.0 - t) ** 3


def swing_positions(start_m: np.ndarray, end_m: np.ndarray, step_height_m: float, t: np.ndarray) -> np.ndarray:
    """Sole positions (len(t), 3) from ``start_m`` to ``end_m`` (3,) at normalised times ``t``."""
    if not np.isfinite(step_height_m) or step_height_m < 0:
        raise ParameterError("step_height_m", f"must be finite and >= 0, got {step_height_m!r}")
    a = np.asarray(start_m, dtype=float).reshape(3)
    b = np.asarray(end_m, dtype=float).reshape(3)
    s = quintic_blend(t)[:, None]
    out = a + s * (b - a)
    out[:, 2] += step_height_m * height_bump(t)
    return out


def soft_landing(positions_m: np.ndarray, end_m: np.ndarray, duration_s: float, landing_height_m: float,
                 landing_speed_mps: float, liftoff_height_m: float = 0.0, liftoff_speed_mps: float = 0.0) -> np.ndarray:
    """A swing's sole positions (n, 3), sampled at tau = i / n of ``duration_s`` and ending at
    ``end_m`` (3,) at tau = 1, re-timed to end in a slow final descent and, optionally, to start
    with a slow first rise (issue 12, used with sensing delay by
    :mod:`wholebody.control.walk_feedforward`; docs/realism.md "The landing"):

    * the first t_u = liftoff_height / liftoff_speed (0 without): the sole rises straight up
      from its lift-off position at ``liftoff_speed_mps``;
    * then the original swing, played faster over what remains before the last t_l (horizontal
      motion and height bump done there, zero velocity at both of its ends), its height offset
      by a quintic blend from ``liftoff_height_m`` to ``landing_height_m``;
    * the last t_l = landing_height / landing_speed: the sole descends straight down from
      ``landing_height_m`` to ``end_m`` at ``landing_speed_mps``, reaching it at the planned
      touch-down.

    Why: under position control the floor stops the leg-body chain at once, so the landing foot's
    load in its first 3 ms is ~ M v (PyBullet: ~25 N per mm/s of sole descent speed at contact);
    on the bump's (1 - t)^3 approach a sole 0.05 mm low meets the floor at ~13 mm/s instead of
    ~4, and within the last ``landing_height_m`` the speed is ``landing_speed_mps`` whatever the
    sole's height error. Likewise a loaded foot unloads as fast as its sole rises.
    """
    p = np.asarray(positions_m, dtype=float)
    end = np.asarray(end_m, dtype=float).reshape(3)
    n = p.shape[0]
    for h, v in ((landing_height_m, landing_speed_mps), (liftoff_height_m, liftoff_speed_mps)):
        if not (math.isfinite(h) and math.isfinite(v) and h >= 0.0 and v >= 0.0 and (h == 0.0 or v > 0.0)):
            raise ParameterError("landing", "heights must be finite and >= 0, speeds > 0 where the height is > 0")
    t_l = landing_height_m / landing_speed_mps if landing_height_m > 0.0 else 0.0
    t_u = liftoff_height_m / liftoff_speed_mps if liftoff_height_m > 0.0 else 0.0
    if n < 2 or t_l + t_u >= 0.5 * duration_s:
        raise ParameterError("landing", f"the landing and lift-off ({t_l + t_u:.3f} s) must be shorter than half "
                                        f"the swing ({duration_s:.3f} s)")
    s = np.arange(n) / n * duration_s  # time since lift-off
    middle = duration_s - t_l - t_u
    tau_c = np.clip((s - t_u) / middle, 0.0, 1.0)
    grid = np.append(np.arange(n) / n, 1.0)
    out = np.stack([np.interp(tau_c, grid, np.append(p[:, i], end[i])) for i in range(3)], axis=1)
    out[:, 2] += np.where(s < t_u, liftoff_speed_mps * s,
                          np.where(s < duration_s - t_l,
                                   liftoff_height_m + (landing_height_m - liftoff_height_m) * quintic_blend(tau_c),
                                   landing_speed_mps * (duration_s - s)))
    return out
