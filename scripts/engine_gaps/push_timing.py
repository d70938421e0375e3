"""--push-timing: the walk's push start moved against the swing foot's touchdown."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import LIBRARY, WALKS
from wholebody.analysis.contact_phases import touchdowns
from wholebody.analysis.zmp_jumps import running_median


TRANSIENT_S = 0.05
"""The touchdown transient left out of the 'clean' commanded-vs-measured RMS (s after contact)."""


def moved_push_run(scenario: str, engine: str, push_start_s: float | None, duration_s: float | None = None,
                   controller_options: dict | None = None):
    """The library ``scenario`` on ``engine`` with its (first) push moved to ``push_start_s`` (None:
    as written), its duration replaced by ``duration_s`` and ``controller_options`` merged into its
    own (None: as written); returns the runner's result and the push's start (s)."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    data = scenario_to_dict(load_scenario(LIBRARY / f"{scenario}.yaml"))
    if push_start_s is not None:
        data["pushes"][0]["start_s"] = float(push_start_s)
    if duration_s is not None:
        data["duration_s"] = float(duration_s)
    if controller_options:
        data["controller_options"] = {**(data.get("controller_options") or {}), **controller_options}
    return run_scenario(with_engine(validate_scenario(data), engine)), float(data["pushes"][0]["start_s"])


def push_timing_run(scenario: str, engine: str, push_start_s: float | None, duration_s: float | None = None) -> dict:
    """One walk run with its (first) push moved to ``push_start_s`` (None: as written), for the
    scenario's duration (or ``duration_s``; the walk's reference depends on the run's duration, so
    a shortened run is not the same walk). Returns the push start, the touchdown of a
    swing foot nearest before or inside the push (s), the summary's peak y / sigma_y and its time,
    the commanded-vs-measured ZMP RMS during the push (x, y) and the same RMS with the first
    ``TRANSIENT_S`` after every touchdown inside the push left out."""
    result, start_s = moved_push_run(scenario, engine, push_start_s, duration_s)
    ts, s = result.timeseries, result.summary
    t = ts["time_s"]
    pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
    k0 = int(np.flatnonzero(pushed)[0])
    downs = touchdowns(ts)
    near = downs[(downs <= np.flatnonzero(pushed)[-1])]
    td = int(near[np.argmin(np.abs(near - k0))]) if near.size else -1
    d = ts["zmp_contacts_m"][:, :2] - ts["zmp_cmd_m"][:, :2]
    clean = pushed.copy()
    for k in downs:
        clean[k:k + int(round(TRANSIENT_S / (t[1] - t[0])))] = False
    ey = ts["zmp_contacts_m"][:, 1] - ts["zmp_ref_m"][:, 1]
    kp = int(np.nanargmax(np.abs(ey)))
    return {"median_peak_y_sigma": float(np.nanmax(np.abs(running_median(ey)))) / s["zmp"]["y"]["sigma_m"],
            "min_margin_mm": 1e3 * float(np.nanmin(ts["support_margin_m"])),
            "engine": engine, "push_start_s": start_s, "touchdown_s": float(t[td]) if td >= 0 else float("nan"),
            "fell": bool(s["fell"]), "peak_y_sigma": s["zmp"]["y"]["peak_error_m"] / s["zmp"]["y"]["sigma_m"],
            "peak_y_time_s": float(t[kp]),
            "cmd_rms_mm": 1e3 * np.sqrt(np.mean(d[pushed] ** 2, axis=0)),
            "cmd_rms_clean_mm": 1e3 * np.sqrt(np.mean(d[clean] ** 2, axis=0)) if clean.any() else np.full(2, np.nan)}


def push_timing(engines: list[str], offsets_ms: list[float], walks: list[str]) -> None:
    print("| walk | engine | push start [s] | touchdown [s] | push start - touchdown [ms] | fell | peak y / sigma_y (at [s]) | "
          "11 ms running median: peak y / sigma_y | min margin [mm] | "
          "cmd-vs-meas RMS during the push x / y [mm] | same without 50 ms after touchdown x / y [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for walk in walks:
        for engine in engines:
            for off in offsets_ms:
                r = push_timing_run(WALKS[walk], engine, 3.7 + 1e-3 * off)
                print(f"| {walk} | {engine} | {r['push_start_s']:.3f} | {r['touchdown_s']:.3f} | "
                      f"{1e3 * (r['push_start_s'] - r['touchdown_s']):+.0f} | {'yes' if r['fell'] else 'no'} | "
                      f"{r['peak_y_sigma']:.3f} ({r['peak_y_time_s']:.3f}) | {r['median_peak_y_sigma']:.3f} | "
                      f"{r['min_margin_mm']:.1f} | {r['cmd_rms_mm'][0]:.2f} / {r['cmd_rms_mm'][1]:.2f} | "
                      f"{r['cmd_rms_clean_mm'][0]:.2f} / {r['cmd_rms_clean_mm'][1]:.2f} |", flush=True)
