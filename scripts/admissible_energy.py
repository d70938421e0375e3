#!/usr/bin/env python
"""Largest push energy that keeps the ZMP strictly inside the support polygon, per controller,
axis and shape, in units of gamma_certified of the robust controller on that axis (issue 4).

For each (controller, axis, shape) a bisection on E (the scenario's ``energy_gamma``) finds the
largest E whose standing run keeps ``zmp_left_support`` false (the measured ZMP never reaches the
edge of the support polygon) and does not fall, over the push and ``--settle`` seconds after it
(a robot whose ZMP is still inside when a short run ends may fall a second later).
``--sim`` overrides PyBullet SimSettings fields (JSON). ``--criterion survived`` bisects on "no fall" and no chatter (``contact.chatter_fraction`` < 0.001;
the survival limits of docs/closed_loop.md). ``--friction`` sets the scenario's ``ground.friction``. Shapes: ``worst_case`` (eq. (16) for the robust K), ``rectangle``
and ``half_sine`` of ``--duration`` seconds (0.1 s), pushes at the CoM in +x / +y (axes ``x``, ``y``)
or -x / -y (axes ``-x``, ``-y``: ``direction_deg`` 180 / 270, energy in units of gamma_x / gamma_y).
Next to each full-body value: the LIPM-only value of the same controller and shape (E at which
the linear model (7) reaches |z| = sigma), and the controller's own gamma_certified / gamma_robust.

Usage:
  python scripts/admissible_energy.py --controllers robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid \
      --axes x,y --shapes worst_case,rectangle,half_sine --iterations 6 --jobs 2 --md out.md
"""

from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor

BRACKETS = {"worst_case": (0.5, 2.0), "rectangle": (0.25, 4.0), "half_sine": (0.25, 4.0)}
START_S = 0.3


def _run_case(args: tuple) -> tuple:
    """One run -> (key, E, passed, fell, peak/sigma); ``passed`` per ``criterion`` (see main)."""
    controller, axis, shape, E, duration, options, settle_s, criterion, friction, sim = args
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import Scenario

    push = {"start_s": START_S, "energy_gamma": float(E), "profile": shape}
    if axis.startswith("-"):
        push["direction_deg"] = {"-x": 180.0, "-y": 270.0}[axis]
    else:
        push["axis"] = axis
    if shape != "worst_case":
        push["duration_s"] = duration
        run_s = START_S + duration + settle_s
    else:
        run_s = START_S + 3.2 + settle_s  # the worst case lasts ~3.1 s (its end is the predicted peak)
    sc = Scenario.model_validate({"robot": "talos", "controller": controller, "duration_s": run_s,
                                  "gait": {"type": "stand"}, "pushes": [push], "ground": {"friction": friction}})
    sim_settings = None
    if sim:
        from dataclasses import replace

        from wholebody.sim.backend import SimSettings

        sim_settings = replace(SimSettings(), **sim)
    s = run_scenario(sc, controller_options=options or None, sim_settings=sim_settings).summary
    z = s["zmp"][axis.lstrip("-")]
    # a run that falls later counts as leaving: the ZMP of a falling robot leaves the polygon
    # and a survival counts only where the run is free of chatter (issue 10: after a capture step the
    # weight used to hop between the feet every millisecond, every contact number meaningless)
    chatter_free = s["contact"]["chatter_fraction"] < 1e-3
    passed = (not s["fell"] and chatter_free) if criterion == "survived" else not (s["zmp_left_support"] or s["fell"])
    return (controller, axis, shape), float(E), passed, bool(s["fell"]), z["peak_error_m"] / z["sigma_m"]


