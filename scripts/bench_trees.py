#!/usr/bin/env python
"""Two (or more) source trees of wholebody timed on the same run, alternating blocks, one process each.

A before/after speed comparison on a shared, noisy machine needs both versions to see the same
load: this script starts one worker process per tree (``WHOLEBODY_SRC=<tree>``, so each imports
its own ``wholebody``), each holding the full loop of :class:`wholebody.scenario.runner.TalosRun`
on the same scenario; the parent asks them in turn for blocks of ``--block`` steps
(:mod:`bench_blocks`' scheme across processes: only one worker runs at a time) and prints per
tree the median CPU time per 1 ms step of the full loop, of its physics (the backend's ``step``,
timed inside the loop) and of the rest (the non-physics part: readout, ZMP, recording, sensing,
controller, IK), and the ratios to the first tree.

    git archive <old-commit> | tar -x -C /tmp/old      # a tree to compare with
    python scripts/bench_trees.py --tree before=/tmp/old --tree after=. [--engine mujoco] [--blocks 10] [--block 200]

The default scenario is :mod:`bench_engines`' (standing, robust controller, a 60 N lateral push
at 0.5 s).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import time

SCENARIO = """
robot: talos
controller: robust
engine: {engine}
duration_s: {duration}
pushes:
  - {{start_s: 0.5, duration_s: 0.1, force_n: [0, 60, 0], profile: rectangle}}
"""


def worker(engine: str, n_steps: int, scenario_path: str | None) -> None:
    """Serve ``run N`` requests on stdin: N loop steps, reply ``cpu_s physics_cpu_s wall_s``."""
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario
    from wholebody.yaml_numbers import load_yaml

    duration = n_steps / 1000.0 + 0.01
    if scenario_path:
        spec = load_yaml(pathlib.Path(scenario_path).read_text())
        spec["engine"] = engine
        spec["duration_s"] = max(float(spec.get("duration_s", 0.0)), duration)
    else:
        spec = load_yaml(SCENARIO.format(engine=engine, duration=duration))
    run = TalosRun(validate_scenario(spec))
    physics = [0.0]
    step = run.backend.step

    def timed_step() -> None:
        c0 = time.process_time()
        step()
        physics[0] += time.process_time() - c0

    run.backend.step = timed_step
    k = 0
    print("ready", flush=True)
    for line in sys.stdin:
        cmd = line.split()
        if not cmd or cmd[0] != "run":
            break
        n = int(cmd[1])
        physics[0] = 0.0
        t0, c0 = time.perf_counter(), time.process_time()
        for j in range(n):
            run.step(k + j)
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
        k += n
        print(f"{cpu / n} {physics[0] / n} {wall / n}", flush=True)
    print(f"fell {run.fall.outcome().fell}", flush=True)
    run.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", action="append", required=True, help="NAME=PATH (a directory holding wholebody/)")
    ap.add_argument("--engine", default="mujoco", choices=("mujoco", "pybullet"))
    ap.add_argument("--scenario", default=None, help="a scenario file (default: bench_engines' push)")
    ap.add_argument("--blocks", type=int, default=10)
    ap.add_argument("--block", type=int, default=200)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    n_total = args.blocks * args.block
    if args.worker:
        worker(args.engine, n_total, args.scenario)
        return
    trees = dict(t.split("=", 1) for t in args.tree)
    procs = {}
    for name, path in trees.items():
        env = {**os.environ, "WHOLEBODY_SRC": str(pathlib.Path(path).resolve())}
        cmd = [sys.executable, __file__, "--worker", "--tree", f"{name}={path}", "--engine", args.engine,
               "--blocks", str(args.blocks), "--block", str(args.block)]
        if args.scenario:
            cmd += ["--scenario", args.scenario]
        p = subprocess.Popen(cmd, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        if p.stdout.readline().strip() != "ready":
            raise SystemExit(f"worker {name} failed to start")
        procs[name] = p
    full: dict[str, list[float]] = {n: [] for n in trees}
    phys: dict[str, list[float]] = {n: [] for n in trees}
    for _ in range(args.blocks):
        for name, p in procs.items():
            p.stdin.write(f"run {args.block}\n")
            p.stdin.flush()
            cpu, physics, _wall = (float(x) for x in p.stdout.readline().split())
            full[name].append(cpu)
            phys[name].append(physics)
    fell = {}
    for name, p in procs.items():
        p.stdin.write("stop\n")
        p.stdin.flush()
        fell[name] = p.stdout.readline().strip()
        p.wait()
    first = next(iter(trees))
    med = {n: (statistics.median(full[n]), statistics.median(phys[n]),
               statistics.median(f - ph for f, ph in zip(full[n], phys[n]))) for n in trees}
    print(f"{args.engine}, {n_total} steps per tree in {args.blocks} alternating blocks of {args.block}; "
          f"median CPU per 1 ms step")
    print("| tree | full loop [ms] | physics [ms] | non-physics [ms] | full / first | non-physics / first |")
    print("|---|---|---|---|---|---|")
    for n, (f, ph, rest) in med.items():
        print(f"| {n} | {1e3 * f:.3f} | {1e3 * ph:.3f} | {1e3 * rest:.3f} | {f / med[first][0]:.2f} | "
              f"{rest / med[first][2]:.2f} |")
    print("(sanity: " + ", ".join(f"{n} {fell[n]}" for n in trees) + ")")


if __name__ == "__main__":
    main()
