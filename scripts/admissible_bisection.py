#!/usr/bin/env python
"""Admissible push energy per controller and direction, by bisection on the push magnitude.

For each controller and push direction (a 0.1 s rectangle at the CoM by default, standing), two
bisections run side by side on the force magnitude:

* *inside*: the largest magnitude whose run keeps the measured ZMP strictly inside the support
  polygon (``zmp_left_support`` false),
* *survived*: the largest magnitude whose run does not fall (``fell`` false).

Each round evaluates the midpoints of every open bracket as one batch of campaign cases (the
local pool, or ``--scheduler`` Dask), stored in ``OUT/results.parquet``: cases are content-hashed,
so rerunning the script after an interruption replays stored rounds instantly. The bracket starts
at [0, --max-force]; if --max-force passes, the result is reported as a lower bound.

``--profile worst_case`` bisects the energy of the worst-case push (16) along each direction
instead, in units of the direction's certified gamma(theta) = min(gamma_x/|cos|, gamma_y/|sin|)
(:func:`wholebody.disturbances.direction_gamma`; ``direction_deg`` on the scenario's energy push),
on [0, --max-energy-gamma] to --resolution-gamma; the push lasts ~3.1 s from --push-start, so give
--duration >= push start + 3.1 s + the time a fall takes (e.g. 4.6 with the push at 0.3).

The table (stdout, and ``--md FILE``) reports, per controller and direction, the bracket
[largest pass, smallest fail] in N, the pass as energy_l2 in the paper's sense
(``||f||_2 = F sqrt(duration / 1 ms)`` for a rectangle, taken from the run summary), and
for axis-aligned directions that energy in units of gamma_certified of the axis when the run
summary reports it.

Usage:
  python scripts/admissible_bisection.py --robot talos --controllers robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid \
      --directions 0,90,180,270 --iterations 6 --max-force 600 --out /tmp/bisect --md docs/bisection_table.md
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from wholebody.campaign.case import Case, build_scenario, case_id
from wholebody.campaign.executor import run_cases
from wholebody.campaign.store import ResultStore, grid_column_type

GRID = ("controller", "pushes.0.direction_deg", "pushes.0.magnitude_n")
WORST_CASE_GRID = ("controller", "pushes.0.direction_deg", "pushes.0.energy_gamma")


@dataclass
class Bracket:
    lo: float = 0.0                 # largest passing magnitude (0: nothing passed yet)
    hi: float | None = None          # smallest failing magnitude (None: nothing failed)
    lo_row: dict | None = None
    evaluated: list = field(default_factory=list)
    errors: list = field(default_factory=list)  # magnitudes whose run raised (counted as failures)

    def next_probe(self, max_force: float, resolution_n: float) -> float | None:
        if not self.evaluated:
            return max_force
        if self.hi is None:
            return None  # max passed: lower bound
        if self.hi - self.lo <= resolution_n:
            return None
        return round(0.5 * (self.lo + self.hi), 3)

    def add(self, magnitude: float, passed: bool, row: dict) -> None:
        self.evaluated.append((magnitude, passed))
        if passed and magnitude >= self.lo:
            self.lo, self.lo_row = magnitude, row
        elif not passed and (self.hi is None or magnitude < self.hi):
            self.hi = magnitude


def gamma_certified_of(robot: str, axis: str) -> float:
    """gamma_certified of the robot's robust controller (Theorem 1 optimum) on ``axis``."""
    from wholebody.synthesis import synthesize_robust

    if robot == "paper":
        from wholebody.params import load_robot_params

        params = load_robot_params("paper")
    else:
        from wholebody.body import load_robot_model

        params = load_robot_model(robot).robot_params()
    return float(synthesize_robust(params, axis).gamma_certified)


def base_scenario(args: argparse.Namespace) -> dict:
    if args.profile == "worst_case":
        push = {"start_s": args.push_start, "profile": "worst_case", "direction_deg": 0.0, "energy_gamma": 1.0}
    else:
        push = {"start_s": args.push_start, "duration_s": args.push_duration, "profile": args.profile,
                "force_n": [0.0, 0.0, 0.0]}
    if args.link:
        push["link"] = args.link
    base = {"robot": args.robot, "controller": "rigid", "duration_s": args.duration,
            "gait": {"type": "stand"}, "pushes": [push]}
    if args.engine != "pybullet":
        base["engine"] = args.engine
    return base


