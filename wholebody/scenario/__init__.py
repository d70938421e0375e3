"""Scenarios: the YAML schema, loading, the headless runner and its summary."""

from .loader import load_scenario, load_scenario_text
from .schema import PushSpec, Scenario, validate_scenario

__all__ = ["load_scenario", "load_scenario_text", "PushSpec", "Scenario", "validate_scenario",
           "run_scenario", "RunResult"]


def __getattr__(name: str):  # runner imports the simulator: load it lazily
    if name in ("run_scenario", "RunResult"):
        from . import runner

        return getattr(runner, name)
    raise AttributeError(name)
