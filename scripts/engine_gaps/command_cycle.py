"""--command-cycle: the compare scenario's 500 Hz alternation of the commanded ZMP and its clamp."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import compare_scenario, sim_settings
from wholebody.analysis.command_margin import command_margin_m
from wholebody.analysis.zmp_jumps import command_cycle, running_median


def command_cycle_table(engines: list[str], controller: str, variants: dict) -> None:
    """The compare scenario with ``controller`` per engine: on each axis the fraction of samples
    where the commanded ZMP alternates at 500 Hz (:func:`command_cycle`), where it sits within 1 mm
    of the inner loop's clamp (the support polygon shrunk by 10 mm), the first commanded samples,
    and the measured ZMP's 11 ms running median just before the first push."""
    from wholebody.scenario.runner import run_scenario

    print("| controller | engine | axis | 500 Hz alternation of u [fraction of samples] | u at the clamp [fraction] | "
          "u, first 14 samples [mm] | measured ZMP before the push, running median [mm] | peak / sigma |")
    print("|---|---|---|---|---|---|---|---|")
    runs = [(e, "", None) for e in engines] + [("mujoco", f" ({n})", ov) for n, ov in variants.items()]
    for engine, vname, ov in runs:
        settings = sim_settings(engine, ov)
        result = run_scenario(compare_scenario(engine, controller), sim_settings=settings)
        ts, summ = result.timeseries, result.summary
        u = ts["zmp_cmd_m"]
        ok = np.all(np.isfinite(u), axis=1)
        clamp = []
        for k in np.flatnonzero(ok):
            clamp.append(abs(command_margin_m(ts, k) - 0.01) < 1e-3)
        for a, name in enumerate("xy"):
            first = " ".join(f"{1e3 * v:.0f}" for v in u[1:15, a])
            before = 1e3 * float(running_median(ts["zmp_contacts_m"][:, a])[990])
            z = summ["zmp"][name]
            print(f"| {controller} | {engine}{vname} | {name} | {command_cycle(u[ok, a]):.3f} | {np.mean(clamp):.3f} | {first} | "
                  f"{before:.1f} | {z['peak_error_m'] / z['sigma_m']:.3f} |", flush=True)
