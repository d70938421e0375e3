"""``wholebody report --out DIR``: run the library's key scenarios and write one Markdown
validation page (DIR/report.md) with the synthesis table, the LIPM reproduction, the
full-body scenarios and comparison, the theory-to-full-body ratios and the plots."""

from __future__ import annotations

import argparse
import sys


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("report", help="run the key scenarios and write a Markdown validation report",
                              description="Run the library's key scenarios and write one Markdown validation page "
                                          "(DIR/report.md) with its plots.")
    p.add_argument("--out", metavar="DIR", required=True, help="output directory (report.md and plots)")
    p.add_argument("--quick", action="store_true",
                   help="small report: Talos scenarios cut to 1 s, 20 random seeds (for tests and the docs copy)")
    p.add_argument("--scenarios", help="comma-separated library scenario names (default: the key scenarios)")
    p.add_argument("--controllers", help="comma-separated controllers of the comparison (default: all)")
    p.add_argument("--max-duration", type=float, metavar="S", help="cut Talos scenarios to S seconds")
    p.add_argument("--seeds", type=int, help="random forces per axis in the LIPM reproduction (default 100)")
    p.add_argument("--no-cross-engine", action="store_true",
                   help="skip section 3b (each Talos scenario also run on the other engine)")
    p.add_argument("--engine", help="physics engine of every Talos run (pybullet | mujoco; default: the scenario's)")
    p.add_argument("--campaign", action="append", default=[], metavar="DIR",
                   help="campaign result store (the --out DIR of `wholebody sweep`): adds its survival maps and "
                        "admissible energies (repeatable)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from ..exceptions import ParameterError
    from ..report import ReportOptions, write_report

    options = ReportOptions()
    if args.quick:
        options = replace(options, max_duration_s=1.0, n_seeds=20)
    if args.scenarios:
        options = replace(options, scenarios=tuple(s.strip() for s in args.scenarios.split(",") if s.strip()))
    if args.controllers:
        options = replace(options, controllers=tuple(c.strip() for c in args.controllers.split(",") if c.strip()))
    if args.max_duration is not None:
        if not args.max_duration > 0:
            raise ParameterError("max-duration", f"must be > 0, got {args.max_duration}")
        options = replace(options, max_duration_s=args.max_duration)
    if args.seeds is not None:
        if args.seeds < 1:
            raise ParameterError("seeds", f"must be an integer >= 1, got {args.seeds}")
        options = replace(options, n_seeds=args.seeds)
    if args.no_cross_engine:
        options = replace(options, cross_engine=False)
    if args.engine is not None:
        from ..scenario.schema import ENGINES

        if args.engine not in ENGINES:
            raise ParameterError("engine", f"unknown value {args.engine!r} (allowed: {' or '.join(ENGINES)})")
        options = replace(options, engine=args.engine)
    if args.campaign:
        from pathlib import Path

        options = replace(options, campaigns=tuple(Path(d) for d in args.campaign))
    command = ["wholebody", "report", *sys.argv[2:]] if sys.argv[1:2] == ["report"] else None
    path = write_report(args.out, options, log=lambda line: print(line, file=sys.stderr, flush=True),
                        progress=sys.stderr.isatty(), command=command)
    print(f"wrote {path}")
    return 0
