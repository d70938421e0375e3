"""--walk-events: the walks as written: commanded-vs-measured RMS, CoP jumps, running medians, min margin."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import WALKS, library_scenario, sim_settings
from wholebody.analysis.command_margin import command_margin_m
from wholebody.analysis.contact_phases import touchdowns
from wholebody.analysis.zmp_jumps import planar_jumps, running_median


def walk_events(scenario: str, engine: str, controller: str | None = None, sim_overrides: dict | None = None) -> dict:
    """A library scenario (the walk; any with a push) on one engine as written (``controller``:
    another controller; ``sim_overrides``: engine settings fields): the commanded-vs-measured RMS during the push per axis,
    its 3 largest samples (value, ms after the last touchdown before them) and the RMS without
    them; one-sample ZMP jumps (> :data:`JUMP_M`, either axis) over the run and within 0.3 s of the
    push start; the peak y error raw and of the :data:`MEDIAN_SAMPLES` running median; the min
    support margin and whether a jump lies within 3 samples of it."""
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario

    sc = library_scenario(scenario, engine)
    if controller is not None:
        data = scenario_to_dict(sc)
        data["controller"] = controller
        sc = validate_scenario(data)
    settings = sim_settings(engine, sim_overrides)
    result = run_scenario(sc, sim_settings=settings)
    ts, s = result.timeseries, result.summary
    t = ts["time_s"]
    pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
    k0 = int(np.flatnonzero(pushed)[0])
    downs = touchdowns(ts)
    d = ts["zmp_contacts_m"][:, :2] - ts["zmp_cmd_m"][:, :2]
    idx = np.flatnonzero(pushed)
    out = {"engine": engine, "fell": bool(s["fell"]), "touchdowns_s": t[downs]}
    for a, name in enumerate("xy"):
        v = d[idx, a]
        top = np.argsort(np.abs(v))[::-1][:3]
        since = [int(idx[j] - downs[downs <= idx[j]][-1]) if np.any(downs <= idx[j]) else -1 for j in top]
        out[f"cmd_rms_{name}_mm"] = 1e3 * float(np.sqrt(np.mean(v ** 2)))
        out[f"top3_{name}"] = [(1e3 * float(v[j]), ms) for j, ms in zip(top, since)]
        out[f"cmd_rms_{name}_without_top3_mm"] = 1e3 * float(np.sqrt(np.mean(np.delete(v, top) ** 2)))
    jumps = planar_jumps(ts["zmp_contacts_m"])
    out["jumps_run"] = int(jumps.size)
    out["jumps_push"] = int(np.sum((jumps >= k0) & (jumps < k0 + 300)))
    ey = ts["zmp_contacts_m"][:, 1] - ts["zmp_ref_m"][:, 1]
    sig = s["zmp"]["y"]["sigma_m"]
    med = running_median(ey)
    out["peak_y_sigma"] = float(np.nanmax(np.abs(ey)) / sig)
    out["peak_y_time_s"] = float(t[np.nanargmax(np.abs(ey))])
    out["median_peak_y_sigma"] = float(np.nanmax(np.abs(med)) / sig)
    out["median_peak_y_time_s"] = float(t[np.nanargmax(np.abs(med))])
    for a, name in enumerate("xy"):
        dm = running_median(ts["zmp_contacts_m"][:, a])[idx] - ts["zmp_cmd_m"][idx, a]
        out[f"median_cmd_rms_{name}_mm"] = 1e3 * float(np.sqrt(np.nanmean(dm ** 2)))
    km = int(np.nanargmin(ts["support_margin_m"]))
    out["min_margin_mm"] = 1e3 * float(ts["support_margin_m"][km])
    out["min_margin_time_s"] = float(t[km])
    out["min_margin_at_jump"] = bool(np.any(np.abs(jumps - km) <= 3))
    mm = running_median(ts["support_margin_m"])
    out["median_min_margin_mm"] = 1e3 * float(np.nanmin(mm))
    # the min margin split: the commanded ZMP's margin in the same polygon, minus measured - commanded
    out["cmd_margin_at_min_mm"] = 1e3 * command_margin_m(ts, km) if np.all(np.isfinite(ts["zmp_cmd_m"][km])) else float("nan")
    return out


def walk_events_table(engines: list[str], walks: list[str], controller: str | None = None, variants: dict | None = None,
                      pybullet_variants: dict | None = None) -> None:
    print("| scenario | engine | cmd-vs-meas RMS during the push x / y [mm] | 3 largest samples x [mm] (ms after touchdown) | "
          "RMS without them x / y [mm] | 11 ms running median of the measured ZMP: RMS x / y [mm] | one-sample ZMP jumps > 10 mm: run / first 0.3 s of the push | "
          "peak y / sigma_y (at [s]) | 11 ms running median: peak y / sigma_y (at [s]) | min margin [mm] (at [s], at a jump) | "
          "running median: min margin [mm] | commanded ZMP's margin at the min-margin sample [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    runs = [(e, "", None) for e in engines] + [("mujoco", f" ({n})", ov) for n, ov in (variants or {}).items()]
    runs += [("pybullet", f" ({n})", ov) for n, ov in (pybullet_variants or {}).items()]
    for walk in walks:
        for engine, vname, ov in runs:
            r = walk_events(WALKS.get(walk, walk), engine, controller, ov)
            top = ", ".join(f"{v:.1f} ({ms})" for v, ms in r["top3_x"])
            print(f"| {walk}{'' if controller is None else ', ' + controller} | {engine}{vname} | {r['cmd_rms_x_mm']:.2f} / {r['cmd_rms_y_mm']:.2f} | {top} | "
                  f"{r['cmd_rms_x_without_top3_mm']:.2f} / {r['cmd_rms_y_without_top3_mm']:.2f} | "
                  f"{r['median_cmd_rms_x_mm']:.2f} / {r['median_cmd_rms_y_mm']:.2f} | {r['jumps_run']} / {r['jumps_push']} | "
                  f"{r['peak_y_sigma']:.3f} ({r['peak_y_time_s']:.3f}) | {r['median_peak_y_sigma']:.3f} ({r['median_peak_y_time_s']:.3f}) | "
                  f"{r['min_margin_mm']:.1f} ({r['min_margin_time_s']:.3f}, {'yes' if r['min_margin_at_jump'] else 'no'}) | "
                  f"{r['median_min_margin_mm']:.1f} | {r['cmd_margin_at_min_mm']:.1f} |", flush=True)
