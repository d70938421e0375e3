"""--creep, --creep-law, --creep-servo: the loaded feet's creep per stance, the creep law, the servo gains."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import WALK, force_step_run, library_scenario, sim_settings
from wholebody.analysis.creep import creep_law_fit, creep_law_predict, stance_creep


def creep_table(engines: list[str], walk: str) -> None:
    from wholebody.scenario.runner import run_scenario

    print("| engine | per stance (touchdown [s]): sole creep while loaded > 200 N [mm] / largest friction ratio there | summary slip [mm] |")
    print("|---|---|---|")
    for engine in engines:
        r = run_scenario(library_scenario(walk, engine))
        rows = stance_creep(r.timeseries)
        cells = ", ".join(f"{x['touchdown_s']:.3f}: {x['creep_mm']:.3f} / {x['max_ratio']:.2f}" for x in rows)
        slip = r.summary["contact"].get("max_slip_m") if isinstance(r.summary.get("contact"), dict) else None
        print(f"| {engine} | {cells} | {'-' if slip is None else f'{1e3 * slip:.3f}'} |", flush=True)


def creep_law_table(engines: list[str], targets: list[str], fit_on: str = "0 ms") -> None:
    """The creep law fitted on ``fit_on``'s stances per engine, then each target scenario's stances
    predicted by it beside the measured sole motion."""
    from wholebody.scenario.runner import run_scenario

    print(f"| engine | c fitted on {fit_on} [mm/s per N] | scenario | stance above 200 N (foot, [s]; first 20 ms left out) | "
          "sole motion: measured / law [mm] | end displacement x, y: measured / law [mm] |")
    print("|---|---|---|---|---|---|")
    for engine in engines:
        run = lambda name: run_scenario(library_scenario(name, engine)).timeseries  # noqa: E731
        c = creep_law_fit(run(fit_on))
        for name in targets:
            for r in creep_law_predict(run(name), c):
                me, pe = r["measured_end_mm"], r["predicted_end_mm"]
                print(f"| {engine} | {1e3 * c:.4f} | {name} | {r['side']}, {r['start_s']:.3f}-{r['end_s']:.3f} | "
                      f"{r['measured_mm']:.3f} / {r['predicted_mm']:.3f} | ({me[0]:.3f}, {me[1]:.3f}) / ({pe[0]:.3f}, {pe[1]:.3f}) |", flush=True)


def creep_servo_table(kvs: tuple[float, ...] = (100.0, 300.0, 500.0, 1000.0, 2000.0), walk_kvs: tuple[float, ...] = (300.0, 500.0, 1000.0)) -> None:
    """MuJoCo only: the feet's slip against the servo gains (kp = kv / 10 ms) and the integrator.
    Standing, a constant 60 N x force at the CoM from 1.0 s (:func:`force_step_run`): how far the
    left sole moves in the 0.5 s after the onset and in the 0.5 s before it, per kv, with and
    without noslip (10), implicitfast, and explicit Euler at kv 100 (explicit Euler falls at the
    default gains); then the undelayed walk's summary slip and its full stances' creep
    (:func:`stance_creep`) per kv."""
    from wholebody.scenario.runner import run_scenario

    print("| integrator | kv [N m s/rad] (kp = kv / 10 ms) | noslip iterations | standing, 60 N x push: left sole moves in its first 0.5 s [mm] | in the 0.5 s before the push [mm] |")
    print("|---|---|---|---|---|")
    cases = [("implicitfast", kv, ns) for kv in kvs for ns in (0, 10)] + [("euler", 100.0, 0), ("euler", 100.0, 10)]
    for integ, kv, ns in cases:
        ts = force_step_run("mujoco", 0, 60.0, 1.0, 1.5, sim_overrides={"integrator": integ, "servo_damping_nms": kv, "noslip_iterations": ns})
        p = ts["sole_left_m"][:, :2]
        print(f"| {integ} | {kv:g} | {ns} | {1e3 * float(np.hypot(*(p[-1] - p[1000]))):.4f} | {1e3 * float(np.hypot(*(p[1000] - p[500]))):.4f} |", flush=True)
    print()
    print("| kv [N m s/rad] | walk: summary slip [mm] | full stances: creep above 200 N [mm] | their largest friction ratios |")
    print("|---|---|---|---|")
    for kv in walk_kvs:
        r = run_scenario(library_scenario(WALK, "mujoco"),
                         sim_settings=sim_settings("mujoco", {"servo_damping_nms": kv}))
        rows = [x for x in stance_creep(r.timeseries) if 1.0 < x["touchdown_s"] < 6.5]
        print(f"| {kv:g} | {1e3 * r.summary['contact']['max_slip_m']:.3f} | {min(x['creep_mm'] for x in rows):.3f}-{max(x['creep_mm'] for x in rows):.3f} | "
              f"{min(x['max_ratio'] for x in rows):.2f}-{max(x['max_ratio'] for x in rows):.2f} |", flush=True)
