"""``wholebody reproduce --out DIR``: the paper's Section IV on the LIPM (Figs. 2-6, Tables II-III)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .synth import robot_params_for


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("reproduce", help="reproduce Figs. 2-6 and Tables II-III on the LIPM",
                              description=__doc__)
    p.add_argument("--out", required=True, type=Path, help="output directory (created)")
    p.add_argument("--robot", default="paper", help="robot name (default: paper)")
    p.add_argument("--seeds", type=int, default=200, help="random forces per energy level and axis (default 200)")
    p.add_argument("--seed", type=int, default=0, help="random generator seed (default 0)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..reproduce import reproduce, summary_dict, write_outputs

    rep = reproduce(robot_params_for(args.robot), n_seeds=args.seeds, seed=args.seed)
    files = write_outputs(rep, args.out)
    summary = summary_dict(rep)
    for axis, a in summary["axes"].items():
        wc, rnd = a["worst_case_peak_over_sigma"], a["random_max_peak_over_sigma"]
        print(f"{axis}: gamma {a['gamma_certified']:.2f}, K [{a['K'][0]:.5f} {a['K'][1]:.5f}]; worst case peak/sigma "
              f"{wc['1gamma']:.6f} at gamma, {wc['2gamma']:.6f} at 2 gamma; random max peak/sigma "
              f"{rnd['1gamma']:.4f} at gamma, {rnd['2gamma']:.4f} at 2 gamma "
              f"({100 * a['random_fraction_exceeding_sigma']['2gamma']:.0f}% exceed)")
    print(f"wrote {len(files)} files to {args.out}")
    return 0
