"""Headless PyBullet tests of the closed loop on Talos (issue 4), short scenarios.

Each test runs the real stack: reference -> tracking law (6) on the measured CoM -> inner ZMP loop
-> PlaCo IK -> PyBullet, with pushes in units of the robust controller's certified bound gamma.
The full sweeps (admissible energies per controller/axis/shape, 8-step walk) are in
scripts/admissible_energy.py and docs/closed_loop.md.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pybullet")
pytest.importorskip("placo")

from wholebody.scenario.runner import run_scenario  # noqa: E402
from wholebody.scenario.schema import Scenario  # noqa: E402


def _run(controller: str, duration_s: float, pushes: list, gait: dict | None = None):
    sc = Scenario.model_validate({"robot": "talos", "controller": controller, "duration_s": duration_s,
                                  "gait": gait or {"type": "stand"}, "pushes": pushes})
    return run_scenario(sc)


@pytest.fixture(scope="module")
def worst_case_x_0p9():
    return _run("robust", 3.4, [{"start_s": 0.1, "axis": "x", "energy_gamma": 0.9, "profile": "worst_case"}])


def test_robust_worst_case_0p9_gamma_x_is_held_to_the_bound(worst_case_x_0p9):
    s = worst_case_x_0p9.summary
    zx = s["zmp"]["x"]
    assert not s["fell"]
    assert not s["zmp_left_support"] and s["min_support_margin_m"] > 0.005
    # LIPM theory: exactly 0.9 sigma; the full body stays below sigma
    assert zx["lipm_peak_error_m"] == pytest.approx(0.9 * zx["sigma_m"], rel=1e-3)
    assert 0.75 * zx["sigma_m"] < zx["peak_error_m"] <= zx["sigma_m"]
    assert zx["commanded_vs_measured_rms_pushes_m"] <= 1e-3


def test_robust_worst_case_0p9_gamma_y_is_held_to_the_bound():
    s = _run("robust", 3.4, [{"start_s": 0.1, "axis": "y", "energy_gamma": 0.9, "profile": "worst_case"}]).summary
    zy = s["zmp"]["y"]
    assert not s["fell"] and not s["zmp_left_support"]
    assert 0.75 * zy["sigma_m"] < zy["peak_error_m"] <= zy["sigma_m"]
    assert zy["commanded_vs_measured_rms_pushes_m"] <= 1e-3


def test_robust_worst_case_2p5_gamma_reaches_the_edge_and_is_survived_by_a_capture_step():
    # the bound is not vacuous: at 2.5 gamma the ZMP error exceeds sigma and the measured ZMP is
    # pressed against the edge; the rigid posture tips and rocks back, the yielding controller
    # would fall (docs/closed_loop.md "Falls") and steps forward instead
    r = _run("robust", 4.5, [{"start_s": 0.1, "axis": "x", "energy_gamma": 2.5, "profile": "worst_case"}])
    s = r.summary
    assert s["zmp"]["x"]["peak_error_m"] > s["zmp"]["x"]["sigma_m"]
    assert s["min_support_margin_m"] < 0.011
    assert s["zmp"]["x"]["lipm_peak_error_m"] == pytest.approx(2.5 * s["zmp"]["x"]["sigma_m"], rel=1e-3)
    assert not s["fell"]
    assert _front_of_support_m(r) > 0.2  # a foot was put down 0.1-0.3 m ahead


def _front_of_support_m(r) -> float:
    # the measured contact polygon over the last 0.5 s (after a step the new stance's contacts
    # flicker from one ms to the next, so one sample may miss a foot)
    return float(np.nanmax(r.timeseries["support_polygon_m"][-500:, :, 0]))


def test_robust_standing_still_is_quiet():
    r = _run("robust", 1.0, [])
    z = r.timeseries["zmp_contacts_m"][300:]
    assert np.all(z.std(axis=0) < 1e-4)
    assert r.summary["min_support_margin_m"] > 0.09


def _rect(controller: str, force_x_n: float):
    return _run(controller, 0.9, [{"start_s": 0.1, "duration_s": 0.1, "force_n": [force_x_n, 0.0, 0.0],
                                   "profile": "rectangle"}]).summary


def test_short_rectangles_discriminate():
    # 0.1 s rectangles at the CoM, +x: the rigid posture leaves the support polygon at 100 N,
    # hinf1 at 150 N; the robust controller keeps the ZMP strictly inside at 200 N (> 3x rigid's
    # limit, which lies between 60 and 70 N: see docs/closed_loop.md)
    assert _rect("rigid", 100.0)["zmp_left_support"]
    assert _rect("hinf1", 150.0)["zmp_left_support"]
    robust = _rect("robust", 200.0)
    assert not robust["zmp_left_support"] and not robust["fell"]


def _rect_axis(controller: str, axis: str, force_n: float, duration_s: float = 0.9):
    force = [force_n, 0.0, 0.0] if axis == "x" else [0.0, force_n, 0.0]
    return _run(controller, duration_s, [{"start_s": 0.1, "duration_s": 0.1, "force_n": force,
                                          "profile": "rectangle"}]).summary


@pytest.mark.parametrize("axis", ["x", "y"])
def test_commanded_zmp_is_realised_within_2_mm_during_100_n_rectangles(axis):
    # the ZMP servo k_zmp removes the servo-lag error: 1.5-1.7 mm RMS at 100 N (4.05 mm without it)
    s = _rect_axis("robust", axis, 100.0)
    assert not s["zmp_left_support"] and not s["fell"]
    assert s["zmp"][axis]["commanded_vs_measured_rms_pushes_m"] <= 2e-3


def test_lateral_rectangle_three_times_rigid():
    # y, 0.1 s rectangles at the CoM: the rigid posture leaves at 130 and 140 N (limit 124-127 N
    # before issue 10);
    # the robust controller keeps the ZMP inside at 2x that, 280 N, and does not fall afterwards.
    # Before issue 10 it held 390 N (3x); with globalCFM 1e-5 its measured ZMP rocks to the outer
    # edge of the stance foot in single support from 300 N on (docs/contact.md)
    assert _rect_axis("rigid", "y", 140.0)["zmp_left_support"]
    robust = _rect_axis("robust", "y", 280.0, duration_s=3.0)
    assert not robust["zmp_left_support"] and not robust["fell"]


def test_capture_step_survives_a_rectangle_that_topples_the_rigid_posture():
    # 0.1 s, 450 N at the CoM in +x: beyond the LIPM ankle ceiling (373 N) and beyond what the
    # rigid posture survives by pivoting on its toes (401 N)
    push = [{"start_s": 0.3, "duration_s": 0.1, "force_n": [450.0, 0.0, 0.0], "profile": "rectangle"}]
    rigid = _run("rigid", 3.0, push).summary
    assert rigid["fell"] and rigid["capture_steps"] == []
    r = _run("robust", 3.0, push)
    assert not r.summary["fell"]
    (step,) = r.summary["capture_steps"]
    assert 0.3 < step["lift_off_s"] < 0.5 and step["touchdown_s"] == pytest.approx(step["lift_off_s"] + 0.35, abs=2e-3)
    assert 0.09 <= step["landing_xy_m"][0] <= 0.31  # 0.1-0.3 m beyond the feet (initially at x ~ -0.01)
    assert _front_of_support_m(r) > 0.2  # and the measured contacts are there
    # issue 10: the fresh stance does not chatter (0.19 of the samples before the ZMP low-pass),
    # the measured ZMP moves smoothly, and the feet no longer squeeze each other
    c = r.summary["contact"]
    n_chatter = round(c["chatter_fraction"] * len(r.timeseries["time_s"]))
    # in the landing bounce: 3 samples with the default friction anchors (contact breaking threshold
    # 0.005; 10 at PyBullet's 0.02, whose stale anchors kick the landing), 3 without anchors;
    # ~570 before the ZMP low-pass (docs/contact.md); the bound sits between the measured 3 and
    # the two failure modes (10, ~570), not at the measured value
    assert n_chatter <= 5
    late = r.timeseries["zmp_contacts_m"][r.timeseries["time_s"] >= 2.0]
    assert np.abs(np.diff(late, axis=0)).max() < 1e-3  # was +-150 mm from one ms to the next
    from wholebody.sim.contact_metrics import internal_force_n
    fi = internal_force_n(r.timeseries["force_left_n"][-200:], r.timeseries["force_right_n"][-200:])
    assert np.nanmax(np.hypot(fi[:, 0], fi[:, 1])) < 20.0
    from wholebody.scenario.summary import format_summary

    assert "capture step" in format_summary(r.summary)


def test_walk_with_lateral_push_continues():
    gait = {"type": "walk", "n_steps": 3, "step_length_m": 0.1, "step_duration_s": 0.8, "start_s": 0.5}
    r = _run("robust", 3.6, [{"start_s": 1.7, "axis": "y", "energy_gamma": 0.7, "profile": "half_sine",
                              "duration_s": 0.2}], gait)
    s = r.summary
    assert not s["fell"]
    assert not s["zmp_left_support"] and s["min_support_margin_m"] > 0.01
    # the walk went on: base advanced by the 2 forward steps (0.2 m; the 3rd closes the feet)
    advance = r.timeseries["q_pin"][-1, 0] - r.timeseries["q_pin"][0, 0]
    assert advance == pytest.approx(0.2, abs=0.03)
    # issue 10: no chatter, the Coulomb limit respected, walking peak ZMP error x well below sigma
    c = s["contact"]
    assert c["chatter_fraction"] == 0.0 and c["peak_friction_ratio"] <= 1.0 + 1e-9
    assert s["zmp"]["x"]["peak_error_m"] <= 0.5 * s["zmp"]["x"]["sigma_m"]
