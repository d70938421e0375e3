"""Reference CoM phi from the reference ZMP mu, satisfying (5) exactly and bounded.

Method: exact discrete stable/unstable split of A_d. A_d = exp(A T) has eigenvalues
lambda_s = e^{-omega0 T} < 1 < lambda_u = e^{omega0 T}; in its eigenbasis V (taken numerically
from the given A_d, so no closed form is assumed) (5) decouples into two scalar recursions

    s[k+1] = lambda_s s[k] + b_s mu[k]   (stable: solved forward from s[0])
    u[k+1] = lambda_u u[k] + b_u mu[k]   (unstable, the DCM: solved BACKWARD from u[N])

with [b_s, b_u] = V^-1 B_ud. The terminal condition u[N] = the rest value for the final ZMP
(mu[N-1]), and s[0] is chosen so that the initial CoM velocity is zero. The backward recursion
divides by lambda_u > 1, so it is stable; phi = V [s; u] then satisfies (5) to rounding error
(residual ~1e-15 m) and is bounded by the range of mu (no preview truncation, unlike Kajita's
preview control). This is the discrete analytic LIPM solution.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ParameterError
from ..lipm import DiscreteLipm


def com_reference(mu: np.ndarray, lipm: DiscreteLipm) -> np.ndarray:
    """phi[0..N] (shape [N+1, 2]: CoM position [m], velocity [m/s]) with
    phi[k+1] = A_d phi[k] + B_ud mu[k] (5) for a reference ZMP mu[0..N-1] of one axis."""
    mu = np.asarray(mu, dtype=float)
    if mu.ndim != 1 or mu.size < 1 or not np.all(np.isfinite(mu)):
        raise ParameterError("mu", f"must be a finite 1-D array of ZMP samples, got shape {mu.shape}")
    evals, V = np.linalg.eig(lipm.A_d)
    evals, V = evals.real, V.real
    order = np.argsort(evals)          # [stable, unstable]
    evals, V = evals[order], V[:, order]
    lam_s, lam_u = evals
    if not (abs(lam_s) < 1.0 < abs(lam_u)):
        raise ParameterError("lipm", f"A_d must have one stable and one unstable eigenvalue, got {evals}")
    b_s, b_u = np.linalg.solve(V, lipm.B_ud[:, 0])
    n = mu.size
    # Rest value of each mode for a constant ZMP m: q = b m / (1 - lambda).
    u = np.empty(n + 1)
    u[n] = b_u * mu[-1] / (1.0 - lam_u)
    for k in range(n - 1, -1, -1):
        u[k] = (u[k + 1] - b_u * mu[k]) / lam_u
    # s[0]: zero initial velocity, i.e. second row of V [s0; u0] = 0.
    s = np.empty(n + 1)
    s[0] = -V[1, 1] * u[0] / V[1, 0]
    for k in range(n):
        s[k + 1] = lam_s * s[k] + b_s * mu[k]
    return np.column_stack([s, u]) @ V.T


def reference_residual(phi: np.ndarray, mu: np.ndarray, lipm: DiscreteLipm) -> float:
    """max_k |phi[k+1] - A_d phi[k] - B_ud mu[k]| (should be ~1e-15)."""
    phi = np.asarray(phi)
    pred = phi[:-1] @ lipm.A_d.T + np.outer(np.asarray(mu), lipm.B_ud[:, 0])
    return float(np.max(np.abs(phi[1:] - pred)))
