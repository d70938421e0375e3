#!/usr/bin/env python
"""The 3 ms rectangle and worst-case targets of issue 12 with the delay schedule's standing push
settings (default) against the schedule alone (``push_schedule: false``), per engine and seed
(docs/realism.md, "The 3 ms rectangle by default").

Per run: the 100 N 0.1 s rectangle's commanded-vs-measured ZMP RMS during the push, split into the
first 10 ms and the rest, and its peak / sigma; for the worst cases the peak / sigma and min margin.

    python scripts/rectangle_3ms_runs.py                                  # both engines, seeds 0-2, all
    python scripts/rectangle_3ms_runs.py --engines mujoco --seeds 0 --only rectangle --sensing oracle
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

REALISM = Path(__file__).resolve().parent / "scenarios" / "realism"
CASES = {"rectangle": ("nominal_3ms_rectangle_x", "nominal_3ms_rectangle_y"),
         "worst_case": ("nominal_3ms_worst_case_x", "nominal_3ms_worst_case_y")}
VARIANTS = {"default": {}, "schedule alone": {"push_schedule": False}}


def _run(task: tuple) -> tuple:
    name, engine, seed, variant, sensing = task
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    data = scenario_to_dict(load_scenario(REALISM / f"{name}.yaml"))
    data["seed"] = seed
    if sensing == "oracle":
        data["sensing"] = {"delay_ms": data["sensing"]["delay_ms"]}
    if VARIANTS[variant]:
        data["controller_options"] = {**(data.get("controller_options") or {}), **VARIANTS[variant]}
    r = run_scenario(with_engine(validate_scenario(data), engine))
    s, ts = r.summary, r.timeseries
    axis = name[-1]
    i = "xy".index(axis)
    pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
    e = (ts["zmp_contacts_m"][:, i] - ts["zmp_cmd_m"][:, i])[pushed]
    rms = lambda v: float(np.sqrt(np.mean(v ** 2)))  # noqa: E731
    return (name, engine, seed, variant, sensing, rms(e), rms(e[:10]), rms(e[10:]),
            s["zmp"][axis]["peak_error_m"] / s["zmp"][axis]["sigma_m"], s["min_support_margin_m"], s["fell"],
            s["zmp_left_support"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--only", default="rectangle,worst_case", help="rectangle, worst_case")
    ap.add_argument("--variants", default="default,schedule alone")
    ap.add_argument("--sensing", default="nominal", help="nominal (the scenarios' profile) or oracle (same delay)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    tasks = [(name, engine, int(seed), variant, a.sensing) for kind in a.only.split(",") for name in CASES[kind]
             for engine in a.engines.split(",") for variant in a.variants.split(",") for seed in a.seeds.split(",")]
    print("| scenario | engine | seed | loop | sensing | cmd-vs-meas RMS during the push [mm] | first 10 ms / rest [mm] | "
          "peak / sigma | min margin [mm] | fell | ZMP left support |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(a.jobs) as pool:
        for name, engine, seed, variant, sensing, rms, on, rest, peak, margin, fell, left in pool.map(_run, tasks):
            print(f"| {name} | {engine} | {seed} | {variant} | {sensing} | {1e3 * rms:.2f} | {1e3 * on:.2f} / {1e3 * rest:.2f} | "
                  f"{peak:.3f} | {1e3 * margin:.1f} | {fell} | {left} |", flush=True)


if __name__ == "__main__":
    main()
