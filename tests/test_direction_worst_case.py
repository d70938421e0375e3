"""The worst-case push (16) along any horizontal direction (issue 11's survival maps):
gamma(theta), the profile, its axis limits, an independent LIPM check and the campaign path."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from wholebody.campaign.case import build_scenario, push_direction_deg
from wholebody.campaign.case import expand
from wholebody.campaign.executor import run_cases, store_for
from wholebody.campaign.spec import parse_campaign
from wholebody.campaign.summaries import case_views, survival_table, write_summaries
from wholebody.disturbances import (DirectionalWorstCaseProfile, direction_gamma, energy_l2, horizontal_unit,
                                    sample_profile)
from wholebody.exceptions import ParameterError
from wholebody.lipm import discretize
from wholebody.params import load_robot_params
from wholebody.scenario.runner import resolve_pushes, run_scenario
from wholebody.scenario.schema import validate_scenario
from wholebody.synthesis import synthesize_robust

DT = 0.001
N_STEPS = 5000


def paper():
    return load_robot_params("paper")


def resolved(params, push: dict, n_steps: int = N_STEPS):
    scenario = validate_scenario({"robot": "paper", "controller": "robust", "duration_s": n_steps * DT,
                                  "pushes": [push]})
    return resolve_pushes(scenario, params, n_steps, DT, {None: params.com_height_m})[0]


def test_direction_gamma_axes_and_diagonals():
    gx, gy = 1168.0, 676.0
    assert direction_gamma(gx, gy, 0) == gx and direction_gamma(gx, gy, 180.0) == gx
    assert direction_gamma(gx, gy, 90) == gy and direction_gamma(gx, gy, -90.0) == gy
    assert direction_gamma(gx, gy, 45.0) == pytest.approx(gy * math.sqrt(2.0), rel=1e-12)  # y binds
    # where both bind: tan(theta) = gy / gx
    theta = math.degrees(math.atan2(gy, gx))
    assert direction_gamma(gx, gy, theta) == pytest.approx(math.hypot(gx, gy), rel=1e-12)
    assert direction_gamma(gx, gy, 10.0) == pytest.approx(gx / math.cos(math.radians(10.0)), rel=1e-12)
    assert horizontal_unit(270.0) == (0.0, -1.0, 0.0) and horizontal_unit(-180.0) == (-1.0, 0.0, 0.0)
    with pytest.raises(ParameterError, match="gamma_y"):
        direction_gamma(gx, 0.0, 45.0)
    with pytest.raises(ParameterError, match="direction_deg"):
        direction_gamma(gx, gy, float("nan"))


@pytest.mark.parametrize("direction, axis, sign", [(0.0, "x", 1.0), (90.0, "y", 1.0), (180.0, "x", -1.0),
                                                   (270.0, "y", -1.0)])
def test_axis_directions_reproduce_the_axis_worst_case(direction, axis, sign):
    params = paper()
    along_axis = resolved(params, {"start_s": 0.5, "axis": axis, "energy_gamma": 0.9, "profile": "worst_case"})
    along_dir = resolved(params, {"start_s": 0.5, "direction_deg": direction, "energy_gamma": 0.9,
                                  "profile": "worst_case"})
    assert isinstance(along_dir.push.profile, DirectionalWorstCaseProfile)
    assert np.max(np.abs(along_dir.samples_n - sign * along_axis.samples_n)) <= 1e-12
    assert along_dir.gamma_certified == along_axis.gamma_certified
    assert np.abs(along_axis.samples_n).max() > 10.0  # a real push, not two zero arrays


def test_profile_is_the_scaled_shape_along_theta():
    shape = np.array([0.0, 1.0, 2.0, 2.0])
    prof = DirectionalWorstCaseProfile(0.01, shape, 30.0, 30.0, DT)
    samples = sample_profile(prof, DT, 20)
    assert energy_l2(samples) == pytest.approx(30.0, rel=1e-12)
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    np.testing.assert_allclose(samples[10:14], 30.0 / 3.0 * np.outer(shape, [c, s, 0.0]), rtol=0, atol=1e-12)
    assert not samples[:10].any() and not samples[14:].any()
    assert prof.end_s == pytest.approx(0.014)
    for bad, field in (({"unit_shape": np.zeros(3)}, "unit_shape"), ({"energy_l2": -1.0}, "energy_l2"),
                       ({"direction_deg": float("inf")}, "direction_deg")):
        kwargs = {"start_s": 0.0, "unit_shape": shape, "energy_l2": 1.0, "direction_deg": 0.0, **bad}
        with pytest.raises(ParameterError, match=field):
            DirectionalWorstCaseProfile(**kwargs)


@pytest.mark.parametrize("direction", [30.0, 61.4, 135.0, 200.0])
def test_lipm_peak_equals_the_energy_to_peak_prediction(direction):
    """Independent of the impulse-response code: X from scipy's Lyapunov solver (17), the
    error from the LIPM runner's own scalar recursion per axis (wholebody.scenario.lipm_runner)."""
    params = paper()
    energy_gamma = 0.8
    scenario = validate_scenario({"robot": "paper", "controller": "robust", "duration_s": 5.0,
                                  "pushes": [{"start_s": 0.5, "direction_deg": direction,
                                              "energy_gamma": energy_gamma, "profile": "worst_case"}]})
    summary = run_scenario(scenario).summary
    rx, ry = synthesize_robust(params, "x"), synthesize_robust(params, "y")
    lipm = discretize(params)
    K = np.asarray(rx.K, dtype=float).reshape(1, 2)
    A2 = lipm.A_d + lipm.B_ud @ K
    X = scipy.linalg.solve_discrete_lyapunov(A2, lipm.B_wd @ lipm.B_wd.T)
    h_norm = math.sqrt(float((K @ X @ K.T)[0, 0]))
    gamma = direction_gamma(float(rx.gamma_certified), float(ry.gamma_certified), direction)
    c, s = abs(math.cos(math.radians(direction))), abs(math.sin(math.radians(direction)))
    predicted = energy_gamma * gamma * h_norm * max(c / params.sigma_x_m, s / params.sigma_y_m)
    peak = max(summary["zmp"]["x"]["peak_error_m"] / params.sigma_x_m,
               summary["zmp"]["y"]["peak_error_m"] / params.sigma_y_m)
    assert peak == pytest.approx(predicted, rel=1e-6)
    # the certified gamma is the optimum: the direction's binding axis reaches E sigma
    assert peak == pytest.approx(energy_gamma, rel=1e-3)
    # both components peak at the same sample, in the ratio cos : sin
    assert summary["zmp"]["x"]["peak_error_m"] / summary["zmp"]["y"]["peak_error_m"] == pytest.approx(c / s, rel=1e-9)
    push = summary["pushes"][0]
    assert push["energy_l2"] == pytest.approx(energy_gamma * gamma, rel=1e-9)
    assert push["gamma_certified"] == pytest.approx(gamma, rel=1e-12) and push["direction_deg"] == direction
    assert summary["zmp_left_support"] is False


