"""The tracking law (6)'s feedback on one axis split into its position and velocity terms."""

from __future__ import annotations

import numpy as np


def law_terms(gain: tuple[float, float], com_m: np.ndarray, com_vel_mps: np.ndarray, com_ref_m: np.ndarray,
              com_ref_vel_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The feedback of (6) on one axis, u - mu = K (x_hat - phi), split into its position term
    k_p (c - c_ref) and its velocity term k_v (cd - cd_ref) (m, per sample)."""
    kp, kv = float(gain[0]), float(gain[1])
    return (kp * (np.asarray(com_m, dtype=float) - np.asarray(com_ref_m, dtype=float)),
            kv * (np.asarray(com_vel_mps, dtype=float) - np.asarray(com_ref_vel_mps, dtype=float)))
