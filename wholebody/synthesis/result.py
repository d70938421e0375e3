"""Result values of the syntheses; each one re-checks itself against its certificate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import CertificateError
from .certificate import Certificate


@dataclass(frozen=True)
class RobustResult:
    """Theorem 1 optimum on one axis (one SDP or bisection).

    Attributes:
        axis: "x" or "y".
        sigma_m: admissible ZMP error sigma of (8) [m].
        K: gain of (6), shape (2,), K = Q P^-1 (21) mapped back to the original coordinates.
        gamma_max: the LMI value sigma / sigma_gamma* (the largest gamma for which (19)-(20)
            are feasible, as the solver reports it) [N sqrt(s)-free l2 norm of the force samples].
        gamma_certified: sigma / sqrt(K X K^T) with X from (12) solved by scipy.
        certificate: the full certificate (spectral radius, X, gain).
        solve_time_s: wall time of the solve (all SDPs for a bisection) [s].
        method: "one-sdp" or "bisection".
        n_solves: number of SDPs solved.
    """

    axis: str
    sigma_m: float
    K: np.ndarray
    gamma_max: float
    gamma_certified: float
    certificate: Certificate
    solve_time_s: float
    method: str
    n_solves: int = 1

    @property
    def relative_gap(self) -> float:
        """|gamma_max - gamma_certified| / gamma_certified."""
        return abs(self.gamma_max - self.gamma_certified) / self.gamma_certified

    def is_certified(self, eps: float = 1e-3) -> bool:
        """A_2d Schur and LMI value within ``eps`` (relative) of the certified value."""
        return self.certificate.is_stable and self.gamma_certified > 0 and self.relative_gap <= eps

    def check(self, rtol: float = 1e-3) -> "RobustResult":
        """Raise CertificateError unless :meth:`is_certified` (rtol); returns self."""
        if not self.certificate.is_stable:
            raise CertificateError(self.K, f"A_2d not Schur stable (spectral radius "
                                           f"{self.certificate.spectral_radius:.9f})")
        if not self.is_certified(rtol):
            raise CertificateError(self.K, f"LMI gamma {self.gamma_max:.9g} and certified gamma "
                                           f"{self.gamma_certified:.9g} differ by "
                                           f"{self.relative_gap:.3g} > {rtol:g}")
        return self

    def as_dict(self) -> dict:
        """The CLI contract's per-axis object."""
        return {
            "sigma_m": float(self.sigma_m),
            "gamma_max": float(self.gamma_max),
            "gamma_certified": float(self.gamma_certified),
            "K": [float(k) for k in self.K],
            "solve_time_s": float(self.solve_time_s),
        }


@dataclass(frozen=True)
class FeasibilityResult:
    """Theorem 1 for a GIVEN gamma (the paper's form): a K with (11), i.e. gamma_certified > gamma.

    Attributes:
        axis, sigma_m, K, certificate, solve_time_s: as in :class:`RobustResult`.
        gamma: the requested energy bound.
        gamma_certified: sigma / sqrt(K X K^T) from (12); (11) holds iff it exceeds gamma.
        margin: the LMI margin t (smallest eigenvalue bound) found by the solver, > 0.
    """

    axis: str
    sigma_m: float
    K: np.ndarray
    gamma: float
    gamma_certified: float
    certificate: Certificate
    solve_time_s: float
    margin: float

    def is_certified(self, eps: float = 1e-9) -> bool:
        """A_2d Schur and gamma_certified >= gamma (1 - eps)."""
        return self.certificate.is_stable and self.gamma_certified >= self.gamma * (1.0 - eps)

    def check(self, rtol: float = 1e-9) -> "FeasibilityResult":
        """Raise CertificateError unless :meth:`is_certified`; returns self."""
        if not self.is_certified(rtol):
            raise CertificateError(self.K, f"certified gamma {self.gamma_certified:.9g} below the "
                                           f"requested gamma {self.gamma:.9g}")
        return self
