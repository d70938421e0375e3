"""``robot: paper`` -- the LIPM-only run of the paper's robot (Table I), milliseconds per run.

Per axis the plant is the ZOH-discretized LIPM (4) of ``robots/paper.yaml`` and the controller
is the tracking law (6) ``u = mu - K (phi - x)`` with the scenario controller's gain:

* ``robust``: the Theorem 1 optimum for the axis' sigma (:func:`wholebody.synthesis.synthesize_robust`),
* ``hinf1``..``hinf4``: the H-infinity designs (:func:`wholebody.synthesis.synthesize_hinf`),
* ``dcm``: the hand-tuned DCM gain (:func:`wholebody.control.dcm.dcm_gain`),
* ``rigid``: K = 0 (no balance feedback: the ZMP stays at the reference and a push makes the
  CoM diverge).

Gains are synthesized once per process and cached. Only ``gait: {type: stand}`` is supported
(reference mu = 0, phi = 0: the support centre). Pushes are the runner's profiles
(:func:`wholebody.scenario.runner.resolve_pushes`), applied at the CoM; their x, y components
are the LIPM forces w of (1) on each axis (``link:`` is rejected: the LIPM has no links).

Verdicts, per axis with the ZMP error z = mu - u = K e of (14):

* ``zmp_left_support``: |z| >= sigma at some step on some axis (the paper's criterion: the ZMP
  must stay *strictly* inside mu +- sigma, Lemma 1);
* ``min_support_margin_m``: min over steps and axes of sigma - |z|;
* ``fell``: the DCM xi = c + c_dot / omega0 left mu +- sigma on some axis -- from there no ZMP
  inside the admissible region can bring the CoM to rest (capture criterion); ``fall_time_s``
  is the first such instant. The linear closed loop itself never falls; this is what a ZMP
  bounded to the region could not recover.
"""

from __future__ import annotations

import time
from functools import lru_cache
from typing import Any

import numpy as np

from ..exceptions import ScenarioError
from ..params import RobotParams, load_robot_params

AXES = ("x", "y")
MAX_VERTICES = 8


@lru_cache(maxsize=None)
def paper_params() -> RobotParams:
    return load_robot_params("paper")


@lru_cache(maxsize=None)
def controller_gain(controller: str, axis: str) -> tuple[float, float]:
    """K of (6) for ``controller`` on ``axis`` of the paper robot (cached per process)."""
    params = paper_params()
    if controller == "robust":
        from ..synthesis import synthesize_robust

        K = synthesize_robust(params, axis).K
    elif controller.startswith("hinf") and controller[4:] in ("1", "2", "3", "4"):
        from ..synthesis import synthesize_hinf

        K = synthesize_hinf(params, axis, int(controller[4:])).K
    elif controller == "dcm":
        from ..control.dcm import dcm_gain

        K = dcm_gain(params.omega0)
    elif controller == "rigid":
        K = (0.0, 0.0)
    else:  # pragma: no cover - the schema rejects other names
        raise ScenarioError("controller", f"unknown controller {controller!r} for robot paper")
    K = np.asarray(K, dtype=float).reshape(-1)
    return float(K[0]), float(K[1])


def preload(controllers: tuple[str, ...] = ("robust", "hinf1", "hinf2", "hinf3", "hinf4", "dcm", "rigid")) -> None:
    """Synthesize and cache every gain (a campaign worker calls this once)."""
    for controller in controllers:
        for axis in AXES:
            controller_gain(controller, axis)


def run_paper_scenario(scenario: Any, *, progress: bool = False, **options: Any) -> Any:
    """LIPM-only run of ``scenario`` (see module docstring); returns the runner's RunResult."""
    from ..lipm import discretize
    from .runner import RunResult, resolve_pushes

    if options:
        raise ScenarioError("options", f"robot paper takes no runner options, got {sorted(options)}")
    if scenario.gait.type != "stand":
        raise ScenarioError("gait.type", "robot paper (LIPM-only run) supports only stand")
    for i, spec in enumerate(scenario.pushes):
        if spec.link is not None:
            raise ScenarioError(f"pushes.{i}.link", "robot paper is a LIPM: pushes act at the CoM, no links")
    params = paper_params()
    lipm = discretize(params)
    dt = params.dt_s
    n = int(round(scenario.duration_s / dt))
    t_wall = time.perf_counter()
    pushes = resolve_pushes(scenario, params, n, dt, {None: params.com_height_m})
    force = np.zeros((n, 3))
    for rp in pushes:
        force += rp.samples_n
    omega0 = lipm.omega0
    x = np.zeros((n + 1, 2, 2))  # step, axis, [c, c_dot]
    u = np.zeros((n, 2))
    for j, axis in enumerate(AXES):
        k1, k2 = controller_gain(scenario.controller, axis)
        x[:, j], u[:, j] = _simulate_axis(lipm, k1, k2, force[:, j])
    wall_s = time.perf_counter() - t_wall
    z = -u  # mu = 0: z = mu - u
    sigma = np.array([params.sigma_x_m, params.sigma_y_m])
    margin_axes = sigma[None, :] - np.abs(z)
    margin = margin_axes.min(axis=1)
    xi = x[1:, :, 0] + x[1:, :, 1] / omega0  # DCM after each step
    out = np.any(np.abs(xi) > sigma[None, :], axis=1)
    fell = bool(out.any())
    t = (np.arange(n) + 1) * dt
    fall_time = float(t[np.argmax(out)]) if fell else None
    ts = _timeseries(t, x, u, force, margin, sigma, params.com_height_m)
    summary = _summary(scenario, params, z, margin, fell, fall_time, pushes, force, dt, wall_s, n)
    metadata = {"robot": "paper", "dt_s": dt, "joint_names": [], "robot_params": params.__dict__.copy(),
                "gains": {axis: list(controller_gain(scenario.controller, axis)) for axis in AXES},
                "note": "LIPM-only run (wholebody.scenario.lipm_runner): no full-body channels"}
    return RunResult(summary=summary, timeseries=ts, metadata=metadata, fell=fell)


