"""Bad scenario inputs: one line naming the field and what is allowed, asserted word for
word (the schema is pydantic, wholebody/scenario/schema.py), through the loader and
through the `wholebody run` command (exit code 2, no traceback)."""

from __future__ import annotations


import pytest

from wholebody.exceptions import ScenarioError
from wholebody.scenario.loader import load_scenario, load_scenario_text

BASE = "robot: talos\ncontroller: rigid\nduration_s: 2.0\n"
PUSH = BASE + "pushes:\n  - "

CASES = {
    "unknown key": (BASE + "colour: red\n",
                    "colour: unknown key (allowed: robot, controller, duration_s, seed, gait, pushes, controller_options, sensing, model_error, payload, engine, ground, sim)"),
    "unknown push key": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10, 0], strength: 3}\n",
                         "pushes.0.strength: unknown key (allowed: start_s, duration_s, profile, force_n, axis, "
                         "energy_gamma, link, direction_deg)"),
    "wrong type": ("robot: talos\ncontroller: rigid\nduration_s: long\n", "duration_s: must be a number, got 'long'"),
    "bool is not a number": ("robot: talos\ncontroller: rigid\nduration_s: true\n",
                             "duration_s: must be a number, got True"),
    "NaN": ("robot: talos\ncontroller: rigid\nduration_s: .nan\n", "duration_s: must be a finite number, got nan"),
    "inf in a force": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, .inf, 0]}\n",
                       "pushes.0.force_n.1: must be a finite number, got inf"),
    "negative duration": ("robot: talos\ncontroller: rigid\nduration_s: -1\n", "duration_s: must be > 0.0, got -1"),
    "negative energy": (PUSH + "{start_s: 1.0, axis: y, energy_gamma: -0.5, profile: worst_case}\n",
                        "pushes.0.energy_gamma: must be > 0.0, got -0.5"),
    "push after the end": (PUSH + "{start_s: 3.0, duration_s: 0.1, force_n: [0, 10, 0]}\n",
                           "pushes.0.start_s: must be before the end of the run (duration_s=2.0), got 3.0"),
    "zero steps": (BASE + "gait: {type: walk, n_steps: 0}\n", "gait.n_steps: must be >= 1, got 0"),
    "unknown robot": ("robot: atlas\ncontroller: rigid\nduration_s: 2\n",
                      "robot: unknown value 'atlas' (allowed: talos or paper)"),
    "unknown controller": ("robot: talos\ncontroller: lqr\nduration_s: 2\n",
                           "controller: unknown value 'lqr' (allowed: rigid, robust, hinf1, hinf2, hinf3, hinf4 "
                           "or dcm)"),
    "unknown profile": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10, 0], profile: triangle}\n",
                        "pushes.0.profile: unknown value 'triangle' (allowed: rectangle, half_sine or worst_case)"),
    "force of the wrong length": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10]}\n",
                                  "pushes.0.force_n: must have exactly 3 components [fx, fy, fz], got 2"),
    "force and energy": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10, 0], axis: y, energy_gamma: 1.0}\n",
                         "pushes.0.force_n: give either force_n or energy_gamma, not both"),
    "worst case with a duration": (PUSH + "{start_s: 1.0, axis: y, energy_gamma: 0.9, profile: worst_case, "
                                   "duration_s: 0.2}\n",
                                   "pushes.0.duration_s: not allowed for profile worst_case (it lasts until the "
                                   "impulse response has decayed)"),
    "direction and axis": (PUSH + "{start_s: 1.0, axis: y, direction_deg: 45, energy_gamma: 0.9, profile: worst_case}\n",
                           "pushes.0.direction_deg: give either axis or direction_deg, not both"),
    "direction with a force": (PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10, 0], direction_deg: 45}\n",
                               "pushes.0.direction_deg: only allowed with energy_gamma (force_n gives the direction)"),
    "direction not a number": (PUSH + "{start_s: 1.0, direction_deg: north, energy_gamma: 0.9, profile: worst_case}\n",
                               "pushes.0.direction_deg: must be a number, got 'north'"),
    "direction out of range": (PUSH + "{start_s: 1.0, direction_deg: 720, energy_gamma: 0.9, profile: worst_case}\n",
                               "pushes.0.direction_deg: must be <= 360.0, got 720"),
    "missing field": ("robot: talos\nduration_s: 2\n", "controller: is required"),
    "YAML syntax error": ("robot: talos\ncontroller: [rigid\n",
                          "scenario: YAML syntax error at line 3, column 1: expected ',' or ']', but got "
                          "'<stream end>'"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_scenario_message_word_for_word(name):
    text, message = CASES[name]
    with pytest.raises(ScenarioError) as exc:
        load_scenario_text(text)
    assert str(exc.value) == message
    assert "\n" not in str(exc.value)


def test_missing_file(tmp_path):
    with pytest.raises(ScenarioError) as exc:
        load_scenario(tmp_path / "nope.yaml")
    assert str(exc.value) == f"scenario: file not found: {tmp_path / 'nope.yaml'}"


def test_valid_scenario_passes():
    s = load_scenario_text(PUSH + "{start_s: 1.0, duration_s: 0.1, force_n: [0, 10, 0]}\n")
    assert s.duration_s == 2.0 and s.pushes[0].force_n == (0.0, 10.0, 0.0)


@pytest.mark.parametrize("name", ["unknown key", "NaN", "force and energy", "YAML syntax error", "zero steps",
                                  "direction and axis"])
def test_cli_prints_one_line_and_exits_2(name, tmp_path, capsys):
    from wholebody.cli import main

    text, message = CASES[name]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert main(["run", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.err == f"error: {message}\n"
    assert captured.out == ""


def test_cli_missing_file_no_traceback(tmp_path):
    import subprocess
    import sys

    missing = tmp_path / "missing.yaml"
    proc = subprocess.run([sys.executable, "-m", "wholebody", "run", str(missing), "--json"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.splitlines()[-1] == f"error: scenario: file not found: {missing}"
    assert "Traceback" not in proc.stderr and proc.stdout == ""
