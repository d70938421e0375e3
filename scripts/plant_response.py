"""The plant each engine presents to the controller, and what the cross-engine gaps of the walk
come from (docs/engines.md, "Disagreements, each explained").

Two measurements:

- ``--push-timing``: the walk with the lateral push (``walk_8_steps_lateral_push`` and its 3 ms
  oracle variant) with the push start moved in steps, per engine. Every run records the swing
  foot's touchdown before / during the push (the contact flag turning on); the peak y error and the
  commanded-vs-measured ZMP RMS during the push are printed against the push start *relative to
  that touchdown*. If the engines' curves agree at equal relative timing, the gap at the scenario's
  nominal start is the touchdown time, not the response to the push.
- ``--dither``: the measured plant from the commanded CoM (the IK target) to the measured ZMP and
  to the measured CoM, per axis: a multisine dither (one component per frequency) is added to the
  controller's CoM target; the same run without the dither is the baseline, so the difference of
  the two deterministic runs is the answer to the dither alone. Closed-loop identification by the
  indirect method: P = Y / U with Y (measured ZMP or CoM) and U (the commanded CoM actually sent,
  dither plus the controller's reaction) both fitted at the dither frequencies against the
  dither (:func:`frequency_response`). Also T = (measured ZMP) / (commanded ZMP u) if the
  controller commands one. Windows: quiet standing, or the walk's single / double support.

    python scripts/plant_response.py --push-timing
    python scripts/plant_response.py --dither --engines pybullet,mujoco --axes x,y
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

LIBRARY = Path(__file__).resolve().parent / "scenarios"


def rising_edges(flag: np.ndarray) -> np.ndarray:
    """Sample indices where a boolean series turns True (a touchdown in a contact flag)."""
    f = np.asarray(flag, dtype=bool)
    return np.flatnonzero(f[1:] & ~f[:-1]) + 1


def fit_sinusoids(y: np.ndarray, t_s: np.ndarray, freqs_hz: np.ndarray, mask: np.ndarray | None = None,
                  segments: np.ndarray | None = None) -> np.ndarray:
    """Least-squares phasors of ``y`` at ``freqs_hz`` over the samples in ``mask``: y ~ sum_k
    Re(Y_k exp(i 2 pi f_k t)) + a constant and a linear trend per segment (``segments``: an integer
    label per sample, e.g. one per support phase, so windows that are not contiguous can be fitted
    together). Returns the complex amplitudes Y_k (same units as y)."""
    y = np.asarray(y, dtype=float)
    t = np.asarray(t_s, dtype=float)
    m = np.ones(len(y), dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    seg = np.zeros(len(y), dtype=int) if segments is None else np.asarray(segments, dtype=int)
    cols = []
    for f in freqs_hz:
        w = 2.0 * np.pi * f * t
        cols += [np.cos(w), -np.sin(w)]
    for s in np.unique(seg[m]):
        ind = (seg == s).astype(float)
        tc = t - np.mean(t[m & (seg == s)])
        cols += [ind, ind * tc]
    A = np.stack(cols, axis=1)[m]
    coef, *_ = np.linalg.lstsq(A, y[m], rcond=None)
    n = len(freqs_hz)
    return coef[0:2 * n:2] + 1j * coef[1:2 * n:2]


def frequency_response(r: np.ndarray, u: np.ndarray, y: np.ndarray, t_s: np.ndarray, freqs_hz: np.ndarray,
                       mask: np.ndarray | None = None, segments: np.ndarray | None = None) -> dict:
    """Indirect closed-loop estimate of the plant u -> y at ``freqs_hz``: both u (the input actually
    applied: excitation ``r`` plus the loop's reaction) and y are fitted against the excitation's
    frequencies and P = Y / U. Returns P, and U / R (how much of the excitation reached u)."""
    R = fit_sinusoids(r, t_s, freqs_hz, mask, segments)
    U = fit_sinusoids(u, t_s, freqs_hz, mask, segments)
    Y = fit_sinusoids(y, t_s, freqs_hz, mask, segments)
    return {"P": Y / U, "U_over_R": U / R, "R": R, "U": U, "Y": Y}


WALKS = {"0 ms": "walk_8_steps_lateral_push", "3 ms": "realism/oracle_3ms_walk_8_steps_lateral_push",
         "nominal 3 ms": "realism/nominal_3ms_walk_8_steps_lateral_push"}
"""The walk with the lateral push, undelayed and with 3 ms of oracle sensing delay (docs/realism.md)."""


def push_timing_run(scenario: str, engine: str, push_start_s: float | None, duration_s: float | None = None) -> dict:
    """One walk run with its (first) push moved to ``push_start_s`` (None: as written), for the
    scenario's duration (or ``duration_s``; the walk's reference depends on the run's duration, so
    a shortened run is not the same walk). Returns the push start, the touchdown of a
    swing foot nearest before or inside the push (s), the summary's peak y / sigma_y and its time,
    the commanded-vs-measured ZMP RMS during the push (x, y) and the same RMS with the first
    ``TRANSIENT_S`` after every touchdown inside the push left out."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    data = scenario_to_dict(load_scenario(LIBRARY / f"{scenario}.yaml"))
    push = data["pushes"][0]
    if push_start_s is not None:
        push["start_s"] = float(push_start_s)
    if duration_s is not None:
        data["duration_s"] = float(duration_s)
    result = run_scenario(with_engine(validate_scenario(data), engine))
    ts, s = result.timeseries, result.summary
    t = ts["time_s"]
    pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
    k0 = int(np.flatnonzero(pushed)[0])
    downs = np.sort(np.concatenate([rising_edges(ts["contact_left"]), rising_edges(ts["contact_right"])]))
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
            "engine": engine, "push_start_s": float(push["start_s"]), "touchdown_s": float(t[td]) if td >= 0 else float("nan"),
            "fell": bool(s["fell"]), "peak_y_sigma": s["zmp"]["y"]["peak_error_m"] / s["zmp"]["y"]["sigma_m"],
            "peak_y_time_s": float(t[kp]),
            "cmd_rms_mm": 1e3 * np.sqrt(np.mean(d[pushed] ** 2, axis=0)),
            "cmd_rms_clean_mm": 1e3 * np.sqrt(np.mean(d[clean] ** 2, axis=0)) if clean.any() else np.full(2, np.nan)}


TRANSIENT_S = 0.05
"""The touchdown transient left out of the 'clean' commanded-vs-measured RMS (s after contact)."""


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



JUMP_M = 0.01
"""A one-sample change of the measured ZMP above this is a contact-set switch (a CoP jump)."""
MEDIAN_SAMPLES = 11
"""Running-median width (samples, 11 ms) that removes CoP jumps lasting a few samples."""


def one_sample_jumps(zmp_m: np.ndarray, threshold_m: float = JUMP_M) -> np.ndarray:
    """Indices k where abs(zmp[k] - zmp[k-1]) > ``threshold_m``."""
    z = np.asarray(zmp_m, dtype=float)
    return np.flatnonzero(np.abs(np.diff(z)) > threshold_m) + 1


def running_median(x: np.ndarray, width: int = MEDIAN_SAMPLES) -> np.ndarray:
    """Centered running median (edges: the nearest full window's values repeated by scipy)."""
    from scipy.ndimage import median_filter

    return median_filter(np.asarray(x, dtype=float), size=width, mode="nearest")