def make_case(base: dict, ctrl: str, direction: float, magnitude: float, index: int) -> Case:
    """``magnitude``: the force [N], or for a worst-case base push its energy_gamma."""
    key = "pushes.0.energy_gamma" if base["pushes"][0].get("profile") == "worst_case" else "pushes.0.magnitude_n"
    grid_values = (("controller", ctrl), ("pushes.0.direction_deg", direction), (key, magnitude))
    scenario = build_scenario(base, grid_values)
    return Case(case_id=case_id(scenario), index=index, grid_values=grid_values, scenario=scenario)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robot", default="talos")
    parser.add_argument("--controllers", default="robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid")
    parser.add_argument("--directions", default="0,90,180,270", help="push directions [deg], 0 = +x, 90 = +y")
    parser.add_argument("--iterations", type=int, default=6, help="bisection rounds after the first probe")
    parser.add_argument("--max-force", type=float, default=600.0, help="upper end of the bracket [N]")
    parser.add_argument("--resolution", type=float, default=2.0, help="stop when the bracket is this narrow [N]")
    parser.add_argument("--duration", type=float, default=3.0, help="scenario duration [s]")
    parser.add_argument("--push-start", type=float, default=1.0)
    parser.add_argument("--push-duration", type=float, default=0.1)
    parser.add_argument("--profile", default="rectangle", help="rectangle | half_sine | worst_case (16)")
    parser.add_argument("--max-energy-gamma", type=float, default=8.0,
                        help="worst_case: upper end of the bracket [gamma(theta)]")
    parser.add_argument("--resolution-gamma", type=float, default=0.05,
                        help="worst_case: stop when the bracket is this narrow [gamma(theta)]")
    parser.add_argument("--link", default=None, help="push point link (default: the CoM)")
    parser.add_argument("--engine", default="pybullet", help="physics engine of the runs (pybullet | mujoco)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler", default=None)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--md", type=Path, default=None, help="also write the Markdown table to this file")
    args = parser.parse_args()

    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    directions = [float(d) for d in args.directions.split(",")]
    base = base_scenario(args)
    worst = args.profile == "worst_case"
    max_probe = args.max_energy_gamma if worst else args.max_force
    resolution = args.resolution_gamma if worst else args.resolution
    unit = "gamma(theta)" if worst else "N"
    store = ResultStore(args.out, {"controller": grid_column_type(controllers), "pushes.0.direction_deg": "float64",
                                   ("pushes.0.energy_gamma" if worst else "pushes.0.magnitude_n"): "float64"})
    brackets = {(c, d, crit): Bracket() for c in controllers for d in directions for crit in ("inside", "survived")}
    gammas = {axis: gamma_certified_of(args.robot, axis) for axis in ("x", "y")}
    t0 = time.perf_counter()
    n_runs = 0
    cluster = client = None
    scheduler = args.scheduler
    if scheduler is None:  # one Dask LocalCluster for every round: workers stay warm between rounds
        from distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = scheduler = Client(cluster)
    for round_k in range(args.iterations + 1):
        probes: dict[tuple[str, float, float], list[tuple[str, float, str]]] = {}
        for (ctrl, direction, crit), br in brackets.items():
            mag = br.next_probe(max_probe, resolution)
            if mag is not None:
                probes.setdefault((ctrl, direction, mag), []).append((ctrl, direction, crit))
        if not probes:
            break
        cases = [make_case(base, c, d, m, i) for i, (c, d, m) in enumerate(probes)]
        report = run_cases(cases, store, scheduler=scheduler, compact=False)
        n_runs += report.ran
        rows = {r["case_id"]: r for r in store.read().to_pylist()}
        for case, (key, users) in zip(cases, probes.items()):
            row = rows[case.case_id]
            failed_run = row["status"] != "ok"
            if failed_run:
                print(f"error in {key}: {row['error']}", file=sys.stderr)
                passed_inside = passed_survived = False
            else:
                passed_inside = not row.get("zmp_left_support")
                passed_survived = not row.get("fell")
            for ctrl, direction, crit in users:
                br = brackets[(ctrl, direction, crit)]
                br.add(key[2], passed_inside if crit == "inside" else passed_survived, row)
                if failed_run:
                    br.errors.append(key[2])
        print(f"round {round_k}: {len(cases)} probes ({report.ran} run, {report.skipped} from the store), "
              f"{time.perf_counter() - t0:.0f} s elapsed", file=sys.stderr)
    store.compact()
    if client is not None:
        client.close()
        cluster.close()

    shape = "worst case (16)" if worst else f"{args.profile} {args.push_duration} s"
    lines = [
        f"Admissible push per controller and direction: robot `{args.robot}`, engine {args.engine}, standing, {shape} "
        f"at {'`' + args.link + '`' if args.link else 'the CoM'}, start {args.push_start} s, "
        f"scenario {args.duration} s; bisection on the {'energy' if worst else 'magnitude'} in [0, {max_probe:g}] {unit} "
        f"to {resolution:g} {unit} "
        f"or {args.iterations} rounds. Bracket = [largest pass, smallest fail] {unit} (`>=`: the upper end passed; "
        f"a run that raised counts as a failure of both criteria and is listed in the last column). "
        f"energy_l2 of the largest pass from the run summary; /gamma: divided by gamma_certified of the robust "
        f"controller on the push axis (x: {gammas['x']:.4g}, y: {gammas['y']:.4g}; axis-aligned directions only). "
        f"{n_runs} runs, {time.perf_counter() - t0:.0f} s.",
        "",
        f"| controller | direction [deg] | ZMP strictly inside [{unit}] | energy_l2 | /gamma | survived (no fall) [{unit}] "
        f"| energy_l2 | /gamma | runs that raised [{unit}] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for ctrl in controllers:
        for d in directions:
            cells = []
            for crit in ("inside", "survived"):
                br = brackets[(ctrl, d, crit)]
                if br.hi is None:
                    cells.append(f">= {br.lo:g}")
                else:
                    cells.append(f"[{br.lo:g}, {br.hi:g}]")
                row = br.lo_row or {}
                energy = row.get("pushes.0.energy_l2")
                axis = {0.0: "x", 180.0: "x", 90.0: "y", 270.0: "y"}.get(d % 360.0)
                gamma = gammas.get(axis) if axis else None
                cells.append(f"{energy:.4g}" if energy is not None else "-")
                cells.append(f"{energy / gamma:.3g}" if energy is not None and gamma else "-")
            raised = sorted(set(brackets[(ctrl, d, "inside")].errors + brackets[(ctrl, d, "survived")].errors))
            cells.append(", ".join(f"{m:g}" for m in raised) or "-")
            lines.append(f"| {ctrl} | {d:g} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.md is not None:
        args.md.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
