"""Wrench distribution between the feet (wholebody/control/wrench_distribution.py): known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from wholebody.control.wrench_distribution import (FootRectangle, WrenchDistributionConfig, distribute,
                                                   release_height_m, share_limits)
from wholebody.exceptions import ParameterError
from wholebody.sim.contact_metrics import internal_force_n

CORNERS = np.array([[0.12, 0.06, 0.0], [0.12, -0.06, 0.0], [-0.08, -0.06, 0.0], [-0.08, 0.06, 0.0]])  # 0.2 x 0.12 m
CFG = WrenchDistributionConfig(distribution_cop_margin_m=0.01, distribution_friction=0.7)


def sole(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = [x, y]
    return T


def rects(left=(0.0, 0.1, 0.0), right=(0.0, -0.1, 0.0)) -> dict:
    return {"left": FootRectangle.from_corners(sole(*left), CORNERS),
            "right": FootRectangle.from_corners(sole(*right), CORNERS)}


def local(p, rect):
    return rect.axes_in_world.T @ (np.asarray(p) - rect.centre_in_world_m)


BOTH = {"left": 1.0, "right": 1.0}


def test_rectangle_from_corners():
    r = FootRectangle.from_corners(sole(1.0, 2.0, math.pi / 2), CORNERS)
    np.testing.assert_allclose(r.centre_in_world_m, [1.0, 2.02], atol=1e-12)  # centre 0.02 m ahead, rotated
    np.testing.assert_allclose(r.half_size_m, [0.1, 0.06])


def test_symmetric_stance_equal_split():
    R = rects()
    d = distribute(800.0, R["left"].centre_in_world_m / 2 + R["right"].centre_in_world_m / 2, [0.0, 0.0], R, BOTH, CFG)
    assert d.closed_form
    assert d.feet["left"].normal_force_n == pytest.approx(400.0, abs=1e-9)
    assert d.feet["right"].normal_force_n == pytest.approx(400.0, abs=1e-9)
    np.testing.assert_allclose(d.feet["left"].cop_in_world_m, R["left"].centre_in_world_m, atol=1e-12)
    np.testing.assert_allclose(d.zmp_residual_m, 0.0, atol=1e-12)


def test_zmp_on_one_foot_carries_all_the_weight():
    R = rects()
    d = distribute(800.0, R["left"].centre_in_world_m, [0.0, 0.0], R, BOTH, CFG)
    assert d.feet["left"].normal_force_n == pytest.approx(800.0, abs=1e-6)
    assert d.feet["right"].normal_force_n == pytest.approx(0.0, abs=1e-6)
    # one foot allowed: everything on it, CoP = u projected on its shrunk sole
    u = np.array([0.5, 0.1])
    d = distribute(800.0, u, [0.0, 0.0], R, {"left": 1.0, "right": 0.0}, CFG)
    assert d.feet["left"].normal_force_n == 800.0 and d.feet["right"].normal_force_n == 0.0
    np.testing.assert_allclose(d.feet["left"].cop_in_world_m, [0.02 + 0.09, 0.1], atol=1e-12)


@pytest.mark.parametrize("u, closed", [((0.04, 0.07), True), ((0.12, 0.05), False), ((-0.1, -0.02), False)])
def test_zmp_between_feet_off_axis_uses_cops_and_matches_independent_solver(u, closed):
    R = rects(left=(0.05, 0.1, 0.1), right=(-0.05, -0.1, 0.0))  # staggered, left yawed
    u = np.array(u)  # off the centre segment
    d = distribute(800.0, u, [0.0, 0.0], R, BOTH, CFG)
    assert d.closed_form == closed  # (D2) puts a CoP outside its sole for the last two: the QP
    realised = sum(d.feet[s].normal_force_n * d.feet[s].cop_in_world_m for s in ("left", "right")) / 800.0
    np.testing.assert_allclose(realised, u, atol=2e-4)  # slack weight 1e4: sub-mm ZMP residual
    for s in ("left", "right"):
        assert np.all(np.abs(local(d.feet[s].cop_in_world_m, R[s])) <= R[s].half_size_m - 0.01 + 1e-6)
    # independent check: SLSQP on the hard-constrained problem (D1), min sum ||a_i (p_i - c_i)||^2
    c = {s: R[s].centre_in_world_m for s in ("left", "right")}

    def unpack(x):
        return x[0], x[1:3], 1.0 - x[0], x[3:5]

    def cost(x):
        a, pl, b, pr = unpack(x)
        return float(a**2 * np.sum((pl - c["left"])**2) + b**2 * np.sum((pr - c["right"])**2))

    cons = [{"type": "eq", "fun": lambda x: unpack(x)[0] * unpack(x)[1] + unpack(x)[2] * unpack(x)[3] - u}]
    for s, sl in (("left", slice(1, 3)), ("right", slice(3, 5))):
        h = R[s].half_size_m - 0.01
        cons.append({"type": "ineq", "fun": lambda x, s=s, sl=sl, h=h: np.concatenate(
            [h - local(x[sl], R[s]), h + local(x[sl], R[s])])})
    x0 = np.concatenate([[0.5], c["left"], c["right"]])
    ref = minimize(cost, x0, constraints=cons, bounds=[(0, 1)] + [(None, None)] * 4, method="SLSQP",
                   options={"ftol": 1e-14, "maxiter": 500})
    assert ref.success
    assert d.feet["left"].normal_force_n / 800.0 == pytest.approx(ref.x[0], abs=2e-3)


def test_cop_inside_the_shrunk_sole_for_random_zmps():
    rng = np.random.default_rng(3)
    R = rects(left=(0.1, 0.1, 0.2), right=(-0.05, -0.1, -0.1))
    for _ in range(40):
        u = rng.uniform([-0.1, -0.15], [0.2, 0.15])
        d = distribute(800.0, u, [0.0, 0.0], R, BOTH, CFG)
        tot = d.feet["left"].normal_force_n + d.feet["right"].normal_force_n
        assert tot == pytest.approx(800.0, rel=1e-9)
        for s in ("left", "right"):
            assert d.feet[s].normal_force_n >= -1e-9
            assert np.all(np.abs(local(d.feet[s].cop_in_world_m, R[s])) <= R[s].half_size_m - 0.01 + 1e-6)


def test_friction_pyramid_and_zero_internal_force():
    R = rects()
    d = distribute(800.0, [0.0, 0.05], [100.0, -50.0], R, BOTH, CFG)
    fl = np.r_[d.feet["left"].tangential_force_n, d.feet["left"].normal_force_n]
    fr = np.r_[d.feet["right"].tangential_force_n, d.feet["right"].normal_force_n]
    np.testing.assert_allclose(fl[:2] + fr[:2], [100.0, -50.0], atol=1e-9)
    np.testing.assert_allclose(internal_force_n(fl[None], fr[None])[0], 0.0, atol=1e-9)
    assert not d.friction_saturated
    d = distribute(800.0, [0.0, 0.05], [900.0, 0.0], R, BOTH, CFG)  # beyond mu F_z / sqrt 2 = 396 N
    assert d.friction_saturated
    for s in ("left", "right"):
        f = d.feet[s]
        assert np.max(np.abs(f.tangential_force_n)) <= 0.7 / math.sqrt(2) * f.normal_force_n + 1e-9


def test_unloading_ramp_moves_the_weight_off_before_liftoff():
    cfg = WrenchDistributionConfig(distribution_unload_s=0.1, distribution_unload_lead_s=0.02)
    contact = {"left": True, "right": True}
    lo = {"left": 1.0, "right": None}
    assert share_limits(0.5, lo, contact, cfg) == {"left": 1.0, "right": 1.0}
    assert share_limits(0.93, lo, contact, cfg)["left"] == pytest.approx(0.5)
    assert share_limits(0.98, lo, contact, cfg)["left"] == 0.0
    R = rects()
    mid = R["left"].centre_in_world_m / 2 + R["right"].centre_in_world_m / 2
    d = distribute(800.0, mid, [0.0, 0.0], R, share_limits(0.95, lo, contact, cfg), cfg)
    assert d.feet["left"].normal_force_n == pytest.approx(0.3 * 800.0, abs=1e-3)
    d = distribute(800.0, mid, [0.0, 0.0], R, share_limits(0.99, lo, contact, cfg), cfg)
    assert d.feet["left"].normal_force_n == 0.0
    assert share_limits(0.5, lo, {"left": False, "right": True}, cfg) == {"left": 0.0, "right": 1.0}


def test_release_rises_from_its_start_holds_and_decays_after_the_liftoff():
    """distribution_release_m: 0 before its start, a quintic rise over distribution_release_s
    (half-way at half the time, zero slope at both ends), h until the lift-off, then a linear
    decay over distribution_release_decay_s; off (h = 0) or not started: 0."""
    cfg = WrenchDistributionConfig(distribution_release_m=5e-4, distribution_release_s=0.01,
                                   distribution_release_decay_s=0.1)
    assert release_height_m(1.0, None, None, cfg) == 0.0
    assert release_height_m(0.99, 1.0, None, cfg) == 0.0
    assert release_height_m(1.005, 1.0, None, cfg) == pytest.approx(2.5e-4, rel=1e-9)
    assert release_height_m(1.0001, 1.0, None, cfg) < 1e-8  # zero slope at the start
    assert release_height_m(1.02, 1.0, None, cfg) == pytest.approx(5e-4)
    assert release_height_m(1.02, 1.0, 1.02, cfg) == pytest.approx(5e-4)  # at the lift-off
    assert release_height_m(1.07, 1.0, 1.02, cfg) == pytest.approx(2.5e-4)  # half-way through the decay
    assert release_height_m(1.2, 1.0, 1.02, cfg) == 0.0
    # started 4 ms before the lift-off: the rise goes on in swing, times the decay (no jump)
    h = [release_height_m(1.016 + i * 1e-3, 1.016, 1.02, cfg) for i in range(12)]
    assert all(b >= a for a, b in zip(h[:8], h[1:9]))
    assert max(np.diff(h)) < 1.2e-4
    assert release_height_m(1.0, 0.99, None, WrenchDistributionConfig()) == 0.0  # off by default


def test_bad_input_names_the_field():
    with pytest.raises(ParameterError, match="distribution_friction"):
        WrenchDistributionConfig(distribution_friction=-1.0)
    with pytest.raises(ParameterError, match="wrench_distribution"):
        WrenchDistributionConfig(wrench_distribution=1)
    with pytest.raises(ParameterError, match="normal_force_n"):
        distribute(0.0, [0, 0], [0, 0], rects(), BOTH, CFG)


def test_force_difference_tracks_the_distributed_share_even_with_one_foot_unloading():
    from types import SimpleNamespace

    from wholebody.control.force_difference import ForceDifferenceConfig, ForceDifferenceControl

    fd = ForceDifferenceControl(ForceDifferenceConfig(force_difference_gain_mps_per_n=1e-5), 900.0, 0.001)
    st = SimpleNamespace(force_left_n=np.array([0.0, 0.0, 50.0]), force_right_n=np.array([0.0, 0.0, 850.0]))
    fd.update(True, None, {}, st, left_share_desired=0.0)  # wants -900, has -800: raise the left foot
    assert fd.z_m == pytest.approx(1e-3 * 1e-5 * (-900.0 + 800.0))
    assert fd.offset_m("left") > 0.0
    z = fd.z_m
    fast = ForceDifferenceControl(ForceDifferenceConfig(force_difference_gain_mps_per_n=1e-5,
                                                        force_difference_single_support_leak_s=0.1), 900.0, 0.001)
    fast.z_m = z
    fast.update(False, None, {}, st)  # single support: the faster leak
    assert fast.z_m == pytest.approx(z * (1 - 1e-3 / 0.1))
    fd.update(False, None, {}, st)
    assert fd.z_m == pytest.approx(z * (1 - 1e-3 / 1.0))
    with pytest.raises(ParameterError, match="force_difference_single_support_leak_s"):
        ForceDifferenceConfig(force_difference_single_support_leak_s=0.0)


def test_cop_admittance_tilts_the_sole_toward_the_desired_cop_and_leaks_back():
    from types import SimpleNamespace

    from wholebody.control.cop_admittance import CopAdmittance, CopAdmittanceConfig

    cfg = CopAdmittanceConfig(cop_admittance_rad_per_m_s=2.0, cop_admittance_leak_s=0.1)
    ca = CopAdmittance(cfg, 900.0, 0.001)
    st = SimpleNamespace(force_left_n=np.array([0.0, 0.0, 450.0]), force_right_n=np.array([0.0, 0.0, 450.0]),
                         cop_left_in_world_m=np.array([0.0, 0.1]), cop_right_in_world_m=np.array([0.0, -0.1]),
                         left_sole_in_world=sole(0.0, 0.1, math.pi / 2), right_sole_in_world=sole(0.0, -0.1))
    # left sole yawed 90 deg: a desired CoP +0.01 m along world y is +0.01 along the sole's x (toe)
    ca.update(True, {"left": np.array([0.0, 0.11]), "right": np.array([0.0, -0.11])}, st)
    np.testing.assert_allclose(ca.roll_pitch_rad["left"], [0.0, 1e-3 * 2.0 * 0.01], atol=1e-12)  # toe down
    np.testing.assert_allclose(ca.roll_pitch_rad["right"], [1e-3 * 2.0 * 0.01, 0.0], atol=1e-12)  # -y edge down
    R = ca.rotation("left")
    assert R[2, 0] < 0.0  # the sole's x axis points down: toe pressed
    before = ca.roll_pitch_rad["left"].copy()
    ca.update(False, None, st)
    np.testing.assert_allclose(ca.roll_pitch_rad["left"], before * (1 - 1e-3 / 0.1), rtol=1e-12)
    with pytest.raises(ParameterError, match="controller_options.cop_admittance_leak_s"):
        CopAdmittanceConfig(cop_admittance_leak_s=0.0)


def test_distribution_options_reach_the_controller_and_are_validated():
    from wholebody.control.tracking_controller import TrackingController, check_option_types

    TrackingController("robust", wrench_distribution=True, distribution_unload_s=0.1, cop_admittance_rad_per_m_s=1.0)
    with pytest.raises(ParameterError, match="controller_options.distribution_cop_margin_m"):
        TrackingController("robust", distribution_cop_margin_m=-0.1)
    with pytest.raises(ParameterError, match="controller_options.wrench_distribution"):
        check_option_types("robust", {"wrench_distribution": 1.0})


def test_two_step_walk_unloads_the_foot_before_liftoff_with_the_distribution():
    """PyBullet, oracle sensing, friction 1.0, 2 steps of 0.1 m / 0.8 s (scripts/contact_targets.py
    --only walk2): at lift-off the unloading foot carries 120-126 N without the parts, 11-14 N with
    the distribution + force difference control (K = 2e-5, 1 s leak, no release), measured; no bounce."""
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun
    from wholebody.sim.contact_metrics import liftoff_forces

    text = ("robot: talos\ncontroller: robust\nduration_s: 1.6\n"
            "gait: {type: walk, n_steps: 2, step_length_m: 0.1, step_duration_s: 0.8}\n")
    run = TalosRun(load_scenario_text(text), controller_options={"wrench_distribution": True,
                                                                 "force_difference_gain_mps_per_n": 2e-5,
                                                                 "distribution_release_m": 0.0})
    try:
        for k in range(run.n_steps):
            assert run.step(k)
        r = run.result(0.0)
        planned = run.controller.planned_contact
        weight = float(run.params.mass_kg * run.settings.gravity_mps2)
    finally:
        run.close()
    lo = liftoff_forces(r.timeseries["force_left_n"], r.timeseries["force_right_n"], planned, weight, 1e-3)
    assert [e.side for e in lo] == ["left", "right"]
    for e in lo:
        assert e.force_n < 30.0  # 120-126 N without
        assert not e.bounced
    assert r.summary["contact"]["chatter_fraction"] == 0.0


def test_two_step_walk_releases_the_unloaded_foot_before_liftoff():
    """With the release (distribution + force difference 2e-5 / 0.2 s leak + distribution_release_m
    0.5 mm; scripts/contact_targets.py --only walk2 measured 0 N at both lift-offs) the unloading foot
    carries < 5 N at its planned lift-off (11-14 N without the release), no bounce, no chatter, and
    the raise reaches the sole target: the left target rises above the plan's (plus the force
    difference's offset) only once the ramp has unloaded the foot (measured from 14 ms before the
    lift-off at 0.7 s), monotonically, to 0.5 mm."""
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun
    from wholebody.sim.contact_metrics import liftoff_forces

    text = ("robot: talos\ncontroller: robust\nduration_s: 1.6\n"
            "gait: {type: walk, n_steps: 2, step_length_m: 0.1, step_duration_s: 0.8}\n")
    run = TalosRun(load_scenario_text(text), controller_options={
        "wrench_distribution": True, "force_difference_gain_mps_per_n": 2e-5, "force_difference_leak_s": 0.2,
        "distribution_release_m": 5e-4})
    raise_m = {}
    try:
        for k in range(run.n_steps):
            assert run.step(k)
            if 600 <= k + 1 < 700:  # the targets of iteration k are the controller's sample k + 1
                ctrl = run.controller
                plan_z = ctrl._reference.sole_position_m["left"][k + 1, 2]
                raise_m[k + 1] = float(run.targets.left_sole_in_world[2, 3] - plan_z
                                       - ctrl.force_difference.offset_m("left"))
        r = run.result(0.0)
        planned = run.controller.planned_contact
        weight = float(run.params.mass_kg * run.settings.gravity_mps2)
    finally:
        run.close()
    lo = liftoff_forces(r.timeseries["force_left_n"], r.timeseries["force_right_n"], planned, weight, 1e-3)
    assert [e.side for e in lo] == ["left", "right"]
    for e in lo:
        assert e.force_n < 5.0
        assert not e.bounced
    assert r.summary["contact"]["chatter_fraction"] == 0.0
    # not before the ramp has unloaded the foot (20 ms lead: sample 680), measured from sample 686 on
    started = min(k for k, v in raise_m.items() if v > 1e-9)
    assert 680 <= started < 699
    assert max(abs(v) for k, v in raise_m.items() if k < started) < 1e-12
    assert raise_m[699] == pytest.approx(5e-4 if started <= 689 else raise_m[699], abs=1e-6)
    assert all(b >= a - 1e-12 for a, b in zip([raise_m[k] for k in range(started, 699)],
                                              [raise_m[k] for k in range(started + 1, 700)]))


def test_liftoff_forces_on_a_synthetic_series():
    from wholebody.sim.contact_metrics import liftoff_forces

    n = 100
    fl = np.zeros((n, 3)); fl[:, 2] = 500.0
    fl[40:50, 2] = np.linspace(500.0, 100.0, 10)
    fr = np.zeros((n, 3)); fr[:, 2] = 500.0
    fr[70:75, 2] = 0.0  # bounce: falls below 2 % of 1000 N, back above 5 %, then lift-off
    fr[75:80, 2] = 200.0
    planned = {"left": np.r_[np.ones(50, bool), np.zeros(50, bool)], "right": np.r_[np.ones(80, bool), np.zeros(20, bool)]}
    lo = liftoff_forces(fl, fr, planned, 1000.0, 0.01, window_s=0.2)
    assert [(e.side, e.time_s, e.force_n, e.bounced) for e in lo] == [("left", 0.5, 100.0, False),
                                                                     ("right", 0.8, 200.0, True)]


def test_walk_unloading_defaults_apply_to_undelayed_walks_only_and_explicit_options_win():
    """walk_unloading (default on): a walk without sensing delay gets WALK_UNLOADING for every
    option not given; standing, a delayed walk, or walk_unloading false: the parts' own defaults."""
    from wholebody.control.contact_stage import ContactStageConfig
    from wholebody.control.tracking_controller import walk_unloading_config
    from wholebody.control.wrench_distribution import WALK_UNLOADING
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    c = walk_unloading_config(ContactStageConfig(), frozenset({"force_difference_leak_s", "distribution_release_m"}))
    assert c.distribution.wrench_distribution is True and c.distribution.distribution_release_m == 0.0
    assert c.force_difference.force_difference_gain_mps_per_n == WALK_UNLOADING["force_difference_gain_mps_per_n"]
    assert c.force_difference.force_difference_leak_s == 1.0  # given explicitly (here: its default) wins

    walk = "gait: {type: walk, n_steps: 1, step_length_m: 0.1, step_duration_s: 0.8}\n"
    cases = [("", walk, None, True), ("", "", None, False), ("sensing: {delay_ms: 10}\n", walk, None, False),
             ("", walk, {"walk_unloading": False}, False), ("", walk, {"wrench_distribution": False}, False)]
    for extra, gait, options, on in cases:
        run = TalosRun(load_scenario_text(f"robot: talos\ncontroller: robust\nduration_s: 0.05\n{extra}{gait}"),
                       controller_options=options)
        try:
            run.step(0)
            cfg = run.controller.contact.config
        finally:
            run.close()
        assert cfg.distribution.wrench_distribution is on, (extra, gait, options)
        if options is None:
            assert (cfg.distribution.distribution_release_m == 5e-4) is on
            assert (cfg.force_difference.force_difference_gain_mps_per_n == 2e-5) is on
