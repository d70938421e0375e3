"""MuJoCo's contact fields (internal force, slip, friction ratio) by a second, independent method.

The summary's ``contact`` entry (:mod:`wholebody.sim.contact_metrics`) is computed on both engines
from the recorded series: the floor force on each foot summed over MuJoCo's contact points
(``efc_force`` rotated by the contact frames) and the sole origin from pinocchio's forward
kinematics of the measured configuration. Here the same scenario is stepped with
:class:`~wholebody.scenario.runner.TalosRun` and, after every step, two other sources are read
from the MuJoCo data:

- the floor force on each foot from the ankle force/torque sensor (the foot's Newton-Euler
  balance, :meth:`MuJoCoBackend.ankle_floor_wrench`: ``cfrc_int`` across the ankle, not the
  contact solver's per-contact forces);
- the sole origin from MuJoCo's own kinematics (``xpos`` of the ``*_sole_link`` body), not
  pinocchio's.

From these the internal force is computed as f_L - a (f_L + f_R), a = f_nL / (f_nL + f_nR)
(algebraically the module's (f_nR f_L - f_nL f_R) / (f_nL + f_nR), written independently), the
loaded intervals from the F/T normal force, the slip as the largest horizontal excursion of the
MuJoCo sole position within a loaded interval, and the friction ratio from the F/T forces.

    python scripts/contact_crosscheck.py                       # the library's MuJoCo-relevant scenarios
    python scripts/contact_crosscheck.py --only walk_8_steps_lateral_push --max-duration 4
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

LIBRARY = Path(__file__).resolve().parent / "scenarios"
SIDES = ("left", "right")
DEFAULT = ("stand_push_y_rectangle", "stand_push_x_rectangle", "worst_case_y_2p5_gamma", "walk_8_steps_lateral_push",
           "stand_push_x_capture_step")


def crosscheck(scenario) -> dict:
    """Run ``scenario`` (engine mujoco) and return the summary's contact fields next to the
    second method's (keys ``*_summary`` and ``*_second``; slip in m, forces in N)."""
    from wholebody.scenario.runner import TalosRun
    from wholebody.sim.contact_metrics import LOADED_FRACTION

    if scenario.engine != "mujoco":
        raise ValueError("crosscheck: the scenario's engine must be mujoco")
    run = TalosRun(scenario)
    b = run.backend
    sole_body = {s: b.link_index_of(run.model.sole_frames[s]) for s in SIDES}
    f_ft = {s: [] for s in SIDES}
    p_mj = {s: [] for s in SIDES}
    try:
        t0 = time.perf_counter()
        for k in range(run.n_steps):
            alive = run.step(k)
            for s in SIDES:
                f_ft[s].append(b.ankle_floor_wrench(s)[0])
                p_mj[s].append(np.array(b.d.xpos[sole_body[s]]))
            if not alive:
                break
        result = run.result(time.perf_counter() - t0)
    finally:
        run.close()
    s = result.summary
    n = len(f_ft["left"])
    if s["fell"] and s["fall_time_s"] is not None:
        n = int(np.searchsorted(result.timeseries["time_s"], s["fall_time_s"], side="right"))
    weight_n = float(run.params.mass_kg * run.settings.gravity_mps2)
    F = {side: np.array(f_ft[side][:n]) for side in SIDES}
    P = {side: np.array(p_mj[side][:n]) for side in SIDES}
    loaded = {side: F[side][:, 2] > LOADED_FRACTION * weight_n for side in SIDES}
    ratio = max(float(np.max(np.hypot(F[side][loaded[side], 0], F[side][loaded[side], 1]) / F[side][loaded[side], 2]))
                for side in SIDES if loaded[side].any())
    both = loaded["left"] & loaded["right"]
    internal = None
    if both.any():
        fl, fr = F["left"][both], F["right"][both]
        a = fl[:, 2] / (fl[:, 2] + fr[:, 2])
        f_int = fl[:, :2] - a[:, None] * (fl[:, :2] + fr[:, :2])
        internal = float(np.max(np.linalg.norm(f_int, axis=1)))
    slip = 0.0
    for side in SIDES:
        on = np.concatenate(([False], loaded[side], [False]))
        starts = np.flatnonzero(on[1:] & ~on[:-1])
        ends = np.flatnonzero(~on[1:] & on[:-1])
        for i, j in zip(starts, ends):
            seg = P[side][i:j, :2]
            slip = max(slip, float(np.max(np.linalg.norm(seg - seg[0], axis=1))))
    ts = result.timeseries
    sole_diff = max(float(np.max(np.abs(ts[f"sole_{side}_m"][:n] - P[side]))) for side in SIDES)
    # xpos after mj_step is the kinematics of the state the step started from (computed before the
    # integration, like the contacts), the series' pinocchio FK that of the new state: one sample apart
    sole_diff_shifted = max(float(np.max(np.abs(ts[f"sole_{side}_m"][:n - 1] - P[side][1:]))) for side in SIDES)
    force_diff = max(float(np.max(np.abs(ts[f"force_{side}_n"][:n] - F[side]))) for side in SIDES)
    c = s["contact"]
    return {"fell": s["fell"], "internal_summary_n": c["peak_internal_force_n"], "internal_second_n": internal,
            "slip_summary_m": c["max_slip_m"], "slip_second_m": slip,
            "friction_summary": c["peak_friction_ratio"], "friction_second": ratio,
            "max_sole_diff_m": sole_diff,
            "max_sole_diff_shifted_m": sole_diff_shifted, "max_force_diff_n": force_diff}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", help="comma-separated scenario names (file stems)")
    ap.add_argument("--max-duration", type=float, help="cut each scenario (the report's shorten)")
    args = ap.parse_args()
    from wholebody.report import shorten
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.schema import with_engine

    names = [w.strip() for w in args.only.split(",")] if args.only else list(DEFAULT)
    print("| scenario | internal force: series / F/T [N] | slip: series / MuJoCo xpos [mm] | friction ratio: series / "
          "F/T | max abs(sole series - xpos) [mm]: same sample / xpos one sample later | max abs(contact - F/T force) [N] |")
    print("|---|---|---|---|---|---|")
    for name in names:
        sc = load_scenario(LIBRARY / f"{name}.yaml")
        if args.max_duration:
            sc = shorten(sc, args.max_duration)
        r = crosscheck(with_engine(sc, "mujoco"))
        print(f"| {name} | {r['internal_summary_n']:.2f} / {r['internal_second_n']:.2f} | "
              f"{1e3 * r['slip_summary_m']:.3f} / {1e3 * r['slip_second_m']:.3f} | "
              f"{r['friction_summary']:.3f} / {r['friction_second']:.3f} | {1e3 * r['max_sole_diff_m']:.2e} / "
              f"{1e3 * r['max_sole_diff_shifted_m']:.1e} | "
              f"{r['max_force_diff_n']:.2f} |", flush=True)


if __name__ == "__main__":
    main()
