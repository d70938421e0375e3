"""Theorem 1 synthesis: certified optimum, feasibility, bisection, scaling, property test."""

import math

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from wholebody.exceptions import CertificateError, InfeasibleError, ParameterError
from wholebody.lipm import discretize
from wholebody.params import RobotParams
from wholebody.synthesis import (bisect_max_gamma, certify, energy_to_peak_gain, feasible_gain,
                                 gamma_certified, max_gamma, synthesize_robust)

PAPER_KX = [1.3457, 0.3587]
PAPER_KY = [1.5891, 0.4236]


def impulse_gain(K, lipm, n=20000):
    """Independent of (12): sqrt(sum_i |K A_2d^i B_wd|^2), the series (17)."""
    A2 = lipm.closed_loop(K)
    v = lipm.B_wd[:, 0].copy()
    total = 0.0
    for _ in range(n):
        total += float(np.dot(K, v)) ** 2
        v = A2 @ v
    return math.sqrt(total)


def independent_minimum(lipm, omega0):
    """Nelder-Mead over stabilizing K of sqrt(K X K^T), several starts (no SDP)."""
    def f(k):
        g = energy_to_peak_gain(k, lipm)
        return g if math.isfinite(g) else 1e9
    best = None
    for k0 in ([1.5, 0.5 / omega0], [3.0, 2.0 / omega0], [1.2, 0.1 / omega0]):
        if not math.isfinite(energy_to_peak_gain(k0, lipm)):
            continue
        r = minimize(f, k0, method="Nelder-Mead",
                     options=dict(xatol=1e-10, fatol=1e-16, maxiter=4000))
        if best is None or r.fun < best.fun:
            best = r
    return best


def test_paper_optimum_certified(params, lipm):
    rx = synthesize_robust(params, "x")
    ry = synthesize_robust(params, "y")
    for r in (rx, ry):
        assert r.certificate.is_stable and r.is_certified(1e-3)
        assert r.relative_gap < 1e-6          # LMI and Lyapunov agree far below the 0.1 % contract
    # Known answer (independent Nelder-Mead, see independent_minimum): gamma_x ~ 891.99, gamma_y ~ 486.54.
    assert rx.gamma_certified == pytest.approx(891.989, rel=1e-5)
    assert ry.gamma_certified == pytest.approx(486.540, rel=1e-5)
    # Proposition 1: gamma scales with sigma and the optimal K does not depend on sigma.
    np.testing.assert_allclose(rx.K, ry.K, rtol=1e-4)
    assert rx.gamma_max / ry.gamma_max == pytest.approx(0.11 / 0.06, rel=1e-6)
    # The certificate agrees with the impulse-response series (18), independent of scipy's solver.
    assert rx.certificate.gain == pytest.approx(impulse_gain(rx.K, lipm), rel=1e-9)
    best = independent_minimum(lipm, lipm.omega0)
    assert 0.11 / best.fun == pytest.approx(rx.gamma_certified, rel=1e-6)
    np.testing.assert_allclose(rx.K, best.x, rtol=2e-3)


def test_paper_gains_are_not_the_optimum(lipm):
    gx = gamma_certified(PAPER_KX, lipm, 0.11)
    gy = gamma_certified(PAPER_KY, lipm, 0.06)
    # Certified energy bounds of the paper's own gains (they exceed the printed 507.5 / 305.5).
    assert gx == pytest.approx(779.934, rel=1e-5)
    assert gy == pytest.approx(470.177, rel=1e-5)
    opt = max_gamma(lipm, 0.11)
    assert gx < opt.gamma_certified and 0.11 / 0.06 * gy < opt.gamma_certified


def test_naive_sdp_returns_non_stabilizing_gain(lipm):
    # Regression for the conditioning issue: unscaled LMIs "solve" but K does not stabilize A_2d.
    naive = max_gamma(lipm, 0.11, conditioning=False)
    assert not naive.certificate.is_stable
    with pytest.raises(CertificateError, match="not Schur stable"):
        naive.check()


def test_feasibility_and_infeasibility(lipm):
    res = feasible_gain(lipm, 0.11, 800.0, axis="x").check()
    assert res.gamma_certified > 800.0 and res.margin > 0
    with pytest.raises(InfeasibleError) as info:
        feasible_gain(lipm, 0.11, 900.0, axis="x")
    assert info.value.gamma == 900.0
    assert info.value.gamma_max == pytest.approx(891.989, rel=1e-5)
    assert str(info.value) == ("LMIs (19)-(20) infeasible for gamma=900 on axis x: "
                               "the largest feasible gamma is 891.989")


