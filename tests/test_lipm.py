"""LIPM (2)-(4): exact ZOH against closed forms, closed-loop (6)-(7) consistency."""

import numpy as np
import pytest

from wholebody.exceptions import ParameterError
from wholebody.lipm import (closed_form, dcm, discretize, is_schur, simulate_error,
                            simulate_tracking)
from wholebody.params import RobotParams


def test_continuous_matrices_eq3(lipm):
    w2 = 9.81 / 0.697
    np.testing.assert_allclose(lipm.A, [[0, 1], [w2, 0]], rtol=1e-15)
    np.testing.assert_allclose(lipm.B_w, [[0], [1 / 50.0]], rtol=1e-15)
    np.testing.assert_allclose(lipm.B_u, [[0], [-w2]], rtol=1e-15)
    assert lipm.omega0 == pytest.approx(np.sqrt(w2), rel=1e-15)


@pytest.mark.parametrize("mass,h,dt", [(50.0, 0.697, 1e-3), (93.0, 0.87, 2e-3), (10.0, 0.3, 5e-3)])
def test_zoh_matches_cosh_sinh(mass, h, dt):
    lip = discretize(RobotParams("t", mass, h, 0.1, 0.05, dt_s=dt))
    A_d, B_wd, B_ud = closed_form(lip.omega0, mass, dt)
    np.testing.assert_allclose(lip.A_d, A_d, rtol=1e-12, atol=0)
    np.testing.assert_allclose(lip.B_ud, B_ud, rtol=1e-9, atol=0)
    np.testing.assert_allclose(lip.B_wd, B_wd, rtol=1e-9, atol=0)
    assert lip.A_d.shape == (2, 2) and lip.B_wd.shape == (2, 1) and lip.B_ud.shape == (2, 1)


def test_paper_bwd_is_tiny(lipm):
    # The conditioning issue of the synthesis: B_wd ~ 1e-5 (first entry ~ 1e-8).
    assert 1.5e-5 < lipm.B_wd[1, 0] < 2.5e-5
    assert lipm.B_wd[0, 0] == pytest.approx(1e-6 / 2 / 50, rel=1e-3)


def test_zoh_differs_from_euler(lipm):
    euler = np.eye(2) + lipm.A * lipm.dt_s
    assert np.max(np.abs(lipm.A_d - euler)) > 1e-6


def test_tracking_without_disturbance_follows_reference(lipm):
    n = 500
    mu = 0.02 * np.sin(np.linspace(0, 3, n))
    phi = np.zeros((n + 1, 2))
    phi[0] = [0.01, 0.0]
    for k in range(n):
        phi[k + 1] = lipm.A_d @ phi[k] + lipm.B_ud[:, 0] * mu[k]
    K = [1.3457, 0.3587]
    run = simulate_tracking(lipm, K, phi, mu)
    np.testing.assert_allclose(run.e, 0.0, atol=1e-14)
    # With an initial error, e follows (7) exactly and z = K e (14).
    run = simulate_tracking(lipm, K, phi, mu, w=np.ones(n) * 5.0, x0=[0.0, 0.0])
    e, z = simulate_error(lipm, K, np.ones(n) * 5.0, e0=phi[0])
    np.testing.assert_allclose(run.e, e, atol=1e-12)
    np.testing.assert_allclose(run.z, z[:-1], atol=1e-12)
    np.testing.assert_allclose(run.z, run.e[:-1] @ np.array(K), atol=1e-12)


def test_closed_loop_and_dcm(lipm):
    assert not is_schur(lipm.A_d)
    assert is_schur(lipm.closed_loop([1.3457, 0.3587]))
    assert dcm(np.array([0.1, lipm.omega0]), lipm.omega0) == pytest.approx(1.1)


def test_bad_gain_message(lipm):
    with pytest.raises(ParameterError, match=r"^K: must be 2 finite numbers"):
        lipm.closed_loop([1.0, float("nan")])
