"""The ``wholebody`` command: thin subcommands that parse, call the package, print.

Each subcommand lives in its own module of this package with two functions,
``add_parser(subparsers)`` and ``main(args) -> int``. Errors the user can fix
(:class:`~wholebody.exceptions.ParameterError`) print one line and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..exceptions import ParameterError, WholebodyError

SUBCOMMANDS = ("synth", "reproduce", "run", "compare", "replay", "report", "sweep")
"""Subcommand module names, in the order ``wholebody --help`` lists them."""

EXIT_USAGE = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="wholebody",
        description="Robust LIPM balance control (LMI) validated on a full-body Talos in PyBullet.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue  # subcommand not built yet
            raise
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    try:
        return int(args.func(args) or 0)
    except ParameterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except WholebodyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
