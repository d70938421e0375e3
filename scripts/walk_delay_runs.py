#!/usr/bin/env python
"""The 8-step walk with the lateral push under sensing delay, one row per variant (issue 12;
docs/realism.md "Walking under realistic sensing").

Runs ``scripts/scenarios/realism/{oracle,nominal}_3ms_walk_8_steps_lateral_push.yaml`` (or any
walk scenario given with ``--scenario``) with each ``--options`` variant (``key=value`` pairs
joined by ``;``, added to the scenario's ``controller_options``; ``default`` = none) and prints per
run: peak |measured ZMP - mu| / sigma per axis over the run and before the push (t < 3.7 s), the
ZMP error content above ~50 Hz (measured minus commanded ZMP minus its 9 ms moving average, RMS)
in single and in double support (both feet above 40 N, 1.0-3.6 s), the normal force at each
touch-down (max over its first 3 ms) and the largest |z - mu| in the 15 ms after it.

Usage:
  python scripts/walk_delay_runs.py --profile oracle,nominal --engine pybullet,mujoco
  python scripts/walk_delay_runs.py --options 'default|walk_plan_lead_s=0;walk_double_support_gain_scale=1' --seeds 0,1,2
  python scripts/walk_delay_runs.py --sim 'friction_anchor=true'
  python scripts/walk_delay_runs.py --profile oracle,nominal --engine pybullet,mujoco --push-shifts-ms=-20,-10,10,20
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = {p: ROOT / f"scripts/scenarios/realism/{p}_3ms_walk_8_steps_lateral_push.yaml" for p in ("oracle", "nominal")}


def _value(text: str):
    return yaml.safe_load(text)


def _pairs(text: str) -> dict:
    if text in ("", "default"):
        return {}
    return {k.strip(): _value(v) for k, v in (item.split("=", 1) for item in text.split(";") if item.strip())}


def run(path: Path, engine: str, options: dict, seed: int | None, sim: dict, push_shift_s: float = 0.0) -> dict:
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    data = yaml.safe_load(path.read_text())
    data["engine"] = engine
    if options:
        data["controller_options"] = {**(data.get("controller_options") or {}), **options}
    if seed is not None:
        data["seed"] = seed
    if sim:
        data["sim"] = {**(data.get("sim") or {}), **sim}
    if push_shift_s:
        data["pushes"] = [{**p, "start_s": round(p["start_s"] + push_shift_s, 6)} for p in data.get("pushes", [])]
    r = run_scenario(validate_scenario(data))
    ts, s = r.timeseries, r.summary
    t = ts["time_s"]
    sigma = np.array([s["zmp"]["x"]["sigma_m"], s["zmp"]["y"]["sigma_m"]])
    err = np.abs(ts["zmp_contacts_m"] - ts["zmp_ref_m"])
    push_start = min((p["start_s"] for p in data.get("pushes", [])), default=np.inf)
    e_u = np.nan_to_num(ts["zmp_contacts_m"] - ts["zmp_cmd_m"])
    smooth = np.apply_along_axis(lambda a: np.convolve(a, np.ones(9) / 9, mode="same"), 0, e_u)
    fast = e_u - smooth
    fl, fr = ts["force_left_n"][:, 2], ts["force_right_n"][:, 2]
    double = (fl > 40.0) & (fr > 40.0)
    window = (t > 1.0) & (t < min(3.6, push_start))
    touchdowns = []
    for f in (fl, fr):
        on = f > 5.0
        for i in np.flatnonzero(np.diff(on.astype(int)) == 1) + 1:
            if 1.0 < t[i] < t[-1] - 0.5:
                touchdowns.append((float(t[i]), float(f[i:i + 3].max()), float(np.max(err[i:i + 15, 1]))))
    touchdowns.sort()
    return {
        "peak": np.nanmax(err, axis=0) / sigma,
        "peak_y_time_s": float(t[int(np.nanargmax(err[:, 1]))]),
        "peak_before_push": np.nanmax(err[t < push_start], axis=0) / sigma,
        "fast_ss_mm": 1e3 * np.sqrt(np.mean(fast[window & ~double] ** 2, axis=0)),
        "fast_ds_mm": 1e3 * np.sqrt(np.mean(fast[window & double] ** 2, axis=0)),
        "cmd_rms_mm": 1e3 * np.array([s["zmp"][a]["commanded_vs_measured_rms_m"] for a in "xy"]),
        "min_margin_mm": 1e3 * s["min_support_margin_m"], "fell": s["fell"], "touchdowns": touchdowns,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="oracle", help="oracle,nominal (the realism walk scenarios)")
    ap.add_argument("--scenario", default=None, help="a walk scenario file instead of --profile")
    ap.add_argument("--engine", default="pybullet", help="pybullet,mujoco")
    ap.add_argument("--options", default="default", help="variants separated by |, each key=value;key=value")
    ap.add_argument("--seeds", default="", help="seeds (default: the scenario's)")
    ap.add_argument("--sim", default="", help="sim keys, key=value;... (PyBullet)")
    ap.add_argument("--push-shifts-ms", default="0", help="shifts of the pushes' start [ms], e.g. -20,-10,10,20")
    ap.add_argument("--touchdowns", action="store_true", help="print the touch-downs of each run")
    args = ap.parse_args()
    paths = [Path(args.scenario)] if args.scenario else [SCENARIOS[p] for p in args.profile.split(",")]
    seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else [None]
    sim = _pairs(args.sim)
    shifts = [float(v) for v in args.push_shifts_ms.split(",")]
    print("| scenario | engine | seed | push shift [ms] | options | peak / sigma x | peak / sigma y | t of peak y [s] "
          "| before the push x / y "
          "| >50 Hz ZMP error SS x / y [mm] | DS x / y [mm] | cmd-vs-meas RMS x / y [mm] | min margin [mm] | fell |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in paths:
        for engine in args.engine.split(","):
            for seed, shift, variant in ((s, h, v) for s in seeds for h in shifts for v in args.options.split("|")):
                r = run(path, engine, _pairs(variant), seed, sim, 1e-3 * shift)
                name = path.stem.replace("_walk_8_steps_lateral_push", "")
                print(f"| {name} | {engine} | {'-' if seed is None else seed} | {shift:+.0f} | {variant} | "
                      f"{r['peak'][0]:.3f} | {r['peak'][1]:.4f} | {r['peak_y_time_s']:.3f} | "
                      f"{r['peak_before_push'][0]:.3f} / {r['peak_before_push'][1]:.3f} | "
                      f"{r['fast_ss_mm'][0]:.2f} / {r['fast_ss_mm'][1]:.2f} | {r['fast_ds_mm'][0]:.2f} / "
                      f"{r['fast_ds_mm'][1]:.2f} | {r['cmd_rms_mm'][0]:.2f} / {r['cmd_rms_mm'][1]:.2f} | "
                      f"{r['min_margin_mm']:.1f} | {'yes' if r['fell'] else 'no'} |", flush=True)
                if args.touchdowns:
                    print("    touch-downs (t, N, max |z - mu| y in 15 ms [mm]): " + ", ".join(
                        f"{a:.3f} {f:.0f} {1e3 * e:.0f}" for a, f, e in r["touchdowns"]), flush=True)


if __name__ == "__main__":
    main()
