"""Solver-independent certificate of a gain K: Proposition 1, eqs. (11)-(12), (17)-(18).

For a gain K of (6): A_2d = A_d + B_ud K must be Schur stable; X solves the Lyapunov
equation (12) ``A_2d X A_2d^T - X + B_wd B_wd^T = 0`` (scipy, not the SDP), and the
energy-to-peak gain of w -> z = K e is ``sqrt(K X K^T)`` (17). The largest admissible
disturbance energy for ``|z| <= sigma`` is then ``gamma = sigma / sqrt(K X K^T)`` (11).
Nothing here uses cvxpy, so it checks the LMI solutions independently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_lyapunov

from ..exceptions import CertificateError, ParameterError
from ..lipm import DiscreteLipm, as_gain, spectral_radius


@dataclass(frozen=True)
class Certificate:
    """Proposition 1 evaluated for one K.

    Attributes:
        K: the gain, shape (2,).
        spectral_radius: max |eig(A_2d)| (must be < 1).
        X: solution of (12) (NaN when A_2d is not Schur).
        gain: energy-to-peak gain sqrt(K X K^T) of (17) [m / (N sqrt(s))...] (inf if unstable).
    """

    K: np.ndarray
    spectral_radius: float
    X: np.ndarray
    gain: float

    @property
    def is_stable(self) -> bool:
        return self.spectral_radius < 1.0

    def gamma(self, sigma: float) -> float:
        """gamma = sigma / sqrt(K X K^T) of (11) (0 when A_2d is not Schur)."""
        return sigma / self.gain if self.is_stable and self.gain > 0 else 0.0


def certify(K: object, lipm: DiscreteLipm) -> Certificate:
    """Schur test of A_2d, X from (12) with scipy, gain sqrt(K X K^T) (17)."""
    Kv = as_gain(K)
    A2 = lipm.closed_loop(Kv)
    rho = spectral_radius(A2)
    if rho >= 1.0:
        return Certificate(K=Kv, spectral_radius=rho, X=np.full((2, 2), np.nan), gain=math.inf)
    X = solve_discrete_lyapunov(A2, lipm.B_wd @ lipm.B_wd.T)
    X = 0.5 * (X + X.T)
    return Certificate(K=Kv, spectral_radius=rho, X=X, gain=float(math.sqrt(max(Kv @ X @ Kv, 0.0))))


def energy_to_peak_gain(K: object, lipm: DiscreteLipm) -> float:
    """sup_{||w||_2 <= 1} ||K e||_inf = sqrt(K X K^T), eqs. (17)-(18); inf if K does not stabilize."""
    return certify(K, lipm).gain


def gamma_certified(K: object, lipm: DiscreteLipm, sigma: float) -> float:
    """Largest l2 norm of w with ||z||_inf <= sigma for this K: sigma / sqrt(K X K^T) (11).

    Returns 0.0 when A_2d is not Schur stable (no disturbance energy is admissible).
    """
    if not (isinstance(sigma, (int, float)) and math.isfinite(sigma) and sigma > 0):
        raise ParameterError("sigma", f"must be a finite positive number, got {sigma!r}")
    return certify(K, lipm).gamma(float(sigma))


def require_stable(cert: Certificate, what: str = "") -> None:
    """Raise CertificateError if A_2d is not Schur stable."""
    if not cert.is_stable:
        raise CertificateError(cert.K, f"A_2d = A_d + B_ud K is not Schur stable "
                                       f"(spectral radius {cert.spectral_radius:.9f}){what}")
