"""A push cut short by the end of the run is reported, not silently weaker.

The worst case (16) puts its energy at its end (it grows like exp(omega0 t)), so a run that
stops before the push does applies only a sliver of the requested energy.
"""

from __future__ import annotations

import pytest

from wholebody.scenario.runner import run_scenario
from wholebody.scenario.schema import Scenario
from wholebody.scenario.summary import format_summary


def _scenario(duration_s: float) -> Scenario:
    return Scenario.model_validate({
        "robot": "paper", "controller": "robust", "duration_s": duration_s, "gait": {"type": "stand"},
        "pushes": [{"start_s": 0.5, "axis": "y", "energy_gamma": 0.9, "profile": "worst_case"}],
    })


def test_a_whole_worst_case_push_is_fully_delivered():
    push = run_scenario(_scenario(4.0)).summary["pushes"][0]
    assert push["energy_delivered_fraction"] == pytest.approx(1.0, abs=1e-9)
    assert push["energy_l2"] == pytest.approx(push["energy_target_l2"], rel=1e-9)


def test_a_cut_worst_case_push_is_flagged():
    summary = run_scenario(_scenario(2.0)).summary
    push = summary["pushes"][0]
    # 1.5 s of a 2.76 s worst case: the energy still to come is almost all of it
    assert push["energy_delivered_fraction"] < 0.05
    assert "warning: the run ended before push 0 did" in format_summary(summary)