def walk_events(scenario: str, engine: str, controller: str | None = None, sim_overrides: dict | None = None) -> dict:
    """A library scenario (the walk; any with a push) on one engine as written (``controller``:
    another controller; ``sim_overrides``: engine settings fields): the commanded-vs-measured RMS during the push per axis,
    its 3 largest samples (value, ms after the last touchdown before them) and the RMS without
    them; one-sample ZMP jumps (> :data:`JUMP_M`, either axis) over the run and within 0.3 s of the
    push start; the peak y error raw and of the :data:`MEDIAN_SAMPLES` running median; the min
    support margin and whether a jump lies within 3 samples of it."""
    from dataclasses import replace

    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine
    from wholebody.sim.engines import default_settings

    sc = with_engine(load_scenario(LIBRARY / f"{scenario}.yaml"), engine)
    if controller is not None:
        data = scenario_to_dict(sc)
        data["controller"] = controller
        sc = validate_scenario(data)
    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
    result = run_scenario(sc, sim_settings=settings)
    ts, s = result.timeseries, result.summary
    t = ts["time_s"]
    pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
    k0 = int(np.flatnonzero(pushed)[0])
    downs = np.sort(np.concatenate([rising_edges(ts["contact_left"]), rising_edges(ts["contact_right"])]))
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
    jumps = np.union1d(one_sample_jumps(ts["zmp_contacts_m"][:, 0]), one_sample_jumps(ts["zmp_contacts_m"][:, 1]))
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
    from wholebody.gait.support_region import signed_margin

    poly = ts["support_polygon_m"][km]
    poly = poly[np.isfinite(poly[:, 0])]
    u = ts["zmp_cmd_m"][km]
    out["cmd_margin_at_min_mm"] = 1e3 * float(signed_margin((float(u[0]), float(u[1])), poly)) \
        if np.all(np.isfinite(u)) and len(poly) >= 3 else float("nan")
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


FREQS_HZ = np.array([1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 22.0, 33.0, 47.0, 68.0, 100.0, 150.0, 220.0, 330.0, 470.0])
"""Dither frequencies (one multisine component each)."""
STAND = """
robot: talos
controller: {controller}
engine: {engine}
duration_s: {duration_s}
gait: {{type: stand}}
"""
WALK = "walk_8_steps_lateral_push"


def dither_signal(t_s: np.ndarray, freqs_hz: np.ndarray, amplitude_m: float, low_amplitude_m: float,
                  start_s: float) -> np.ndarray:
    """The multisine: amplitude ``low_amplitude_m`` below 20 Hz, ``amplitude_m`` from 20 Hz, phases
    spread (Schroeder) so that the components do not add up at one instant; 0 before ``start_s``,
    a 0.1 s ramp after it."""
    t = np.asarray(t_s, dtype=float)
    out = np.zeros_like(t)
    n = len(freqs_hz)
    for i, f in enumerate(freqs_hz):
        a = low_amplitude_m if f < 20.0 else amplitude_m
        out += a * np.cos(2.0 * np.pi * f * (t - start_s) - np.pi * i * (i + 1) / n)
    return out * np.clip((t - start_s) / 0.1, 0.0, 1.0)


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
    from wholebody.sim.engines import default_settings

    if walk:
        data = scenario_to_dict(load_scenario(LIBRARY / f"{WALK}.yaml"))
        data["pushes"] = []
        data["duration_s"] = float(duration_s)
        sc = with_engine(validate_scenario(data), engine)
    else:
        sc = load_scenario_text(STAND.format(engine=engine, duration_s=duration_s, controller="robust"))
    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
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


def support_phase_masks(ts: dict, start_s: float) -> dict:
    """Masks (and segment labels) of the samples after ``start_s``: 'single' (one foot in
    contact), 'double' (both), 'all'; each contiguous stretch of a phase is one segment."""
    t = ts["time_s"]
    cl, cr = ts["contact_left"].astype(bool), ts["contact_right"].astype(bool)
    late = t >= start_s
    out = {}
    for name, m in (("single", late & (cl ^ cr)), ("double", late & cl & cr), ("all", late)):
        seg = np.cumsum(np.concatenate(([0], (m[1:] != m[:-1]).astype(int))))
        out[name] = (m, seg)
    return out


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



def force_step_run(engine: str, axis: int, force_n: float, start_s: float = 1.0, duration_s: float = 1.5,
                   sim_overrides: dict | None = None, controller: str = "robust") -> dict:
    """Standing (``controller``, :data:`STAND`), a constant force ``force_n`` on ``axis`` from ``start_s`` on,
    applied at the measured CoM on the base link as the runner applies a push (0: the baseline).
    Returns the timeseries."""
    from dataclasses import replace

    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun
    from wholebody.sim.engines import default_settings

    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
    run = TalosRun(load_scenario_text(STAND.format(engine=engine, duration_s=duration_s, controller=controller)),
                   sim_settings=settings)
    backend = run.backend
    step = backend.step
    f = np.zeros(3)
    f[axis] = force_n
    n = [0]

    def pushed_step():
        if force_n != 0.0 and n[0] * run.dt >= start_s - 1e-9:
            backend.apply_force(f, run._com_prev, None)
        n[0] += 1
        step()

    backend.step = pushed_step
    return run.run_to_end().timeseries


def unit_step_response(engine: str, axis: int, force_n: float = 10.0, start_s: float = 1.0,
                       sim_overrides: dict | None = None) -> dict:
    """Per newton of a force step at the CoM (``force_n`` against the unforced baseline, standing):
    measured ZMP - commanded ZMP (``e``), measured ZMP (``p``), commanded ZMP (``u``) on ``axis``,
    from the first sample the force acts (index 0) on."""
    base = force_step_run(engine, axis, 0.0, start_s, sim_overrides=sim_overrides)
    push = force_step_run(engine, axis, force_n, start_s, sim_overrides=sim_overrides)
    k0 = int(round(start_s / (base["time_s"][1] - base["time_s"][0])))
    out = {}
    for name, key in (("p", "zmp_contacts_m"), ("u", "zmp_cmd_m")):
        out[name] = (push[key][k0:, axis] - base[key][k0:, axis]) / force_n
    out["e"] = out["p"] - out["u"]
    return out


def predict_rectangle(step_per_n: np.ndarray, force_n: float, samples: int, length: int | None = None) -> np.ndarray:
    """Linear superposition: the response to a rectangle of ``force_n`` lasting ``samples`` from a
    unit step response (index 0 = first pushed sample): force x (s(k) - s(k - samples)), over the
    pushed samples (``length`` None) or the first ``length`` samples (the falling edge included)."""
    s = np.asarray(step_per_n, dtype=float)
    n = samples if length is None else int(length)
    out = s[:n].copy()
    if n > samples:
        out[samples:] -= s[:n - samples]
    return force_n * out


def rms_split(e: np.ndarray, onset_samples: int = 10) -> tuple[float, float, float]:
    """RMS over all samples, the first ``onset_samples`` and the rest (m)."""
    e = np.asarray(e, dtype=float)
    r = lambda v: float(np.sqrt(np.mean(v ** 2)))  # noqa: E731
    return r(e), r(e[:onset_samples]), r(e[onset_samples:])


RECTANGLES = {"stand_push_x_rectangle": (0, 60.0), "stand_push_y_rectangle": (1, 80.0)}
"""Library standing rectangles (0.1 s at 1.0 s, at the CoM): axis, force [N]."""


