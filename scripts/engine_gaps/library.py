"""The scenario library and the runs the modes share: the walks, standing, a constant force step."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from wholebody.scenario.schema import Scenario


LIBRARY = Path(__file__).resolve().parent.parent / "scenarios"

WALKS = {"0 ms": "walk_8_steps_lateral_push", "3 ms": "realism/oracle_3ms_walk_8_steps_lateral_push",
         "nominal 3 ms": "realism/nominal_3ms_walk_8_steps_lateral_push"}
"""The walk with the lateral push, undelayed and with 3 ms of oracle sensing delay (docs/realism.md)."""

WALK = "walk_8_steps_lateral_push"

STAND = """
robot: talos
controller: {controller}
engine: {engine}
duration_s: {duration_s}
gait: {{type: stand}}
"""


def library_scenario(name: str, engine: str) -> "Scenario":
    """The library scenario ``name`` (a key of :data:`WALKS` or a file name under scripts/scenarios
    without ``.yaml``) on ``engine``."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.schema import with_engine

    return with_engine(load_scenario(LIBRARY / f"{WALKS.get(name, name)}.yaml"), engine)


def sim_settings(engine: str, overrides: dict | None) -> Any:
    """The engine's default settings at 1 ms with ``overrides`` (fields of its settings dataclass)
    replaced; None (the runner's defaults) without overrides."""
    from dataclasses import replace

    from wholebody.sim.engines import default_settings

    return replace(default_settings(engine, 0.001), **overrides) if overrides else None


def force_step_run(engine: str, axis: int, force_n: float, start_s: float = 1.0, duration_s: float = 1.5,
                   sim_overrides: dict | None = None, controller: str = "robust") -> dict:
    """Standing (``controller``, :data:`STAND`), a constant force ``force_n`` on ``axis`` from ``start_s`` on,
    applied at the measured CoM on the base link as the runner applies a push (0: the baseline).
    Returns the timeseries."""
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    settings = sim_settings(engine, sim_overrides)
    run = TalosRun(load_scenario_text(STAND.format(engine=engine, duration_s=duration_s, controller=controller)),
                   sim_settings=settings)
    backend = run.backend
    step = backend.step
    f = np.zeros(3)
    f[axis] = force_n
    n = [0]

    def pushed_step():
        if force_n != 0.0 and n[0] * run.dt >= start_s - 1e-9:
            backend.apply_force(f, run._com_prev, None)
        n[0] += 1
        step()

    backend.step = pushed_step
    return run.run_to_end().timeseries


def step_per_newton(engine: str, axis: int, force_n: float, keys: tuple[str, ...], start_s: float = 1.0,
                    duration_s: float = 1.5, sim_overrides: dict | None = None, controller: str = "robust") -> dict:
    """The answer per newton to a constant force step on ``axis`` (:func:`force_step_run` with
    ``force_n`` minus the unforced baseline, divided by ``force_n``) of each recorded channel in
    ``keys``, on ``axis``, from the first sample the force acts (index 0) on."""
    base = force_step_run(engine, axis, 0.0, start_s, duration_s, sim_overrides=sim_overrides, controller=controller)
    push = force_step_run(engine, axis, force_n, start_s, duration_s, sim_overrides=sim_overrides, controller=controller)
    k0 = int(round(start_s / (base["time_s"][1] - base["time_s"][0])))
    return {key: (push[key][k0:, axis] - base[key][k0:, axis]) / force_n for key in keys}


def compare_scenario(engine: str, controller: str) -> "Scenario":
    """The library's compare scenario (scripts/scenarios/compare_controllers.yaml: the 0.1 s x and y
    rectangles) with ``controller`` on ``engine``."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    data = scenario_to_dict(load_scenario(LIBRARY / "compare_controllers.yaml"))
    data["controller"] = controller
    return with_engine(validate_scenario(data), engine)
