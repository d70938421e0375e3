"""Issue-10 targets, measured (docs/contact.md): quiet standing, capture steps, walking, worst cases.

Usage: python scripts/contact_targets.py [--friction F] [--only quiet,capture,walk,walk2,worst,rect]
       [--quiet-s 10] [--options 'key=value,...'] (controller options, Python literals)
       [--sim 'key=value,...'] (SimSettings fields overriding the defaults, e.g.
       'friction_anchor=True,friction_erp=0.01') [--gait 'key: value, ...'] (added to the walks'
       gait mappings, e.g. 'zmp_transfer_s: 0.1') [--engine mujoco] [--push-start 3.7] (the walk's push)
Engine PyBullet (SimSettings defaults unless --sim), oracle sensing. One line per run: fell, peak ZMP error
(mm and sigma, whole run incl. t = 0), commanded-vs-measured RMS during pushes, the summary's
contact entry, the measured ZMP std from 3 s on, the mean internal force over the last 0.5 s; for
quiet standing also the values at 1 / 5 / 10 / 20 / 30 s (``--quiet-s 30``: does anything grow).
"""

from __future__ import annotations

import argparse

from dataclasses import replace

import numpy as np

from wholebody.scenario.loader import load_scenario_text
from wholebody.scenario.runner import TalosRun
from wholebody.sim.backend import SimSettings
from wholebody.sim.contact_metrics import internal_force_n, liftoff_forces


SIM: dict = {}
"""SimSettings overrides (``--sim``)."""


def run_with_plan(text: str, options: dict):
    """``run_scenario`` of a Talos scenario, plus the controller's planned contact flags."""
    run = TalosRun(load_scenario_text(text), controller_options=options or None,
                   sim_settings=replace(SimSettings(), **SIM) if SIM else None)
    return run.run_to_end(), getattr(run.controller, "planned_contact", None), float(
        run.params.mass_kg * run.settings.gravity_mps2)


def growth(ts: dict) -> str:
    """Quiet standing at 1 / 5 / 10 / 20 / 30 s (those within the run): internal force |f_int|,
    ZMP error y (measured - reference), left sole drift from t = 0, left foot's |f_t| / f_n."""
    t = ts["time_s"]
    fi = np.hypot(*internal_force_n(ts["force_left_n"], ts["force_right_n"]).T)
    ref_y = ts["zmp_ref_m"][:, 1]
    err_y = np.abs(ts["zmp_contacts_m"][:, 1] - np.where(np.isfinite(ref_y), ref_y, ts["zmp_contacts_m"][0, 1]))
    drift = np.hypot(*(ts["sole_left_m"][:, :2] - ts["sole_left_m"][0, :2]).T)
    fl = ts["force_left_n"]
    use = np.hypot(fl[:, 0], fl[:, 1]) / fl[:, 2]
    ks = [int(round(c / (t[1] - t[0]))) - 1 for c in (1, 5, 10, 20, 30) if c <= t[-1] + 1e-9]
    cols = lambda a, fmt: " / ".join(format(a[k], fmt) for k in ks)  # noqa: E731
    return (f"  at {' / '.join(f'{t[k]:g}' for k in ks)} s: internal {cols(fi, '.1f')} N, "
            f"ZMP error y {cols(err_y * 1e3, '.3f')} mm, left sole drift {cols(drift * 1e3, '.3f')} mm, "
            f"friction use left {cols(use, '.3f')}")


