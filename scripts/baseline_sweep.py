#!/usr/bin/env python
"""Rigid-posture baseline of Talos: the largest 0.1 s rectangular push that is survived, and
the largest that keeps the measured ZMP strictly inside the support polygon, per direction
(+x, -x, +y, -y) and application point (whole-body CoM, torso_2_link).

Each figure is a bisection on the force magnitude with real runs of the scenario runner
(`robot: talos, controller: rigid`, push at 0.5 s); "strictly inside" means the summary's
``zmp_left_support`` is false (margin never below 0.1 mm at 1 ms sampling); "survived" means
no fall (trunk tilt > 30 deg or base collapse, :mod:`wholebody.sim.fall`) in an 8 s run
(:data:`SURVIVAL_DURATION_S`). The bracket
[lo, hi] printed is: lo passes, hi fails.

    /work/venv/bin/python scripts/baseline_sweep.py [--resolution 1.0] [--workers 2] [--json out.json]
    /work/venv/bin/python scripts/baseline_sweep.py --standing   # standing drift, static ZMP, ZMP methods
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor

DIRECTIONS = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}
POINTS = {"CoM": None, "torso": "torso_2_link"}


SURVIVAL_DURATION_S = 8.0
"""A tipping rigid Talos can linger near its tipping point for seconds before it falls (a 402 N
CoM push in x fell only at 3.1 s): survival runs last 8 s without a fall."""

RECOVERED_TILT_RAD = 0.05
"""Reported, not a criterion: at the end, trunk tilt below this and both feet in contact (after
lateral pushes Talos keeps rocking from foot to foot for seconds, so this often fails although
the robot is in no danger of falling)."""


def run_once(direction: str, link: str | None, force_n: float, duration_s: float) -> dict:
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    ux, uy = DIRECTIONS[direction]
    push = {"start_s": 0.5, "duration_s": 0.1, "profile": "rectangle", "force_n": [ux * force_n, uy * force_n, 0.0]}
    if link:
        push["link"] = link
    s = validate_scenario({"robot": "talos", "controller": "rigid", "duration_s": duration_s, "pushes": [push]})
    r = run_scenario(s)
    ts = r.timeseries
    summary = dict(r.summary)
    summary["recovered"] = bool(not r.fell and ts["trunk_tilt_rad"][-1] < RECOVERED_TILT_RAD
                                and ts["contact_left"][-1] and ts["contact_right"][-1])
    summary["final_trunk_tilt_rad"] = float(ts["trunk_tilt_rad"][-1])
    return summary


def bisect(direction: str, point: str, criterion: str, lo: float, hi: float, resolution: float) -> dict:
    """Largest force passing ``criterion`` ("survived" or "zmp_inside") in [lo, hi]."""
    link = POINTS[point]
    duration = SURVIVAL_DURATION_S if criterion == "survived" else 1.5

    def passes(f: float) -> tuple[bool, dict]:
        s = run_once(direction, link, f, duration)
        ok = (not s["fell"]) if criterion == "survived" else (not s["zmp_left_support"] and not s["fell"])
        return ok, s

    ok_hi, _ = passes(hi)
    if ok_hi:
        return {"direction": direction, "point": point, "criterion": criterion, "lo": hi, "hi": None, "runs": 1}
    runs = 1
    last_ok = None
    while hi - lo > resolution:
        mid = 0.5 * (lo + hi)
        ok, s = passes(mid)
        runs += 1
        if ok:
            lo, last_ok = mid, s
        else:
            hi = mid
    out = {"direction": direction, "point": point, "criterion": criterion, "lo": lo, "hi": hi, "runs": runs}
    if last_ok is not None:
        out["min_margin_m_at_lo"] = last_ok["min_support_margin_m"]
        out["lipm_equivalent_scale"] = last_ok["pushes"][0]["lipm_equivalent_scale"]
        out["max_trunk_tilt_rad_at_lo"] = last_ok["max_trunk_tilt_rad"]
        out["foot_lifted_at_lo"] = last_ok["foot_lifted"]
        out["final_trunk_tilt_rad_at_lo"] = last_ok["final_trunk_tilt_rad"]
        out["recovered_at_lo"] = last_ok["recovered"]
    return out


def standing_report() -> None:
    """Standing 10 s: base drift, ZMP vs CoM projection, contact vs F/T ZMP; then the two ZMP
    methods during 0.1 s rectangles at the CoM (RMS over the push + 0.5 s)."""
    import numpy as np

    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    r = run_scenario(validate_scenario({"robot": "talos", "controller": "rigid", "duration_s": 10.0}))
    ts = r.timeseries
    q = ts["q_pin"]
    late = ts["time_s"] > 5.0
    d = np.hypot(*(ts["zmp_contacts_m"] - ts["zmp_ft_m"]).T)
    print(f"standing 10 s: base drift {np.linalg.norm(q[-1, :3] - q[0, :3]) * 1e3:.4f} mm; "
          f"|ZMP - CoM projection| max (t > 5 s) {np.abs(ts['zmp_contacts_m'][late] - ts['com_meas_m'][late, :2]).max() * 1e3:.4f} mm; "
          f"contacts vs F/T ZMP max {d.max() * 1e3:.4f} mm, RMS {np.sqrt(np.mean(d ** 2)) * 1e3:.4f} mm")
    for force in ([60.0, 0, 0], [250.0, 0, 0], [0, 100.0, 0], [0, 400.0, 0]):
        s = validate_scenario({"robot": "talos", "controller": "rigid", "duration_s": 2.0,
                               "pushes": [{"start_s": 0.5, "duration_s": 0.1, "force_n": force}]})
        sm = run_scenario(s).summary
        print(f"push {force} N at the CoM: contacts vs F/T ZMP RMS during push {sm['zmp_methods_rms_diff_pushes_m'] * 1e3:.3f} mm, "
              f"max {sm['zmp_methods_max_diff_m'] * 1e3:.3f} mm; fell={sm['fell']}, min margin "
              f"{sm['min_support_margin_m'] * 1e3:.2f} mm, foot lifted={sm['foot_lifted']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=float, default=1.0, help="bisection resolution [N]")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--directions", default="+x,-x,+y,-y")
    ap.add_argument("--points", default="CoM,torso")
    ap.add_argument("--criteria", default="survived,zmp_inside")
    ap.add_argument("--json", help="write the results to this file")
    ap.add_argument("--standing", action="store_true", help="only the standing / ZMP-method figures")
    args = ap.parse_args()
    if args.standing:
        standing_report()
        return
    jobs = []
    for d in args.directions.split(","):
        for p in args.points.split(","):
            if "survived" in args.criteria:
                jobs.append((d, p, "survived", 0.0, 1000.0, args.resolution))
            if "zmp_inside" in args.criteria:
                jobs.append((d, p, "zmp_inside", 0.0, 600.0, args.resolution / 2))
    t0 = time.time()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(bisect, *zip(*jobs)))
    print(f"{len(results)} bisections, {sum(r['runs'] for r in results)} runs, {time.time() - t0:.0f} s wall")
    print("| direction | point | criterion | largest passing [N] | smallest failing [N] | z_point/z_CoM |")
    print("|---|---|---|---|---|---|")
    for r in results:
        hi = "none <= bracket" if r["hi"] is None else f"{r['hi']:.1f}"
        scale = r.get("lipm_equivalent_scale")
        print(f"| {r['direction']} | {r['point']} | {r['criterion']} | {r['lo']:.1f} | {hi} | "
              f"{'' if scale is None else f'{scale:.3f}'} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
