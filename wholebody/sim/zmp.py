"""Measured ZMP of the simulated robot, two independent ways.

1. From contact points: per foot, the normal forces f_i at contact points p_i give the
   centre of pressure CoP = sum f_i p_i / sum f_i; on a flat floor the total ZMP is the
   normal-force-weighted mean of the per-foot CoPs (tangential forces act in the floor plane
   and do not move the ZMP).
2. From the ankle force-torque sensors (PyBullet joint reaction wrench). Three corrections
   are needed for it to match method 1 (found in a trial, verified in tests/test_zmp.py):
   - request joint feedback in WORLD space (``JOINT_FEEDBACK_IN_WORLD_SPACE``): the wrench
     is then the force/moment the parent link applies on the foot, the moment taken about
     the foot link's centre of mass as PyBullet places it (its inertial frame origin);
   - add the foot's own weight (the sensor carries the foot body, not only the floor);
   - add the motor torque about the joint axis, which the reaction wrench does not include.
   The floor wrench on the foot is then F_g = -F_s - m_foot g,
   M_g(r) = -(M_s + tau_motor a) - (c_foot - r) x m_foot g, and its CoP on z = z_floor
   follows from M_g(p) = M_g(r) + (r - p) x F_g having no horizontal component.

The paper's ZMP p of (1)-(2) is the total measured ZMP; Lemma 1's criterion is that it stays
strictly inside the support polygon (:mod:`wholebody.sim.support`).
"""

from __future__ import annotations

import math
from typing import Sequence

NAN2 = (math.nan, math.nan)


def cop_from_contact_points(points: Sequence[tuple]) -> tuple[float, float, float]:
    """CoP of one foot from its contact points ``(x, y, z, normal_force_n, ...)``.

    Returns ``(normal_force_n, cop_x_m, cop_y_m)``; the CoP is NaN without contact.
    """
    fz, cx, cy, _ = foot_contact_wrench(points)
    return fz, cx, cy


def foot_contact_wrench(points: Sequence[tuple]) -> tuple[float, float, float, tuple[float, float, float]]:
    """:func:`cop_from_contact_points` and the total contact force in one pass over the points
    ``(x, y, z, normal_force_n[, force_on_foot_in_world_n (3-tuple)])`` (the backends'
    ``foot_contacts``; points without a force vector add none).

    Returns ``(normal_force_n, cop_x_m, cop_y_m, force_in_world_n)``; every sum in the order of the points.
    """
    fz = sx = sy = fx = fy = fzt = 0.0
    for pt in points:
        fn = pt[3]
        fz += fn
        sx += fn * pt[0]
        sy += fn * pt[1]
        if len(pt) > 4:
            f = pt[4]
            fx += f[0]
            fy += f[1]
            fzt += f[2]
    if fz <= 0.0:
        return 0.0, math.nan, math.nan, (fx, fy, fzt)
    return fz, sx / fz, sy / fz, (fx, fy, fzt)


def combine_cops(normal_forces_n: Sequence[float], cops_m: Sequence[tuple[float, float]]) -> tuple[float, float]:
    """Total ZMP on a flat floor: per-foot CoPs weighted by their normal forces."""
    total = 0.0
    sx = 0.0
    sy = 0.0
    for fz, cop in zip(normal_forces_n, cops_m):
        if fz > 0.0:
            total += fz
            sx += fz * cop[0]
            sy += fz * cop[1]
    if total <= 0.0:
        return NAN2
    return sx / total, sy / total


def floor_wrench_from_ankle_sensor(
    reaction_wrench_in_world: Sequence[float],
    motor_torque_nm: float,
    joint_axis_in_world: Sequence[float],
    foot_mass_kg: float,
    foot_com_in_world_m: Sequence[float],
    sensor_point_in_world_m: Sequence[float],
    gravity_mps2: float = 9.81,
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Floor wrench on a foot (force, moment about ``sensor_point``) from the ankle sensor.

    Args:
        reaction_wrench_in_world: PyBullet's joint reaction ``[Fx, Fy, Fz, Mx, My, Mz]`` in
            world space (force of the parent on the foot, moment about the foot link's
            inertial origin ``sensor_point_in_world_m``).
        motor_torque_nm: applied motor torque about the joint axis.
        joint_axis_in_world: unit joint axis.
        foot_mass_kg, foot_com_in_world_m: the body below the sensor.

    Pure Python floats (it runs twice per 1 ms step); returns (force, moment) 3-tuples.
    """
    w = -gravity_mps2 * foot_mass_kg  # weight (0, 0, w)
    f = reaction_wrench_in_world
    a = joint_axis_in_world
    force_floor = (-f[0], -f[1], -f[2] - w)
    # lever = c_foot - r ; lever x (0, 0, w) = (ly w, -lx w, 0)
    lx = foot_com_in_world_m[0] - sensor_point_in_world_m[0]
    ly = foot_com_in_world_m[1] - sensor_point_in_world_m[1]
    moment_floor = (
        -(f[3] + motor_torque_nm * a[0]) - ly * w,
        -(f[4] + motor_torque_nm * a[1]) + lx * w,
        -(f[5] + motor_torque_nm * a[2]),
    )
    return force_floor, moment_floor


def cop_from_wrench(force_n: Sequence[float], moment_nm: Sequence[float], point_m: Sequence[float],
                    floor_z_m: float = 0.0, min_normal_force_n: float = 1e-6) -> tuple[float, float]:
    """Point of the floor plane z = floor_z where the wrench (force, moment about ``point``)
    has no horizontal moment: the CoP. NaN if the normal force is ~0."""
    fz = float(force_n[2])
    if fz <= min_normal_force_n:
        return NAN2
    h = float(point_m[2]) - floor_z_m
    x = float(point_m[0]) - (float(moment_nm[1]) + h * float(force_n[0])) / fz
    y = float(point_m[1]) + (float(moment_nm[0]) - h * float(force_n[1])) / fz
    return x, y
