"""--dither: the measured plant from the commanded CoM (or ZMP) to the measured ZMP and CoM."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import LIBRARY, STAND, WALK, sim_settings
from wholebody.analysis.frequency_response import frequency_response
from wholebody.analysis.contact_phases import support_phase_masks
from wholebody.analysis.multisine import FREQS_HZ, dither_signal


def dithered_run(engine: str, where: str, axis: int, dither, walk: bool, duration_s: float,
                 sim_overrides: dict | None = None) -> dict:
    """One run with ``dither(t)`` (m) added on ``axis`` to the controller's CoM target
    (``where='com'``: the IK target; the record's ``com_cmd_m`` holds it) or to the tracking
    law's ZMP command u (``where='zmp'``: before the inner loop's clamp; ``zmp_cmd_m`` holds it).
    ``dither=None``: the baseline. Standing (robust, :data:`STAND`) or the walk (:data:`WALK`,
    its push removed). Returns the timeseries."""
    from dataclasses import replace

    from wholebody.scenario.loader import load_scenario, load_scenario_text
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    if walk:
        data = scenario_to_dict(load_scenario(LIBRARY / f"{WALK}.yaml"))
        data["pushes"] = []
        data["duration_s"] = float(duration_s)
        sc = with_engine(validate_scenario(data), engine)
    else:
        sc = load_scenario_text(STAND.format(engine=engine, duration_s=duration_s, controller="robust"))
    settings = sim_settings(engine, sim_overrides)
    run = TalosRun(sc, sim_settings=settings)
    dt = run.dt
    if dither is not None and where == "com":
        step = run.controller.step

        def dithered_step(state):
            targets = step(state)
            com = np.array(targets.com_in_world_m, dtype=float)
            com[axis] += dither(state.time_s + dt)  # acts (and is recorded) at the next step
            return replace(targets, com_in_world_m=com)

        run.controller.step = dithered_step
    elif dither is not None and where == "zmp":
        law = run.controller.law

        class _DitheredLaw:
            def zmp_command(self, mu, phi, x_hat):
                u = np.array(law.zmp_command(mu, phi, x_hat), dtype=float)
                u[axis] += dither(run.sensors_time_s + dt)
                return u

            def __getattr__(self, name):
                return getattr(law, name)

        run.sensors_time_s = 0.0
        read = run.sensors.read

        def read_and_keep_time():
            m = read()
            run.sensors_time_s = m.time_s
            return m

        run.sensors.read = read_and_keep_time
        run.controller.law = _DitheredLaw()
    elif dither is not None:
        raise ValueError(f"where must be 'com' or 'zmp', not {where!r}")
    return run.run_to_end().timeseries


def plant_response(engine: str, where: str, axis: int, walk: bool, duration_s: float, start_s: float,
                   fit_from_s: float, amplitude_m: float, low_amplitude_m: float, freqs_hz: np.ndarray,
                   sim_overrides: dict | None = None) -> dict:
    """Baseline and dithered run; per support phase (walk) or over the quiet window (standing) the
    responses of the measured ZMP and the measured CoM to the commanded CoM (``where='com'``,
    P_zmp, P_com) or of the measured ZMP to the commanded ZMP (``where='zmp'``, T)."""
    base = dithered_run(engine, where, axis, None, walk, duration_s, sim_overrides)
    dith = dithered_run(engine, where, axis,
                        lambda t: float(dither_signal(np.array([t]), freqs_hz, amplitude_m, low_amplitude_m, start_s)[0]),
                        walk, duration_s, sim_overrides)
    n = min(len(base["time_s"]), len(dith["time_s"]))
    t = dith["time_s"][:n]
    r = dither_signal(t, freqs_hz, amplitude_m, low_amplitude_m, start_s)
    inp = "com_cmd_m" if where == "com" else "zmp_cmd_m"
    du = dith[inp][:n, axis] - base[inp][:n, axis]
    dz = dith["zmp_contacts_m"][:n, axis] - base["zmp_contacts_m"][:n, axis]
    dc = dith["com_meas_m"][:n, axis] - base["com_meas_m"][:n, axis]
    phases = support_phase_masks({k: v[:n] for k, v in dith.items()}, fit_from_s)
    out = {}
    for name in (("single", "double") if walk else ("all",)):
        mask, seg = phases[name]
        keep = freqs_hz >= (5.0 if walk else 0.0)
        f = freqs_hz[keep]
        z = frequency_response(r, du, dz, t, f, mask, seg)
        c = frequency_response(r, du, dc, t, f, mask, seg)
        out[name] = {"freqs_hz": f, "P_zmp": z["P"], "P_com": c["P"], "U_over_R": z["U_over_R"],
                     "samples": int(mask.sum())}
    return out


def dither_table(engines: list[str], where: str, axes: list[int], walk: bool, args, variants: dict) -> None:
    what = "measured ZMP / commanded CoM [m/m], arg [deg]; measured CoM / commanded CoM" if where == "com" \
        else "T = measured ZMP / commanded ZMP u, arg [deg]; measured CoM / u"
    print(f"| engine | settings | axis | phase | f [Hz] | {what} | abs(1 - T) | commanded / dither |")
    print("|---|---|---|---|---|---|---|---|")
    runs = [(e, "default", None) for e in engines] + [("mujoco", n, ov) for n, ov in variants.items()]
    for engine, vname, ov in runs:
        for axis in axes:
            res = plant_response(engine, where, axis, walk, args.duration, args.start, args.fit_from,
                                 1e-6 * args.amplitude_um, 1e-6 * args.low_amplitude_um, FREQS_HZ, ov)
            for phase, r in res.items():
                for i, f in enumerate(r["freqs_hz"]):
                    pz, pc, ur = r["P_zmp"][i], r["P_com"][i], r["U_over_R"][i]
                    print(f"| {engine} | {vname} | {'xy'[axis]} | {phase} ({r['samples']}) | {f:g} | "
                          f"{abs(pz):.3g}, {np.degrees(np.angle(pz)):.1f}; {abs(pc):.3g}, {np.degrees(np.angle(pc)):.0f} | "
                          f"{abs(1.0 - pz):.3g} | {abs(ur):.2f} |", flush=True)
