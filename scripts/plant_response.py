"""The plant each engine presents to the controller, and what the cross-engine gaps come from
(docs/engines.md, "Disagreements, each explained"): one command line, one measurement mode per
flag, each mode a module of ``scripts/engine_gaps/`` and its analysis in ``wholebody.analysis``.

Modes (each documented with its table in docs/engines.md):

- ``--push-timing``: the walk's push start moved in steps; peaks against the push start relative
  to the touchdown.
- ``--walk-events``: the walks as written: one-sample CoP jumps, 11 ms running medians.
- ``--dither com|zmp``: closed-loop plant identification with a multisine dither (indirect
  method, :func:`wholebody.analysis.frequency_response.frequency_response`).
- ``--step-prediction N`` / ``--rigid-prediction N`` / ``--rigid-com N``: a force-step response
  at the CoM predicting the rectangles' RMS, the rigid posture's peak and its CoM error.
- ``--inside-check CASES`` / ``--survival-scan DIR:F1,...``: pushes probed one force at a time.
- ``--command-cycle CONTROLLER``: the 500 Hz alternation of the commanded ZMP.
- ``--creep WALK`` / ``--creep-law`` / ``--creep-servo`` / ``--slip-events`` / ``--contact-ratios``:
  where the feet slide, and why.
- ``--unload-split SCENARIO`` / ``--walk-margin``: errors split by the unloading foot's load, the
  walk's minimum margin at equal times.

    python scripts/plant_response.py --push-timing
    python scripts/plant_response.py --dither com --engines pybullet,mujoco --axes x,y
"""

from __future__ import annotations

import argparse

