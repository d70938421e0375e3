"""Worst-case disturbance of Proposition 1, eq. (16).

For z = K e with e from (7), the force of l2 norm ``gamma`` that maximises |z[N]| is the
time-reversed impulse response ``w[i] = lambda (K A_2d^{N-1-i} B_wd)`` (i = 0..N-1), scaled to
``||w||_2 = gamma`` (equality in the Cauchy-Schwarz step (15)). It attains
``|z[N]| = gamma * sqrt(sum_{j<N} |K A_2d^j B_wd|^2) -> gamma sqrt(K X K^T)`` (17).

Norms are the paper's discrete l2 norms of the force samples, ``||w||_2 = (sum_k w[k]^2)^(1/2)``
[N] (one sample per period T); the continuous-time energy is ``T ||w||_2^2`` [N^2 s].
"""

from __future__ import annotations

import math

import numpy as np

from ..exceptions import ParameterError
from ..lipm import DiscreteLipm
from .certificate import certify, require_stable

MAX_SAMPLES = 10_000_000


def impulse_response(K: object, lipm: DiscreteLipm, tol: float = 1e-9) -> np.ndarray:
    """h[j] = K A_2d^j B_wd for j = 0..N-1, N the first length with remaining energy fraction < tol."""
    if not (0.0 < tol < 1.0):
        raise ParameterError("tol", f"must be in (0, 1), got {tol!r}")
    cert = certify(K, lipm)
    require_stable(cert)
    Kv = cert.K
    total = cert.gain**2
    if total <= 0.0:
        raise ParameterError("K", "z = K e is identically zero (K A_2d^j B_wd = 0 for all j)")
    A2 = lipm.closed_loop(Kv)
    v = lipm.B_wd[:, 0].copy()
    out: list[float] = []
    acc = 0.0
    block = 4096
    while True:
        for _ in range(block):
            h = float(Kv @ v)
            out.append(h)
            acc += h * h
            v = A2 @ v
        # Remaining energy fraction, from the Lyapunov total (12) and the partial sum.
        if (total - acc) / total < tol:
            break
        if len(out) >= MAX_SAMPLES:  # pragma: no cover - needs spectral radius ~ 1 - 1e-7
            raise ParameterError("tol", f"impulse response longer than {MAX_SAMPLES} samples")
    h = np.asarray(out)
    tail = total - np.cumsum(h**2)           # energy not yet accumulated after j+1 samples
    n = int(np.argmax(tail / total < tol)) + 1
    return h[:n]


def worst_case_disturbance(K: object, lipm: DiscreteLipm, energy_l2: float, tol: float = 1e-9) -> np.ndarray:
    """w[0..N-1] of (16) with ||w||_2 = energy_l2 [N]; the peak of |z| is at sample N (just after
    the last force sample). lambda > 0, so z[N] = -energy_l2 * ||h|| (a negative ZMP error)."""
    if isinstance(energy_l2, bool) or not isinstance(energy_l2, (int, float)) or not math.isfinite(energy_l2) or energy_l2 < 0:
        raise ParameterError("energy_l2", f"must be a finite non-negative number, got {energy_l2!r}")
    h = impulse_response(K, lipm, tol)
    return float(energy_l2) * h[::-1] / np.linalg.norm(h)


def worst_case_peak(K: object, lipm: DiscreteLipm, energy_l2: float, tol: float = 1e-9) -> float:
    """Predicted peak |z| [m] under :func:`worst_case_disturbance` (same tol): energy_l2 * ||h||."""
    return float(energy_l2) * float(np.linalg.norm(impulse_response(K, lipm, tol)))
