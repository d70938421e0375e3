"""Shared fixtures: the paper's robot (Table I) and its discretized LIPM (4)."""

from __future__ import annotations

import pytest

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
