"""--unload-split: a standing y push's x error split by the unloading foot's load."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import LIBRARY
from wholebody.analysis.foot_load import rms_by_load
from wholebody.analysis.zmp_jumps import planar_jumps, running_median


def unload_split_table(engines: list[str], scenario: str, times_s: list[float]) -> None:
    """A standing scenario with a y push (the 2.5 gamma_y worst case), per engine: the x
    commanded-vs-measured RMS during the push split by the unloading (right) foot's load
    (:func:`rms_by_load`), when that foot first carries less than 5 % of the weight, the x peak error
    (raw, at a CoP jump or not, and of the running median), and at ``times_s`` the total measured
    ZMP y with each foot's load and CoP y in its sole (the split of the load between the feet)."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import with_engine

    print("| engine | cmd-vs-meas RMS x during the push [mm] | right foot < 200 N: samples, RMS x [mm] | >= 200 N: samples, RMS x [mm] | "
          "right foot below 5 % of the weight from [s] | peak x / sigma_x (at [s], at a jump) | running median: peak x / sigma_x | "
          "at t [s]: ZMP y [mm]; right foot load [N]; CoP y in the sole left / right [mm] |")
    print("|---|---|---|---|---|---|---|---|")
    for engine in engines:
        run = TalosRun(with_engine(load_scenario(LIBRARY / f"{scenario}.yaml"), engine))
        weight_n = float(run.params.mass_kg * run.settings.gravity_mps2)
        result = run.run_to_end()
        ts, summ = result.timeseries, result.summary
        t = ts["time_s"]
        pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
        d = ts["zmp_contacts_m"][:, 0] - ts["zmp_cmd_m"][:, 0]
        fr = ts["force_right_n"][:, 2]
        split = rms_by_load(d, fr, pushed & np.isfinite(d))
        low = np.flatnonzero(fr < 0.05 * weight_n)
        ex = ts["zmp_contacts_m"][:, 0] - ts["zmp_ref_m"][:, 0]
        sig = summ["zmp"]["x"]["sigma_m"]
        k = int(np.nanargmax(np.abs(ex)))
        jumps = planar_jumps(ts["zmp_contacts_m"])
        med = running_median(ex)
        cells = []
        for tt in times_s:
            j = int(np.searchsorted(t, tt))
            cells.append(f"{t[j]:.1f}: {1e3 * ts['zmp_contacts_m'][j, 1]:.1f}; {fr[j]:.0f}; "
                         f"{1e3 * (ts['cop_left_m'][j, 1] - ts['sole_left_m'][j, 1]):.1f} / {1e3 * (ts['cop_right_m'][j, 1] - ts['sole_right_m'][j, 1]):.1f}")
        rms = 1e3 * float(np.sqrt(np.mean(d[pushed & np.isfinite(d)] ** 2)))
        print(f"| {engine} | {rms:.3f} | {split['below'][0]}, {1e3 * split['below'][1]:.3f} | {split['above'][0]}, {1e3 * split['above'][1]:.3f} | "
              f"{t[low[0]] if low.size else float('nan'):.3f} | {abs(ex[k]) / sig:.3f} ({t[k]:.3f}, {'yes' if np.any(np.abs(jumps - k) <= 3) else 'no'}) | "
              f"{float(np.nanmax(np.abs(med))) / sig:.3f} | {'; '.join(cells)} |", flush=True)
