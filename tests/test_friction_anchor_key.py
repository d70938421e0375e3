"""Scenario key ``sim: {friction_anchor, friction_erp}`` (issue 10, docs/contact.md "Standing
slip"): validated, PyBullet only, out of the canonical scenario at its defaults (anchors on for
PyBullet: ``friction_anchor: false`` opts out), reaches the backend's SimSettings, stated in the
summary, and a campaign grid axis."""

from __future__ import annotations

import collections
import json

import pytest

BASE = {"robot": "talos", "controller": "robust", "duration_s": 1.0,
        "pushes": [{"start_s": 0.5, "duration_s": 0.1, "force_n": [100, 0, 0]}]}
# case id of BASE computed on main before the key existed (commit 61ddea3): defaults must keep it
BASE_CASE_ID = "8249439796d7fd97"


@pytest.mark.parametrize("text, message", [
    ("sim: {friction_anchor: yes please}\n", "sim.friction_anchor: must be true or false, got 'yes please'"),
    ("sim: {friction_anchor: 1}\n", "sim.friction_anchor: must be true or false, got 1"),
    ("sim: {friction_anchor: true, friction_erp: 0}\n", "sim.friction_erp: must be > 0.0, got 0.0"),
    ("sim: {friction_anchor: true, friction_erp: 1.5}\n", "sim.friction_erp: must be <= 1.0, got 1.5"),
    ("sim: {friction_anchor: true, friction_erp: .nan}\n", "sim.friction_erp: must be a finite number, got nan"),
    ("sim: {anchor: true}\n", "sim.anchor: unknown key (allowed: friction_anchor, friction_erp)"),
    ("engine: mujoco\nsim: {friction_anchor: true}\n",
     "sim.friction_anchor: is PyBullet's (friction anchors); engine mujoco has none "
     "(use engine pybullet or remove sim)"),
    ("engine: mujoco\nsim: {friction_erp: 0.01}\n",
     "sim.friction_erp: is PyBullet's (friction anchors); engine mujoco has none "
     "(use engine pybullet or remove sim)"),
])
def test_bad_sim_keys_exit_2_with_one_line(text, message, tmp_path, capsys):
    from wholebody.cli import main

    path = tmp_path / "bad.yaml"
    path.write_text("robot: talos\ncontroller: robust\nduration_s: 1\n" + text)
    assert main(["run", str(path)]) == 2
    assert capsys.readouterr().err == f"error: {message}\n"


def test_paper_robot_and_mujoco_override_reject_the_key():
    from wholebody.exceptions import ScenarioError
    from wholebody.scenario.schema import validate_scenario, with_engine

    with pytest.raises(ScenarioError, match=r"^sim: robot paper is the LIPM alone"):
        validate_scenario({"robot": "paper", "controller": "robust", "duration_s": 1.0,
                           "sim": {"friction_anchor": True}})
    anchored = validate_scenario({**BASE, "sim": {"friction_anchor": True}})
    with pytest.raises(ScenarioError, match=r"^sim\.friction_anchor: is PyBullet's"):
        with_engine(anchored, "mujoco")
    # --engine keeps working where the key holds its defaults, and keeps the key on pybullet
    assert with_engine(validate_scenario({**BASE, "sim": {}}), "mujoco").engine == "mujoco"
    assert with_engine(anchored, "pybullet").sim.friction_anchor is True
    # MuJoCo has no anchors: "off" is what it does, accepted and the same case as no key
    off = validate_scenario({**BASE, "sim": {"friction_anchor": False}})
    assert with_engine(off, "mujoco").sim.friction_anchor is False


def test_defaults_stay_out_of_the_canonical_scenario_and_case_id():
    from wholebody.campaign.case import canonical_scenario, case_id

    # anchors on is PyBullet's default: every spelling of it is the run without the key
    for spelling in ({}, {"sim": {}}, {"sim": {"friction_anchor": True}}, {"sim": {"friction_anchor": None}}):
        canon = canonical_scenario({**BASE, **spelling})
        assert "sim" not in canon
        assert case_id(canon) == BASE_CASE_ID
    off = canonical_scenario({**BASE, "sim": {"friction_anchor": False}})
    assert off["sim"] == {"friction_anchor": False}
    erp = canonical_scenario({**BASE, "sim": {"friction_anchor": True, "friction_erp": 0.01}})
    assert erp["sim"] == {"friction_erp": 0.01}
    assert len({BASE_CASE_ID, case_id(off), case_id(erp)}) == 3
    mujoco = {**BASE, "engine": "mujoco"}
    assert case_id(canonical_scenario({**mujoco, "sim": {"friction_anchor": False}})) == \
        case_id(canonical_scenario(mujoco))


