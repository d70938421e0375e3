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
    python scripts/bench_trees.py --tree before=/tmp/old --tree after=. [--engine mujoco] [--blocks 10] [--block 200] [--parts]

With ``--parts`` each step is also cut into the parts of :mod:`bench_loop_parts` (readout,
record, sensing, controller, IK, ...; the timers then slow every tree alike).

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



def worker(engine: str, n_steps: int, scenario_path: str | None, parts: bool) -> None:
    """Serve ``run N`` requests on stdin: N loop steps, reply ``cpu_s physics_cpu_s wall_s`` and,
    with ``parts``, the median wall time per step of each part of :mod:`bench_loop_parts`."""
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario
    from wholebody.yaml_numbers import load_yaml

    duration = n_steps / 1000.0 + 0.01
    if scenario_path:
        spec = load_yaml(pathlib.Path(scenario_path).read_text())
        spec["engine"] = engine
        spec["duration_s"] = max(float(spec.get("duration_s", 0.0)), duration)
    else:
        from bench_engines import SCENARIO  # the same run as bench_engines.py

        spec = load_yaml(SCENARIO.format(engine=engine, duration=duration))
    run = TalosRun(validate_scenario(spec))
    physics = [0.0]
    step = run.backend.step

    def timed_step() -> None:
        c0 = time.process_time()
        step()
        physics[0] += time.process_time() - c0

    run.backend.step = timed_step
    acc = None
    if parts:
        from bench_loop_parts import instrument

        acc = instrument(run)
    k = 1 if parts else 0
    print("ready", flush=True)
    for line in sys.stdin:
        cmd = line.split()
        if not cmd or cmd[0] != "run":
            break
        n = int(cmd[1])
        physics[0] = 0.0
        per_step: dict[str, list[float]] = {name: [] for name in (acc or {})}
        t0, c0 = time.perf_counter(), time.process_time()
        for j in range(n):
            if acc is None:
                run.step(k + j)
                continue
            for name in acc:
                acc[name] = 0.0
            t1 = time.perf_counter()
            run.step(k + j)
            total = time.perf_counter() - t1
            for name, v in acc.items():
                per_step[name].append(v)
            per_step.setdefault("rest", []).append(total - sum(acc.values()))
            per_step.setdefault("non-physics", []).append(total - acc["physics"])
        cpu, wall = time.process_time() - c0, time.perf_counter() - t0
        k += n
        extra = " ".join(f"{name}={statistics.median(v)}" for name, v in per_step.items())
        print(f"{cpu / n} {physics[0] / n} {wall / n} {extra}".strip(), flush=True)
    print(f"fell {run.fall.outcome().fell}", flush=True)
    run.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", action="append", required=True, help="NAME=PATH (a directory holding wholebody/)")
    ap.add_argument("--engine", default="mujoco", choices=("mujoco", "pybullet"))
    ap.add_argument("--scenario", default=None, help="a scenario file (default: bench_engines' push)")
    ap.add_argument("--blocks", type=int, default=10)
    ap.add_argument("--block", type=int, default=200)
    ap.add_argument("--parts", action="store_true",
                    help="also time the parts of a step (bench_loop_parts' wrappers; wall clock medians)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    n_total = args.blocks * args.block
    if args.worker:
        worker(args.engine, n_total + 1, args.scenario, args.parts)
        return
    trees = dict(t.split("=", 1) for t in args.tree)
    procs = {}
    for name, path in trees.items():
        env = {**os.environ, "WHOLEBODY_SRC": str(pathlib.Path(path).resolve())}
        cmd = [sys.executable, __file__, "--worker", "--tree", f"{name}={path}", "--engine", args.engine,
               "--blocks", str(args.blocks), "--block", str(args.block)]
        if args.scenario:
            cmd += ["--scenario", args.scenario]
        if args.parts:
            cmd += ["--parts"]
        p = subprocess.Popen(cmd, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        if p.stdout.readline().strip() != "ready":
            raise SystemExit(f"worker {name} failed to start")
        procs[name] = p
    full: dict[str, list[float]] = {n: [] for n in trees}
    phys: dict[str, list[float]] = {n: [] for n in trees}
    part_meds: dict[str, dict[str, list[float]]] = {n: {} for n in trees}
    for _ in range(args.blocks):
        for name, p in procs.items():
            p.stdin.write(f"run {args.block}\n")
            p.stdin.flush()
            fields = p.stdout.readline().split()
            cpu, physics, _wall = (float(x) for x in fields[:3])
            full[name].append(cpu)
            phys[name].append(physics)
            for item in fields[3:]:
                part, value = item.split("=")
                part_meds[name].setdefault(part, []).append(float(value))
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
    if args.parts:
        print()
        print("parts (wall clock, median over blocks of the per-step medians) [us]:")
        print("| part | " + " | ".join(trees) + " | " + " | ".join(f"{n} / {first}" for n in list(trees)[1:]) + " |")
        print("|---|" + "---|" * (2 * len(trees) - 1))
        for part in part_meds[first]:
            vals = [statistics.median(part_meds[n][part]) for n in trees]
            ratios = [v / vals[0] if vals[0] else float("nan") for v in vals[1:]]
            print(f"| {part} | " + " | ".join(f"{1e6 * v:.1f}" for v in vals) + " | "
                  + " | ".join(f"{r:.2f}" for r in ratios) + " |")
    print("(sanity: " + ", ".join(f"{n} {fell[n]}" for n in trees) + ")")


if __name__ == "__main__":
    main()
