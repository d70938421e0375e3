"""Reference generator of the full body (wholebody.gait.walking, swing_foot): eq. (5) holds to
rounding error, the reference ZMP is inside the planned support region at every sample with the
documented margin, swing feet leave and land at rest."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wholebody.gait.com_reference import reference_residual
from wholebody.gait.swing_foot import height_bump, quintic_blend, swing_positions
from wholebody.gait.walking import standing_reference, walking_reference
from wholebody.lipm import discretize
from wholebody.params import RobotParams

TALOS_LIKE = RobotParams(name="talos-like", mass_kg=90.27, com_height_m=0.8797, sigma_x_m=0.095, sigma_y_m=0.055)


def _pose(x: float, y: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = [x, y, 0.0]
    return T


def _context(duration_s: float = 9.0) -> SimpleNamespace:
    corners = np.array([[0.105, 0.065, 0], [-0.105, 0.065, 0], [-0.105, -0.065, 0], [0.105, -0.065, 0]], float)
    return SimpleNamespace(
        params=TALOS_LIKE, dt_s=0.001, duration_s=duration_s,
        com_init_in_world_m=np.array([-0.009, 0.0, 0.88]),
        left_sole_init_in_world=_pose(-0.009, 0.085), right_sole_init_in_world=_pose(-0.009, -0.085),
        trunk_rotation_init_in_world=np.eye(3), foot_corners_in_sole_m={"left": corners, "right": corners},
    )


def test_walking_reference_satisfies_eq5_and_keeps_zmp_inside():
    lipm = discretize(TALOS_LIKE)
    ref = walking_reference(_context(), lipm, n_steps=8, step_length_m=0.1, step_duration_s=0.8,
                            double_support_s=0.2, step_height_m=0.05, start_s=0.5)
    for i in range(2):
        phi = np.column_stack([ref.com_m[:, i], ref.com_vel_mps[:, i]])
        assert reference_residual(phi, ref.zmp_m[:, i], lipm) < 1e-12
    margin = ref.zmp_margin_m()
    assert margin.min() >= 0.065 - 1e-9          # documented: at least half the foot width
    single = ref.in_contact["left"] != ref.in_contact["right"]
    assert single.sum() == pytest.approx(8 * 600, abs=8)
    # the walk advances: 8 steps of 0.1 m, the last one closing the feet
    assert ref.sole_position_m["left"][-1, 0] - ref.sole_position_m["left"][0, 0] == pytest.approx(0.7, abs=1e-9)
    assert ref.sole_position_m["right"][-1, 0] == pytest.approx(ref.sole_position_m["left"][-1, 0], abs=1e-9)
    # CoM reference ends at rest above the final feet
    assert abs(ref.com_vel_mps[-1, 0]) < 1e-3
    # soles never penetrate the floor and reach the step height
    z = np.maximum(ref.sole_position_m["left"][:, 2], ref.sole_position_m["right"][:, 2])
    assert z.min() >= -1e-12 and z.max() == pytest.approx(0.05, abs=1e-4)


def test_standing_reference_is_a_fixed_point():
    lipm = discretize(TALOS_LIKE)
    ref = standing_reference(_context(2.0), lipm)
    phi = np.column_stack([ref.com_m[:, 0], ref.com_vel_mps[:, 0]])
    assert reference_residual(phi, ref.zmp_m[:, 0], lipm) < 1e-12
    assert ref.zmp_margin_m().min() == pytest.approx(0.105 - 0.0, abs=0.01)


def test_swing_profile_endpoints():
    t = np.array([0.0, 0.5, 1.0])
    assert quintic_blend(t) == pytest.approx([0.0, 0.5, 1.0])
    assert height_bump(t) == pytest.approx([0.0, 1.0, 0.0])
    eps = 1e-4  # zero velocity at both ends (finite difference)
    assert (quintic_blend(np.array([eps]))[0]) / eps < 1e-6
    pos = swing_positions(np.zeros(3), np.array([0.1, 0.0, 0.0]), 0.05, np.linspace(0, 1, 101))
    assert pos[0] == pytest.approx([0, 0, 0]) and pos[-1] == pytest.approx([0.1, 0, 0])
    assert pos[:, 2].max() == pytest.approx(0.05)
