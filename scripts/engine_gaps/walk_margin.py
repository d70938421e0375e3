"""--walk-margin: the walk's min support margin at equal times on both engines."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import WALK, library_scenario
from wholebody.analysis.command_margin import command_margin_m
from wholebody.analysis.contact_phases import falling_edges
from wholebody.analysis.law_terms import law_terms


def walk_margin_table(engines: list[str], scenario: str = WALK, compare_at_s: tuple[float, ...] = (3.92, 3.94, 3.96)) -> None:
    """The walk's min support margin per engine: the first lift-off after the push (the measured
    contact flag turning off), the commanded ZMP's margin at the next sample and its smallest value
    in the 0.1 s after, the measured min margin (time, ms after that lift-off, measured - commanded
    ZMP y there), that foot's planned lift-off with the normal force left at it and when the force
    falls below 5 % of the weight, and at ``compare_at_s`` (equal times on both engines) the CoM y error, its velocity
    error and u - mu in y split into the law's position and velocity terms (:func:`law_terms`)."""
    from wholebody.scenario.runner import TalosRun

    print("| engine | lift-off after the push [s] (foot) | commanded margin at the first sample without that contact / its min in the 0.1 s after [mm] | "
          "min margin [mm] (at [s], ms after the lift-off) | commanded margin there / measured - commanded y there [mm] | "
          "at t [s]: CoM y error [mm], velocity error [mm/s]; u - mu y = position + velocity term [mm] | "
          "that foot: planned lift-off [s], its normal force there [N], below 5 % of the weight from [s] |")
    print("|---|---|---|---|---|---|---|")
    for engine in engines:
        run = TalosRun(library_scenario(scenario, engine))
        ts = run.run_to_end().timeseries
        ref, gain = run.controller._reference, run.controller.law.K_y
        t = ts["time_s"]
        n = len(t)
        pushed = np.flatnonzero(np.any(ts["push_force_n"] != 0.0, axis=1))
        offs = []
        for side in ("left", "right"):
            c = np.asarray(ts[f"contact_{side}"], dtype=bool)
            offs += [(int(k), side) for k in falling_edges(c) if k > pushed[0]]
        k_off, side = min(offs)

        window = range(k_off, min(k_off + 100, n))
        cmin = min(command_margin_m(ts, k) for k in window)
        km = int(np.nanargmin(ts["support_margin_m"]))
        pos, vel = law_terms(gain, ts["com_meas_m"][:, 1], ts["com_vel_meas_mps"][:, 1], ref.com_m[:n, 1], ref.com_vel_mps[:n, 1])
        cells = []
        for tt in compare_at_s:
            k = int(np.searchsorted(t, tt))
            cells.append(f"{t[k]:.2f}: {1e3 * (ts['com_meas_m'][k, 1] - ref.com_m[k, 1]):.1f}, "
                         f"{1e3 * (ts['com_vel_meas_mps'][k, 1] - ref.com_vel_mps[k, 1]):.1f}; "
                         f"{1e3 * (ts['zmp_cmd_m'][k, 1] - ref.zmp_m[k, 1]):.1f} = {1e3 * pos[k]:.1f} + {1e3 * vel[k]:.1f}")
        weight_n = float(run.params.mass_kg * run.settings.gravity_mps2)
        plan = np.asarray(run.controller.planned_contact[side][:n], dtype=bool)
        planned_offs = falling_edges(plan)
        # the plan's lift-off nearest the contact's (a released foot can leave before its plan)
        j = int(planned_offs[np.argmin(np.abs(planned_offs - k_off))])
        fz = ts[f"force_{side}_n"][:, 2]
        k5 = int(np.flatnonzero(fz[:k_off + 1] >= 0.05 * weight_n)[-1]) + 1  # below 5 % from here to the lift-off
        print(f"| {engine} | {t[k_off]:.3f} ({side}) | {1e3 * command_margin_m(ts, k_off):.1f} / {1e3 * cmin:.1f} | "
              f"{1e3 * ts['support_margin_m'][km]:.1f} ({t[km]:.3f}, {int(round(1e3 * (t[km] - t[k_off])))}) | "
              f"{1e3 * command_margin_m(ts, km):.1f} / {1e3 * (ts['zmp_contacts_m'][km, 1] - ts['zmp_cmd_m'][km, 1]):.1f} | {'; '.join(cells)} | "
              f"{t[j]:.3f}, {fz[j - 1]:.0f}, {t[k5]:.3f} |", flush=True)
