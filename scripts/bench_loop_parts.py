#!/usr/bin/env python
"""Where the non-physics time of one 1 kHz step of :class:`wholebody.scenario.runner.TalosRun`
goes: per part, median microseconds per step (wall clock, ``time.perf_counter`` around each part).

Parts (in loop order): ``physics`` (backend step), ``readout`` (``Sensors.read``: state, CoM,
both ZMPs, support polygon, margin), ``record`` (``TalosRun._record``), ``fall`` (fall detector),
``sensing`` (the sensing pipeline and the controller's measured state), ``controller``
(``controller.step``), ``ik`` (PlaCo ``set_targets`` + ``solve``), ``send`` (joint targets to the
backend); ``rest`` is the full step minus all of them (pushes, loop glue, the timers themselves).
Each part is wrapped on the run's objects, so the run is the real one (same numbers).

With ``--detail`` the readout and the controller are cut further (timed inside them, so these are
not added to the parts above): the backend's ``read``, pinocchio's CoM and frame updates, the
per-foot contact sums, the ankle F/T wrenches, the support polygon and margin; the controller's
planned polygon, capture-step trigger, ZMP filter, inner loop, contact-stage update and targets.

    python scripts/bench_loop_parts.py [--engine mujoco] [--scenario scripts/scenarios/worst_case_y_0p9_gamma.yaml] [--steps 2000] [--detail]
"""

from __future__ import annotations

import argparse
import pathlib
import statistics
import time

from wholebody.scenario.schema import validate_scenario
from wholebody.scenario.runner import TalosRun
from wholebody.yaml_numbers import load_yaml

PARTS = ("physics", "readout", "record", "fall", "sensing", "controller", "ik", "send")


def _timed(acc: dict, name: str, fn):
    def wrapper(*a, **kw):
        t0 = time.perf_counter()
        out = fn(*a, **kw)
        acc[name] += time.perf_counter() - t0
        return out
    return wrapper


def instrument(run: TalosRun) -> dict[str, float]:
    """Wrap each part of ``run`` in a timer and take its first step (it creates the IK); returns
    the accumulator (seconds per part, summed over the calls since the caller last zeroed it)."""
    acc = dict.fromkeys(PARTS, 0.0)
    run.backend.step = _timed(acc, "physics", run.backend.step)
    run.backend.set_joint_targets = _timed(acc, "send", run.backend.set_joint_targets)
    run.sensors.read = _timed(acc, "readout", run.sensors.read)
    run._record = _timed(acc, "record", run._record)
    run.fall.update = _timed(acc, "fall", run.fall.update)
    run.sensing.step = _timed(acc, "sensing", run.sensing.step)
    run.controller.step = _timed(acc, "controller", run.controller.step)
    run.step(0)  # creates the IK (PlaCo) on the first step when the controller sends no joints
    if run.ik is not None:
        ik = run.ik
        ik.set_targets = _timed(acc, "ik", ik.set_targets)
        ik.solve = _timed(acc, "ik", ik.solve)
    return acc


def instrument_detail(run: TalosRun) -> dict[str, float]:
    """Wrap the sub-parts of the readout and the controller (``--detail``; call after the first
    step); returns their accumulator."""
    import types

    acc: dict[str, float] = {}

    def wrap(obj, name, label):
        fn = getattr(obj, name)

        def timed(*a, **kw):
            t0 = time.perf_counter()
            out = fn(*a, **kw)
            acc[label] = acc.get(label, 0.0) + time.perf_counter() - t0
            return out
        setattr(obj, name, timed)

    s, b, c = run.sensors, run.backend, run.controller
    pin = s._pin
    s._pin = types.SimpleNamespace(centerOfMass=pin.centerOfMass, updateFramePlacement=pin.updateFramePlacement)
    wrap(s._pin, "centerOfMass", "readout: pinocchio CoM")
    wrap(s._pin, "updateFramePlacement", "readout: pinocchio frames")
    for name in ("read", "foot_contact_wrenches", "ankle_floor_wrench"):
        wrap(b, name, f"readout: backend.{name}")
    for name in ("_support", "_margin"):
        wrap(s, name, f"readout: Sensors.{name}")
    for name in ("_planned_support", "_maybe_step", "_targets"):
        if hasattr(c, name):
            wrap(c, name, f"controller: {name}")
    if getattr(c, "contact", None) is not None:
        for name in ("filter_zmp", "update"):
            wrap(c.contact, name, f"controller: contact.{name}")
    if getattr(c, "_inner", None) is not None:
        wrap(c._inner, "step", "controller: inner loop step")
    return acc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="mujoco", choices=("mujoco", "pybullet"))
    ap.add_argument("--scenario", default="scripts/scenarios/worst_case_y_0p9_gamma.yaml")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--detail", action="store_true", help="also time the sub-parts of the readout and the controller")
    args = ap.parse_args()
    # the project's loader (YAML 1.2 floats: `1e3` is a number, as in `wholebody run`)
    spec = load_yaml(pathlib.Path(args.scenario).read_text())
    spec["engine"] = args.engine
    spec["duration_s"] = max(float(spec.get("duration_s", 0.0)), args.steps / 1000.0 + 0.01)
    run = TalosRun(validate_scenario(spec))
    acc = instrument(run)
    detail = instrument_detail(run) if args.detail else {}
    per_step = {name: [] for name in (*PARTS, "rest", "non-physics", "full step")}
    per_detail: dict[str, list] = {}
    for k in range(1, args.steps):
        for name in PARTS:
            acc[name] = 0.0
        detail.clear()
        t0 = time.perf_counter()
        if not run.step(k):
            break
        total = time.perf_counter() - t0
        parts = sum(acc.values())
        for name in PARTS:
            per_step[name].append(acc[name])
        per_step["rest"].append(total - parts)
        per_step["non-physics"].append(total - acc["physics"])
        per_step["full step"].append(total)
        for name, v in detail.items():
            per_detail.setdefault(name, []).append(v)
    run.close()
    print(f"{args.engine}, {args.scenario}, {len(per_step['full step'])} steps; median per step [us]")
    print("| part | median [us] | mean [us] |")
    print("|---|---|---|")
    for name, v in per_step.items():
        print(f"| {name} | {1e6 * statistics.median(v):.1f} | {1e6 * statistics.fmean(v):.1f} |")
    if per_detail:
        print()
        print("sub-parts (inside readout / controller, summed per step; median over the steps that called them) [us]")
        print("| sub-part | median [us] | steps |")
        print("|---|---|---|")
        for name, v in per_detail.items():
            print(f"| {name} | {1e6 * statistics.median(v):.1f} | {len(v)} |")


if __name__ == "__main__":
    main()