def test_campaign_grid_axis_expands_into_the_case_id():
    from wholebody.campaign.case import expand
    from wholebody.campaign.spec import parse_campaign

    cases = expand(parse_campaign({"name": "anchors", "base": BASE,
                                   "grid": {"sim.friction_anchor": [False, True],
                                            "controller": ["robust", "rigid"]}}))
    assert len(cases) == 4
    by = {(c.grid_dict["sim.friction_anchor"], c.grid_dict["controller"]): c for c in cases}
    assert "sim" not in by[(True, "robust")].scenario
    assert by[(True, "robust")].case_id == BASE_CASE_ID  # the default (on) case is the run without the key
    assert by[(False, "rigid")].scenario["sim"] == {"friction_anchor": False}
    assert by[(False, "robust")].model().sim.friction_anchor is False
    assert len({c.case_id for c in cases}) == 4


@pytest.mark.physics
def test_the_key_reaches_pybullet_and_stops_the_creep(tmp_path):
    """1 s rigid quiet stand: the opt-out (``friction_anchor: false``) creeps 19 um (> 5 um), the
    default (anchored) run 0.17 um (measured; asserted at least 20x smaller); the settings,
    summary JSON and verdict say which."""
    pytest.importorskip("pybullet")
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario
    from wholebody.scenario.summary import format_summary

    stand = {"robot": "talos", "controller": "rigid", "duration_s": 1.0}
    default = run_scenario(validate_scenario(stand))
    off = run_scenario(validate_scenario({**stand, "sim": {"friction_anchor": False}}))
    assert default.metadata["sim_settings"]["friction_anchor"] is True
    assert default.metadata["sim_settings"]["friction_erp"] == 0.005
    assert off.metadata["sim_settings"]["friction_anchor"] is False
    slip_default = default.summary["contact"]["max_slip_m"]
    slip_off = off.summary["contact"]["max_slip_m"]
    assert slip_off > 5e-6
    assert slip_default < slip_off / 20.0
    summary = json.loads(json.dumps(default.summary))
    assert summary["sim"] == {"friction_anchor": True, "friction_erp": 0.005, "contact_breaking_threshold": 0.005}
    # the threshold is applied with the anchors only: the opt-out runs at PyBullet's
    assert off.summary["sim"] == {"friction_anchor": False, "friction_erp": 0.005, "contact_breaking_threshold": None}
    assert ("PyBullet friction anchors on (the default; frictionERP 0.005, contactBreakingThreshold 0.005)"
            in format_summary(default.summary))
    assert "PyBullet friction anchors off (opted out)" in format_summary(off.summary)


def test_friction_erp_key_reaches_the_settings():
    pytest.importorskip("pybullet")
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario

    run = TalosRun(validate_scenario({"robot": "talos", "controller": "rigid", "duration_s": 0.01,
                                      "sim": {"friction_erp": 0.01}}))
    try:
        assert run.backend.settings.friction_anchor is True
        assert run.backend.settings.friction_erp == 0.01
    finally:
        run.close()
    from wholebody.sim.backend import SimSettings

    # the scenario's opt-out also wins over explicit settings (a script's --sim)
    run = TalosRun(validate_scenario({"robot": "talos", "controller": "rigid", "duration_s": 0.01,
                                      "sim": {"friction_anchor": False}}), sim_settings=SimSettings())
    try:
        assert run.backend.settings.friction_anchor is False
    finally:
        run.close()


def test_report_cross_engine_runs_an_anchored_scenario_on_mujoco_without_the_key(monkeypatch):
    """Section 3b runs each Talos scenario on the other engine: the PyBullet-only key is dropped
    there (MuJoCo has no anchors) instead of failing the report."""
    from wholebody import report
    from wholebody.scenario.schema import validate_scenario

    anchored = validate_scenario({**BASE, "sim": {"friction_anchor": True}})
    ran = []

    class _Result:
        summary = {"fell": False}

    monkeypatch.setattr(report, "_load", lambda name, options: anchored)
    monkeypatch.setattr(report, "_run", lambda scenario, progress: ran.append(scenario) or _Result())
    monkeypatch.setattr(report, "_engine_row_values", lambda s: collections.defaultdict(lambda: None))
    monkeypatch.setattr(report, "_differing", lambda a, b: [])

    class _Page:
        def add(self, *a): pass
        def table(self, *a, **k): pass

    options = report.ReportOptions(scenarios=("anchored",))
    report._cross_engine_section(_Page(), options, {"anchored": _Result()}, lambda msg: None, False)
    assert [(s.engine, s.sim.friction_anchor) for s in ran] == [("mujoco", None)]
