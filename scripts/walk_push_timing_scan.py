"""The undelayed walk's peak against the push timing (docs/contact.md, "The walk's peak against the
push timing"): ``walk_8_steps_lateral_push`` (the 0.7 gamma_y half-sine, oracle sensing, default
physics: PyBullet with friction anchors, MuJoCo's defaults) with its push start moved over a grid,
one row per (engine, push start): the raw peak y / sigma_y and its time, the 11 ms running median's
peak (:func:`wholebody.analysis.zmp_jumps.running_median`), the peak x / sigma_x, the minimum
support margin, fell, and whether the raw peak sample lies within ``NEAR_SAMPLES`` of a one-sample
CoP jump > 10 mm (:func:`wholebody.analysis.zmp_jumps.planar_jumps`; the largest such jump given).

    nice -n 10 python scripts/walk_push_timing_scan.py --from-s 3.55 --to-s 3.90 --step-ms 10
    nice -n 10 python scripts/walk_push_timing_scan.py --engines pybullet --no-walk-unloading
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from engine_gaps.library import WALKS  # noqa: E402
from engine_gaps.push_timing import moved_push_run  # noqa: E402
from wholebody.analysis.zmp_jumps import JUMP_M, planar_jumps, running_median  # noqa: E402

NEAR_SAMPLES = 2
"""A raw peak within this many samples of a one-sample CoP jump is counted as made of the jump."""


def scan_row(engine: str, push_start_s: float, controller_options: dict | None) -> dict:
    """One walk run with the push at ``push_start_s``: the row's figures (see the module docstring)."""
    result, start_s = moved_push_run(WALKS["0 ms"], engine, push_start_s, controller_options=controller_options)
    ts, s = result.timeseries, result.summary
    t = ts["time_s"]
    zmp = ts["zmp_contacts_m"][:, :2]
    err = zmp - ts["zmp_ref_m"][:, :2]
    sig_x, sig_y = s["zmp"]["x"]["sigma_m"], s["zmp"]["y"]["sigma_m"]
    finite = np.isfinite(err[:, 1])
    kp = int(np.nanargmax(np.abs(err[:, 1])))
    jumps = planar_jumps(np.where(np.isfinite(zmp), zmp, 0.0)[finite.argmax():])
    jumps = jumps + int(finite.argmax())
    near = jumps[np.abs(jumps - kp) <= NEAR_SAMPLES]
    jump_mm = max((1e3 * float(np.max(np.abs(zmp[k] - zmp[k - 1]))) for k in near), default=0.0)
    med = running_median(np.where(finite, err[:, 1], 0.0))
    return {"engine": engine, "push_start_s": start_s, "fell": bool(s["fell"]),
            "peak_y_sigma": float(np.abs(err[kp, 1])) / sig_y, "peak_y_time_s": float(t[kp]),
            "median_peak_y_sigma": float(np.max(np.abs(med))) / sig_y,
            "peak_x_sigma": float(np.nanmax(np.abs(err[:, 0]))) / sig_x,
            "min_margin_mm": 1e3 * float(np.nanmin(ts["support_margin_m"])),
            "near_jump": bool(near.size), "jump_mm": jump_mm}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--from-s", type=float, default=3.55, help="first push start [s]")
    ap.add_argument("--to-s", type=float, default=3.90, help="last push start [s] (included)")
    ap.add_argument("--step-ms", type=float, default=10.0, help="push start step [ms]")
    ap.add_argument("--no-walk-unloading", action="store_true",
                    help="controller_options: {walk_unloading: false} (the default before b5546c8)")
    args = ap.parse_args()
    if args.step_ms <= 0.0 or args.to_s < args.from_s:
        raise SystemExit("walk_push_timing_scan: --step-ms must be > 0 and --to-s >= --from-s")
    n = int(round(1e3 * (args.to_s - args.from_s) / args.step_ms)) + 1
    starts = [round(args.from_s + 1e-3 * args.step_ms * i, 4) for i in range(n)]
    options = {"walk_unloading": False} if args.no_walk_unloading else None
    print(f"walk_8_steps_lateral_push, oracle sensing, default physics, controller_options {options or 'as written'}; "
          f"jump: one-sample CoP change > {1e3 * JUMP_M:.0f} mm within {NEAR_SAMPLES} samples of the raw peak")
    print("| engine | push start [s] | fell | raw peak y / sigma_y (at [s]) | 11 ms median peak y / sigma_y | "
          "peak x / sigma_x | min margin [mm] | raw peak at a CoP jump (jump [mm]) |")
    print("|---|---|---|---|---|---|---|---|")
    for engine in [e.strip() for e in args.engines.split(",")]:
        for start in starts:
            r = scan_row(engine, start, options)
            at_jump = f"yes ({r['jump_mm']:.1f})" if r["near_jump"] else "no"
            print(f"| {engine} | {r['push_start_s']:.3f} | {'yes' if r['fell'] else 'no'} | "
                  f"{r['peak_y_sigma']:.3f} ({r['peak_y_time_s']:.3f}) | {r['median_peak_y_sigma']:.3f} | "
                  f"{r['peak_x_sigma']:.3f} | {r['min_margin_mm']:.1f} | {at_jump} |", flush=True)


if __name__ == "__main__":
    main()