def step_prediction_table(engines: list[str], variants: dict, force_n: float) -> None:
    """The library rectangles' commanded-vs-measured error predicted from each engine's measured
    unit step response (a ``force_n`` step; linear superposition) beside the run itself."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import with_engine
    from dataclasses import replace

    from wholebody.sim.engines import default_settings

    print(f"| scenario | engine | settings | step response per N: e at +1 / +10 / +50 / +99 ms [um/N] | "
          "largest e after the first 5 ms [um/N] (at [ms]) | "
          f"predicted from the {force_n:g} N step: RMS / first 10 ms / rest [mm] | run: RMS / first 10 ms / rest [mm] |")
    print("|---|---|---|---|---|---|---|")
    runs = [(e, "default", None) for e in engines] + [("mujoco", n, ov) for n, ov in variants.items()]
    for name, (axis, amp) in RECTANGLES.items():
        for engine, vname, ov in runs:
            s = unit_step_response(engine, axis, force_n, sim_overrides=ov)
            pred = predict_rectangle(s["e"], amp, 100)
            settings = replace(default_settings(engine, 0.001), **ov) if ov else None
            ts = run_scenario(with_engine(load_scenario(LIBRARY / f"{name}.yaml"), engine), sim_settings=settings).timeseries
            pushed = np.any(ts["push_force_n"] != 0.0, axis=1)
            e_run = ts["zmp_contacts_m"][pushed, axis] - ts["zmp_cmd_m"][pushed, axis]
            a, b = rms_split(pred), rms_split(e_run)
            pts = " / ".join(f"{1e6 * s['e'][k]:.2f}" for k in (0, 9, 49, 98))
            late = s["e"][5:100]
            kmax = 5 + int(np.argmax(np.abs(late)))
            print(f"| {name} | {engine} | {vname} | {pts} | {1e6 * s['e'][kmax]:.2f} ({kmax + 1}) | {1e3 * a[0]:.3f} / {1e3 * a[1]:.3f} / {1e3 * a[2]:.3f} | "
                  f"{1e3 * b[0]:.3f} / {1e3 * b[1]:.3f} / {1e3 * b[2]:.3f} |", flush=True)



def inside_check(engine: str, profile: str, direction_deg: float, magnitude: float) -> dict:
    """The bisections' standing case (robust; a 0.1 s rectangle of ``magnitude`` N at 1.0 s, 3 s
    run, or the worst case (16) of ``magnitude`` gamma(theta) from 0.3 s, 4 s run) on one engine:
    the samples whose support margin is <= 0 (what fails "ZMP strictly inside"), how many of them
    lie within 3 samples of a one-sample ZMP jump, the min margin, and the min margin of the
    :data:`MEDIAN_SAMPLES` running median of the margin."""
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    if profile == "worst_case":
        push = {"start_s": 0.3, "profile": "worst_case", "direction_deg": float(direction_deg), "energy_gamma": float(magnitude)}
        duration = 4.0
    else:
        a = np.radians(direction_deg)
        push = {"start_s": 1.0, "duration_s": 0.1, "profile": profile,
                "force_n": [float(magnitude * np.cos(a)), float(magnitude * np.sin(a)), 0.0]}
        duration = 3.0
    data = {"robot": "talos", "controller": "robust", "duration_s": duration, "gait": {"type": "stand"},
            "pushes": [push], "engine": engine}
    ts = run_scenario(validate_scenario(data)).timeseries
    margin = ts["support_margin_m"]
    jumps = np.union1d(one_sample_jumps(ts["zmp_contacts_m"][:, 0]), one_sample_jumps(ts["zmp_contacts_m"][:, 1]))
    bad = np.flatnonzero(margin <= 0.0)
    near = int(sum(np.any(np.abs(jumps - k) <= 3) for k in bad))
    return {"bad": int(bad.size), "bad_at_jump": near, "jumps": int(jumps.size),
            "min_margin_mm": 1e3 * float(np.nanmin(margin)), "median_min_margin_mm": 1e3 * float(np.nanmin(running_median(margin)))}


def inside_table(engines: list[str], cases: list[str]) -> None:
    print("| push | engine | samples with margin <= 0 (of them within 3 samples of a CoP jump) | one-sample ZMP jumps > 10 mm | "
          "min margin [mm] | 11 ms running median: min margin [mm] |")
    print("|---|---|---|---|---|---|")
    for case in cases:
        profile, direction, magnitude = case.split(":")
        for engine in engines:
            r = inside_check(engine, profile, float(direction), float(magnitude))
            unit = "gamma" if profile == "worst_case" else "N"
            print(f"| {profile} {direction} deg {magnitude} {unit} | {engine} | {r['bad']} ({r['bad_at_jump']}) | {r['jumps']} | "
                  f"{r['min_margin_mm']:.1f} | {r['median_min_margin_mm']:.1f} |", flush=True)



def rigid_prediction_table(engines: list[str], force_n: float) -> None:
    """The rigid posture (no feedback): its measured-ZMP answer to a ``force_n`` x step at the CoM,
    and the compare scenario's 50 N x 0.1 s rectangle (at 2.5 s) predicted from it by superposition
    (force x (s(t) - s(t - 0.1 s))) beside the compare scenario's rigid run: the peak ZMP
    displacement toward the toe from the pre-push mean, its time, and the run's min margin."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    print(f"| engine | {force_n:g} N step: ZMP x at +10 / +50 / +100 / +300 ms [um/N] | predicted peak displacement [mm] (at [ms]) | "
          "run: peak displacement [mm] (at [ms]) | run: min margin [mm] |")
    print("|---|---|---|---|---|")
    for engine in engines:
        base = force_step_run(engine, 0, 0.0, 1.0, 1.8, controller="rigid")
        push = force_step_run(engine, 0, force_n, 1.0, 1.8, controller="rigid")
        k0 = 1000
        step = (push["zmp_contacts_m"][k0:, 0] - base["zmp_contacts_m"][k0:, 0]) / force_n
        pred = predict_rectangle(step, 50.0, 100, 400)
        data = scenario_to_dict(load_scenario(LIBRARY / "compare_controllers.yaml"))
        data["controller"] = "rigid"
        ts = run_scenario(with_engine(validate_scenario(data), engine)).timeseries
        z = ts["zmp_contacts_m"][:, 0]
        disp = z[2500:2900] - np.mean(z[2400:2500])
        kp, kr = int(np.argmax(pred)), int(np.argmax(disp))
        pts = " / ".join(f"{1e6 * step[k]:.1f}" for k in (9, 49, 99, 299))
        print(f"| {engine} | {pts} | {1e3 * pred[kp]:.2f} ({kp + 1}) | {1e3 * disp[kr]:.2f} ({kr + 1}) | "
              f"{1e3 * float(np.nanmin(ts['support_margin_m'])):.1f} |", flush=True)



COMPARE_PUSHES = {0: (2500, 50.0), 1: (1000, 60.0)}
"""The compare scenario's 0.1 s rectangles: axis -> (first pushed sample at 1 ms, force [N])."""


def com_split(model, q_m: np.ndarray, k_ref: int, k: int) -> dict:
    """The CoM's displacement between samples ``k_ref`` and ``k`` of the configurations ``q_m``
    split per foot into what the foot's own motion on the floor carries (the body frozen in the
    foot's frame: T_f(k) c_f(k_ref) - c(k_ref), the contact's share) and the rest (the CoM moving
    in the foot's frame: c(k) - T_f(k) c_f(k_ref), the joints' share), averaged over both feet (m, (3,) each)."""
    c0, c1 = model.com(q_m[k_ref]), model.com(q_m[k])
    contact, joints = np.zeros(3), np.zeros(3)
    for side in ("left", "right"):
        t0, t1 = model.sole_pose(q_m[k_ref], side), model.sole_pose(q_m[k], side)
        c_in_foot = t0[:3, :3].T @ (c0 - t0[:3, 3])
        carried = t1[:3, :3] @ c_in_foot + t1[:3, 3]
        contact += 0.5 * (carried - c0)
        joints += 0.5 * (c1 - carried)
    return {"total": c1 - c0, "contact": contact, "joints": joints}