def lipm_admissible(controller: str, axis: str, shape: str, duration: float) -> float:
    """E (units of gamma_robust) at which the linear LIPM (7) with this controller reaches sigma."""
    import numpy as np

    from wholebody.body.model import load_robot_model
    from wholebody.control.lipm_prediction import lipm_peak_errors
    from wholebody.control.robust import design_gains
    from wholebody.disturbances import HalfSineProfile, RectangleProfile, sample_profile
    from wholebody.lipm import discretize
    from wholebody.synthesis import worst_case_disturbance

    if controller == "rigid":
        return float("nan")
    axis = axis.lstrip("-")  # the LIPM is linear: -x admits what +x does
    params = load_robot_model("talos").robot_params()
    lipm = discretize(params)
    gamma = design_gains("robust", params).gamma_certified[axis]
    law = design_gains(controller, params).law
    i = "xy".index(axis)
    if shape == "worst_case":
        w = worst_case_disturbance(design_gains("robust", params).law.gain(axis), lipm, gamma)
    else:
        cls = RectangleProfile if shape == "rectangle" else HalfSineProfile
        w = sample_profile(cls(0.0, duration, (1.0, 0.0, 0.0)), params.dt_s, int(math.ceil(duration / params.dt_s)) + 2)[:, 0]
        w = w * gamma / np.linalg.norm(w)  # the same sampling as the scenario runner
    f = np.zeros((len(w), 3))
    f[:, i] = w
    peak = lipm_peak_errors(law, lipm, f)[axis]
    return params.sigma(axis) / peak


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controllers", default="robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid")
    ap.add_argument("--axes", default="x,y")
    ap.add_argument("--shapes", default="worst_case,rectangle,half_sine")
    ap.add_argument("--duration", type=float, default=0.1, help="rectangle / half-sine duration [s]")
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--bracket", help="lo,hi initial bracket of E for every shape (default per shape)")
    ap.add_argument("--options", default="{}", help="controller options as JSON (inner-loop gains), not for rigid")
    ap.add_argument("--settle", type=float, default=4.0,
                    help="seconds simulated after the push ends (a later fall counts as leaving)")
    ap.add_argument("--criterion", choices=("inside", "survived"), default="inside",
                    help="inside: ZMP strictly inside and no fall; survived: no fall")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--friction", type=float, default=1.0, help="ground friction (scenario ground.friction)")
    ap.add_argument("--sim", default="{}", help="PyBullet SimSettings overrides as JSON, e.g. '{\"friction_anchor\": true}'")
    ap.add_argument("--md", help="write the Markdown table here")
    ap.add_argument("--json", help="write the raw results here")
    a = ap.parse_args()
    keys = [(c, ax, sh) for c in a.controllers.split(",") for ax in a.axes.split(",") for sh in a.shapes.split(",")]
    brackets = dict(BRACKETS)
    if a.bracket:
        b = tuple(float(v) for v in a.bracket.split(","))
        brackets = {name: b for name in BRACKETS}
    lo = {k: brackets[k[2]][0] for k in keys}
    hi = {k: brackets[k[2]][1] for k in keys}
    log: list = []
    t0 = time.time()
    with ProcessPoolExecutor(a.jobs) as pool:
        # check the bracket ends first, then bisect (geometric midpoints)
        opts = json.loads(a.options)
        sim = json.loads(a.sim)
        tasks = [(k[0], k[1], k[2], E, a.duration, opts if k[0] != "rigid" else {}, a.settle, a.criterion,
                  a.friction, sim) for k in keys for E in (lo[k], hi[k])]
        ends = {}
        for key, E, inside, fell, peak in pool.map(_run_case, tasks):
            log.append((key, E, inside, fell, peak))
            print("run", *key, f"E={E:.4f}", "pass" if inside else "fail", "fell" if fell else "",
                  f"peak/sigma={peak:.3f}", flush=True)
            ends[(key, E)] = inside
        open_keys = []
        for k in keys:
            if not ends[(k, lo[k])]:
                hi[k], lo[k] = lo[k], 0.0       # even the smallest leaves: upper bound only
            elif ends[(k, hi[k])]:
                lo[k] = hi[k]                    # even the largest stays inside: lower bound only
                hi[k] = math.inf
            else:
                open_keys.append(k)
        for it in range(a.iterations):
            tasks = [(k[0], k[1], k[2], math.sqrt(lo[k] * hi[k]), a.duration, opts if k[0] != "rigid" else {},
                      a.settle, a.criterion, a.friction, sim) for k in open_keys]
            for key, E, inside, fell, peak in pool.map(_run_case, tasks):
                log.append((key, E, inside, fell, peak))
                print("run", *key, f"E={E:.4f}", "pass" if inside else "fail", "fell" if fell else "",
                      f"peak/sigma={peak:.3f}", flush=True)
                if inside:
                    lo[key] = E
                else:
                    hi[key] = E
            print(f"iteration {it + 1}/{a.iterations} done ({time.time() - t0:.0f} s)", flush=True)
    from wholebody.body.model import load_robot_model
    from wholebody.control.robust import design_gains

    params = load_robot_model("talos").robot_params()
    rows = []
    for k in keys:
        c, ax, sh = k
        g_rob = design_gains("robust", params).gamma_certified[ax.lstrip("-")]
        g_own = design_gains(c, params).gamma_certified[ax.lstrip("-")] / g_rob if c != "rigid" else float("nan")
        rows.append({"controller": c, "axis": ax, "shape": sh, "inside_E_lo": lo[k], "outside_E_hi": hi[k],
                     "lipm_E": lipm_admissible(c, ax, sh, a.duration), "gamma_certified_over_robust": g_own,
                     "gamma_robust": g_rob})
    word = "survived" if a.criterion == "survived" else "inside"
    lines = [f"| controller | axis | shape | full body: largest E {word} [gamma] | first E failing | LIPM: E at sigma | "
             "own gamma_certified / gamma_robust |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['controller']} | {r['axis']} | {r['shape']} | {r['inside_E_lo']:.3f} | {r['outside_E_hi']:.3f} "
                     f"| {r['lipm_E']:.3f} | {r['gamma_certified_over_robust']:.3f} |")
    text = "\n".join(lines)
    print(text)
    print(f"gamma_robust: x = {design_gains('robust', params).gamma_certified['x']:.1f}, "
          f"y = {design_gains('robust', params).gamma_certified['y']:.1f} (l2 norm of 1 ms force samples, N); "
          f"shapes of {a.duration} s; wall {time.time() - t0:.0f} s")
    if a.md:
        open(a.md, "w").write(text + "\n")
    if a.json:
        open(a.json, "w").write(json.dumps({"rows": rows, "runs": [[list(k), E, i, f, p] for k, E, i, f, p in log]}, indent=1))


if __name__ == "__main__":
    main()
