#!/usr/bin/env python
"""Single standing runs under the worst-case push (16), one factor changed at a time (issue 10:
which change moved docs/closed_loop.md's PyBullet worst-case survival to docs/engines.md's).

Each run: Talos standing, worst-case push (16) along ``--direction`` (deg) at ``--energy`` gamma(theta)
from ``--push-start`` s, ``--duration`` s; ``--sim`` overrides PyBullet SimSettings fields (JSON);
``--settle`` sets the runner's pre-t=0 settle time (runner.SETTLE_S, 0.6 s since issue 10, 0.05 s
before); ``--options`` controller options (JSON, not for rigid). Prints one line per energy:
fell, fall time, chatter fraction, capture steps.

Usage:
  nice -n 10 python scripts/worst_case_factor_runs.py --controller robust --energies 2.9,3.1,3.3 \
      --duration 8 --push-start 0.3 --sim '{"global_cfm": 0.0}' --settle 0.05
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controller", default="robust")
    ap.add_argument("--energies", default="2.9,3.1,3.3", help="energy_gamma values, comma separated")
    ap.add_argument("--direction", type=float, default=0.0)
    ap.add_argument("--duration", type=float, default=8.0)
    ap.add_argument("--push-start", type=float, default=0.3)
    ap.add_argument("--sim", default="{}")
    ap.add_argument("--settle", type=float, default=None, help="runner.SETTLE_S override [s]")
    ap.add_argument("--options", default="{}")
    a = ap.parse_args()

    from wholebody.scenario import runner
    from wholebody.scenario.schema import Scenario
    from wholebody.sim.backend import SimSettings

    if a.settle is not None:
        runner.SETTLE_S = a.settle
    sim = json.loads(a.sim)
    opts = json.loads(a.options)
    for E in (float(e) for e in a.energies.split(",")):
        sc = Scenario.model_validate({
            "robot": "talos", "controller": a.controller, "duration_s": a.duration, "gait": {"type": "stand"},
            "pushes": [{"start_s": a.push_start, "profile": "worst_case", "direction_deg": a.direction,
                        "energy_gamma": E}]})
        t0 = time.perf_counter()
        s = runner.run_scenario(sc, controller_options=(opts or None) if a.controller != "rigid" else None,
                                sim_settings=replace(SimSettings(), **sim) if sim else None).summary
        steps = [(st["swing_side"], round(st["lift_off_s"], 3)) for st in s.get("capture_steps") or []]
        print(json.dumps({"controller": a.controller, "E": E, "duration_s": a.duration, "push_start_s": a.push_start,
                          "sim": sim, "settle_s": runner.SETTLE_S, "options": opts, "fell": s["fell"],
                          "fall_time_s": s["fall_time_s"], "chatter": round(s["contact"]["chatter_fraction"], 5),
                          "capture_steps": steps,
                          "wall_s": round(time.perf_counter() - t0, 1)}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
