"""``wholebody replay DIR [--html FILE]``: replay a recorded run (``wholebody run ... --out DIR``)
in a live meshcat viewer on 127.0.0.1, or write a self-contained static HTML animation."""

from __future__ import annotations

import argparse


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replay", help="replay a recorded run in meshcat (live on 127.0.0.1, or static HTML)",
        description="Replay a run recorded with `wholebody run SCENARIO --out DIR`: the robot's meshes, "
                    "the measured ZMP, the support polygon and the push arrow.",
    )
    p.add_argument("run_dir", metavar="DIR", help="directory written by `wholebody run ... --out DIR`")
    p.add_argument("--html", metavar="FILE", help="write a self-contained static HTML animation instead of serving")
    p.add_argument("--fps", type=float, default=30.0, help="animation frame rate (default 30)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..exceptions import ParameterError
    from ..record.replay import serve_live, write_html

    if not args.fps > 0:
        raise ParameterError("fps", f"must be > 0, got {args.fps}")
    if args.html:
        info = write_html(args.run_dir, args.html, fps=args.fps)
        print(f"wrote {args.html}: {info.n_frames} frames at {info.fps:g} fps over {info.duration_s:.3f} s")
        return 0
    serve_live(args.run_dir, fps=args.fps, announce=lambda line: print(line, flush=True))
    return 0
