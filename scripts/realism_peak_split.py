#!/usr/bin/env python
"""Where a run's peak ZMP error sits, per engine (docs/realism.md "Where the engines disagree"):
the sample of the peak |measured ZMP - mu| (mu the reference ZMP of (8)), split there into the
command's part u - mu and the tracking part measured - u; the peak |u - mu| over the run; the
measured ZMP's content above 20 Hz (RMS) while a push acts and from 0.1 s after the last push.

    python scripts/realism_peak_split.py --axis y --delays 10,20          # 0.9 gamma worst case, oracle
    python scripts/realism_peak_split.py --scenario scripts/scenarios/realism/nominal_3ms_rectangle_y.yaml --axis y
    python scripts/realism_peak_split.py --axis y --delays 0,10,20 \
        --push '{"start_s": 0.5, "duration_s": 2.0, "force_n": [0, 50, 0], "profile": "rectangle"}'   # a held force
"""

from __future__ import annotations

import argparse
import json

import numpy as np

HIGHPASS_HZ = 20.0
WINDOW_S = 0.1
"""The window after a push's first and last sample for the largest |measured - commanded ZMP| [s]."""


def peak_split(ts: dict, axis: str, sigma_m: float, dt_s: float = 0.001) -> dict:
    """The peak |z - mu| of ``ts`` on ``axis`` ('x' or 'y') and its split (see module docstring).

    Returns ``peak_over_sigma``, ``t_peak_s``, ``u_minus_mu_m`` and ``meas_minus_u_m`` at the peak,
    ``peak_abs_u_minus_mu_m``, ``hf_rms_push_m``, ``hf_rms_after_m``, and the largest |measured - u|
    within ``WINDOW_S`` after the first pushed sample and after the last one, ``onset_max_abs_meas_minus_u_m``,
    ``end_max_abs_meas_minus_u_m`` (None without pushes)."""
    from scipy.signal import butter, sosfiltfilt

    i = "xy".index(axis)
    t = np.asarray(ts["time_s"])
    z, mu, u = ts["zmp_contacts_m"][:, i], ts["zmp_ref_m"][:, i], ts["zmp_cmd_m"][:, i]
    e = np.abs(z - mu)
    k = int(np.nanargmax(e))
    pushed = np.any(np.asarray(ts["push_force_n"]) != 0.0, axis=1)
    hp = sosfiltfilt(butter(4, HIGHPASS_HZ, "highpass", fs=1.0 / dt_s, output="sos"), z)
    out = {"peak_over_sigma": float(e[k] / sigma_m), "t_peak_s": float(t[k]),
           "u_minus_mu_m": float(u[k] - mu[k]), "meas_minus_u_m": float(z[k] - u[k]),
           "peak_abs_u_minus_mu_m": float(np.nanmax(np.abs(u - mu))), "hf_rms_push_m": None, "hf_rms_after_m": None,
           "onset_max_abs_meas_minus_u_m": None, "end_max_abs_meas_minus_u_m": None}
    if pushed.any():
        t0, t1 = t[pushed][0], t[pushed][-1]
        for key, w in (("onset", (t >= t0) & (t < t0 + WINDOW_S)), ("end", (t > t1) & (t <= t1 + WINDOW_S))):
            if w.any():
                out[f"{key}_max_abs_meas_minus_u_m"] = float(np.nanmax(np.abs(z[w] - u[w])))
        after = t > t[pushed][-1] + 0.1
        out["hf_rms_push_m"] = float(np.sqrt(np.mean(hp[pushed] ** 2)))
        out["hf_rms_after_m"] = float(np.sqrt(np.mean(hp[after] ** 2))) if after.any() else None
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", help="a scenario file (default: the 0.9 gamma worst case along --axis, 5 s)")
    ap.add_argument("--axis", default="y")
    ap.add_argument("--delays", default=None, help="comma-separated sensing.delay_ms values (oracle), one run each")
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--push", help="JSON: one push replacing the default scenario's (e.g. a held rectangle)")
    a = ap.parse_args()
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario

    if a.scenario:
        base = scenario_to_dict(load_scenario(a.scenario))
    else:
        base = {"robot": "talos", "controller": "robust", "duration_s": 5.0, "gait": {"type": "stand"},
                "pushes": [{"start_s": 0.5, "axis": a.axis, "energy_gamma": 0.9, "profile": "worst_case"}]}
    if a.push:
        base["pushes"] = [json.loads(a.push)]
    delays = [None] if a.delays is None else [int(d) for d in a.delays.split(",")]
    print("| case | engine | peak / sigma at [s] | u - mu there [mm] | measured - u there [mm] | peak abs(u - mu) [mm] | "
          f"ZMP > {HIGHPASS_HZ:g} Hz RMS in the push / after [mm] | max abs(measured - u), {WINDOW_S:g} s after the "
          "push's start / end [mm] | fell |\n|---|---|---|---|---|---|---|---|---|")
    for d in delays:
        for engine in a.engines.split(","):
            data = dict(base, engine=engine)
            if d is not None:
                data["sensing"] = dict(data.get("sensing") or {}, delay_ms=d)
            r = run_scenario(validate_scenario(data))
            s = peak_split(r.timeseries, a.axis, r.summary["zmp"][a.axis]["sigma_m"])
            mm = (lambda v: "-" if v is None else f"{v * 1e3:.2f}")
            name = (a.scenario or (f"push {a.push}" if a.push else f"wc {a.axis}")) + ("" if d is None else f", {d} ms")
            print(f"| {name} | {engine} | {s['peak_over_sigma']:.3f} at {s['t_peak_s']:.3f} | "
                  f"{s['u_minus_mu_m'] * 1e3:+.1f} | {s['meas_minus_u_m'] * 1e3:+.1f} | {s['peak_abs_u_minus_mu_m'] * 1e3:.1f} | "
                  f"{mm(s['hf_rms_push_m'])} / {mm(s['hf_rms_after_m'])} | "
                  f"{mm(s['onset_max_abs_meas_minus_u_m'])} / {mm(s['end_max_abs_meas_minus_u_m'])} | "
                  f"{'yes' if r.summary['fell'] else 'no'} |",
                  flush=True)


if __name__ == "__main__":
    main()
