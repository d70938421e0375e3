"""Where the commanded-vs-measured ZMP RMS of a push comes from, per engine: the push onset or the
rest of the push.

The summary's ``commanded_vs_measured_rms_pushes_m`` is the RMS of measured minus commanded ZMP
over the samples a push acts. This script splits it into the first ``--onset-ms`` of each push
(the measured ZMP's jump at the onset, before the command follows) and the rest (the tracking lag
while the command ramps), and prints the measured-minus-commanded error at the first push
sample, on each engine and on MuJoCo with the settings variants of docs/engines.md.

    python scripts/cmd_vs_measured_split.py                       # the standing rectangles, to 0.5 s after the push
    python scripts/cmd_vs_measured_split.py --only stand_push_y_rectangle --no-variants
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np

LIBRARY = Path(__file__).resolve().parent / "scenarios"
DEFAULT = ("stand_push_x_rectangle", "stand_push_y_rectangle", "stand_push_y_torso")
MUJOCO_VARIANTS = {
    "solref 0.003, solimp 0.95-0.99": {"contact_solref": (0.003, 1.0), "contact_solimp": (0.95, 0.99, 0.001, 0.5, 2.0)},
    "kv 500": {"servo_damping_nms": 500.0},
}


def split(timeseries: dict, axis: int, onset_samples: int) -> dict:
    """RMS of measured - commanded ZMP over the pushed samples, over the first ``onset_samples`` of
    each push and over the rest (m); the error at each push's first sample (m, the first push's)."""
    pushed = np.any(timeseries["push_force_n"] != 0.0, axis=1)
    d = timeseries["zmp_contacts_m"][:, axis] - timeseries["zmp_cmd_m"][:, axis]
    starts = np.flatnonzero(pushed & ~np.concatenate(([False], pushed[:-1])))
    onset = np.zeros_like(pushed)
    for s in starts:
        onset[s:s + onset_samples] = True
    onset &= pushed
    rest = pushed & ~onset
    def rms(mask):
        return float(np.sqrt(np.mean(d[mask] ** 2))) if mask.any() else float("nan")
    return {"rms_m": rms(pushed), "onset_rms_m": rms(onset), "rest_rms_m": rms(rest),
            "onset_share": float(np.sum(d[onset] ** 2) / np.sum(d[pushed] ** 2)),
            "rest_mean_m": float(np.mean(d[rest])), "first_m": float(d[starts[0]])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", help="comma-separated scenario names (file stems)")
    ap.add_argument("--after-s", type=float, default=0.5,
                    help="run until this long after the last push ends (pushes and gait kept as written)")
    ap.add_argument("--onset-ms", type=int, default=10)
    ap.add_argument("--no-variants", action="store_true")
    ap.add_argument("--axes", default="push", help="'push' (the first push's axis) or any of x, y, e.g. 'xy'")
    args = ap.parse_args()
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine
    from wholebody.sim.engines import default_settings

    names = [w.strip() for w in args.only.split(",")] if args.only else list(DEFAULT)
    variants = [("pybullet", "default", None), ("mujoco", "default", None)]
    if not args.no_variants:
        variants += [("mujoco", name, ov) for name, ov in MUJOCO_VARIANTS.items()]
    print(f"| scenario | axis | engine | settings | cmd-vs-meas RMS [mm] | first {args.onset_ms} ms: RMS [mm] (share of the "
          "squares) | rest: RMS [mm] | rest: mean [mm] | error at the first push sample [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in names:
        sc = load_scenario(LIBRARY / f"{name}.yaml")
        data = scenario_to_dict(sc)
        end = max(p["start_s"] + p.get("duration_s", 0.0) for p in data.get("pushes", []))
        data["duration_s"] = min(data["duration_s"], end + args.after_s)
        sc = validate_scenario(data)
        push = sc.pushes[0]
        if args.axes != "push":
            axes = ["xy".index(a) for a in args.axes]
        elif push.force_n is not None:
            axes = [int(np.argmax(np.abs(np.array(push.force_n)[:2])))]
        else:
            axes = ["xy".index(push.axis)]
        for engine, vname, ov in variants:
            settings = replace(default_settings(engine, 0.001), **ov) if ov else None
            ts = run_scenario(with_engine(sc, engine), sim_settings=settings).timeseries
            for axis in axes:
                r = split(ts, axis, args.onset_ms)
                print(f"| {name} | {'xy'[axis]} | {engine} | {vname} | {1e3 * r['rms_m']:.3f} | "
                      f"{1e3 * r['onset_rms_m']:.3f} ({r['onset_share']:.2f}) | {1e3 * r['rest_rms_m']:.3f} | "
                      f"{1e3 * r['rest_mean_m']:.3f} | {1e3 * r['first_m']:.2f} |", flush=True)


if __name__ == "__main__":
    main()
