"""A synthetic recorded run for the record/plot/replay tests (no physics): Talos in its
SRDF posture swaying sideways, a rectangular push, the support polygon of the two box
feet from pinocchio. Every channel of the contract, at 1 ms."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wholebody.gait.support_region import convex_hull, signed_margin


@dataclass(frozen=True)
class SyntheticRun:
    summary: dict[str, Any]
    timeseries: dict[str, np.ndarray]
    metadata: dict[str, Any]
    fell: bool = False


def synthetic_talos_run(duration_s: float = 1.0, dt_s: float = 0.001, push_n: float = 60.0) -> SyntheticRun:
    from wholebody.body import load_robot_model

    robot = load_robot_model("talos")
    n = int(round(duration_s / dt_s)) + 1
    t = np.arange(n) * dt_s
    q0 = robot.q_reference.copy()
    sway = 0.01 * np.sin(2 * np.pi * t / max(duration_s, 1e-9))
    q = np.tile(q0, (n, 1))
    q[:, 1] += sway
    corners = np.vstack([robot.foot_corners_in_world(q0, s)[:, :2] for s in ("left", "right")])
    hull = convex_hull(corners)
    poly = np.full((n, 8, 2), np.nan)
    poly[:, : len(hull)] = hull
    com0 = robot.com(q0)
    com = np.tile(com0, (n, 1))
    com[:, 1] += sway
    zmp_ref = np.tile(com0[:2], (n, 1))
    zmp = com[:, :2].copy()
    zmp[:, 1] += 0.3 * sway
    push = np.zeros((n, 3))
    on = (t >= 0.3 * duration_s) & (t < 0.3 * duration_s + 0.1)
    push[on, 1] = push_n
    margin = np.array([signed_margin(z, hull) for z in zmp])
    ts = {
        "time_s": t, "q_pin": q,
        "com_ref_m": np.tile(com0[:2], (n, 1)), "com_cmd_m": com.copy(), "com_meas_m": com,
        "com_vel_meas_mps": np.gradient(com, dt_s, axis=0),
        "zmp_ref_m": zmp_ref, "zmp_cmd_m": zmp_ref.copy(), "zmp_contacts_m": zmp,
        "zmp_ft_m": zmp + 1e-4,
        "force_left_n": np.tile([0, 0, 450.0], (n, 1)), "force_right_n": np.tile([0, 0, 450.0], (n, 1)),
        "cop_left_m": np.tile(corners[:4].mean(axis=0), (n, 1)),
        "cop_right_m": np.tile(corners[4:].mean(axis=0), (n, 1)),
        "contact_left": np.ones(n, bool), "contact_right": np.ones(n, bool),
        "push_force_n": push, "push_point_m": com.copy(),
        "support_polygon_m": poly, "support_margin_m": margin,
    }
    err = np.abs(zmp - zmp_ref).max(axis=0)
    summary = {
        "robot": "talos", "controller": "synthetic", "duration_s": duration_s, "fell": False,
        "fall_time_s": None, "zmp_left_support": bool(margin.min() <= 0),
        "min_support_margin_m": float(margin.min()),
        "zmp": {ax: {"peak_error_m": float(err[i]), "sigma_m": [robot.sigma_x_m, robot.sigma_y_m][i]}
                for i, ax in enumerate("xy")},
        "pushes": [{"impulse_ns": push_n * 0.1, "energy_l2": float(np.sqrt(np.sum(push[:, 1] ** 2)))}],
        "realtime_factor": 1.234,
    }
    metadata = {"robot": "talos", "controller": "synthetic", "joint_names": list(robot.joint_names),
                "urdf": str(robot.assets.urdf_path), "dt_s": dt_s,
                "sigma_x_m": robot.sigma_x_m, "sigma_y_m": robot.sigma_y_m}
    return SyntheticRun(summary, ts, metadata)