def line(name: str, text: str, options: dict) -> None:
    r, planned, weight_n = run_with_plan(text, options)
    s, ts = r.summary, r.timeseries
    t = ts["time_s"]
    late = t >= 3.0
    std = (ts["zmp_contacts_m"][late].std(axis=0) * 1e3).round(3).tolist() if late.any() else None
    fi = np.hypot(*internal_force_n(ts["force_left_n"][-500:], ts["force_right_n"][-500:]).T)
    z = s["zmp"]
    c = s["contact"]
    print(f"{name}: fell {s['fell']} upright {s['upright_at_end']} steps {len(s.get('capture_steps') or [])} "
          f"peak x {z['x']['peak_error_m'] * 1e3:.3f} mm ({z['x']['peak_error_m'] / z['x']['sigma_m']:.3f} sigma) "
          f"y {z['y']['peak_error_m'] * 1e3:.3f} mm ({z['y']['peak_error_m'] / z['y']['sigma_m']:.3f} sigma) "
          f"inside {not s['zmp_left_support']} cmd-vs-meas RMS pushes "
          f"{[None if z[a]['commanded_vs_measured_rms_pushes_m'] is None else round(z[a]['commanded_vs_measured_rms_pushes_m'] * 1e3, 3) for a in 'xy']} mm "
          f"| ratio {c['peak_friction_ratio']:.3f} internal {c['peak_internal_force_n']:.1f} N slip "
          f"{c['max_slip_m'] * 1e3:.3f} mm chatter {c['chatter_fraction']:.4f} (friction {c['friction']:g}) "
          f"| ZMP std from 3 s {std} mm | internal last 0.5 s {float(np.nanmean(fi)):.1f} N", flush=True)
    if name.startswith("quiet"):
        print(growth(ts), flush=True)
    if planned is not None:  # walks and capture steps
        lo = liftoff_forces(ts["force_left_n"], ts["force_right_n"], planned, weight_n, 1e-3)
        if lo:
            f = [e.force_n for e in lo]
            print(f"  lift-offs {len(lo)}: unloading foot's force at lift-off {min(f):.1f}-{max(f):.1f} N "
                  f"(mean {np.mean(f):.1f}), bounces {sum(e.bounced for e in lo)}: "
                  f"{[(e.side[0], round(e.time_s, 2), round(e.force_n)) for e in lo]}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--friction", type=float, default=1.0)
    ap.add_argument("--only", default="quiet,capture,walk,worst,rect")
    ap.add_argument("--quiet-s", type=float, default=10.0)
    ap.add_argument("--options", default="")
    ap.add_argument("--sim", default="")
    ap.add_argument("--gait", default="")
    ap.add_argument("--push-start", type=float, default=3.7, help="start of the walk's push [s]")
    ap.add_argument("--engine", default="", help="pybullet (default) or mujoco (--sim then does not apply)")
    a = ap.parse_args()
    options = eval(f"dict({a.options})")  # noqa: S307 (a measurement script, options typed by hand)
    SIM.update(eval(f"dict({a.sim})"))  # noqa: S307
    g = f"ground: {{friction: {a.friction}}}\n" + (f"engine: {a.engine}\n" if a.engine else "")
    extra = f", {a.gait}" if a.gait else ""
    only = a.only.split(",")
    if "quiet" in only:
        for ctrl in ("rigid", "robust"):
            line(f"quiet {ctrl} {a.quiet_s:g} s", f"robot: talos\ncontroller: {ctrl}\nduration_s: {a.quiet_s}\n{g}",
                 options if ctrl != "rigid" else {})
    if "capture" in only:
        for f in (450, 500, 550, 600):
            line(f"capture {f} N +x", f"robot: talos\ncontroller: robust\nduration_s: 5\n{g}pushes:\n"
                 f"  - {{start_s: 0.5, duration_s: 0.1, force_n: [{f}, 0, 0], profile: rectangle}}\n", options)
    if "walk" in only:
        line("walk 8 steps + 0.7 gamma_y half-sine", "robot: talos\ncontroller: robust\nduration_s: 8.5\n" + g +
             f"gait: {{type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8{extra}}}\npushes:\n"
             f"  - {{start_s: {a.push_start}, axis: y, energy_gamma: 0.7, profile: half_sine, duration_s: 0.2}}\n",
             options)
    if "walk2" in only:  # the short walk of tests/test_wrench_distribution.py
        line("walk 2 steps", "robot: talos\ncontroller: robust\nduration_s: 2.4\n" + g +
             f"gait: {{type: walk, n_steps: 2, step_length_m: 0.1, step_duration_s: 0.8{extra}}}\n", options)
    if "worst" in only:
        for axis in "xy":
            line(f"worst case 0.9 gamma_{axis}", f"robot: talos\ncontroller: robust\nduration_s: 3.4\n{g}pushes:\n"
                 f"  - {{start_s: 0.1, axis: {axis}, energy_gamma: 0.9, profile: worst_case}}\n", options)
    if "rect" in only:
        for axis, force in (("x", "[100, 0, 0]"), ("y", "[0, 100, 0]")):
            line(f"100 N rectangle {axis}", f"robot: talos\ncontroller: robust\nduration_s: 0.9\n{g}pushes:\n"
                 f"  - {{start_s: 0.1, duration_s: 0.1, force_n: {force}, profile: rectangle}}\n", options)


if __name__ == "__main__":
    main()
