"""Where the walk's friction ratio peaks (docs/contact.md "The walk's friction ratio").

Usage: python scripts/walk_friction_peaks.py [--friction F] [--options 'key=value,...'] [--threshold 0.5]
Runs the walk of ``contact_targets.py --only walk`` (PyBullet, oracle sensing, 8 steps of 0.1 m /
0.8 s, the 0.7 gamma_y half-sine at 3.7 s) and prints every run of loaded samples (normal force
above 5 % of the weight) with |f_t| / f_n >= threshold: foot, time span, normal force, peak ratio,
the time since the foot's planned touch-down / to its planned lift-off, and the tangential force
the wrench distribution assigned to that foot at that sample (a_i F_t), next to the measured |f_t|,
the two feet's net |F_t| and the internal force |f_int| (contact_metrics.internal_force_n).
"""

from __future__ import annotations

import argparse

import numpy as np

from wholebody.scenario.loader import load_scenario_text
from wholebody.scenario.runner import TalosRun
from wholebody.sim.contact_metrics import LOADED_FRACTION, internal_force_n

SIDES = ("left", "right")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--friction", type=float, default=1.0)
    ap.add_argument("--options", default="")
    ap.add_argument("--threshold", type=float, default=0.5)
    ap.add_argument("--engine", default="")
    a = ap.parse_args()
    options = eval(f"dict({a.options})")  # noqa: S307 (a measurement script, options typed by hand)
    text = ("robot: talos\ncontroller: robust\nduration_s: 8.5\n" + f"ground: {{friction: {a.friction}}}\n"
            + (f"engine: {a.engine}\n" if a.engine else "")
            + "gait: {type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8}\npushes:\n"
            "  - {start_s: 3.7, axis: y, energy_gamma: 0.7, profile: half_sine, duration_s: 0.2}\n")
    run = TalosRun(load_scenario_text(text), controller_options=options or None)
    dist_ft: dict = {s: [] for s in SIDES}

    def logging_step(k: int) -> bool:
        ok = original(k)
        stage = run.controller.contact
        d = None if stage is None else getattr(stage, "last_distribution", None)
        for s in SIDES:
            dist_ft[s].append(np.full(2, np.nan) if d is None else np.asarray(d.feet[s].tangential_force_n, float))
        return ok

    original = run.step
    for k in range(run.n_steps):
        if not logging_step(k):
            break
    r = run.result(0.0)
    run.close()
    ts = r.timeseries
    t = ts["time_s"]
    dt = t[1] - t[0]
    weight = float(run.params.mass_kg * run.settings.gravity_mps2)
    planned = run.controller.planned_contact
    c = r.summary["contact"]
    z = r.summary["zmp"]
    print(f"friction {a.friction:g} options {options}: ratio {c['peak_friction_ratio']:.3f} peak x / y "
          f"{z['x']['peak_error_m'] / z['x']['sigma_m']:.3f} / {z['y']['peak_error_m'] / z['y']['sigma_m']:.3f} sigma "
          f"chatter {c['chatter_fraction']:.4f} fell {r.summary['fell']}")
    n = len(t)
    f_int = np.hypot(*internal_force_n(ts["force_left_n"], ts["force_right_n"]).T)
    total_ft = np.hypot(*(ts["force_left_n"][:, :2] + ts["force_right_n"][:, :2]).T)
    for s in SIDES:
        f = ts[f"force_{s}_n"]
        ft = np.hypot(f[:, 0], f[:, 1])
        loaded = f[:, 2] > LOADED_FRACTION * weight
        ratio = np.where(loaded, ft / np.maximum(f[:, 2], 1e-9), 0.0)
        plan = np.asarray(planned[s][:n], bool)
        # the controller's sample k produces the targets of sample k + 1: dist_ft[s][k] acts at k + 1
        dft = np.vstack([np.full((1, 2), np.nan)] + dist_ft[s][:n - 1])
        hot = ratio >= a.threshold
        k = 0
        while k < n:
            if not hot[k]:
                k += 1
                continue
            k1 = k
            while k1 + 1 < n and hot[k1 + 1]:
                k1 += 1
            j = k + int(np.argmax(ratio[k:k1 + 1]))
            down = [i for i in range(j, 0, -1) if plan[i] and not plan[i - 1]]
            up = [i for i in range(j, n) if not plan[i] and plan[i - 1]]
            since = (j - down[0]) * dt * 1e3 if down else float("nan")
            until = (up[0] - j) * dt * 1e3 if up else float("nan")
            print(f"{s[0]} {t[k]:.3f}-{t[k1]:.3f} s: peak {ratio[j]:.3f} at {t[j]:.3f} s, f_n {f[j, 2]:.1f} N "
                  f"(range {f[k:k1 + 1, 2].min():.0f}-{f[k:k1 + 1, 2].max():.0f}), |f_t| {ft[j]:.1f} N, "
                  f"distribution's |t_i| {np.hypot(*dft[j]):.1f} N, both feet's |F_t| {total_ft[j]:.1f} N, internal {f_int[j]:.1f} N, plan: {since:.0f} ms after touch-down, "
                  f"{until:.0f} ms before lift-off, in plan contact {bool(plan[j])}")
            k = k1 + 1


if __name__ == "__main__":
    main()
