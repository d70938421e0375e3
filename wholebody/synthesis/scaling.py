"""Well-conditioned coordinates for the LMIs of Theorem 1 and the H-infinity baselines.

Why: with T = 1 ms the paper's B_wd is ~[1e-8, 2e-5] and A_d = I + O(T). Solved as printed,
LMI (20) mixes entries of size 1 with entries of size 1e-10 and its Lyapunov part
``P - A_2d P A_2d^T`` is a difference of two nearly equal O(1) numbers; Clarabel then reports
"optimal" for a K that does not even stabilize A_2d (tests/test_synthesis.py shows it).

What (all exact, no approximation; the certificate in :mod:`.certificate` is computed in the
original coordinates and checks the result independently):

1. State coordinates e = S e~, S = diag(1, omega0): position [m] and velocity / omega0 [m] have
   the same unit and size. Then A~_d = S^-1 A_d S, B~_ud = S^-1 B_ud, K = K~ S^-1.
2. Disturbance scaling w~ = beta w with beta = sqrt(T) / (m omega0): B~_wd = S^-1 B_wd / beta
   (second entry ~ sqrt(T), which item 3 divides by sqrt(T)), so every LMI entry is O(1) and
   K~ X~ K~^T = K X K^T / beta^2, i.e. sigma_gamma^2 = beta^2 s~.
3. Delta-operator congruence of the Lyapunov block. Writing A_2d = I + T F, the congruence
   with [[I, -I], [0, I]] followed by dividing the first block row/column by sqrt(T) turns
   ``[[P, A_2d P], [P A_2d^T, P]]`` into ``[[-(F P + P F^T), sqrt(T) F P], [sqrt(T) P F^T, P]]``
   (see :func:`lyapunov_rows`), which is positive definite iff the original is. F P is
   linear in (P, Q): F P = ((A_d - I) P + B_ud Q) / T.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..lipm import DiscreteLipm


@dataclass(frozen=True)
class ScaledLipm:
    """The LIPM (4) in the coordinates of this module (tilde quantities).

    Attributes:
        S: state scaling, e = S e~.
        beta: disturbance scaling, w~ = beta w.
        A_d, B_ud, B_wd: scaled matrices S^-1 A_d S, S^-1 B_ud, S^-1 B_wd / beta.
        dt_s: sampling period T [s].
    """

    S: np.ndarray
    beta: float
    A_d: np.ndarray
    B_ud: np.ndarray
    B_wd: np.ndarray
    dt_s: float

    def gain_to_original(self, K_scaled: np.ndarray) -> np.ndarray:
        """K = K~ S^-1 (shape (2,))."""
        return np.asarray(K_scaled, dtype=float).reshape(1, 2) @ np.linalg.inv(self.S)


def scale(lipm: DiscreteLipm) -> ScaledLipm:
    """Scaled coordinates (items 1-2 of the module docstring) of ``lipm``."""
    S = np.diag([1.0, lipm.omega0])
    S_inv = np.linalg.inv(S)
    beta = math.sqrt(lipm.dt_s) / (lipm.mass_kg * lipm.omega0)
    return ScaledLipm(
        S=S,
        beta=beta,
        A_d=S_inv @ lipm.A_d @ S,
        B_ud=S_inv @ lipm.B_ud,
        B_wd=S_inv @ lipm.B_wd / beta,
        dt_s=lipm.dt_s,
    )


def lyapunov_rows(P, Q, sl: ScaledLipm):
    """First two block rows of (20) after the delta congruence (item 3), as cvxpy expressions.

    Returns (M11, M12) with M11 = -(F P + P F^T), M12 = sqrt(T) F P, where
    F P = ((A~_d - I) P + B~_ud Q) / T and Q = K~ P; the (2,2) block is P.
    """
    dt = sl.dt_s
    FP = ((sl.A_d - np.eye(2)) @ P + sl.B_ud @ Q) / dt
    return -(FP + FP.T), math.sqrt(dt) * FP
