"""What the LIPM itself gives for the walk's lateral push (issue 10's "walking peak <= 0.5 sigma_y").

The issue asks the 8-step walk with the lateral 0.7 gamma_y half-sine
(``scripts/scenarios/walk_8_steps_lateral_push.yaml``) for a peak ZMP error <= 0.5 sigma_y. This
script computes what the paper's model gives for that exact push with the same K (the robust
controller's, Theorem 1 on Talos' LIPM), two ways that must agree:

1. the error dynamics (7) alone, e[k+1] = A_2d e[k] - B_wd w[k], z = K e (14), from e = 0
   (``wholebody.control.lipm_prediction.lipm_zmp_error``, the run summary's ``lipm_peak_error_m``);
2. the LIPM plant (4) WALKING the same footstep plan under law (6), u = mu - K (phi - x), phi the
   exact reference (5) of the plan's mu (``wholebody.lipm.simulate_tracking``): peak |mu - u| over
   the run, with and without the push. On the LIPM the walk itself adds nothing (phi satisfies (5),
   so e stays 0 without a push) and the push alone sets the peak.

With ``--full-body`` it also runs the full body (PyBullet, oracle, the scenario's defaults) with and
without the push and splits its peak y error: the walk's own error (the run without the push), the
push response (the difference of the two runs), and the LIPM's z at the same instants.

Usage: python scripts/walk_push_lipm_bound.py [--full-body] [--options 'key=value,...']
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

SCENARIO = Path(__file__).resolve().parent / "scenarios" / "walk_8_steps_lateral_push.yaml"


def lipm_walk_push(scenario_path: Path = SCENARIO) -> dict:
    """The LIPM figures of the module docstring for the walk scenario at ``scenario_path``:
    sigma_y [m], the push's LIPM-equivalent force samples (N,) [N] on y, the peak |z| of (7) [m],
    and the peaks of |mu - u| of the LIPM walking the plan with / without the push [m], with the
    time of the push peak [s]."""
    from wholebody.body import load_robot_model
    from wholebody.control.lipm_prediction import lipm_zmp_error
    from wholebody.gait.com_reference import com_reference
    from wholebody.gait.footsteps import plan_footsteps
    from wholebody.gait.zmp_reference import zmp_reference
    from wholebody.lipm import discretize, simulate_tracking
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import resolve_pushes
    from wholebody.synthesis import synthesize_robust

    scenario = load_scenario(scenario_path)
    params = load_robot_model("talos").robot_params()
    dt = params.dt_s
    n = int(round(scenario.duration_s / dt))
    # pushes at the CoM (no link): the LIPM-equivalent force is the force itself
    pushes = resolve_pushes(scenario, params, n, dt, {None: params.com_height_m})
    w = sum(p.samples_n[:n, 1] for p in pushes)
    lipm = discretize(params)
    K = synthesize_robust(params, "y").K
    z7 = lipm_zmp_error(K, lipm, np.concatenate([w, np.zeros(5000)]))
    gait = scenario.gait  # the walk's plan as gait.walking.walking_reference builds it (its defaults)
    ds = 0.2 if gait.double_support_s is None else gait.double_support_s
    start = 0.5 if gait.start_s is None else gait.start_s
    walk_s = gait.n_steps * gait.step_duration_s + ds
    plan = plan_footsteps(n_steps=gait.n_steps, step_length_m=gait.step_length_m,
                          step_width_m=gait.step_width_m or 0.17, step_duration_s=gait.step_duration_s,
                          double_support_s=ds, initial_stand_s=start,
                          final_stand_s=max(scenario.duration_s - start - walk_s, 0.0) + 1.0,
                          foot_length_m=params.foot_length_m or 0.21, foot_width_m=params.foot_width_m or 0.13)
    mu = zmp_reference(plan, dt).zmp_m[:n, 1]
    phi = com_reference(mu, lipm)
    pushed = simulate_tracking(lipm, K, phi, mu, w)
    quiet = simulate_tracking(lipm, K, phi, mu, np.zeros(n))
    sigma = float(params.sigma_y_m)
    k_peak = int(np.argmax(np.abs(pushed.z)))
    return {"sigma_y_m": sigma, "force_n": w, "peak_z7_m": float(np.max(np.abs(z7))),
            "peak_walk_push_m": float(np.max(np.abs(pushed.z))), "peak_walk_quiet_m": float(np.max(np.abs(quiet.z))),
            "peak_time_s": k_peak * dt, "z_walk_push_m": pushed.z, "push_peak_force_n": float(np.max(np.abs(w))),
            "push_energy_n": float(np.sqrt(np.sum(w * w)))}


def _full_body(options: dict, lipm_z: np.ndarray) -> None:
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import TalosRun

    scenario = load_scenario(SCENARIO)
    runs = {}
    for name, sc in (("push", scenario), ("no push", scenario.model_copy(update={"pushes": ()}))):
        r = TalosRun(sc, controller_options=options or None).run_to_end()
        ts = r.timeseries
        runs[name] = (ts["zmp_contacts_m"][:, 1] - ts["zmp_ref_m"][:, 1],
                      ts["zmp_cmd_m"][:, 1] - ts["zmp_ref_m"][:, 1], r.summary["zmp"]["y"]["sigma_m"])
    (e_p, c_p, sigma), (e_q, c_q, _) = runs["push"], runs["no push"]
    t = np.arange(e_p.size) * 1e-3
    resp = e_p - e_q
    k = int(np.nanargmax(np.abs(e_p)))
    kr = int(np.nanargmax(np.abs(resp)))
    kc = int(np.nanargmax(np.abs(c_p)))
    lz = -lipm_z[: e_p.size]  # measured - reference ZMP is u - mu = -z on the LIPM
    print(f"full body, walk + push: peak |meas - ref| y {abs(e_p[k]) * 1e3:.2f} mm = {abs(e_p[k]) / sigma:.3f} sigma_y "
          f"at {t[k]:.3f} s; there: walk without push {e_q[k] * 1e3:+.2f} mm, push response {resp[k] * 1e3:+.2f} mm, "
          f"LIPM {lz[k] * 1e3:+.2f} mm, commanded (u - mu) {c_p[k] * 1e3:+.2f} mm")
    print(f"  commanded u - mu: peak {abs(c_p[kc]) * 1e3:.2f} mm = {abs(c_p[kc]) / sigma:.3f} sigma_y at {t[kc]:.3f} s "
          f"(walk without push there {c_q[kc] * 1e3:+.2f} mm, LIPM {lz[kc] * 1e3:+.2f} mm)")
    print(f"  push response (walk+push minus walk): peak {abs(resp[kr]) * 1e3:.2f} mm = {abs(resp[kr]) / sigma:.3f} "
          f"sigma_y at {t[kr]:.3f} s (LIPM peak {np.max(np.abs(lz)) * 1e3:.2f} mm = {np.max(np.abs(lz)) / sigma:.3f})")
    rc = c_p - c_q
    krc = int(np.nanargmax(np.abs(rc)))
    print(f"  commanded push response (u - mu with minus without the push): peak {abs(rc[krc]) * 1e3:.2f} mm = "
          f"{abs(rc[krc]) / sigma:.3f} sigma_y at {t[krc]:.3f} s (LIPM there {lz[krc] * 1e3:+.2f} mm)")
    kq = int(np.nanargmax(np.abs(e_q)))
    q = abs(e_q[kq])
    print(f"  walk without push: peak {q * 1e3:.2f} mm = {q / sigma:.3f} sigma_y at {t[kq]:.3f} s; at the push onset (3.7 s) "
          f"{e_q[3700] * 1e3:+.2f} mm")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--full-body", action="store_true")
    ap.add_argument("--options", default="")
    a = ap.parse_args()
    r = lipm_walk_push()
    s = r["sigma_y_m"]
    print(f"push: half-sine, peak {r['push_peak_force_n']:.1f} N, energy {r['push_energy_n']:.1f} N (l2)")
    print(f"LIPM, error dynamics (7): peak |z| {r['peak_z7_m'] * 1e3:.3f} mm = {r['peak_z7_m'] / s:.4f} sigma_y")
    print(f"LIPM walking the plan under (6): with the push {r['peak_walk_push_m'] * 1e3:.3f} mm = "
          f"{r['peak_walk_push_m'] / s:.4f} sigma_y at {r['peak_time_s']:.3f} s; "
          f"without {r['peak_walk_quiet_m'] * 1e3:.2e} mm")
    print(f"target 0.5 sigma_y = {0.5 * s * 1e3:.1f} mm: the LIPM itself exceeds it by "
          f"{r['peak_z7_m'] / s - 0.5:.4f} sigma_y ({(r['peak_z7_m'] / (0.5 * s) - 1) * 100:.1f} %)")
    if a.full_body:
        _full_body(eval(f"dict({a.options})"), r["z_walk_push_m"])  # noqa: S307 (options typed by hand)


if __name__ == "__main__":
    main()
