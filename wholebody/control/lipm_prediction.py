"""What the LIPM theory predicts for a run: the same push and controller on the LIPM.

For the tracking law (6) with gain K on one axis, the error e = phi - x obeys (7),
``e[k+1] = A_2d e[k] - B_wd w[k]``, independently of the reference, and the ZMP error is
``z = K e`` (14). Driving (7) with the LIPM-equivalent push force of a full-body run gives the
peak |z| the paper's model predicts (``lipm_peak_error_m`` of the run summary), so the
theory-to-full-body ratio is visible. The model is linear: no ZMP saturation.
"""

from __future__ import annotations

import numpy as np

from ..lipm import DiscreteLipm
from .tracking import TrackingLaw


def lipm_zmp_error(K: np.ndarray, lipm: DiscreteLipm, force_n: np.ndarray) -> np.ndarray:
    """z[k] = K e[k] of (7), (14) for the force samples ``force_n`` (N,) from e[0] = 0; shape (N + 1,)."""
    w = np.asarray(force_n, dtype=float).reshape(-1)
    A2 = lipm.closed_loop(K)
    b = lipm.B_wd[:, 0]
    Kv = np.asarray(K, dtype=float).reshape(2)
    e = np.zeros(2)
    z = np.empty(w.size + 1)
    z[0] = 0.0
    for k in range(w.size):
        e = A2 @ e - b * w[k]
        z[k + 1] = Kv @ e
    return z


def lipm_peak_errors(law: TrackingLaw, lipm: DiscreteLipm, lipm_force_n: np.ndarray,
                     max_tail_samples: int = 20000) -> dict:
    """Peak |z| per axis ("x", "y") for LIPM-equivalent forces ``lipm_force_n`` (N, >= 2) [m].

    The free response after the last non-zero force sample is followed (up to
    ``max_tail_samples``) until it has decayed, since the peak may come after the push.
    """
    f = np.asarray(lipm_force_n, dtype=float)
    out = {}
    for i, axis in enumerate(("x", "y")):
        col = f[:, i]
        nz = np.flatnonzero(col)
        if nz.size == 0:
            out[axis] = 0.0
            continue
        K = law.gain(axis)
        w = np.concatenate([col[: nz[-1] + 1], np.zeros(max_tail_samples)])
        out[axis] = float(np.max(np.abs(lipm_zmp_error(K, lipm, w))))
    return out
