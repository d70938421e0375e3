"""--slip-events (--noslip): where a run's summary slip and friction ratio occur."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import library_scenario, sim_settings
from wholebody.analysis.foot_load import loaded_intervals


def slip_events_table(engines: list[str], scenarios: list[str], variants: dict | None = None) -> None:
    """Per library scenario and engine, as written (and MuJoCo with ``variants``' settings): the
    loaded interval holding the summary's slip and the one holding its friction ratio
    (:func:`loaded_intervals`), beside the summary's figures, and the largest ratio while a foot
    carries more than 200 N."""
    from wholebody.scenario.runner import TalosRun

    print("| scenario | engine | summary slip [mm] / friction ratio | slip: foot, loaded interval [s], at [ms] after its start | "
          "slip reached below 200 N (landing) / creep above 200 N [mm] | peak ratio: foot, loaded interval [s], "
          "at [ms] after its start / before its end | normal force there [N] | from the nearest planned event of that foot [ms] | largest ratio above 200 N (foot, at [s]) |")
    print("|---|---|---|---|---|---|---|---|---|")
    runs = [(e, "", None) for e in engines] + [("mujoco", f" ({n})", ov) for n, ov in (variants or {}).items()]
    for name in scenarios:
        for engine, vname, ov in runs:
            settings = sim_settings(engine, ov)
            run = TalosRun(library_scenario(name, engine), sim_settings=settings)
            weight_n = float(run.params.mass_kg * run.settings.gravity_mps2)
            result = run.run_to_end()
            planned = getattr(run.controller, "planned_contact", None)
            ts, c = result.timeseries, result.summary["contact"]
            nv = len(ts["time_s"])
            if result.summary["fell"] and result.summary["fall_time_s"] is not None:
                nv = int(np.searchsorted(ts["time_s"], result.summary["fall_time_s"], side="right"))
            rows = loaded_intervals({k: v[:nv] for k, v in ts.items()}, weight_n, planned)
            rs = max(rows, key=lambda r: r["slip_mm"])
            rr = max(rows, key=lambda r: r["ratio"])
            ev = "-" if rr["ratio_from_event_ms"] is None else f"{rr['ratio_from_event_ms']:+d} ({rr['event']})"
            rh = max((r for r in rows if np.isfinite(r["heavy_ratio"])), key=lambda r: r["heavy_ratio"])
            print(f"| {name} | {engine}{vname} | {1e3 * c['max_slip_m']:.3f} / {c['peak_friction_ratio']:.3f} | "
                  f"{rs['side']}, {rs['start_s']:.3f}-{rs['end_s']:.3f}, {rs['slip_mm']:.3f} at {rs['slip_ms']} | "
                  f"{rs['landing_mm']:.3f} / {rs['creep_mm']:.3f} | {rr['side']}, {rr['start_s']:.3f}-{rr['end_s']:.3f}, "
                  f"{rr['ratio']:.3f} at {rr['ratio_after_start_ms']} / {rr['ratio_before_end_ms']} | {rr['ratio_force_n']:.0f} | {ev} | "
                  f"{rh['heavy_ratio']:.3f} ({rh['side']}, {rh['heavy_ratio_s']:.3f}) |", flush=True)