def rigid_com_run(engine: str, force_n: float, sim_overrides: dict | None = None) -> dict:
    """The rigid posture's CoM error in the compare scenario (c~ inf of the comparison table,
    max abs(CoM measured - reference)) per axis, its time, the same predicted from a ``force_n``
    step response of the measured CoM (the error before the push plus force x (s(t) - s(t - 0.1 s))),
    and the run's displacement at the peak split into the feet's motion and the joints' (:func:`com_split`)."""
    from dataclasses import replace

    from wholebody.body.model import load_robot_model
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine
    from wholebody.sim.engines import default_settings

    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
    data = scenario_to_dict(load_scenario(LIBRARY / "compare_controllers.yaml"))
    data["controller"] = "rigid"
    ts = run_scenario(with_engine(validate_scenario(data), engine), sim_settings=settings).timeseries
    err = ts["com_meas_m"][:, :2] - ts["com_ref_m"][:, :2]
    model = load_robot_model("talos")
    out = {}
    for axis, (k0, amp) in COMPARE_PUSHES.items():
        base = force_step_run(engine, axis, 0.0, 1.0, 1.5, sim_overrides=sim_overrides, controller="rigid")
        push = force_step_run(engine, axis, force_n, 1.0, 1.5, sim_overrides=sim_overrides, controller="rigid")
        step = (push["com_meas_m"][1000:, axis] - base["com_meas_m"][1000:, axis]) / force_n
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



def command_cycle(u_m: np.ndarray, jump_m: float = JUMP_M) -> float:
    """Fraction of samples where the command reverses by more than ``jump_m`` both into and out of
    the sample (a period-2, i.e. 500 Hz at 1 ms, alternation)."""
    du = np.diff(np.asarray(u_m, dtype=float))
    rev = (du[:-1] * du[1:] < 0.0) & (np.abs(du[:-1]) > jump_m) & (np.abs(du[1:]) > jump_m)
    return float(np.mean(rev)) if rev.size else 0.0


def command_cycle_table(engines: list[str], controller: str, variants: dict) -> None:
    """The compare scenario with ``controller`` per engine: on each axis the fraction of samples
    where the commanded ZMP alternates at 500 Hz (:func:`command_cycle`), where it sits within 1 mm
    of the inner loop's clamp (the support polygon shrunk by 10 mm), the first commanded samples,
    and the measured ZMP's 11 ms running median just before the first push."""
    from dataclasses import replace

    from wholebody.gait.support_region import signed_margin
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine
    from wholebody.sim.engines import default_settings

    print("| controller | engine | axis | 500 Hz alternation of u [fraction of samples] | u at the clamp [fraction] | "
          "u, first 14 samples [mm] | measured ZMP before the push, running median [mm] | peak / sigma |")
    print("|---|---|---|---|---|---|---|---|")
    runs = [(e, "", None) for e in engines] + [("mujoco", f" ({n})", ov) for n, ov in variants.items()]
    for engine, vname, ov in runs:
        data = scenario_to_dict(with_engine(load_scenario(LIBRARY / "compare_controllers.yaml"), engine))
        data["controller"] = controller
        settings = replace(default_settings(engine, 0.001), **ov) if ov else None
        result = run_scenario(validate_scenario(data), sim_settings=settings)
        ts, summ = result.timeseries, result.summary
        u = ts["zmp_cmd_m"]
        ok = np.all(np.isfinite(u), axis=1)
        clamp = []
        for k in np.flatnonzero(ok):
            poly = ts["support_polygon_m"][k]
            poly = poly[np.isfinite(poly[:, 0])]
            clamp.append(abs(signed_margin((float(u[k, 0]), float(u[k, 1])), poly) - 0.01) < 1e-3)
        for a, name in enumerate("xy"):
            first = " ".join(f"{1e3 * v:.0f}" for v in u[1:15, a])
            before = 1e3 * float(running_median(ts["zmp_contacts_m"][:, a])[990])
            z = summ["zmp"][name]
            print(f"| {controller} | {engine}{vname} | {name} | {command_cycle(u[ok, a]):.3f} | {np.mean(clamp):.3f} | {first} | "
                  f"{before:.1f} | {z['peak_error_m'] / z['sigma_m']:.3f} |", flush=True)



def survival_scan_table(engines: list[str], direction_deg: float, forces_n: list[float], no_anchor: bool = False,
                        profile: str = "rectangle") -> None:
    """The bisections' standing rectangle case (robust, 0.1 s at 1.0 s, 3 s run) at each force, per
    engine (and PyBullet with friction anchors off): fell or not (and when), and the capture steps
    taken (count, last touchdown). ``profile`` "worst_case": the worst-case bisection's case instead
    (the push (16) of ``forces_n`` read as energy_gamma in gamma(theta), from 0.3 s, 8 s runs)."""
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    runs = [(e, e, None) for e in engines] + ([("pybullet", "pybullet, anchors off", {"friction_anchor": False})] if no_anchor else [])
    head = "energy [gamma]" if profile == "worst_case" else "force [N]"
    print(f"| {head} at {direction_deg:g} deg | " + " | ".join(f"{n}: fell (capture steps, last touchdown [s])" for _, n, _ in runs) + " |")
    print("|---|" + "---|" * len(runs))
    a = np.radians(direction_deg)
    for f in forces_n:
        cells = []
        for engine, _, sim in runs:
            if profile == "worst_case":
                push = {"start_s": 0.3, "profile": "worst_case", "direction_deg": float(direction_deg), "energy_gamma": float(f)}
            else:
                push = {"start_s": 1.0, "duration_s": 0.1, "profile": "rectangle",
                        "force_n": [float(f * np.cos(a)), float(f * np.sin(a)), 0.0]}
            data = {"robot": "talos", "controller": "robust", "duration_s": 8.0 if profile == "worst_case" else 3.0,
                    "gait": {"type": "stand"}, "engine": engine, "pushes": [push]}
            if sim:
                data["sim"] = sim
            s = run_scenario(validate_scenario(data)).summary
            steps = s["capture_steps"]
            last = f"{steps[-1]['touchdown_s']:.3f}" if steps else "-"
            fell = f"yes at {s['fall_time_s']:.2f} s" if s["fell"] and s["fall_time_s"] is not None else ("yes" if s["fell"] else "no")
            cells.append(f"{fell} ({len(steps)}, {last})")
        print(f"| {f:g} | " + " | ".join(cells) + " |", flush=True)



