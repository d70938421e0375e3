"""--step-prediction, --rigid-prediction: standing rectangles predicted from a measured force step."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import compare_scenario, library_scenario, sim_settings, step_per_newton
from wholebody.analysis.step_response import predict_rectangle, rms_split


def unit_step_response(engine: str, axis: int, force_n: float = 10.0, start_s: float = 1.0,
                       sim_overrides: dict | None = None) -> dict:
    """Per newton of a force step at the CoM (``force_n`` against the unforced baseline, standing):
    measured ZMP - commanded ZMP (``e``), measured ZMP (``p``), commanded ZMP (``u``) on ``axis``,
    from the first sample the force acts (index 0) on."""
    s = step_per_newton(engine, axis, force_n, ("zmp_contacts_m", "zmp_cmd_m"), start_s, sim_overrides=sim_overrides)
    out = {"p": s["zmp_contacts_m"], "u": s["zmp_cmd_m"]}
    out["e"] = out["p"] - out["u"]
    return out


RECTANGLES = {"stand_push_x_rectangle": (0, 60.0), "stand_push_y_rectangle": (1, 80.0)}
"""Library standing rectangles (0.1 s at 1.0 s, at the CoM): axis, force [N]."""


def step_prediction_table(engines: list[str], variants: dict, force_n: float) -> None:
    """The library rectangles' commanded-vs-measured error predicted from each engine's measured
    unit step response (a ``force_n`` step; linear superposition) beside the run itself."""
    from wholebody.scenario.runner import run_scenario

    print(f"| scenario | engine | settings | step response per N: e at +1 / +10 / +50 / +99 ms [um/N] | "
          "largest e after the first 5 ms [um/N] (at [ms]) | "
          f"predicted from the {force_n:g} N step: RMS / first 10 ms / rest [mm] | run: RMS / first 10 ms / rest [mm] |")
    print("|---|---|---|---|---|---|---|")
    runs = [(e, "default", None) for e in engines] + [("mujoco", n, ov) for n, ov in variants.items()]
    for name, (axis, amp) in RECTANGLES.items():
        for engine, vname, ov in runs:
            s = unit_step_response(engine, axis, force_n, sim_overrides=ov)
            pred = predict_rectangle(s["e"], amp, 100)
            settings = sim_settings(engine, ov)
            ts = run_scenario(library_scenario(name, engine), sim_settings=settings).timeseries
            pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
            e_run = ts["zmp_contacts_m"][pushed, axis] - ts["zmp_cmd_m"][pushed, axis]
            a, b = rms_split(pred), rms_split(e_run)
            pts = " / ".join(f"{1e6 * s['e'][k]:.2f}" for k in (0, 9, 49, 98))
            late = s["e"][5:100]
            kmax = 5 + int(np.argmax(np.abs(late)))
            print(f"| {name} | {engine} | {vname} | {pts} | {1e6 * s['e'][kmax]:.2f} ({kmax + 1}) | {1e3 * a[0]:.3f} / {1e3 * a[1]:.3f} / {1e3 * a[2]:.3f} | "
                  f"{1e3 * b[0]:.3f} / {1e3 * b[1]:.3f} / {1e3 * b[2]:.3f} |", flush=True)


def rigid_prediction_table(engines: list[str], force_n: float) -> None:
    """The rigid posture (no feedback): its measured-ZMP answer to a ``force_n`` x step at the CoM,
    and the compare scenario's 50 N x 0.1 s rectangle (at 2.5 s) predicted from it by superposition
    (force x (s(t) - s(t - 0.1 s))) beside the compare scenario's rigid run: the peak ZMP
    displacement toward the toe from the pre-push mean, its time, and the run's min margin."""
    from wholebody.scenario.runner import run_scenario

    print(f"| engine | {force_n:g} N step: ZMP x at +10 / +50 / +100 / +300 ms [um/N] | predicted peak displacement [mm] (at [ms]) | "
          "run: peak displacement [mm] (at [ms]) | run: min margin [mm] |")
    print("|---|---|---|---|---|")
    for engine in engines:
        step = step_per_newton(engine, 0, force_n, ("zmp_contacts_m",), 1.0, 1.8, controller="rigid")["zmp_contacts_m"]
        pred = predict_rectangle(step, 50.0, 100, 400)
        ts = run_scenario(compare_scenario(engine, "rigid")).timeseries
        z = ts["zmp_contacts_m"][:, 0]
        disp = z[2500:2900] - np.mean(z[2400:2500])
        kp, kr = int(np.argmax(pred)), int(np.argmax(disp))
        pts = " / ".join(f"{1e6 * step[k]:.1f}" for k in (9, 49, 99, 299))
        print(f"| {engine} | {pts} | {1e3 * pred[kp]:.2f} ({kp + 1}) | {1e3 * disp[kr]:.2f} ({kr + 1}) | "
              f"{1e3 * float(np.nanmin(ts['support_margin_m'])):.1f} |", flush=True)
