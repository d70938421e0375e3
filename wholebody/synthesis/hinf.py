"""State-feedback H-infinity baselines of Section IV-B, by LMI, with a frequency-sweep certificate.

Regulated outputs of the error system (7) with v = K e (so z_inf,4 = z of (14)):
    z_inf,1 = e,  z_inf,2 = [e; 0.1 K e],  z_inf,3 = [e; K e],  z_inf,4 = K e,
i.e. z = C e + D v with (C, D) from :func:`output_matrices`.

LMI (discrete bounded-real lemma in the form of de Oliveira, Geromel & Bernussou 2002 [17]):
||C_cl (zI - A_2d)^-1 B_wd||_inf^2 < mu iff there is P > 0 with

    [[P, A_2d P, B_wd, 0], [P A_2d^T, P, 0, P C_cl^T], [B_wd^T, 0, I, 0], [0, C_cl P, 0, mu I]] > 0,

C_cl = C + D K. With Y = K P it is linear in (P, Y, mu); we minimise mu. It is solved in the
coordinates of :mod:`.scaling` (state scaling S, disturbance scaling beta, delta congruence of the
first two block rows; all exact). The achieved norm is certified independently by a dense sweep of
the closed-loop frequency response on the unit circle (:func:`hinf_norm`), refined locally.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import cvxpy as cp
import numpy as np
from scipy.optimize import minimize_scalar

from ..exceptions import CertificateError, ParameterError, SolverError
from ..lipm import DiscreteLipm, as_gain, discretize, spectral_radius
from ..params import RobotParams
from .scaling import scale

OUTPUTS = (1, 2, 3, 4)


def output_matrices(output: int) -> tuple[np.ndarray, np.ndarray]:
    """(C, D) with z_inf,output = C e + D (K e) (Section IV-B)."""
    if output == 1:
        return np.eye(2), np.zeros((2, 1))
    if output in (2, 3):
        rho = 0.1 if output == 2 else 1.0
        return np.vstack([np.eye(2), np.zeros((1, 2))]), np.array([[0.0], [0.0], [rho]])
    if output == 4:
        return np.zeros((1, 2)), np.ones((1, 1))
    raise ParameterError("output", f"must be one of 1, 2, 3, 4 (z_inf,1..4), got {output!r}")


def frequency_response_norm(K: object, lipm: DiscreteLipm, output: int, theta: np.ndarray) -> np.ndarray:
    """|| (C + D K) (e^{j theta} I - A_2d)^-1 B_wd ||_2 for each theta (single input w)."""
    Kv = as_gain(K)
    C, D = output_matrices(output)
    Ccl = C + D @ Kv.reshape(1, 2)
    A2 = lipm.closed_loop(Kv)
    b = lipm.B_wd[:, 0]
    z = np.exp(1j * np.asarray(theta, dtype=float))
    # (zI - A)^-1 b for 2x2 A in closed form.
    a11, a12, a21, a22 = z - A2[0, 0], -A2[0, 1], -A2[1, 0], z - A2[1, 1]
    det = a11 * a22 - a12 * a21
    x1 = (a22 * b[0] - a12 * b[1]) / det
    x2 = (-a21 * b[0] + a11 * b[1]) / det
    G = Ccl[:, :1] * x1 + Ccl[:, 1:] * x2
    return np.sqrt(np.sum(np.abs(G) ** 2, axis=0))


def hinf_norm(K: object, lipm: DiscreteLipm, output: int, n_grid: int = 20001) -> float:
    """H-infinity norm of w -> z_inf,output for gain K by a dense log/linear sweep of theta in
    [0, pi], refined by a bounded scalar search around the best grid point. inf if unstable."""
    Kv = as_gain(K)
    if spectral_radius(lipm.closed_loop(Kv)) >= 1.0:
        return math.inf
    theta = np.unique(np.concatenate([[0.0], np.logspace(-9, math.log10(math.pi), n_grid),
                                      np.linspace(0.0, math.pi, n_grid // 4)]))
    mag = frequency_response_norm(Kv, lipm, output, theta)
    i = int(np.argmax(mag))
    best = float(mag[i])
    lo, hi = theta[max(i - 1, 0)], theta[min(i + 1, theta.size - 1)]
    if hi > lo:
        res = minimize_scalar(lambda th: -frequency_response_norm(Kv, lipm, output, np.array([th]))[0],
                              bounds=(lo, hi), method="bounded", options={"xatol": 1e-14})
        best = max(best, -float(res.fun))
    return best


@dataclass(frozen=True)
class HinfResult:
    """H-infinity state-feedback gain for z_inf,output on one axis.

    Attributes:
        axis: "x" or "y" (the model is the same; kept for labels).
        output: 1..4.
        K: gain, shape (2,).
        hinf_norm: LMI value sqrt(mu*) of the w -> z gain (force in N to z in m).
        hinf_norm_certified: frequency-sweep value for K.
        spectral_radius: of A_2d.
        solve_time_s: [s].
    """

    axis: str
    output: int
    K: np.ndarray
    hinf_norm: float
    hinf_norm_certified: float
    spectral_radius: float
    solve_time_s: float

    @property
    def relative_gap(self) -> float:
        return abs(self.hinf_norm - self.hinf_norm_certified) / self.hinf_norm_certified

    def is_certified(self, eps: float = 1e-3) -> bool:
        return self.spectral_radius < 1.0 and self.relative_gap <= eps

    def check(self, rtol: float = 1e-3) -> "HinfResult":
        if self.spectral_radius >= 1.0:
            raise CertificateError(self.K, f"A_2d not Schur stable (spectral radius {self.spectral_radius:.9f})")
        if not self.is_certified(rtol):
            raise CertificateError(self.K, f"LMI H-inf norm {self.hinf_norm:.9g} and frequency sweep "
                                           f"{self.hinf_norm_certified:.9g} differ by {self.relative_gap:.3g}")
        return self


def hinf_synthesis(lipm: DiscreteLipm, output: int, axis: str = "") -> HinfResult:
    """Minimise the l2 gain of w -> z_inf,output over state feedback K (LMI above); not checked."""
    C, D = output_matrices(output)
    sl = scale(lipm)
    dt = sl.dt_s
    sq = math.sqrt(dt)
    Ct = C @ sl.S  # z = C e + D K e = (C S + D K~) e~
    p = C.shape[0]
    P = cp.Variable((2, 2), symmetric=True)
    Y = cp.Variable((1, 2))
    mu = cp.Variable()
    FP = ((sl.A_d - np.eye(2)) @ P + sl.B_ud @ Y) / dt
    CP = Ct @ P + D @ Y  # p x 2
    b = sl.B_wd / sq
    M = cp.bmat([
        [-(FP + FP.T), sq * FP, b, -CP.T / sq],
        [sq * FP.T, P, np.zeros((2, 1)), CP.T],
        [b.T, np.zeros((1, 2)), np.ones((1, 1)), np.zeros((1, p))],
        [-CP / sq, CP, np.zeros((p, 1)), mu * np.eye(p)],
    ])
    problem = cp.Problem(cp.Minimize(mu), [0.5 * (M + M.T) >> 0])
    t0 = time.perf_counter()
    try:
        problem.solve(solver="CLARABEL")
    except cp.error.SolverError as exc:  # pragma: no cover
        raise SolverError(f"H-inf z_inf,{output}", f"solver failed: {exc}") from exc
    elapsed = time.perf_counter() - t0
    if problem.status != cp.OPTIMAL:
        raise SolverError(f"H-inf z_inf,{output}", str(problem.status))
    K = sl.gain_to_original(Y.value @ np.linalg.inv(P.value)).reshape(2)
    # w~ = beta w  =>  ||w -> z|| = beta ||w~ -> z||.
    gamma = sl.beta * math.sqrt(max(float(mu.value), 0.0))
    return HinfResult(axis=axis, output=output, K=K, hinf_norm=gamma,
                      hinf_norm_certified=hinf_norm(K, lipm, output),
                      spectral_radius=spectral_radius(lipm.closed_loop(K)), solve_time_s=elapsed)


def synthesize_hinf(params: RobotParams, axis: str, output: int) -> HinfResult:
    """H-infinity baseline K_inf,output for robot ``params`` on ``axis``, certified (rtol 1e-3)."""
    params.sigma(axis)  # validates the axis name
    if output not in OUTPUTS:
        output_matrices(output)  # raises the ParameterError
    return hinf_synthesis(discretize(params), output, axis).check(1e-3)
