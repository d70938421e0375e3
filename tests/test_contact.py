"""Contact metrics (issue 10): definitions on synthetic series, and quiet standing on Talos."""

from __future__ import annotations

import numpy as np
import pytest

from wholebody.sim.contact_metrics import contact_metrics, internal_force_n

W = 900.0  # weight [N]


def _series(n: int = 100) -> dict:
    fl = np.tile([30.0, 10.0, 450.0], (n, 1))
    fr = np.tile([-10.0, -10.0, 450.0], (n, 1))
    return {"force_left_n": fl, "force_right_n": fr, "sole_left_m": np.zeros((n, 3)), "sole_right_m": np.zeros((n, 3))}


def test_internal_force_is_the_cancelling_part_of_the_tangential_forces():
    ts = _series()
    fi = internal_force_n(ts["force_left_n"], ts["force_right_n"])
    # equal loads: half the difference, (30 - -10) / 2 = 20 and (10 - -10) / 2 = 10
    assert fi[0] == pytest.approx([20.0, 10.0])
    # unequal loads: f_L = a f + f_int, f_R = (1 - a) f - f_int with a = f_nL / (f_nL + f_nR)
    fl, fr = np.array([[40.0, 0.0, 600.0]]), np.array([[20.0, 0.0, 300.0]])
    assert internal_force_n(fl, fr)[0] == pytest.approx([0.0, 0.0])  # both at friction ratio 1/15
    fl2 = np.array([[40.0 + 5.0, 0.0, 600.0]])
    fr2 = np.array([[20.0 - 5.0, 0.0, 300.0]])
    assert internal_force_n(fl2, fr2)[0] == pytest.approx([5.0, 0.0])
    m = contact_metrics(ts, W, 0.001)
    assert m.peak_internal_force_n == pytest.approx(np.hypot(20.0, 10.0))
    assert m.peak_friction_ratio == pytest.approx(np.hypot(30.0, 10.0) / 450.0)
    assert m.max_slip_m == 0.0 and m.chatter_fraction == 0.0


def test_slip_and_chatter():
    ts = _series(100)
    ts["sole_left_m"][50:, 0] = 2e-4          # the loaded left foot moves 0.2 mm
    ts["force_right_n"][70:, 2] = 0.0          # the right foot unloads in one sample: one chatter sample
    ts["force_right_n"][70:, :2] = 0.0
    ts["sole_right_m"][80:, 0] = 0.05          # it moves while unloaded: not slip
    m = contact_metrics(ts, W, 0.001)
    assert m.max_slip_m == pytest.approx(2e-4)
    assert m.chatter_fraction == pytest.approx(1 / 100)
    # a planned lift-off at sample 70 excludes it
    planned = {"left": np.ones(100, bool), "right": np.arange(100) < 70}
    assert contact_metrics(ts, W, 0.001, planned).chatter_fraction == 0.0
    # internal force only over double support (samples < 70)
    assert m.peak_internal_force_n == pytest.approx(np.hypot(20.0, 10.0))


@pytest.mark.physics
@pytest.mark.parametrize("controller", ["rigid", "robust"])
def test_quiet_standing_is_quiet(controller):
    pytest.importorskip("pybullet")
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import Scenario

    r = run_scenario(Scenario.model_validate({"robot": "talos", "controller": controller, "duration_s": 1.0}))
    s = r.summary
    c = s["contact"]
    assert c["friction"] == 1.0
    # issue 10 targets (quiet standing): peak ZMP error <= 1 mm from t = 0 on, friction ratio <= 0.1,
    # internal force <= 20 N, slip < 0.1 mm, no chatter
    assert max(s["zmp"]["x"]["peak_error_m"], s["zmp"]["y"]["peak_error_m"]) <= 1e-3
    assert c["peak_friction_ratio"] <= 0.1
    assert c["peak_internal_force_n"] <= 20.0
    assert c["max_slip_m"] < 1e-4
    assert c["chatter_fraction"] == 0.0
    # the verification of the internal force by a second method: the two feet's tangential forces
    # cancel (no push, at rest: the net horizontal force is ~0), so |f_int| = |f_L| = |f_R| to ~1 N
    fl, fr = r.timeseries["force_left_n"][-1], r.timeseries["force_right_n"][-1]
    assert np.hypot(*(fl[:2] + fr[:2])) < 1.0
    assert abs(np.hypot(*fl[:2]) - np.hypot(*(0.5 * (fl[:2] - fr[:2])))) < 1.0
    from wholebody.scenario.summary import format_summary

    assert "internal force" in format_summary(s)