def test_campaign_direction_grid_keeps_the_energy_push(tmp_path):
    base = {"robot": "paper", "controller": "robust", "duration_s": 5.0,
            "pushes": [{"start_s": 0.5, "axis": "x", "energy_gamma": 0.5, "profile": "worst_case"}]}
    scenario = build_scenario(base, (("pushes.0.direction_deg", 45.0),))
    assert scenario["pushes"][0] == {"start_s": 0.5, "profile": "worst_case", "energy_gamma": 0.5,
                                     "direction_deg": 45.0}
    assert push_direction_deg(scenario["pushes"][0]) == 45.0
    # with a magnitude the helper still makes a force push (unchanged behaviour)
    forced = build_scenario({**base, "pushes": [{"start_s": 0.5, "duration_s": 0.1, "axis": "x",
                                                 "energy_gamma": 0.5, "profile": "rectangle"}]},
                            (("pushes.0.direction_deg", 90.0), ("pushes.0.magnitude_n", 10.0)))
    assert forced["pushes"][0]["force_n"] == [0.0, 10.0, 0.0] and "energy_gamma" not in forced["pushes"][0]
    spec = parse_campaign({"base": base, "grid": {"pushes.0.direction_deg": [45.0, 300.0],
                                                  "pushes.0.energy_gamma": [0.5, 1.1]}})
    store = store_for(spec, tmp_path)
    run_cases(expand(spec), store, workers=1)
    rows = store.read().to_pylist()
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    table = survival_table(case_views(rows), units="gamma")["robust"]
    assert sorted(table) == [45.0, 300.0]
    for direction in (45.0, 300.0):
        assert table[direction]["inside"].energy == pytest.approx(0.5, rel=1e-9)
        assert table[direction]["inside"].first_failure == pytest.approx(1.1, rel=1e-9)


    write_summaries(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| robust | 45 | "))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[5] == "0.5"  # ZMP inside, in units of gamma(45 deg)
    assert float(cells[2]) == pytest.approx(0.5 * direction_gamma(892.0, 486.5, 45.0), rel=1e-3)  # energy_l2