def stance_creep(ts: dict, loaded_n: float = 200.0) -> list[dict]:
    """Per stance (a foot's contact stretch) while its normal force exceeds ``loaded_n``: the sole's
    largest horizontal displacement from its first such sample (mm) and the largest friction ratio
    abs(F_t) / F_n there; the touchdown time (s)."""
    out = []
    t = ts["time_s"]
    for side in ("left", "right"):
        c = np.asarray(ts[f"contact_{side}"], dtype=bool)
        sole, f = ts[f"sole_{side}_m"][:, :2], ts[f"force_{side}_n"]
        ons = rising_edges(c)
        offs = np.flatnonzero(c[:-1] & ~c[1:]) + 1
        for a in ons:
            later = offs[offs > a]
            b = int(later[0]) if later.size else len(c)
            k = np.flatnonzero(f[a:b, 2] > loaded_n) + a
            if k.size < 2:
                continue
            d = np.linalg.norm(sole[k] - sole[k[0]], axis=1)
            ratio = np.hypot(f[k, 0], f[k, 1]) / f[k, 2]
            out.append({"side": side, "touchdown_s": float(t[a]), "creep_mm": 1e3 * float(d.max()),
                        "max_ratio": float(ratio.max())})
    return sorted(out, key=lambda r: r["touchdown_s"])


def creep_table(engines: list[str], walk: str) -> None:
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import with_engine

    print("| engine | per stance (touchdown [s]): sole creep while loaded > 200 N [mm] / largest friction ratio there | summary slip [mm] |")
    print("|---|---|---|")
    for engine in engines:
        r = run_scenario(with_engine(load_scenario(LIBRARY / f"{WALKS.get(walk, walk)}.yaml"), engine))
        rows = stance_creep(r.timeseries)
        cells = ", ".join(f"{x['touchdown_s']:.3f}: {x['creep_mm']:.3f} / {x['max_ratio']:.2f}" for x in rows)
        slip = r.summary["contact"].get("max_slip_m") if isinstance(r.summary.get("contact"), dict) else None
        print(f"| {engine} | {cells} | {'-' if slip is None else f'{1e3 * slip:.3f}'} |", flush=True)


def loaded_intervals(ts: dict, weight_n: float, planned: dict | None = None, creep_n: float = 200.0) -> list[dict]:
    """Per loaded interval of each foot (normal force above 5 % of ``weight_n`` without
    interruption, :mod:`wholebody.sim.contact_metrics`' definition): start / end (s), the slip (the
    sole's largest horizontal distance from where it was at the start, mm; the summary's
    ``max_slip_m`` is the largest of these) and its time (ms after the start), the part of it
    reached while the foot carried less than ``creep_n`` (the displacement at the last sample
    before the load first exceeds ``creep_n``, mm: the landing's slide) and the creep after it
    (largest distance from the sole's position there over the samples above ``creep_n``, mm),
    the largest friction ratio abs(F_t) / F_n (the summary's ``peak_friction_ratio`` is the
    largest), its time (ms after the start and before the end), the normal force there (N), the
    largest ratio over the samples above ``creep_n`` and its time (s), and,
    with ``planned`` (per side the plan's contact flags), the ms from the nearest planned
    touchdown or lift-off of that foot to the peak ratio (negative: before it)."""
    t = ts["time_s"]
    n = len(t)
    dt = float(t[1] - t[0]) if n > 1 else 1e-3
    out = []
    for side in ("left", "right"):
        f = np.asarray(ts[f"force_{side}_n"], dtype=float)
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[:, :2]
        loaded = f[:, 2] > 0.05 * weight_n
        edges = np.flatnonzero(np.diff(np.concatenate([[0], loaded.astype(int), [0]])))
        events = np.array([], dtype=int)
        if planned is not None:
            c = np.asarray(planned[side][:n], dtype=bool)
            events = np.flatnonzero(c[1:] != c[:-1]) + 1
        for a, b in zip(edges[::2], edges[1::2]):
            d = np.hypot(*(p[a:b] - p[a]).T)
            ratio = np.hypot(f[a:b, 0], f[a:b, 1]) / f[a:b, 2]
            kd, kr = int(np.argmax(d)), int(np.argmax(ratio))
            heavy = np.flatnonzero(f[a:b, 2] > creep_n)
            heavy_ratio = float(ratio[heavy].max()) if heavy.size else float("nan")
            heavy_ratio_s = float(t[a + heavy[int(np.argmax(ratio[heavy]))]]) if heavy.size else float("nan")
            if heavy.size:
                landing = float(d[max(heavy[0] - 1, 0)])
                creep = float(np.max(np.hypot(*(p[a + heavy] - p[a + heavy[0]]).T)))
            else:
                landing, creep = float(d.max()), 0.0
            row = {"side": side, "start_s": float(t[a]), "end_s": float(t[b - 1]), "slip_mm": 1e3 * float(d[kd]),
                   "slip_ms": int(round(kd * dt * 1e3)), "landing_mm": 1e3 * landing, "creep_mm": 1e3 * creep,
                   "ratio": float(ratio[kr]), "ratio_after_start_ms": int(round(kr * dt * 1e3)),
                   "ratio_before_end_ms": int(round((b - 1 - (a + kr)) * dt * 1e3)), "ratio_force_n": float(f[a + kr, 2]),
                   "ratio_from_event_ms": None, "heavy_ratio": heavy_ratio, "heavy_ratio_s": heavy_ratio_s}
            if events.size:
                e = events[np.argmin(np.abs(events - (a + kr)))]
                row["ratio_from_event_ms"] = int(round((a + kr - e) * dt * 1e3))
                row["event"] = "lift-off" if planned[side][e - 1] and not planned[side][e] else "touchdown"
            out.append(row)
    return sorted(out, key=lambda r: r["start_s"])


def slip_events_table(engines: list[str], scenarios: list[str], variants: dict | None = None) -> None:
    """Per library scenario and engine, as written (and MuJoCo with ``variants``' settings): the
    loaded interval holding the summary's slip and the one holding its friction ratio
    (:func:`loaded_intervals`), beside the summary's figures, and the largest ratio while a foot
    carries more than 200 N."""
    from dataclasses import replace

    from wholebody.sim.engines import default_settings
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import with_engine

    print("| scenario | engine | summary slip [mm] / friction ratio | slip: foot, loaded interval [s], at [ms] after its start | "
          "slip reached below 200 N (landing) / creep above 200 N [mm] | peak ratio: foot, loaded interval [s], "
          "at [ms] after its start / before its end | normal force there [N] | from the nearest planned event of that foot [ms] | largest ratio above 200 N (foot, at [s]) |")
    print("|---|---|---|---|---|---|---|---|---|")
    runs = [(e, "", None) for e in engines] + [("mujoco", f" ({n})", ov) for n, ov in (variants or {}).items()]
    for name in scenarios:
        for engine, vname, ov in runs:
            settings = replace(default_settings(engine, 0.001), **ov) if ov else None
            run = TalosRun(with_engine(load_scenario(LIBRARY / f"{WALKS.get(name, name)}.yaml"), engine), sim_settings=settings)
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



def heavy_stretches(ts: dict, creep_n: float = 200.0, skip_s: float = 0.02, min_s: float = 0.1):
    """(side, first, end) sample ranges where a foot carries more than ``creep_n`` without
    interruption for at least ``min_s``, their first ``skip_s`` (the landing's slide) left out."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    for side in ("left", "right"):
        heavy = np.asarray(ts[f"force_{side}_n"], dtype=float)[:, 2] > creep_n
        e = np.flatnonzero(np.diff(np.concatenate([[0], heavy.astype(int), [0]])))
        for a, b in zip(e[::2], e[1::2]):
            if (b - a) * dt >= min_s:
                yield side, a + int(round(skip_s / dt)), b


def creep_law_fit(ts: dict, creep_n: float = 200.0, settle_s: float = 0.3) -> float:
    """The viscous creep law v_sole = c F_t (sole velocity [m/s] against the floor's horizontal
    force on that foot [N], both axes, one scalar c [m/s/N]) fitted by least squares over the
    samples of :func:`heavy_stretches` after ``settle_s``."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    vs, fs = [], []
    for side, a, b in heavy_stretches(ts, creep_n):
        a = max(a, int(round(settle_s / dt)) + 1)
        if b - a < 2:
            continue
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[a - 1:b, :2]
        vs.append(np.diff(p, axis=0) / dt)
        fs.append(np.asarray(ts[f"force_{side}_n"], dtype=float)[a:b, :2])
    v, f = np.vstack(vs), np.vstack(fs)
    return float(np.sum(v * f) / np.sum(f * f))