def test_bisection_agrees_with_one_sdp(lipm):
    one = max_gamma(lipm, 0.06).check()
    bis = bisect_max_gamma(lipm, 0.06, rtol=1e-4).check()
    assert bis.n_solves > 10
    assert bis.gamma_max <= one.gamma_max * (1 + 1e-7)
    assert bis.gamma_max == pytest.approx(one.gamma_max, rel=1.5e-4)


def test_certificate_of_unstable_gain(lipm):
    cert = certify([0.5, 0.1], lipm)      # k1 < 1: the CoM diverges
    assert not cert.is_stable and cert.gain == math.inf
    assert gamma_certified([0.5, 0.1], lipm, 0.11) == 0.0
    X = sla.solve_discrete_lyapunov(lipm.closed_loop(PAPER_KX), lipm.B_wd @ lipm.B_wd.T)
    A2 = lipm.closed_loop(PAPER_KX)
    np.testing.assert_allclose(A2 @ X @ A2.T - X + lipm.B_wd @ lipm.B_wd.T, 0.0, atol=1e-20)


def test_bad_inputs(params, lipm):
    with pytest.raises(ParameterError, match=r"^axis: must be 'x' or 'y', got 'z'$"):
        synthesize_robust(params, "z")
    with pytest.raises(ParameterError, match=r"^method: must be 'one-sdp' or 'bisection', got 'x'$"):
        synthesize_robust(params, "x", method="x")
    with pytest.raises(ParameterError, match=r"^sigma: must be a finite positive number, got -1.0$"):
        max_gamma(lipm, -1.0)
    with pytest.raises(ParameterError, match=r"^gamma: must be a finite positive number, got 0$"):
        feasible_gain(lipm, 0.1, 0)


@settings(max_examples=20, deadline=None)
@given(mass=st.floats(10.0, 150.0), h=st.floats(0.3, 1.2), dt=st.floats(5e-4, 1e-2),
       sigma=st.floats(0.01, 0.2))
def test_sdp_optimum_matches_independent_minimization(mass, h, dt, sigma):
    p = RobotParams("random", mass, h, sigma, sigma, dt_s=dt)
    lip = discretize(p)
    res = max_gamma(lip, sigma).check(1e-3)
    best = independent_minimum(lip, lip.omega0)
    # Same optimal energy-to-peak gain within 1e-5 relative; SDP never worse than the local search.
    assert res.certificate.gain == pytest.approx(best.fun, rel=1e-5)
    assert res.certificate.gain <= best.fun * (1 + 1e-6)


def test_worst_case_attains_sigma(params, lipm):
    from wholebody.lipm import simulate_error
    from wholebody.synthesis import worst_case_disturbance, worst_case_peak
    for axis in "xy":
        r = synthesize_robust(params, axis)
        w = worst_case_disturbance(r.K, lipm, r.gamma_certified)
        assert np.linalg.norm(w) == pytest.approx(r.gamma_certified, rel=1e-12)
        _, z = simulate_error(lipm, r.K, w)
        assert int(np.argmax(np.abs(z))) == w.size          # peak just after the last sample
        assert np.max(np.abs(z)) == pytest.approx(r.sigma_m, rel=5e-3)
        assert worst_case_peak(r.K, lipm, r.gamma_certified) == pytest.approx(np.max(np.abs(z)), rel=1e-9)
        _, z_big = simulate_error(lipm, r.K, 1.05 * w)
        assert np.max(np.abs(z_big)) > 1.04 * r.sigma_m
    with pytest.raises(ParameterError, match=r"^energy_l2: must be a finite non-negative number"):
        worst_case_disturbance(r.K, lipm, -1.0)
    with pytest.raises(CertificateError, match="not Schur stable"):
        worst_case_disturbance([0.5, 0.1], lipm, 1.0)


def test_continuous_time_limit_closed_form():
    # T -> 0: the optimum is ZMP feedback on the DCM error, K = 2 [1, 1/omega0], and the continuous
    # energy bound is sigma m omega0^(3/2) / sqrt(2) (minimise k^2 / (2 m^2 omega0^3 (k - 1)) over k).
    p = RobotParams("fine", 50.0, 0.697, 0.11, 0.06, dt_s=1e-4)
    r = synthesize_robust(p, "x")
    w0 = p.omega0
    np.testing.assert_allclose(r.K, [2.0, 2.0 / w0], rtol=1e-3)
    assert r.gamma_certified * math.sqrt(p.dt_s) == pytest.approx(0.11 * 50.0 * w0**1.5 / math.sqrt(2), rel=1e-3)
