"""Unit tests of the control stage: support-region geometry, tracking law (6), DCM gain,
gain designs by name, and the inner ZMP loop on a simplified body model (no simulator)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wholebody.control.dcm import dcm, dcm_gain
from wholebody.control.inner_loop import InnerLoopGains, ZmpInnerLoop
from wholebody.control.robust import design_gains
from wholebody.control.tracking import TrackingLaw
from wholebody.exceptions import ParameterError
from wholebody.gait import support_region as sr
from wholebody.lipm import discretize
from wholebody.params import RobotParams

TALOS_LIKE = RobotParams(name="talos-like", mass_kg=90.27, com_height_m=0.8797, sigma_x_m=0.095, sigma_y_m=0.055)
SQUARE = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])


def test_support_region_geometry():
    hull = sr.clean_vertices(np.vstack([SQUARE, [[np.nan, np.nan]]]))
    assert len(hull) == 4
    assert sr.signed_margin(np.array([0.0, 0.0]), hull) == pytest.approx(0.1, abs=1e-12)
    assert sr.signed_margin(np.array([0.13, 0.0]), hull) == pytest.approx(-0.03, abs=1e-12)
    small = sr.shrink(hull, 0.01)
    assert np.max(np.abs(small)) == pytest.approx(0.09, abs=1e-12)
    p, clamped = sr.clamp(np.array([0.5, 0.02]), small)
    assert clamped and p == pytest.approx([0.09, 0.02], abs=1e-12)
    p, clamped = sr.clamp(np.array([0.01, 0.02]), small)
    assert not clamped and p == pytest.approx([0.01, 0.02])
    with pytest.raises(ParameterError, match="margin_m"):
        sr.shrink(hull, 0.2)


def test_tracking_law_is_equation_6():
    law = TrackingLaw((1.5, 0.4), (2.0, 0.5))
    mu = np.array([0.01, -0.02])
    phi = np.array([[0.03, 0.1], [0.0, -0.2]])
    x_hat = np.array([[0.02, 0.3], [0.01, 0.0]])
    u = law.zmp_command(mu, phi, x_hat)
    assert u[0] == pytest.approx(0.01 - (1.5 * 0.01 + 0.4 * (0.1 - 0.3)), abs=1e-15)
    assert u[1] == pytest.approx(-0.02 - (2.0 * -0.01 + 0.5 * -0.2), abs=1e-15)
    with pytest.raises(ParameterError, match="K"):
        TrackingLaw((1.0, float("nan")), (1.0, 1.0))


def test_dcm_gain_is_dcm_feedback():
    omega0 = TALOS_LIKE.omega0
    K = dcm_gain(omega0)
    assert K == pytest.approx([3.0, 3.0 / omega0])
    # u - mu = K (x - phi) equals (1 + k/omega0)(xi - xi_ref)
    x, phi = np.array([0.02, 0.1]), np.array([0.0, 0.0])
    xi = dcm(x[0], x[1], omega0)
    assert K @ (x - phi) == pytest.approx(3.0 * xi, rel=1e-12)
    with pytest.raises(ParameterError, match="k_xi_per_s"):
        dcm_gain(omega0, -1.0)


def test_designs_by_name_are_certified():
    robust = design_gains("robust", TALOS_LIKE)
    dcm_d = design_gains("dcm", TALOS_LIKE)
    for d in (robust, dcm_d):
        assert d.spectral_radius["x"] < 1.0
    # robust maximises the certified bound: any other stabilising K certifies less
    assert robust.gamma_certified["x"] > dcm_d.gamma_certified["x"]
    # gamma scales with sigma, K does not depend on it (Proposition 1)
    assert robust.law.K_x == pytest.approx(robust.law.K_y, rel=1e-6)
    assert robust.gamma_certified["x"] / robust.gamma_certified["y"] == pytest.approx(0.095 / 0.055, rel=1e-6)
    with pytest.raises(ParameterError, match="controller"):
        design_gains("pid", TALOS_LIKE)


class ServoLipmBody:
    """Simplified body: the CoM follows the commanded CoM through a critically damped
    second-order position servo (bandwidth ``wn``), and the measured ZMP is the LIPM (1)
    solved for p: p = c - cdd / omega0^2 + f / (m omega0^2)."""

    def __init__(self, params: RobotParams, wn: float = 60.0) -> None:
        self.m, self.w0, self.dt, self.wn = params.mass_kg, params.omega0, params.dt_s, wn
        self.c = np.zeros(2)
        self.cd = np.zeros(2)

    def step(self, c_cmd: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        cdd = self.wn**2 * (c_cmd - self.c) - 2.0 * self.wn * self.cd
        self.cd = self.cd + self.dt * cdd
        self.c = self.c + self.dt * self.cd
        p = self.c - cdd / self.w0**2 + f / (self.m * self.w0**2)
        return p, self.c.copy(), self.cd.copy()


def _closed_loop(force: np.ndarray, params: RobotParams, gains: InnerLoopGains, K=None):
    body = ServoLipmBody(params)
    loop = ZmpInnerLoop(gains, params.mass_kg, params.omega0, params.dt_s)
    loop.reset(np.zeros(2), np.zeros(2))
    law = TrackingLaw(K if K is not None else (2.0, 0.6), K if K is not None else (2.0, 0.6))
    p, c, cd = np.zeros(2), np.zeros(2), np.zeros(2)
    big = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    P, U = [], []
    for k in range(len(force)):
        u = law.zmp_command(np.zeros(2), np.zeros((2, 2)), np.array([[c[0], cd[0]], [c[1], cd[1]]]))
        out = loop.step(u, p, c, cd, big)
        p, c, cd = body.step(out.com_cmd_in_world_m, force[k])
        P.append(p)
        U.append(out.zmp_cmd_in_world_m)
    return np.array(P), np.array(U), loop


def test_inner_loop_observer_recovers_a_constant_force():
    params = TALOS_LIKE
    n = 3000
    force = np.zeros((n, 2))
    force[500:, 0] = 40.0
    P, U, loop = _closed_loop(force, params, InnerLoopGains(k_z_per_s=1.0))
    assert loop.f_hat[0] == pytest.approx(40.0, rel=0.02)
    # the onset spike f/(m omega0^2) = 40 mm decays: < 5 mm after 0.1 s, < 0.5 mm after 1 s
    err = np.abs(P[:, 0] - U[:, 0])
    assert err[500] == pytest.approx(40.0 / (params.mass_kg * params.omega0**2), rel=0.02)
    assert err[600:].max() < 5e-3
    assert err[1500:].max() < 5e-4
    # without the ZMP damping term (k_z = 0) the spike lasts longer
    P0, U0, _ = _closed_loop(force, params, InnerLoopGains(k_z_per_s=0.0))
    err0 = np.abs(P0[:, 0] - U0[:, 0])
    assert np.sum(err0[500:600] ** 2) > 2.0 * np.sum(err[500:600] ** 2)


def test_zmp_servo_removes_the_servo_lag_error():
    # a 0.1 s, 100 N rectangle on the simplified body, whose position servo lags the commanded
    # CoM: after the onset sample (the f/(m omega0^2) jump no causal loop can avoid) the
    # observer alone leaves a 15 mm error; the ZMP servo k_zmp = 32 cuts it below 3 mm
    params = TALOS_LIKE
    force = np.zeros((1500, 2))
    force[500:600, 0] = 100.0

    def late_error(k_zmp: float) -> float:
        P, U, _ = _closed_loop(force, params, InnerLoopGains(k_zmp=k_zmp))
        return float(np.abs(P[505:600, 0] - U[505:600, 0]).max())

    off, on = late_error(0.0), late_error(32.0)
    assert off > 0.012
    assert on < 3e-3 and on < 0.25 * off


def test_inner_loop_with_robust_gain_respects_the_bound_on_the_simplified_body():
    from wholebody.synthesis import synthesize_robust, worst_case_disturbance

    params = TALOS_LIKE
    res = synthesize_robust(params, "x")
    w = worst_case_disturbance(res.K, discretize(params), 0.9 * res.gamma_certified)
    force = np.zeros((len(w) + 500, 2))
    force[: len(w), 0] = w
    P, U, _ = _closed_loop(force, params, InnerLoopGains(), K=tuple(res.K))
    peak = np.max(np.abs(P[:, 0]))
    # LIPM theory: 0.9 sigma at the end of the push; the inner loop adds its lag
    assert 0.85 * params.sigma_x_m < peak < 0.95 * params.sigma_x_m
    rms = math.sqrt(np.mean((P[: len(w), 0] - U[: len(w), 0]) ** 2))
    assert rms < 5e-4


def test_inner_loop_gains_validated():
    with pytest.raises(ParameterError, match="k_z_per_s"):
        InnerLoopGains(k_z_per_s=-1.0)
    with pytest.raises(ParameterError, match="guard"):
        InnerLoopGains(guard="maybe")
    with pytest.raises(ParameterError, match="k_zmp"):
        InnerLoopGains(k_zmp=float("nan"))
    with pytest.raises(ParameterError, match="capture_margin_m"):
        InnerLoopGains(capture_margin_m=0.02)


def test_capture_margin_is_used_only_once_the_dcm_has_left_the_clamp_region():
    params = TALOS_LIKE
    loop = ZmpInnerLoop(InnerLoopGains(support_margin_m=0.01, capture_margin_m=0.003),
                        params.mass_kg, params.omega0, params.dt_s)
    loop.reset(np.zeros(2), np.zeros(2))
    far = np.array([0.5, 0.0])  # u far outside the +-0.1 m square: saturated
    out = loop.step(far, np.zeros(2), np.zeros(2), np.zeros(2), SQUARE)
    assert out.saturated and not out.capturing
    assert out.zmp_cmd_in_world_m[0] == pytest.approx(0.09, abs=1e-9)
    # DCM at 0.095 m (c = 0.05, c_dot = 0.045 omega0): beyond the 0.09 clamp, the ankles need more foot
    c, cd = np.array([0.05, 0.0]), np.array([0.045 * params.omega0, 0.0])
    out = loop.step(far, np.zeros(2), c, cd, SQUARE)
    assert out.saturated and out.capturing
    assert out.zmp_cmd_in_world_m[0] == pytest.approx(0.097, abs=1e-9)
    # off: the clamp stays at support_margin_m whatever the DCM
    off = ZmpInnerLoop(InnerLoopGains(capture_margin_m=None), params.mass_kg, params.omega0, params.dt_s)
    off.reset(np.zeros(2), np.zeros(2))
    assert off.step(far, np.zeros(2), c, cd, SQUARE).zmp_cmd_in_world_m[0] == pytest.approx(0.09, abs=1e-9)


def test_capture_guard_stops_yielding_once_the_dcm_leaves_the_guard_region():
    params = TALOS_LIKE
    square = SQUARE  # +-0.1 m
    gains = InnerLoopGains(guard="stiffen", guard_margin_m=0.05, guard_hold_s=0.1)
    loop = ZmpInnerLoop(gains, params.mass_kg, params.omega0, params.dt_s)
    loop.reset(np.zeros(2), np.zeros(2))
    zero = np.zeros(2)
    # DCM inside the guard region (|xi| < 0.05): yields, f_hat drives the commanded CoM
    for _ in range(50):
        out = loop.step(zero, np.array([0.02, 0.0]), zero, zero, square)
    assert not out.guard_active and loop.f_hat[0] > 0
    # DCM at 0.06 m (c = 0.03, c_dot = 0.03 omega0): the guard engages and holds for guard_hold_s
    c, cd = np.array([0.03, 0.0]), np.array([0.03 * params.omega0, 0.0])
    out = loop.step(zero, np.array([0.02, 0.0]), c, cd, square)
    assert out.guard_active
    for _ in range(99):
        out = loop.step(zero, np.array([0.02, 0.0]), zero, zero, square)
    assert out.guard_active
    out = loop.step(zero, np.array([0.02, 0.0]), zero, zero, square)
    assert not out.guard_active


def test_force_triggered_guard_engages_on_the_observed_force_alone():
    params = TALOS_LIKE
    gains = InnerLoopGains(guard="freeze", guard_trigger="force", guard_force_n=250.0, guard_hold_s=0.05)
    loop = ZmpInnerLoop(gains, params.mass_kg, params.omega0, params.dt_s)
    loop.reset(np.zeros(2), np.zeros(2))
    zero = np.zeros(2)
    # a ZMP offset p - c = 0.2 m reads as f_raw = m omega0^2 0.2 = 201 N: below the threshold
    for _ in range(100):
        out = loop.step(zero, np.array([0.2, 0.0]), zero, zero, SQUARE)
    assert not out.guard_active and loop.f_hat[0] == pytest.approx(params.mass_kg * params.omega0**2 * 0.2, rel=1e-3)
    # 0.3 m reads as 302 N: the guard engages once f_hat (40 Hz low-pass) passes 250 N
    steps = 0
    while not out.guard_active and steps < 50:
        out = loop.step(zero, np.array([0.3, 0.0]), zero, zero, SQUARE)
        steps += 1
    assert out.guard_active and 1 <= steps <= 10
    assert np.all(out.com_vel_cmd_in_world_mps == 0.0)  # freeze: the commanded CoM stops
    with pytest.raises(ParameterError, match="guard_trigger"):
        InnerLoopGains(guard_trigger="sometimes")


def test_capture_step_options_are_validated():
    from wholebody.control.tracking_controller import TrackingController

    with pytest.raises(ParameterError, match="capture_step_length_m"):
        TrackingController("robust", capture_step_length_m=-0.2)
    with pytest.raises(ParameterError, match="capture_step"):
        TrackingController("robust", capture_step="yes")
    assert TrackingController("robust", capture_step=False).capture_steps == []
    with pytest.raises(ParameterError, match="capture_step_max"):
        TrackingController("robust", capture_step_max=0)


def test_compare_cli_rejects_unknown_controllers_and_formats_rows():
    from wholebody.cli import main
    from wholebody.scenario.comparison import format_table, parse_controllers

    assert parse_controllers("robust, hinf1,rigid") == ["robust", "hinf1", "rigid"]
    with pytest.raises(ParameterError, match="controllers"):
        parse_controllers("robust,pid")
    assert main(["compare", "does-not-matter.yaml", "--controllers", "pid"]) == 2
    row = {"controller": "robust", "fell": False, "fall_time_s": None, "min_support_margin_m": 0.0241,
           "zmp_left_support": False}
    for a in "xy":
        row.update({f"peak_error_over_sigma_{a}": 0.8525, f"lipm_peak_error_over_sigma_{a}": 0.9,
                    f"com_error_inf_{a}_m": 0.0255, f"com_error_l2_{a}_m": 0.54, f"cmd_vs_meas_rms_{a}_m": 7e-4})
    lines = format_table([row]).splitlines()
    assert len(lines) == 3 and lines[0].count("|") == lines[1].count("|") == lines[2].count("|") == 13
    assert "| robust | 0.853 | 0.853 | 0.900 | 0.900 | 24.1 | 25.50 |" in lines[2]