def creep_law_predict(ts: dict, c_m_per_s_n: float, creep_n: float = 200.0) -> list[dict]:
    """Per stretch of :func:`heavy_stretches`: the sole's measured largest horizontal distance
    from its first sample and the same for the displacement the law integrates (sum of c F_t dt),
    and both end displacements (mm)."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    out = []
    for side, a, b in heavy_stretches(ts, creep_n):
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[a:b, :2]
        meas = p - p[0]
        pred = np.concatenate([[np.zeros(2)], np.cumsum(c_m_per_s_n * np.asarray(ts[f"force_{side}_n"], dtype=float)[a + 1:b, :2] * dt, axis=0)])
        out.append({"side": side, "start_s": float(t[a]), "end_s": float(t[b - 1]),
                    "measured_mm": 1e3 * float(np.hypot(*meas.T).max()), "predicted_mm": 1e3 * float(np.hypot(*pred.T).max()),
                    "measured_end_mm": 1e3 * meas[-1], "predicted_end_mm": 1e3 * pred[-1]})
    return out


def creep_law_table(engines: list[str], targets: list[str], fit_on: str = "0 ms") -> None:
    """The creep law fitted on ``fit_on``'s stances per engine, then each target scenario's stances
    predicted by it beside the measured sole motion."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import with_engine

    print(f"| engine | c fitted on {fit_on} [mm/s per N] | scenario | stance above 200 N (foot, [s]; first 20 ms left out) | "
          "sole motion: measured / law [mm] | end displacement x, y: measured / law [mm] |")
    print("|---|---|---|---|---|---|")
    for engine in engines:
        run = lambda name: run_scenario(with_engine(load_scenario(LIBRARY / f"{WALKS.get(name, name)}.yaml"), engine)).timeseries  # noqa: E731
        c = creep_law_fit(run(fit_on))
        for name in targets:
            for r in creep_law_predict(run(name), c):
                me, pe = r["measured_end_mm"], r["predicted_end_mm"]
                print(f"| {engine} | {1e3 * c:.4f} | {name} | {r['side']}, {r['start_s']:.3f}-{r['end_s']:.3f} | "
                      f"{r['measured_mm']:.3f} / {r['predicted_mm']:.3f} | ({me[0]:.3f}, {me[1]:.3f}) / ({pe[0]:.3f}, {pe[1]:.3f}) |", flush=True)



def rms_by_load(err_m: np.ndarray, load_n: np.ndarray, mask: np.ndarray, threshold_n: float = 200.0) -> dict:
    """The RMS of ``err_m`` over the samples of ``mask`` split by ``load_n`` below / at or above
    ``threshold_n``: (sample count, RMS [m]) each, NaN RMS for an empty part."""
    e, f, m = np.asarray(err_m, dtype=float), np.asarray(load_n, dtype=float), np.asarray(mask, dtype=bool)
    out = {}
    for name, part in (("below", m & (f < threshold_n)), ("above", m & (f >= threshold_n))):
        out[name] = (int(part.sum()), float(np.sqrt(np.mean(e[part] ** 2))) if part.any() else float("nan"))
    return out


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
        jumps = np.union1d(one_sample_jumps(ts["zmp_contacts_m"][:, 0]), one_sample_jumps(ts["zmp_contacts_m"][:, 1]))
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



def law_terms(gain: tuple[float, float], com_m: np.ndarray, com_vel_mps: np.ndarray, com_ref_m: np.ndarray,
              com_ref_vel_mps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The feedback of (6) on one axis, u - mu = K (x_hat - phi), split into its position term
    k_p (c - c_ref) and its velocity term k_v (cd - cd_ref) (m, per sample)."""
    kp, kv = float(gain[0]), float(gain[1])
    return (kp * (np.asarray(com_m, dtype=float) - np.asarray(com_ref_m, dtype=float)),
            kv * (np.asarray(com_vel_mps, dtype=float) - np.asarray(com_ref_vel_mps, dtype=float)))


def walk_margin_table(engines: list[str], scenario: str = WALK, compare_at_s: tuple[float, ...] = (3.92, 3.94, 3.96)) -> None:
    """The walk's min support margin per engine: the first lift-off after the push (the measured
    contact flag turning off), the commanded ZMP's margin at the next sample and its smallest value
    in the 0.1 s after, the measured min margin (time, ms after that lift-off, measured - commanded
    ZMP y there), that foot's planned lift-off with the normal force left at it and when the force
    falls below 5 % of the weight, and at ``compare_at_s`` (equal times on both engines) the CoM y error, its velocity
    error and u - mu in y split into the law's position and velocity terms (:func:`law_terms`)."""
    from wholebody.gait.support_region import signed_margin
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import with_engine

    print("| engine | lift-off after the push [s] (foot) | commanded margin at the first sample without that contact / its min in the 0.1 s after [mm] | "
          "min margin [mm] (at [s], ms after the lift-off) | commanded margin there / measured - commanded y there [mm] | "
          "at t [s]: CoM y error [mm], velocity error [mm/s]; u - mu y = position + velocity term [mm] | "
          "that foot: planned lift-off [s], its normal force there [N], below 5 % of the weight from [s] |")
    print("|---|---|---|---|---|---|---|")
    for engine in engines:
        run = TalosRun(with_engine(load_scenario(LIBRARY / f"{WALKS.get(scenario, scenario)}.yaml"), engine))
        ts = run.run_to_end().timeseries
        ref, gain = run.controller._reference, run.controller.law.K_y
        t = ts["time_s"]
        n = len(t)
        pushed = np.flatnonzero(np.any(ts["push_force_n"] != 0.0, axis=1))
        offs = []
        for side in ("left", "right"):
            c = np.asarray(ts[f"contact_{side}"], dtype=bool)
            offs += [(int(k), side) for k in np.flatnonzero(c[:-1] & ~c[1:]) + 1 if k > pushed[0]]
        k_off, side = min(offs)

        def cmd_margin(k: int) -> float:
            poly = ts["support_polygon_m"][k]
            poly = poly[np.isfinite(poly[:, 0])]
            u = ts["zmp_cmd_m"][k]
            return float(signed_margin((float(u[0]), float(u[1])), poly))

        window = range(k_off, min(k_off + 100, n))
        cmin = min(cmd_margin(k) for k in window)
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
        planned_offs = np.flatnonzero(plan[:-1] & ~plan[1:]) + 1
        j = int(planned_offs[planned_offs <= k_off][-1])
        fz = ts[f"force_{side}_n"][:, 2]
        k5 = j + int(np.flatnonzero(fz[j:] < 0.05 * weight_n)[0])
        print(f"| {engine} | {t[k_off]:.3f} ({side}) | {1e3 * cmd_margin(k_off):.1f} / {1e3 * cmin:.1f} | "
              f"{1e3 * ts['support_margin_m'][km]:.1f} ({t[km]:.3f}, {int(round(1e3 * (t[km] - t[k_off])))}) | "
              f"{1e3 * cmd_margin(km):.1f} / {1e3 * (ts['zmp_contacts_m'][km, 1] - ts['zmp_cmd_m'][km, 1]):.1f} | {'; '.join(cells)} | "
              f"{t[j]:.3f}, {fz[j - 1]:.0f}, {t[k5]:.3f} |", flush=True)



