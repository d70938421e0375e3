"""Shared fixtures: the paper's robot (Table I), its discretized LIPM (4), and a loader of the
measurement scripts under scripts/ (not a package) as modules."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

SCRIPTS = Path(__file__).resolve().parent.parent / "scripts"

from wholebody.lipm import discretize
from wholebody.params import load_robot_params


@pytest.fixture(scope="session")
def params():
    """RobotParams of robots/paper.yaml (paper Table I)."""
    return load_robot_params("paper")


@pytest.fixture(scope="session")
def lipm(params):
    """Exact ZOH discretization (4) of the paper robot's LIPM at T = 1 ms."""
    return discretize(params)


@pytest.fixture(scope="session")
def load_script():
    """``load_script(name)``: scripts/NAME.py executed as a fresh module named NAME."""
    def load(name: str) -> ModuleType:
        spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    return load
