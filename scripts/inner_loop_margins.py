#!/usr/bin/env python
"""Measured stability margin of the inner ZMP loop: sweep the ZMP damping gain k_z (and the
force-observer cut-off) on the full body and report where the loop stops being damped.

Scenario: Talos standing, robust controller, a 0.1 s rectangle of ``--force`` N at the CoM in +x
at 0.3 s, 1.8 s run. Per setting: RMS of measured minus commanded ZMP while the push acts, the
RMS of the ZMP about its mean over the last 0.5 s (a sustained oscillation shows here), whether
the ZMP left the support polygon, and fell. The gain margin is k_z,crit / k_z,default with
k_z,crit the smallest swept value that oscillates or leaves the polygon.

Usage: python scripts/inner_loop_margins.py --kz 0,0.5,1,2,3,4,5,5.5,6,7 --cutoffs 20,40,80,160 --jobs 2
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def _run(args: tuple) -> tuple:
    kz, fc, force, ka = args
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import Scenario

    sc = Scenario.model_validate({"robot": "talos", "controller": "robust", "duration_s": 1.8, "gait": {"type": "stand"},
                                  "pushes": [{"start_s": 0.3, "duration_s": 0.1, "force_n": [force, 0.0, 0.0],
                                              "profile": "rectangle"}]})
    r = run_scenario(sc, controller_options={"k_z_per_s": kz, "observer_cutoff_hz": fc, "k_zmp": ka})
    s, ts = r.summary, r.timeseries
    z = ts["zmp_contacts_m"][:, 0]
    late = z[-500:]
    late_rms = float(np.sqrt(np.nanmean((late - np.nanmean(late)) ** 2))) if len(late) else float("nan")
    return kz, fc, ka, s["zmp"]["x"]["commanded_vs_measured_rms_pushes_m"], late_rms, s["zmp_left_support"], s["fell"], \
        s["zmp"]["x"]["peak_error_m"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kz", default="0,0.5,1,2,3,4,5,5.5,6,7")
    ap.add_argument("--cutoffs", default="40", help="observer cut-offs [Hz] for the k_z sweep")
    ap.add_argument("--ka", default="32", help="ZMP servo gains k_zmp (dimensionless) for the sweep")
    ap.add_argument("--force", type=float, default=100.0)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    tasks = [(float(k), float(fc), a.force, float(ka)) for ka in a.ka.split(",") for fc in a.cutoffs.split(",")
             for k in a.kz.split(",")]
    print("| k_zmp | k_z [1/s] | observer cut-off [Hz] | cmd-vs-meas RMS during push [mm] | late ZMP RMS [mm] | "
          "ZMP left support | fell | peak error x [mm] |")
    print("|---|---|---|---|---|---|---|---|")
    with ProcessPoolExecutor(a.jobs) as pool:
        for kz, fc, ka, rms, late, left, fell, peak in pool.map(_run, tasks):
            rms_txt = "-" if rms is None else f"{1e3 * rms:.2f}"
            print(f"| {ka:g} | {kz:g} | {fc:g} | {rms_txt} | {1e3 * late:.3f} | {left} | {fell} | {1e3 * peak:.1f} |", flush=True)


if __name__ == "__main__":
    main()
