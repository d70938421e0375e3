"""``wholebody synth``: Theorem 1 optimum per axis, certified; JSON contract for other tools.

``wholebody synth --robot paper --json`` prints exactly one JSON object
``{"robot": ..., "axes": {"x": {"sigma_m", "gamma_max", "gamma_certified", "K", "solve_time_s"}, "y": {...}}}``.
"""

from __future__ import annotations

import argparse
import importlib
import json

from ..exceptions import DependencyError, ParameterError
from ..params import ROBOTS_DIR, RobotParams, load_robot_params


def robot_params_for(name: str) -> RobotParams:
    """RobotParams of ``name``: ``paper`` from robots/paper.yaml, others from the full-body model
    (wholebody.body.model, imported lazily)."""
    if name == "paper":
        return load_robot_params("paper")
    if not (ROBOTS_DIR / f"{name}.yaml").is_file():
        available = ", ".join(sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml")))
        raise ParameterError("robot", f"unknown robot {name!r} (available: {available})")
    try:
        model = importlib.import_module("wholebody.body.model")
    except ModuleNotFoundError as exc:
        raise DependencyError(f"robot {name!r} needs the full-body model wholebody.body.model, "
                              f"which is not available ({exc})") from exc
    return model.load_robot_model(name).robot_params()


def synth_report(params: RobotParams, method: str = "one-sdp") -> dict:
    """The JSON object of the CLI contract."""
    from ..synthesis import synthesize_robust

    return {
        "robot": params.name,
        "axes": {axis: synthesize_robust(params, axis, method=method).as_dict() for axis in ("x", "y")},
    }


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("synth", help="Theorem 1: the certified maximum gamma and K per axis",
                              description=__doc__)
    p.add_argument("--robot", default="paper", help="robot name: paper (Table I) or talos (default: paper)")
    p.add_argument("--method", default="one-sdp", choices=("one-sdp", "bisection"),
                   help="one SDP (minimise sigma_gamma^2) or the paper's bisection")
    p.add_argument("--json", action="store_true", help="print one JSON object (the stable contract)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    report = synth_report(robot_params_for(args.robot), method=args.method)
    if args.json:
        print(json.dumps(report))
        return 0
    print(f"robot {report['robot']}: Theorem 1 optimum ({args.method}), certified by the Lyapunov equation (12)")
    print(f"{'axis':<5}{'sigma [m]':>10}{'gamma_max (LMI)':>18}{'gamma_certified':>17}"
          f"{'K':>26}{'solve [ms]':>12}")
    for axis, r in report["axes"].items():
        K = f"[{r['K'][0]:.5f} {r['K'][1]:.5f}]"
        print(f"{axis:<5}{r['sigma_m']:>10.4f}{r['gamma_max']:>18.3f}{r['gamma_certified']:>17.3f}"
              f"{K:>26}{1e3 * r['solve_time_s']:>12.2f}")
    return 0