@pytest.mark.physics
def test_friction_anchors_stop_the_standing_creep():
    """Issue 10: with globalCFM alone (the opt-out, ``friction_anchor=False``) a standing foot
    creeps 12-22 um/s at zero tangential force (55 um after 3 s, rigid) and the rigid posture's
    squeeze ratchets up (26 N at 3 s, 117 N at 30 s); with the friction anchors (the PyBullet
    default: frictionERP 0.005, contact breaking threshold 0.005) the feet hold: slip 0.2 um in
    3 s, internal force constant at 13.0 N (docs/contact.md, "Standing slip")."""
    pytest.importorskip("pybullet")
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import Scenario
    from wholebody.sim.backend import SimSettings

    scenario = Scenario.model_validate({"robot": "talos", "controller": "rigid", "duration_s": 3.0})
    creeping = run_scenario(scenario, sim_settings=SimSettings(friction_anchor=False)).summary["contact"]
    assert creeping["max_slip_m"] > 3e-5  # the opt-out's creep (55 um)
    r = run_scenario(scenario)  # the default: anchors on
    assert r.summary["sim"]["friction_anchor"] is True
    c, ts = r.summary["contact"], r.timeseries
    assert c["max_slip_m"] < 1e-5  # 10 um: 5x below the creep of 3 s
    fi = np.hypot(*internal_force_n(ts["force_left_n"], ts["force_right_n"]).T)
    assert fi[-1] <= 20.0 and abs(fi[-1] - fi[999]) < 0.5  # no ratchet between 1 s and 3 s
    for side in ("left", "right"):
        drift = np.hypot(*(ts[f"sole_{side}_m"][-1, :2] - ts[f"sole_{side}_m"][999, :2]))
        assert drift < 2e-6  # the creep moved each sole ~40 um between 1 s and 3 s


@pytest.mark.parametrize("text, message", [
    ("ground: {friction: 0}\n", "ground.friction: must be > 0.0, got 0"),
    ("ground: {friction: slippery}\n", "ground.friction: must be a number, got 'slippery'"),
    ("ground: {mu: 0.7}\n", "ground.mu: unknown key (allowed: friction)"),
])
def test_ground_friction_is_validated(text, message, tmp_path, capsys):
    from wholebody.cli import main

    path = tmp_path / "bad.yaml"
    path.write_text("robot: talos\ncontroller: robust\nduration_s: 1\n" + text)
    assert main(["run", str(path)]) == 2
    assert capsys.readouterr().err == f"error: {message}\n"


def test_ground_friction_reaches_the_simulator_and_stays_out_of_default_case_ids():
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario

    base = {"robot": "talos", "controller": "robust", "duration_s": 1.0}
    assert "ground" not in scenario_to_dict(validate_scenario(base))
    assert scenario_to_dict(validate_scenario({**base, "ground": {"friction": 0.7}}))["ground"] == {"friction": 0.7}
    pytest.importorskip("pybullet")
    from wholebody.scenario.runner import TalosRun

    run = TalosRun(validate_scenario({**base, "duration_s": 0.1, "ground": {"friction": 0.7}}))
    try:
        b = run.backend
        assert b.settings.lateral_friction == 0.7
        # Bullet's combined friction is the product of the two bodies' coefficients: 1.0 x 0.7
        floor = b.p.getDynamicsInfo(b.plane, -1, physicsClientId=b.client)[1]
        for link in b.foot_link_index.values():
            assert b.p.getDynamicsInfo(b.robot, link, physicsClientId=b.client)[1] * floor == pytest.approx(0.7)
    finally:
        run.close()


def test_friction_erp_is_validated_and_inert_without_anchors():
    """``SimSettings.friction_erp`` must be in (0, 1] and ``contact_breaking_threshold`` in
    (0, 1] (one-line ParameterError naming the field); without ``friction_anchor`` neither changes
    anything (frictionERP acts on anchored points only, measured bit-identical: docs/contact.md;
    the threshold is not set without the anchors)."""
    from wholebody.exceptions import ParameterError
    from wholebody.sim.backend import SimSettings

    for bad in (0.0, -0.1, 1.5):
        with pytest.raises(ParameterError, match="sim.friction_erp"):
            SimSettings(friction_erp=bad)
    for bad in (0.0, -0.005, 2.0, float("nan")):
        with pytest.raises(ParameterError, match="sim.contact_breaking_threshold"):
            SimSettings(contact_breaking_threshold=bad)
    s = SimSettings()
    assert s.friction_erp == 0.005 and s.friction_anchor is True and s.contact_breaking_threshold == 0.005
    assert SimSettings(friction_erp=None).friction_erp is None
