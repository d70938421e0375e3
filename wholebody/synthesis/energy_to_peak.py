"""Theorem 1 (LMIs (19)-(21)) as SDPs in cvxpy/Clarabel: one-SDP optimum, feasibility, bisection.

Correction to the paper: LMI (20) is printed with X in its (2,2) block; the proof (the Schur
complement step from (30) to (31)) shows that block is P. We implement

    (19)  [[sigma_gamma^2, Q], [Q^T, P]] > 0
    (20') [[P, A_d P + B_ud Q, B_wd], [P A_d^T + Q^T B_ud^T, P, 0], [B_wd^T, 0, 1]] > 0

with K = Q P^-1 (21), in the exact rescaled form of :mod:`.scaling` (state scaling S,
disturbance scaling beta and the delta-operator congruence of the Lyapunov block). Without it
the solver reports "optimal" for a K that does not stabilize A_2d (``conditioning=False``
reproduces that; tests keep it as a regression).

* :func:`max_gamma` -- the maximum gamma as ONE SDP: (19) is linear in s = sigma_gamma^2, so
  minimise s; gamma_max = sigma / sqrt(s*).
* :func:`feasible_gain` -- the paper's form, gamma given; raises InfeasibleError carrying the
  largest feasible gamma.
* :func:`bisect_max_gamma` -- the paper's procedure ("take gamma larger until infeasible"),
  kept for comparison (scripts/bench_synthesis.py).

Every K is certified by :mod:`.certificate` (scipy Lyapunov solve, no cvxpy).
"""

from __future__ import annotations

import math
import threading
import time

import cvxpy as cp
import numpy as np

from ..exceptions import InfeasibleError, ParameterError, SolverError
from ..lipm import DiscreteLipm, discretize
from ..params import RobotParams
from .certificate import certify
from .result import FeasibilityResult, RobustResult
from .scaling import ScaledLipm, scale

SOLVER = "CLARABEL"
FEASIBILITY_MARGIN = 1e-7
"""Smallest LMI margin t (in the scaled, O(1) coordinates) accepted as strict feasibility."""


def _check_sigma(sigma: float) -> float:
    if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not math.isfinite(sigma) or sigma <= 0:
        raise ParameterError("sigma", f"must be a finite positive number, got {sigma!r}")
    return float(sigma)


class _Theorem1Problem:
    """(19)-(20') in scaled coordinates with the model as cvxpy Parameters (DPP), compiled once
    and reused for every LIPM (the structure does not depend on the robot).

    mode "min-s": minimise s (one-SDP optimum); mode "max-t": s is a Parameter and the margin t
    of ``(19) >> t I``, ``(20') >> t I`` is maximised (strict feasibility for a given gamma).
    """

    def __init__(self, mode: str) -> None:
        self.mode = mode
        self.FA = cp.Parameter((2, 2))   # (A~_d - I) / T
        self.FB = cp.Parameter((2, 1))   # B~_ud / T
        self.GA = cp.Parameter((2, 2))   # sqrt(T) (A~_d - I) / T
        self.GB = cp.Parameter((2, 1))   # sqrt(T) B~_ud / T
        self.b = cp.Parameter((2, 1))    # B~_wd / sqrt(T)
        self.P = cp.Variable((2, 2), symmetric=True)
        self.Q = cp.Variable((1, 2))
        if mode == "min-s":
            self.s = cp.Variable()
            t = 0.0
        else:
            self.s = cp.Parameter(nonneg=True)
            self.t = cp.Variable()
            t = self.t
        P, Q = self.P, self.Q
        FP = self.FA @ P + self.FB @ Q
        M12 = self.GA @ P + self.GB @ Q
        M19 = cp.bmat([[cp.reshape(self.s, (1, 1), order="C"), Q], [Q.T, P]])
        M20 = cp.bmat([
            [-(FP + FP.T), M12, self.b],
            [M12.T, P, np.zeros((2, 1))],
            [self.b.T, np.zeros((1, 2)), np.ones((1, 1))],
        ])
        # Symmetrise explicitly: cvxpy's PSD constraint needs a symmetric expression.
        cons = [0.5 * (M19 + M19.T) >> t * np.eye(3), 0.5 * (M20 + M20.T) >> t * np.eye(5)]
        objective = cp.Minimize(self.s) if mode == "min-s" else cp.Maximize(self.t)
        self.problem = cp.Problem(objective, cons)

    def set_model(self, sl: ScaledLipm) -> None:
        dt = sl.dt_s
        self.FA.value = (sl.A_d - np.eye(2)) / dt
        self.FB.value = sl.B_ud / dt
        self.GA.value = math.sqrt(dt) * self.FA.value
        self.GB.value = math.sqrt(dt) * self.FB.value
        self.b.value = sl.B_wd / math.sqrt(dt)

    def gain(self, sl: ScaledLipm) -> np.ndarray:
        return sl.gain_to_original(self.Q.value @ np.linalg.inv(self.P.value)).reshape(2)


