"""`wholebody run`: --json summary on stdout, --out, bad files -> one line + exit code 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WHOLEBODY = [sys.executable, "-m", "wholebody"]

SHORT = """\
robot: talos
controller: rigid
duration_s: 0.4
pushes:
  - {start_s: 0.1, duration_s: 0.1, force_n: [0, 30, 0], profile: rectangle, link: torso_2_link}
"""


def _run(*args, cwd=None):
    return subprocess.run(WHOLEBODY + list(args), capture_output=True, text=True, timeout=300, cwd=cwd)


@pytest.mark.physics
def test_json_summary_has_the_issue_fields(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SHORT)
    proc = _run("run", str(path), "--json", "--out", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)   # stdout is exactly one JSON object
    for key in ("fell", "fall_time_s", "zmp_left_support", "min_support_margin_m", "zmp", "pushes",
                "realtime_factor", "robot", "controller", "duration_s", "zmp_methods_rms_diff_m"):
        assert key in summary, key
    assert summary["robot"] == "talos" and summary["controller"] == "rigid" and summary["fell"] is False
    assert summary["fall_time_s"] is None
    for axis in "xy":
        assert set(summary["zmp"][axis]) >= {"peak_error_m", "sigma_m"}
    assert summary["zmp"]["y"]["sigma_m"] == pytest.approx(0.055)
    push = summary["pushes"][0]
    assert push["impulse_ns"] == pytest.approx(3.0) and push["energy_l2"] == pytest.approx(300.0)
    # a torso push: z_torso / z_CoM > 1, as the issue's trial found (~1.43)
    assert 1.2 < push["lipm_equivalent_scale"] < 1.6
    assert push["lipm_equivalent_peak_force_n"] == pytest.approx(30.0 * push["lipm_equivalent_scale"])
    out = tmp_path / "out"
    assert (out / "summary.json").is_file()
    written = json.loads((out / "summary.json").read_text())
    assert written["pushes"][0]["energy_l2"] == pytest.approx(300.0)


@pytest.mark.parametrize("content, message", [
    ("robot: talos\ncontroller: rigid\nduration_s: -2\n", "error: duration_s: must be > 0.0, got -2"),
    ("robot: talos\ncontroller: rigid\nduration_s: 2\nwind: 3\n",
     "error: wind: unknown key (allowed: robot, controller, duration_s, seed, gait, pushes, controller_options, sensing, model_error, payload, "
     "engine, ground, sim)"),
    ("robot: talos\ncontroller: [rigid\n",
     "error: scenario: YAML syntax error at line 3, column 1: expected ',' or ']', but got '<stream end>'"),
    ("robot: talos\ncontroller: rigid\nduration_s: 1\npushes:\n  - {start_s: 0.5, duration_s: 0.1, "
     "force_n: [0, 1, 0], link: nose_link}\n", "error: pushes.0.link: robot talos has no link 'nose_link'"),
])
def test_bad_scenario_exit_code_2_one_line(tmp_path, content, message):
    path = tmp_path / "bad.yaml"
    path.write_text(content)
    proc = _run("run", str(path), "--json")
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == message
    assert "Traceback" not in proc.stderr


def test_missing_file_exit_code_2(tmp_path):
    proc = _run("run", str(tmp_path / "absent.yaml"))
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"error: scenario: file not found: {tmp_path / 'absent.yaml'}"


def test_not_yet_built_controller_is_a_clear_error(monkeypatch):
    from wholebody.control import registry
    from wholebody.exceptions import ParameterError

    monkeypatch.delitem(registry.LAZY_FACTORIES, "hinf3", raising=False)
    monkeypatch.delitem(registry._FACTORIES, "hinf3", raising=False)
    with pytest.raises(ParameterError) as info:
        registry.make_controller("hinf3", None)
    assert str(info.value).startswith("controller: controller 'hinf3' is not built yet (available: rigid")
    with pytest.raises(ParameterError, match=r"^controller: unknown controller 'lqr' \(allowed: rigid, robust"):
        registry.make_controller("lqr", None)
    assert type(registry.make_controller("rigid", None)).__name__ == "RigidController"


@pytest.mark.physics
def test_fallback_default_scenario_runs(monkeypatch, capsys, tmp_path):
    """Without SCENARIO and without the embedded default file: the standing rigid fallback."""
    import argparse

    from wholebody.cli import run as run_cli
    from wholebody.scenario.loader import load_scenario_text

    monkeypatch.setattr(run_cli, "DEFAULT_PATH", Path(tmp_path / "absent.yaml"))
    monkeypatch.setattr(run_cli, "FALLBACK_SCENARIO", run_cli.FALLBACK_SCENARIO.replace("duration_s: 3.0", "duration_s: 1.2"))
    assert load_scenario_text(run_cli.FALLBACK_SCENARIO).duration_s == 1.2
    rc = run_cli.main(argparse.Namespace(scenario=None, json=True, out=None))
    assert rc == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["controller"] == "rigid" and summary["pushes"][0]["impulse_vector_ns"][1] == pytest.approx(11.0)
