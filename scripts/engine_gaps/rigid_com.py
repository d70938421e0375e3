"""--rigid-com: the rigid posture's CoM error in the compare scenario, predicted and split feet / joints."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import compare_scenario, sim_settings, step_per_newton
from wholebody.analysis.com_split import com_split
from wholebody.analysis.step_response import predict_rectangle


COMPARE_PUSHES = {0: (2500, 50.0), 1: (1000, 60.0)}
"""The compare scenario's 0.1 s rectangles: axis -> (first pushed sample at 1 ms, force [N])."""


def rigid_com_run(engine: str, force_n: float, sim_overrides: dict | None = None) -> dict:
    """The rigid posture's CoM error in the compare scenario (c~ inf of the comparison table,
    max abs(CoM measured - reference)) per axis, its time, the same predicted from a ``force_n``
    step response of the measured CoM (the error before the push plus force x (s(t) - s(t - 0.1 s))),
    and the run's displacement at the peak split into the feet's motion and the joints' (:func:`com_split`)."""
    from wholebody.body.model import load_robot_model
    from wholebody.scenario.runner import run_scenario

    settings = sim_settings(engine, sim_overrides)
    ts = run_scenario(compare_scenario(engine, "rigid"), sim_settings=settings).timeseries
    err = ts["com_meas_m"][:, :2] - ts["com_ref_m"][:, :2]
    model = load_robot_model("talos")
    out = {}
    for axis, (k0, amp) in COMPARE_PUSHES.items():
        step = step_per_newton(engine, axis, force_n, ("com_meas_m",), 1.0, 1.5, sim_overrides, "rigid")["com_meas_m"]
        pred = err[k0 - 1, axis] + predict_rectangle(step, amp, 100, 400)
        win = err[k0:k0 + 400, axis]
        kr, kp = int(np.argmax(np.abs(win))), int(np.argmax(np.abs(pred)))
        split = com_split(model, ts["q_pin"], k0 - 1, k0 + kr)
        k_all = int(np.argmax(np.abs(err[:, axis])))
        out[axis] = {"inf_mm": 1e3 * float(abs(err[k_all, axis])), "inf_time_s": float(ts["time_s"][k_all]),
                     "run_peak_mm": 1e3 * float(win[kr]), "run_peak_ms": kr + 1,
                     "pred_peak_mm": 1e3 * float(pred[kp]), "pred_peak_ms": kp + 1,
                     "step_um_per_n": [1e6 * float(step[k]) for k in (9, 49, 99, 299)],
                     "contact_mm": 1e3 * float(split["contact"][axis]), "joints_mm": 1e3 * float(split["joints"][axis])}
    return out


STIFF_CONTACT = {"contact_solref": (0.003, 1.0), "contact_solimp": (0.95, 0.99, 0.001, 0.5, 2.0)}

STIFF_VARIANTS = {"solref 0.003, solimp 0.95-0.99": STIFF_CONTACT, "kv 2000": {"servo_damping_nms": 2000.0},
                  "kv 2000, solref 0.003, solimp 0.95-0.99": {**STIFF_CONTACT, "servo_damping_nms": 2000.0}}
"""MuJoCo with its contact stiffened, its servos stiffened (kp = kv / 10 ms: 2e5), and both."""


def rigid_com_table(engines: list[str], force_n: float, variants: dict) -> None:
    print(f"| engine | settings | axis | c~ inf [mm] (at [s]) | {force_n:g} N step: CoM at +10 / +50 / +100 / +300 ms [um/N] | "
          "predicted peak [mm] (at [ms] after the onset) | run: peak [mm] (at [ms]) | run's peak split: feet on the floor / joints [mm] |")
    print("|---|---|---|---|---|---|---|---|")
    runs = [(e, "default", None) for e in engines] + [("mujoco", n, ov) for n, ov in variants.items()]
    for engine, vname, ov in runs:
        r = rigid_com_run(engine, force_n, ov)
        for axis in (0, 1):
            a = r[axis]
            pts = " / ".join(f"{v:.2f}" for v in a["step_um_per_n"])
            print(f"| {engine} | {vname} | {'xy'[axis]} | {a['inf_mm']:.3f} ({a['inf_time_s']:.3f}) | {pts} | "
                  f"{a['pred_peak_mm']:.3f} ({a['pred_peak_ms']}) | {a['run_peak_mm']:.3f} ({a['run_peak_ms']}) | "
                  f"{a['contact_mm']:.3f} / {a['joints_mm']:.3f} |", flush=True)