def _simulate_axis(lipm: Any, k1: float, k2: float, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plant (4) under (6) with mu = 0, phi = 0 on one axis (scalar loop; same recursion as
    :func:`wholebody.lipm.simulate_tracking`, which the tests compare against)."""
    a11, a12, a21, a22 = (float(v) for v in lipm.A_d.reshape(-1))
    bw1, bw2 = (float(v) for v in lipm.B_wd.reshape(-1))
    bu1, bu2 = (float(v) for v in lipm.B_ud.reshape(-1))
    n = w.shape[0]
    xs = np.empty((n + 1, 2))
    us = np.empty(n)
    c = cd = 0.0
    xs[0] = (0.0, 0.0)
    wl = w.tolist()
    for k in range(n):
        uk = k1 * c + k2 * cd  # u = mu - K (phi - x) with mu = phi = 0
        wk = wl[k]
        c, cd = a11 * c + a12 * cd + bw1 * wk + bu1 * uk, a21 * c + a22 * cd + bw2 * wk + bu2 * uk
        us[k] = uk
        xs[k + 1] = (c, cd)
    return xs, us


def _rectangle(sigma: np.ndarray) -> np.ndarray:
    sx, sy = sigma
    poly = np.full((MAX_VERTICES, 2), np.nan)
    poly[:4] = [(-sx, -sy), (sx, -sy), (sx, sy), (-sx, sy)]  # counter-clockwise
    return poly


def _timeseries(t, x, u, force, margin, sigma, h) -> dict[str, np.ndarray]:
    n = t.shape[0]
    nan2 = np.full((n, 2), np.nan)
    com = np.column_stack([x[1:, 0, 0], x[1:, 1, 0], np.full(n, h)])
    vel = np.column_stack([x[1:, 0, 1], x[1:, 1, 1], np.zeros(n)])
    return {
        "time_s": t, "q_pin": np.zeros((n, 0)),
        "com_ref_m": np.zeros((n, 2)), "com_cmd_m": np.full((n, 3), np.nan),
        "com_meas_m": com, "com_vel_meas_mps": vel,
        "zmp_ref_m": np.zeros((n, 2)), "zmp_cmd_m": u.copy(), "zmp_contacts_m": u.copy(), "zmp_ft_m": nan2.copy(),
        "force_left_n": np.full((n, 3), np.nan), "force_right_n": np.full((n, 3), np.nan),
        "cop_left_m": nan2.copy(), "cop_right_m": nan2.copy(),
        "contact_left": np.ones(n, dtype=bool), "contact_right": np.ones(n, dtype=bool),
        "push_force_n": force.copy(), "push_point_m": np.where(np.any(force != 0, axis=1)[:, None], com, np.nan),
        "support_polygon_m": np.broadcast_to(_rectangle(sigma), (n, MAX_VERTICES, 2)).copy(),
        "support_margin_m": margin,
    }


def _summary(scenario, params, z, margin, fell, fall_time, pushes, force, dt, wall_s, n) -> dict:
    from .summary import push_summary

    zmp = {}
    for j, axis in enumerate(AXES):
        peak = float(np.max(np.abs(z[:, j]))) if n else 0.0
        zmp[axis] = {"peak_error_m": peak, "sigma_m": float(params.sigma(axis)), "lipm_peak_error_m": peak,
                     "commanded_vs_measured_rms_m": 0.0}
    rows = [push_summary(rp, dt, 1.0, applied=bool(np.any(rp.samples_n != 0))) for rp in pushes]
    simulated = n * dt
    return {
        "robot": "paper", "controller": scenario.controller, "duration_s": float(scenario.duration_s),
        "simulated_s": simulated, "seed": int(scenario.seed),
        "fell": fell, "fall_time_s": fall_time, "fall_reason": "dcm_outside_support" if fell else None,
        "zmp_left_support": bool(n and margin.min() <= 0.0),
        "min_support_margin_m": float(margin.min()) if n else None,
        "zmp": zmp, "pushes": rows,
        "zmp_methods_rms_diff_m": None, "zmp_methods_rms_diff_pushes_m": None, "zmp_methods_max_diff_m": None,
        "base_drift_m": None, "max_foot_tilt_rad": None, "foot_lifted": False, "max_trunk_tilt_rad": None,
        "realtime_factor": simulated / wall_s if wall_s > 0 else None,
        "gains": {axis: list(controller_gain(scenario.controller, axis)) for axis in AXES},
    }