_CACHE: dict[str, _Theorem1Problem] = {}
_LOCK = threading.Lock()
"""Guards the cached problems (their Parameter values) when called from several threads."""


def _problem(mode: str, fresh: bool = False) -> _Theorem1Problem:
    if fresh:
        return _Theorem1Problem(mode)
    if mode not in _CACHE:
        _CACHE[mode] = _Theorem1Problem(mode)
    return _CACHE[mode]


def _naive_lmis(lipm: DiscreteLipm, s, P, Q):
    """(19)-(20') exactly as printed (only the X -> P correction), no scaling."""
    AP = lipm.A_d @ P + lipm.B_ud @ Q
    M19 = cp.bmat([[cp.reshape(s, (1, 1), order="C"), Q], [Q.T, P]])
    M20 = cp.bmat([
        [P, AP, lipm.B_wd],
        [AP.T, P, np.zeros((2, 1))],
        [lipm.B_wd.T, np.zeros((1, 2)), np.ones((1, 1))],
    ])
    return [0.5 * (M19 + M19.T) >> 0, 0.5 * (M20 + M20.T) >> 0]


def _solve(problem: cp.Problem, name: str) -> float:
    try:
        problem.solve(solver=SOLVER)
    except cp.error.SolverError as exc:  # pragma: no cover - solver crash
        raise SolverError(name, f"solver failed: {exc}") from exc
    if problem.status not in (cp.OPTIMAL,):
        raise SolverError(name, str(problem.status))
    return float(problem.value)


def max_gamma(lipm: DiscreteLipm, sigma: float, axis: str = "", conditioning: bool = True,
              fresh: bool = False) -> RobustResult:
    """Largest gamma of Theorem 1 as one SDP: minimise s = sigma_gamma^2 s.t. (19), (20').

    Args:
        lipm: the discretized model (4).
        sigma: admissible ZMP error of (8) [m].
        axis: label only.
        conditioning: False solves the unscaled LMIs (to demonstrate the failure; do not use).
        fresh: build and compile a new cvxpy problem instead of the cached one (benchmarks).

    Returns:
        A RobustResult (not yet checked; :func:`synthesize_robust` checks it).
    """
    sigma = _check_sigma(sigma)
    t0 = time.perf_counter()
    if conditioning:
        sl = scale(lipm)
        with _LOCK:
            prob = _problem("min-s", fresh)
            prob.set_model(sl)
            _solve(prob.problem, "Theorem 1 max gamma")
            K = prob.gain(sl)
            sigma_gamma2 = float(prob.s.value) * sl.beta**2
    else:
        P = cp.Variable((2, 2), symmetric=True)
        Q = cp.Variable((1, 2))
        s = cp.Variable()
        problem = cp.Problem(cp.Minimize(s), _naive_lmis(lipm, s, P, Q))
        _solve(problem, "Theorem 1 max gamma (unscaled)")
        K = (Q.value @ np.linalg.inv(P.value)).reshape(2)
        sigma_gamma2 = float(s.value)
    elapsed = time.perf_counter() - t0
    cert = certify(K, lipm)
    gamma_lmi = sigma / math.sqrt(sigma_gamma2) if sigma_gamma2 > 0 else math.inf
    return RobustResult(axis=axis, sigma_m=sigma, K=K, gamma_max=gamma_lmi,
                        gamma_certified=cert.gamma(sigma), certificate=cert,
                        solve_time_s=elapsed, method="one-sdp", n_solves=1)


