"""`wholebody synth`: the JSON contract, the table, errors and exit codes."""

import json
import subprocess
import sys

import pytest

from wholebody.cli import main


def test_json_contract(capsys):
    assert main(["synth", "--robot", "paper", "--json"]) == 0
    out = capsys.readouterr().out
    data = json.loads(out)                      # exactly one JSON object
    assert set(data) == {"robot", "axes"} and data["robot"] == "paper"
    assert set(data["axes"]) == {"x", "y"}
    for axis, sigma, gamma in (("x", 0.11, 891.989), ("y", 0.06, 486.540)):
        a = data["axes"][axis]
        assert set(a) == {"sigma_m", "gamma_max", "gamma_certified", "K", "solve_time_s"}
        assert a["sigma_m"] == sigma
        assert a["gamma_certified"] == pytest.approx(gamma, rel=1e-5)
        assert a["gamma_max"] == pytest.approx(a["gamma_certified"], rel=1e-3)
        assert len(a["K"]) == 2 and a["K"][0] == pytest.approx(1.9962, abs=2e-3)
        assert a["solve_time_s"] > 0


def test_table_and_bisection(capsys):
    assert main(["synth", "--method", "bisection"]) == 0
    out = capsys.readouterr().out
    assert "bisection" in out and "gamma_certified" in out
    lines = [line for line in out.splitlines() if line.startswith(("x ", "y "))]
    assert len(lines) == 2 and "891.9" in lines[0] and "486.5" in lines[1]


def test_unknown_robot_exit_code_2(capsys):
    assert main(["synth", "--robot", "nosuch"]) == 2
    assert capsys.readouterr().err.startswith("error: robot: unknown robot 'nosuch' (available: ")


def test_console_script_runs():
    res = subprocess.run([sys.executable, "-m", "wholebody", "synth", "--json"], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["robot"] == "paper"


def test_talos_when_model_exists(capsys):
    pytest.importorskip("wholebody.body.model")
    assert main(["synth", "--robot", "talos", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["robot"] == "talos"
    for a in data["axes"].values():
        assert a["gamma_max"] == pytest.approx(a["gamma_certified"], rel=1e-3) and a["gamma_certified"] > 0
