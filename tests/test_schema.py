"""Scenario schema (pydantic v2): valid files, defaults, and one-line errors for bad ones
(complements tests/test_scenario_errors.py)."""

from __future__ import annotations

import pytest

from wholebody.exceptions import ScenarioError
from wholebody.scenario.loader import load_scenario, load_scenario_text
from wholebody.scenario.schema import scenario_to_dict

BASE = "robot: talos\ncontroller: rigid\nduration_s: 4.0\n"


def test_issue_example_parses_with_defaults():
    s = load_scenario_text(BASE + "gait: {type: stand}\npushes:\n"
                           "  - {start_s: 1.0, duration_s: 0.1, force_n: [0, 110, 0], profile: rectangle}\n")
    assert s.seed == 0 and s.gait.type == "stand"
    p = s.pushes[0]
    assert p.force_n == (0.0, 110.0, 0.0) and p.link is None and not p.is_energy
    assert scenario_to_dict(s)["pushes"][0] == {"start_s": 1.0, "duration_s": 0.1, "profile": "rectangle",
                                                "force_n": [0.0, 110.0, 0.0]}


def test_energy_push_and_walk_gait_fields_of_later_issues_are_accepted():
    s = load_scenario_text(
        "robot: talos\ncontroller: robust\nduration_s: 9\n"
        "gait: {type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8, double_support_s: 0.2}\n"
        "pushes:\n"
        "  - {start_s: 1.0, axis: y, energy_gamma: 0.9, profile: worst_case}\n"
        "  - {start_s: 2.0, axis: x, energy_gamma: 0.7, profile: half_sine, duration_s: 0.3, link: torso_2_link}\n")
    assert s.gait.walk_parameters()["n_steps"] == 8 and s.gait.walk_parameters()["step_height_m"] == 0.05
    assert [p.profile for p in s.pushes] == ["worst_case", "half_sine"] and s.pushes[1].link == "torso_2_link"


@pytest.mark.parametrize("text, message", [
    (BASE + "gait: {type: stand, n_steps: 3}\n", "gait.n_steps: only allowed when type is walk"),
    (BASE + "gait: {type: walk}\n", "gait.n_steps: is required when type is walk (an integer >= 1)"),
    (BASE + "gait: {type: walk, n_steps: 2, step_duration_s: 0.5, double_support_s: 0.5}\n",
     "gait.double_support_s: must be below step_duration_s=0.5, got 0.5"),
    (BASE + "gait: {type: walk, n_steps: 2, zmp_transfer_s: 0.3}\n",
     "gait.zmp_transfer_s: must be at most double_support_s=0.2, got 0.3"),
    (BASE + "gait: {type: run}\n", "gait.type: unknown value 'run' (allowed: stand or walk)"),
    (BASE + "seed: 1.5\n", "seed: must be an integer, got 1.5"),
    (BASE + "pushes:\n  - {start_s: 1, duration_s: 0.1}\n",
     "pushes.0.force_n: one of force_n [fx, fy, fz] or energy_gamma (with axis) is required"),
    (BASE + "pushes:\n  - {start_s: 1, energy_gamma: 1.0, profile: worst_case}\n",
     "pushes.0.axis: is required with energy_gamma (allowed: x, y), or direction_deg instead"),
    (BASE + "pushes:\n  - {start_s: 1, axis: z, energy_gamma: 1.0, profile: worst_case}\n",
     "pushes.0.axis: unknown value 'z' (allowed: x or y)"),
    (BASE + "pushes:\n  - {start_s: 1, force_n: [1, 0, 0], profile: worst_case}\n",
     "pushes.0.profile: 'worst_case' needs energy_gamma; with force_n allowed: rectangle, half_sine"),
    (BASE + "pushes:\n  - {start_s: 1, force_n: [1, 0, 0]}\n",
     "pushes.0.duration_s: is required with force_n (a number > 0)"),
    (BASE + "pushes:\n  - {start_s: 1, axis: x, energy_gamma: 1, profile: rectangle}\n",
     "pushes.0.duration_s: is required for profile rectangle (a number > 0)"),
    (BASE + "pushes:\n  - {start_s: -0.5, duration_s: 0.1, force_n: [1, 0, 0]}\n",
     "pushes.0.start_s: must be >= 0.0, got -0.5"),
    (BASE + "pushes:\n  - {start_s: 1, duration_s: 0.1, force_n: [1, 0, 0, 4]}\n",
     "pushes.0.force_n: must have exactly 3 components [fx, fy, fz], got 4"),
    (BASE + "pushes: {start_s: 1}\n", "pushes: must be a list, got {'start_s': 1}"),
    ("- robot\n", "scenario: must be a mapping of keys (robot, controller, duration_s, ...), got list"),
])
def test_bad_scenarios_one_line_message(text, message):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text)
    assert str(info.value) == message
    assert "\n" not in str(info.value)


def test_missing_and_empty_files(tmp_path):
    with pytest.raises(ScenarioError, match=r"^scenario: file not found: "):
        load_scenario(tmp_path / "nope.yaml")
    (tmp_path / "empty.yaml").write_text("")
    with pytest.raises(ScenarioError, match=r"^scenario: .*empty\.yaml is empty \(needs robot, controller, duration_s\)$"):
        load_scenario(tmp_path / "empty.yaml")