class _FeasibilityProblem:
    """(19)-(20') for a given gamma: s = (sigma/gamma)^2 is a Parameter, the margin t is maximised."""

    def __init__(self, lipm: DiscreteLipm) -> None:
        self.sl = scale(lipm)
        with _LOCK:
            self.prob = _problem("max-t")

    def solve(self, sigma: float, gamma: float) -> tuple[float, np.ndarray | None]:
        """(margin t*, K or None when t* <= FEASIBILITY_MARGIN)."""
        prob = self.prob
        with _LOCK:
            prob.set_model(self.sl)
            prob.s.value = (sigma / gamma) ** 2 / self.sl.beta**2
            _solve(prob.problem, "Theorem 1 feasibility")
            t = float(prob.t.value)
            K = prob.gain(self.sl) if t > FEASIBILITY_MARGIN else None
        return t, K


def feasible_gain(lipm: DiscreteLipm, sigma: float, gamma: float, axis: str = "") -> FeasibilityResult:
    """Theorem 1 for a given gamma: a K with (11) (maximal LMI margin), certified.

    Raises:
        InfeasibleError: (19)-(20') are infeasible for this gamma; carries gamma_max from
            :func:`max_gamma`.
    """
    sigma = _check_sigma(sigma)
    if isinstance(gamma, bool) or not isinstance(gamma, (int, float)) or not math.isfinite(gamma) or gamma <= 0:
        raise ParameterError("gamma", f"must be a finite positive number, got {gamma!r}")
    t0 = time.perf_counter()
    margin, K = _FeasibilityProblem(lipm).solve(sigma, float(gamma))
    elapsed = time.perf_counter() - t0
    if K is not None:
        cert = certify(K, lipm)
        result = FeasibilityResult(axis=axis, sigma_m=sigma, K=K, gamma=float(gamma),
                                   gamma_certified=cert.gamma(sigma), certificate=cert,
                                   solve_time_s=elapsed, margin=margin)
        if result.is_certified():
            return result
    raise InfeasibleError(float(gamma), max_gamma(lipm, sigma, axis).gamma_max, axis)


def bisect_max_gamma(lipm: DiscreteLipm, sigma: float, axis: str = "", rtol: float = 1e-4,
                     gamma_start: float = 1.0) -> RobustResult:
    """The paper's procedure: grow gamma (doubling) until (19)-(20') are infeasible, then bisect
    to relative width ``rtol``. gamma_max is the largest feasible gamma found; K is its gain."""
    sigma = _check_sigma(sigma)
    t0 = time.perf_counter()
    problem = _FeasibilityProblem(lipm)
    n = 0
    lo, K_lo, hi = 0.0, None, gamma_start
    while True:
        n += 1
        _, K = problem.solve(sigma, hi)
        if K is None:
            break
        lo, K_lo, hi = hi, K, 2.0 * hi
        if n > 200:  # pragma: no cover - an unbounded gamma would mean B_wd = 0
            raise SolverError("Theorem 1 bisection", "gamma unbounded")
    while K_lo is None or (hi - lo) > rtol * lo:
        mid = 0.5 * (lo + hi)
        n += 1
        _, K = problem.solve(sigma, mid)
        if K is None:
            hi = mid
        else:
            lo, K_lo = mid, K
        if hi < 1e-300:  # pragma: no cover
            raise SolverError("Theorem 1 bisection", "no feasible gamma")
    elapsed = time.perf_counter() - t0
    cert = certify(K_lo, lipm)
    return RobustResult(axis=axis, sigma_m=sigma, K=K_lo, gamma_max=lo,
                        gamma_certified=cert.gamma(sigma), certificate=cert,
                        solve_time_s=elapsed, method="bisection", n_solves=n)


def synthesize_robust(params: RobotParams, axis: str, method: str = "one-sdp") -> RobustResult:
    """Optimal robust gain of Theorem 1 on ``axis`` for robot ``params``, certified (rtol 1e-3).

    Args:
        params: the robot.
        axis: "x" or "y" (selects sigma_x_m or sigma_y_m).
        method: "one-sdp" (default) or "bisection".
    """
    sigma = params.sigma(axis)
    lipm = discretize(params)
    if method == "one-sdp":
        result = max_gamma(lipm, sigma, axis)
    elif method == "bisection":
        result = bisect_max_gamma(lipm, sigma, axis)
    else:
        raise ParameterError("method", f"must be 'one-sdp' or 'bisection', got {method!r}")
    return result.check(1e-3)
