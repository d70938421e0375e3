#!/usr/bin/env python
"""Delay margin and gain margin of the delay-scheduled inner ZMP loop (issue 12; docs/realism.md).

Scenario as scripts/inner_loop_margins.py: Talos standing, robust controller, a 0.1 s rectangle of
``--force`` N at the CoM at 0.3 s along ``--axis``, 1.8 s run, oracle sensing with ``delay_ms``
of latency. The loop is the one scheduled for ``design`` ms (controller option
``design_delay_ms``); the sensing delay is design + extra:

* delay margin: the largest ``extra`` [ms] that keeps the loop damped (late ZMP RMS < 1 mm, the ZMP
  inside, no fall) for the loop designed for ``design``;
* gain margin: the scheduled k_z and k_zmp times ``scale`` (``schedule_gain_scale``) at the
  design delay; scale_crit = the smallest scale that oscillates or leaves the polygon.

Usage: python scripts/inner_loop_delay_margins.py --design 1,3,10 --extra 0,1,2,3,5 --scale 1 --axis x,y
       python scripts/inner_loop_delay_margins.py --design 3 --extra 0,1,2 --axis x --options '{"force_lead_x_s2": 3e-5}'
       python scripts/inner_loop_delay_margins.py --design 3 --extra 0 --scale 1,1.5,2,3,4 --axis x,y
       python scripts/inner_loop_delay_margins.py --design 3 --extra 0,1,2 --engine mujoco --options '{"push_schedule": false}'
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def _run(args: tuple) -> tuple:
    design, extra, scale, axis, force, engine, options = args
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    f = [force, 0.0, 0.0] if axis == "x" else [0.0, force, 0.0]
    sc = validate_scenario({
        "robot": "talos", "controller": "robust", "duration_s": 1.8, "engine": engine,
        "pushes": [{"start_s": 0.3, "duration_s": 0.1, "force_n": f, "profile": "rectangle"}],
        "sensing": {"delay_ms": design + extra},
        "controller_options": {"design_delay_ms": design, "schedule_gain_scale": scale, **options}})
    r = run_scenario(sc)
    s, ts = r.summary, r.timeseries
    i = 0 if axis == "x" else 1
    late = ts["zmp_contacts_m"][-500:, i]
    late_rms = float(np.sqrt(np.nanmean((late - np.nanmean(late)) ** 2))) if len(late) else float("nan")
    return (design, extra, scale, axis, s["zmp"][axis]["commanded_vs_measured_rms_pushes_m"], late_rms,
            s["zmp_left_support"], s["fell"], s["zmp"][axis]["peak_error_m"] / s["zmp"][axis]["sigma_m"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default="1,3,10", help="delays the loop is scheduled for [ms]")
    ap.add_argument("--extra", default="0,1,2,3,5", help="extra sensing delay beyond the design [ms]")
    ap.add_argument("--scale", default="1", help="factors on the scheduled k_z and k_zmp")
    ap.add_argument("--axis", default="x,y")
    ap.add_argument("--force", type=float, default=100.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--engine", default="pybullet", help="pybullet | mujoco")
    ap.add_argument("--options", default="{}", help="further controller_options as JSON, e.g. "
                                                    "'{\"force_lead_x_s2\": 3e-5}' (docs/realism.md)")
    a = ap.parse_args()
    options = json.loads(a.options)
    tasks = [(int(d), int(e), float(s), ax, a.force, a.engine, options) for ax in a.axis.split(",") for d in a.design.split(",")
             for s in a.scale.split(",") for e in a.extra.split(",")]
    print("| axis | design delay [ms] | actual delay [ms] | gain scale | cmd-vs-meas RMS during push [mm] | "
          "late ZMP RMS [mm] | ZMP left support | fell | peak error / sigma |")
    print("|---|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(a.jobs) as pool:
        for d, e, s, ax, rms, late, left, fell, peak in pool.map(_run, tasks):
            rms_txt = "-" if rms is None else f"{1e3 * rms:.2f}"
            print(f"| {ax} | {d} | {d + e} | {s:g} | {rms_txt} | {1e3 * late:.3f} | {left} | {fell} | {peak:.3f} |",
                  flush=True)


if __name__ == "__main__":
    main()
