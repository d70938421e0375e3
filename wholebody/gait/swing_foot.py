"""Swing-foot trajectory between lift-off and touch-down (single support).

Horizontal: quintic blend ``s5(t) = 10 t^3 - 15 t^4 + 6 t^5`` (zero velocity and acceleration at
both ends), so the foot leaves and lands without a velocity jump. Vertical: the bump
``h 64 t^3 (1 - t)^3`` (peak ``h`` at mid-swing, zero height, velocity and acceleration at both
ends). ``t`` is the normalised swing time in [0, 1]. Positions are sole-frame origins [m].
"""

from __future__ import annotations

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
