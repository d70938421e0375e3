"""MuJoCo's contact fields (issue 11): the summary's internal force, slip and friction ratio
(computed from the recorded series, contact-point forces and pinocchio's sole frames) against a
second method on the same run: the ankle F/T floor forces and MuJoCo's own sole body positions
(scripts/contact_crosscheck.py, docs/engines.md "MuJoCo's contact fields, checked a second way")."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")


@pytest.mark.physics
def test_capture_step_contact_fields_agree_with_ft_and_mujoco_kinematics(load_script):
    """The 500 N capture step cut to 1.5 s by `shorten` (push at 0.3 s, step, landing with slip):
    both methods give the same internal force (1 % + 0.5 N), slip (0.05 mm: the sole series is one step ahead of the
    forces, the touching-down foot moves ~0.04 mm in that step) and friction ratio (0.005);
    MuJoCo's sole xpos equals pinocchio's sole of the previous sample to 1e-9 m (xpos after
    mj_step is the kinematics of the step's start state)."""
    from wholebody.report import shorten
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.schema import with_engine

    mod = load_script("contact_crosscheck")
    sc = shorten(load_scenario(mod.LIBRARY / "stand_push_x_capture_step.yaml"), 1.5)
    r = mod.crosscheck(with_engine(sc, "mujoco"))
    assert not r["fell"]
    assert r["internal_summary_n"] > 100.0 and r["slip_summary_m"] > 5e-4  # a landing that squeezes and slides
    assert abs(r["internal_summary_n"] - r["internal_second_n"]) < 0.01 * r["internal_summary_n"] + 0.5
    assert abs(r["slip_summary_m"] - r["slip_second_m"]) < 5e-5
    assert abs(r["friction_summary"] - r["friction_second"]) < 0.005
    assert r["max_force_diff_n"] < 0.5
    assert r["max_sole_diff_shifted_m"] < 1e-9