from engine_gaps.command_cycle import command_cycle_table
from engine_gaps.contact_ratios import contact_ratio_table
from engine_gaps.creep import creep_law_table, creep_servo_table, creep_table
from engine_gaps.dither import dither_table
from engine_gaps.push_timing import push_timing
from engine_gaps.rigid_com import STIFF_VARIANTS, rigid_com_table
from engine_gaps.slip_events import slip_events_table
from engine_gaps.standing_pushes import inside_table, survival_scan_table
from engine_gaps.step_prediction import rigid_prediction_table, step_prediction_table
from engine_gaps.unload_split import unload_split_table
from engine_gaps.walk_events import walk_events_table
from engine_gaps.walk_margin import walk_margin_table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--push-timing", action="store_true", help="the walk's push start moved (push_timing)")
    ap.add_argument("--offsets-ms", default="-40,-31,-20,-10,0,10,22,31,40",
                    help="push start offsets from the scenario's 3.7 s [ms] for --push-timing")
    ap.add_argument("--walks", default="0 ms,3 ms",
                    help="which walks (keys of WALKS) for --push-timing; for --walk-events also any library scenario name")
    ap.add_argument("--controller", help="--walk-events: run this controller instead of the scenario's")
    ap.add_argument("--walk-events", action="store_true", help="the walks as written: CoP jumps, medians (walk_events)")
    ap.add_argument("--step-prediction", type=float, metavar="N",
                    help="the standing rectangles predicted from an N-newton force step's response")
    ap.add_argument("--inside-check", metavar="CASES",
                    help="comma-separated profile:direction_deg:magnitude (rectangle: N, worst_case: gamma), e.g. rectangle:90:260")
    ap.add_argument("--rigid-prediction", type=float, metavar="N",
                    help="the rigid posture's x push of the compare scenario predicted from an N-newton step")
    ap.add_argument("--rigid-com", type=float, metavar="N",
                    help="the rigid posture's CoM error (c~ inf) in the compare scenario predicted from an N-newton step, split feet / joints")
    ap.add_argument("--command-cycle", metavar="CONTROLLER", help="the compare scenario: 500 Hz alternation of u, clamp")
    ap.add_argument("--survival-scan", metavar="DIR:F1,F2,...", help="rectangles at these forces along DIR deg: fell? (worst_case:DIR:E1,...: the worst case at these gamma)")
    ap.add_argument("--creep", metavar="WALK", help="per stance of WALK (a key of WALKS or a scenario): sole creep, friction ratio")
    ap.add_argument("--slip-events", metavar="SCENARIOS",
                    help="comma-separated scenarios (keys of WALKS or library names): where the summary's slip and friction ratio occur")
    ap.add_argument("--creep-law", metavar="SCENARIOS",
                    help="the viscous creep law v = c F_t fitted on the walk's stances, each SCENARIOS stance predicted")
    ap.add_argument("--unload-split", metavar="SCENARIO",
                    help="a standing y-push scenario: x cmd-vs-meas RMS split by the right foot's load, the x peak, the feet's load split")
    ap.add_argument("--walk-margin", action="store_true",
                    help="the walk's min margin: lift-off, commanded margin, the law's terms at equal times")
    ap.add_argument("--contact-ratios", action="store_true",
                    help="MuJoCo: the walk's stances per contact point (per-contact friction ratios), and a free box's creep")
    ap.add_argument("--creep-servo", action="store_true",
                    help="MuJoCo: the feet's slip against the servo gains and the integrator (standing push, the walk)")
    ap.add_argument("--noslip", action="store_true", help="--slip-events: also MuJoCo with noslip_iterations 10")
    ap.add_argument("--dither", choices=("com", "zmp"), help="the plant response: dither on the commanded CoM or ZMP")
    ap.add_argument("--axes", default="x,y")
    ap.add_argument("--walk", action="store_true", help="during the walk (its push removed), per support phase")
    ap.add_argument("--duration", type=float, default=3.0, help="run length [s] (the walk: its 8.5 s)")
    ap.add_argument("--start", type=float, default=0.8, help="dither start [s]")
    ap.add_argument("--fit-from", type=float, default=1.0, help="fit window start [s]")
    ap.add_argument("--amplitude-um", type=float, default=2.0, help="dither amplitude from 20 Hz [um]")
    ap.add_argument("--low-amplitude-um", type=float, default=10.0, help="dither amplitude below 20 Hz [um]")
    ap.add_argument("--kv500", action="store_true", help="also MuJoCo with kv 500 (kp 5e4)")
    ap.add_argument("--stiff-contact", action="store_true", help="--rigid-com: also MuJoCo with a stiffer contact (solref 0.003, solimp 0.95-0.99), kv 2000, both")
    ap.add_argument("--no-anchor", action="store_true", help="--walk-events: also PyBullet with friction anchors off")
    args = ap.parse_args()
    engines = [e.strip() for e in args.engines.split(",")]
    kv500 = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
    if args.push_timing:
        push_timing(engines, [float(v) for v in args.offsets_ms.split(",")], [w.strip() for w in args.walks.split(",")])
    if args.walk_events:
        pb = {"friction_anchor false": {"friction_anchor": False}} if args.no_anchor else {}
        walk_events_table(engines, [w.strip() for w in args.walks.split(",")], args.controller, kv500, pb)
    if args.creep:
        creep_table(engines, args.creep)
    if args.slip_events:
        variants = {"noslip 10": {"noslip_iterations": 10}} if args.noslip else {}
        slip_events_table(engines, [w.strip() for w in args.slip_events.split(",")], variants)
    if args.creep_law:
        creep_law_table(engines, [w.strip() for w in args.creep_law.split(",")])
    if args.unload_split:
        unload_split_table(engines, args.unload_split, [3.0, 3.3, 3.4, 3.5])
    if args.walk_margin:
        walk_margin_table(engines)
    if args.contact_ratios:
        contact_ratio_table()
    if args.creep_servo:
        creep_servo_table()
    if args.survival_scan:
        parts = args.survival_scan.split(":")
        profile = parts[0] if len(parts) == 3 else "rectangle"
        survival_scan_table(engines, float(parts[-2]), [float(v) for v in parts[-1].split(",")], args.no_anchor, profile)
    if args.command_cycle:
        command_cycle_table(engines, args.command_cycle, kv500)
    if args.rigid_prediction:
        rigid_prediction_table(engines, args.rigid_prediction)
    if args.rigid_com:
        rigid_com_table(engines, args.rigid_com, {**kv500, **(STIFF_VARIANTS if args.stiff_contact else {})})
    if args.inside_check:
        inside_table(engines, [c.strip() for c in args.inside_check.split(",")])
    if args.step_prediction:
        step_prediction_table(engines, kv500, args.step_prediction)
    if args.dither:
        dither_table(engines, args.dither, ["xy".index(a.strip()) for a in args.axes.split(",")], args.walk, args, kv500)


if __name__ == "__main__":
    main()