BOX_XML = """<mujoco><option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="{impratio}" noslip_iterations="{noslip}"/>
<worldbody><geom name="floor" type="plane" size="0 0 0.05" friction="1 0.005 0.0001"/>
<body pos="0 0 0.05"><freejoint/><geom type="box" size="0.1 0.065 0.01" mass="{mass}" friction="1 0.005 0.0001" condim="3"
 solref="0.005 1" solimp="0.9 0.95 0.001 0.5 2"/></body></worldbody></mujoco>"""
"""A Talos-sized sole (0.2 x 0.13 m) as a free box on MuJoCo's floor with the backend's contact settings."""


def box_creep(ratio: float, noslip: int = 0, impratio: float = 10.0, mass_kg: float = 45.0, hold_s: float = 0.5,
              normal_n: float | None = None) -> float:
    """The free box of :data:`BOX_XML` (``mass_kg``; pressed down by an extra force so that the
    floor carries ``normal_n``, default its weight) settled 0.5 s, then pushed horizontally by
    ``ratio`` times that normal load for ``hold_s``: how far it creeps (m), i.e. MuJoCo's
    soft-friction creep of a resting body inside the cone (a ratio above 1 slides)."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(BOX_XML.format(impratio=impratio, noslip=noslip, mass=mass_kg))
    d = mujoco.MjData(m)
    normal = mass_kg * 9.81 if normal_n is None else float(normal_n)
    down = normal - mass_kg * 9.81
    for _ in range(500):
        d.xfrc_applied[1, :3] = (0.0, 0.0, -down)
        mujoco.mj_step(m, d)
    x0 = float(d.qpos[0])
    for _ in range(int(round(hold_s / m.opt.timestep))):
        d.xfrc_applied[1, :3] = (ratio * normal, 0.0, -down)
        mujoco.mj_step(m, d)
    return float(d.qpos[0]) - x0


def contact_ratio_table(scenario: str = WALK, sliding_ratio: float = 0.98) -> None:
    """MuJoCo only: the walk's stances per contact point. After every step the foot-floor contacts
    of the backend (:meth:`MuJoCoBackend.foot_contacts`); per full stance (above 200 N) the contacts
    per sample, the median of the smallest normal force among them, the median and 90th percentile
    of the largest per-contact friction ratio, the fraction of samples with a contact at
    ``sliding_ratio`` or more (sliding at its cone), the sole's displacement over the stance and the
    path it covers on samples with / without such a contact; beside it the free box's creep
    (:func:`box_creep`) at the walk's foot-level ratio 0.13 on a standing foot's load, heavy and
    light (MuJoCo's constraint softness scales with the contact body's inverse inertia), with and
    without noslip."""
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import with_engine

    run = TalosRun(with_engine(load_scenario(LIBRARY / f"{WALKS.get(scenario, scenario)}.yaml"), "mujoco"))
    backend, step, rec = run.backend, run.backend.step, []

    def recorded_step():
        step()
        rec.append(backend.foot_contacts())

    backend.step = recorded_step
    ts = run.run_to_end().timeseries
    t = ts["time_s"]
    print("| stance (foot, [s]) | contacts per sample | median smallest normal force [N] | largest per-contact ratio: median / 90 % | "
          "samples with a contact at >= 0.98 | sole displacement [mm] | sole path with / without such a contact [mm] |")
    print("|---|---|---|---|---|---|---|")
    for side, a, b in heavy_stretches(ts):
        if b - a < 500:
            continue
        counts, fmin, rmax, sliding = [], [], [], []
        for k in range(a, b):
            pts = rec[k][side]
            counts.append(len(pts))
            fn = np.array([p[3] for p in pts])
            ft = np.array([np.hypot(p[4][0], p[4][1]) for p in pts])
            r = ft / np.maximum(fn, 1e-9)
            fmin.append(fn.min() if fn.size else np.nan)
            rmax.append(r.max() if r.size else np.nan)
            sliding.append(bool(r.size and r.max() >= sliding_ratio))
        sole = ts[f"sole_{side}_m"][a - 1:b, :2]
        step_len = np.hypot(*np.diff(sole, axis=0).T)
        sl = np.array(sliding)
        disp = 1e3 * float(np.hypot(*(sole[-1] - sole[0])))
        u, c = np.unique(counts, return_counts=True)
        print(f"| {side}, {t[a]:.3f}-{t[b - 1]:.3f} | {', '.join(f'{n}: {m}' for n, m in zip(u, c))} | {np.nanmedian(fmin):.0f} | "
              f"{np.nanmedian(rmax):.3f} / {np.nanpercentile(rmax, 90):.3f} | {sl.mean():.3f} | {disp:.3f} | "
              f"{1e3 * step_len[sl].sum():.3f} / {1e3 * step_len[~sl].sum():.3f} |", flush=True)
    print()
    print("| free box (0.2 x 0.13 m) on 441 N (45 kg x g), pushed at 0.13 x 441 N for 0.5 s | creep [mm] |")
    print("|---|---|")
    for name, kw in (("45 kg, impratio 10", {}), ("45 kg, noslip 10", {"noslip": 10}), ("45 kg, impratio 100", {"impratio": 100.0}),
                     ("5 kg pressed down to 441 N", {"mass_kg": 5.0}), ("1 kg pressed down to 441 N", {"mass_kg": 1.0}),
                     ("1 kg pressed down to 441 N, noslip 10", {"mass_kg": 1.0, "noslip": 10})):
        print(f"| {name} | {1e3 * box_creep(0.13, normal_n=45.0 * 9.81, **kw):.4f} |", flush=True)



def creep_servo_table(kvs: tuple[float, ...] = (100.0, 300.0, 500.0, 1000.0, 2000.0), walk_kvs: tuple[float, ...] = (300.0, 500.0, 1000.0)) -> None:
    """MuJoCo only: the feet's slip against the servo gains (kp = kv / 10 ms) and the integrator.
    Standing, a constant 60 N x force at the CoM from 1.0 s (:func:`force_step_run`): how far the
    left sole moves in the 0.5 s after the onset and in the 0.5 s before it, per kv, with and
    without noslip (10), implicitfast, and explicit Euler at kv 100 (explicit Euler falls at the
    default gains); then the undelayed walk's summary slip and its full stances' creep
    (:func:`stance_creep`) per kv."""
    from dataclasses import replace

    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import with_engine
    from wholebody.sim.engines import default_settings

    print("| integrator | kv [N m s/rad] (kp = kv / 10 ms) | noslip iterations | standing, 60 N x push: left sole moves in its first 0.5 s [mm] | in the 0.5 s before the push [mm] |")
    print("|---|---|---|---|---|")
    cases = [("implicitfast", kv, ns) for kv in kvs for ns in (0, 10)] + [("euler", 100.0, 0), ("euler", 100.0, 10)]
    for integ, kv, ns in cases:
        ts = force_step_run("mujoco", 0, 60.0, 1.0, 1.5, sim_overrides={"integrator": integ, "servo_damping_nms": kv, "noslip_iterations": ns})
        p = ts["sole_left_m"][:, :2]
        print(f"| {integ} | {kv:g} | {ns} | {1e3 * float(np.hypot(*(p[-1] - p[1000]))):.4f} | {1e3 * float(np.hypot(*(p[1000] - p[500]))):.4f} |", flush=True)
    print()
    print("| kv [N m s/rad] | walk: summary slip [mm] | full stances: creep above 200 N [mm] | their largest friction ratios |")
    print("|---|---|---|---|")
    for kv in walk_kvs:
        r = run_scenario(with_engine(load_scenario(LIBRARY / f"{WALK}.yaml"), "mujoco"),
                         sim_settings=replace(default_settings("mujoco", 0.001), servo_damping_nms=kv))
        rows = [x for x in stance_creep(r.timeseries) if 1.0 < x["touchdown_s"] < 6.5]
        print(f"| {kv:g} | {1e3 * r.summary['contact']['max_slip_m']:.3f} | {min(x['creep_mm'] for x in rows):.3f}-{max(x['creep_mm'] for x in rows):.3f} | "
              f"{min(x['max_ratio'] for x in rows):.2f}-{max(x['max_ratio'] for x in rows):.2f} |", flush=True)



def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--push-timing", action="store_true", help="the walk's push start moved (push_timing)")
    ap.add_argument("--offsets-ms", default="-40,-31,-20,-10,0,10,22,31,40",
                    help="push start offsets from the scenario's 3.7 s [ms] for --push-timing")
    ap.add_argument("--walks", default="0 ms,3 ms",
                    help="which walks (keys of WALKS) for --push-timing; for --walk-events also any library scenario name")
    ap.add_argument("--controller", help="--walk-events: run this controller instead of the scenario's")
    ap.add_argument("--walk-events", action="store_true", help="the walks as written: CoP jumps, medians (walk_events)")
    ap.add_argument("--step-prediction", type=float, metavar="N",
                    help="the standing rectangles predicted from an N-newton force step's response")
    ap.add_argument("--inside-check", metavar="CASES",
                    help="comma-separated profile:direction_deg:magnitude (rectangle: N, worst_case: gamma), e.g. rectangle:90:260")
    ap.add_argument("--rigid-prediction", type=float, metavar="N",
                    help="the rigid posture's x push of the compare scenario predicted from an N-newton step")
    ap.add_argument("--rigid-com", type=float, metavar="N",
                    help="the rigid posture's CoM error (c~ inf) in the compare scenario predicted from an N-newton step, split feet / joints")
    ap.add_argument("--command-cycle", metavar="CONTROLLER", help="the compare scenario: 500 Hz alternation of u, clamp")
    ap.add_argument("--survival-scan", metavar="DIR:F1,F2,...", help="rectangles at these forces along DIR deg: fell? (worst_case:DIR:E1,...: the worst case at these gamma)")
    ap.add_argument("--creep", metavar="WALK", help="per stance of WALK (a key of WALKS or a scenario): sole creep, friction ratio")
    ap.add_argument("--slip-events", metavar="SCENARIOS",
                    help="comma-separated scenarios (keys of WALKS or library names): where the summary's slip and friction ratio occur")
    ap.add_argument("--creep-law", metavar="SCENARIOS",
                    help="the viscous creep law v = c F_t fitted on the walk's stances, each SCENARIOS stance predicted")
    ap.add_argument("--unload-split", metavar="SCENARIO",
                    help="a standing y-push scenario: x cmd-vs-meas RMS split by the right foot's load, the x peak, the feet's load split")
    ap.add_argument("--walk-margin", action="store_true",
                    help="the walk's min margin: lift-off, commanded margin, the law's terms at equal times")
    ap.add_argument("--contact-ratios", action="store_true",
                    help="MuJoCo: the walk's stances per contact point (per-contact friction ratios), and a free box's creep")
    ap.add_argument("--creep-servo", action="store_true",
                    help="MuJoCo: the feet's slip against the servo gains and the integrator (standing push, the walk)")
    ap.add_argument("--noslip", action="store_true", help="--slip-events: also MuJoCo with noslip_iterations 10")
    ap.add_argument("--dither", choices=("com", "zmp"), help="the plant response: dither on the commanded CoM or ZMP")
    ap.add_argument("--axes", default="x,y")
    ap.add_argument("--walk", action="store_true", help="during the walk (its push removed), per support phase")
    ap.add_argument("--duration", type=float, default=3.0, help="run length [s] (the walk: its 8.5 s)")
    ap.add_argument("--start", type=float, default=0.8, help="dither start [s]")
    ap.add_argument("--fit-from", type=float, default=1.0, help="fit window start [s]")
    ap.add_argument("--amplitude-um", type=float, default=2.0, help="dither amplitude from 20 Hz [um]")
    ap.add_argument("--low-amplitude-um", type=float, default=10.0, help="dither amplitude below 20 Hz [um]")
    ap.add_argument("--kv500", action="store_true", help="also MuJoCo with kv 500 (kp 5e4)")
    ap.add_argument("--stiff-contact", action="store_true", help="--rigid-com: also MuJoCo with a stiffer contact (solref 0.003, solimp 0.95-0.99), kv 2000, both")
    ap.add_argument("--no-anchor", action="store_true", help="--walk-events: also PyBullet with friction anchors off")
    args = ap.parse_args()
    engines = [e.strip() for e in args.engines.split(",")]
    if args.push_timing:
        push_timing(engines, [float(v) for v in args.offsets_ms.split(",")], [w.strip() for w in args.walks.split(",")])
    if args.walk_events:
        variants = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
        pb = {"friction_anchor false": {"friction_anchor": False}} if args.no_anchor else {}
        walk_events_table(engines, [w.strip() for w in args.walks.split(",")], args.controller, variants, pb)
    if args.creep:
        creep_table(engines, args.creep)
    if args.slip_events:
        variants = {"noslip 10": {"noslip_iterations": 10}} if args.noslip else {}
        slip_events_table(engines, [w.strip() for w in args.slip_events.split(",")], variants)
    if args.creep_law:
        creep_law_table(engines, [w.strip() for w in args.creep_law.split(",")])
    if args.unload_split:
        unload_split_table(engines, args.unload_split, [3.0, 3.3, 3.4, 3.5])
    if args.walk_margin:
        walk_margin_table(engines)
    if args.contact_ratios:
        contact_ratio_table()
    if args.creep_servo:
        creep_servo_table()
    if args.survival_scan:
        parts = args.survival_scan.split(":")
        profile = parts[0] if len(parts) == 3 else "rectangle"
        survival_scan_table(engines, float(parts[-2]), [float(v) for v in parts[-1].split(",")], args.no_anchor, profile)
    if args.command_cycle:
        variants = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
        command_cycle_table(engines, args.command_cycle, variants)
    if args.rigid_prediction:
        rigid_prediction_table(engines, args.rigid_prediction)
    if args.rigid_com:
        variants = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
        if args.stiff_contact:
            variants.update(STIFF_VARIANTS)
        rigid_com_table(engines, args.rigid_com, variants)
    if args.inside_check:
        inside_table(engines, [c.strip() for c in args.inside_check.split(",")])
    if args.step_prediction:
        variants = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
        step_prediction_table(engines, variants, args.step_prediction)
    if args.dither:
        variants = {"kv 500": {"servo_damping_nms": 500.0}} if args.kv500 else {}
        dither_table(engines, args.dither, ["xy".index(a.strip()) for a in args.axes.split(",")], args.walk, args, variants)


if __name__ == "__main__":
    main()
