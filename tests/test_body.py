"""Robot description: assets, joint mapping by name, feet, mass, half-sitting, LIPM params, IK."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from wholebody.body import load_robot_model
from wholebody.body.assets import placo_urdf_path, talos_assets
from wholebody.exceptions import RobotModelError


@pytest.fixture(scope="module")
def model():
    return load_robot_model("talos")


def test_assets_locate_the_reduced_box_urdf_and_resolve_packages():
    a = talos_assets()
    assert a.urdf_path.name == "talos_reduced_box.urdf" and a.urdf_path.is_file()
    assert a.srdf_path.is_file()
    text = placo_urdf_path(a).read_text()
    assert "package://" not in text
    # every mesh the rewritten URDF names exists on disk
    meshes = [m.get("filename") for m in ET.fromstring(text).iter("mesh")]
    assert meshes and all(__import__("os").path.isfile(f) for f in meshes)


def test_joint_names_and_round_trip_by_name(model):
    assert len(model.joint_names) == 32
    assert "gripper_left_joint" in model.joint_names and "leg_right_6_joint" in model.joint_names
    rng = np.random.default_rng(1)
    q = model.neutral()
    q[7:] = rng.uniform(-0.5, 0.5, size=32)
    named = model.joints_to_dict(q)
    assert np.array_equal(model.joints_from_dict(named), q)
    # indices are a permutation of 7..38
    assert sorted(model.q_index.values()) == list(range(7, 39))
    with pytest.raises(RobotModelError, match="no joint 'elbow'"):
        model.joints_from_dict({"elbow": 0.0})


def test_mass_equals_the_sum_of_urdf_link_masses(model):
    root = ET.parse(model.assets.urdf_path).getroot()
    total = sum(float(l.find("inertial/mass").get("value")) for l in root.iter("link") if l.find("inertial") is not None)
    assert model.mass_kg == pytest.approx(total, rel=1e-12)
    assert model.mass_kg == pytest.approx(90.272192, abs=1e-6)


def test_feet_from_collision_boxes(model):
    for side in ("left", "right"):
        f = model.feet[side]
        assert (f.length_m, f.width_m) == pytest.approx((0.21, 0.13), abs=1e-12)
        # box centre at z = -0.1 in the ankle frame, height 0.02, sole frame at -0.107
        assert f.center_in_sole_m == pytest.approx([0.0, 0.0, -0.003], abs=1e-12)
        assert f.corners_in_sole_m[:, 0].min() == pytest.approx(-0.105)
        assert f.mass_kg == pytest.approx(1.59457 + 0.01, abs=1e-9)


def test_half_sitting_com_above_middle_of_feet_feet_flat(model):
    q = model.half_sitting
    com = model.com(q)
    center = model.support_center(q)
    assert np.hypot(*(com[:2] - center[:2])) < 1e-4
    for side in ("left", "right"):
        T = model.sole_pose(q, side)
        assert T[:3, :3] == pytest.approx(np.eye(3), abs=1e-4)
        assert model.foot_corners_in_world(q, side)[:, 2] == pytest.approx(np.zeros(4), abs=1e-5)
    assert model.sole_pose(q, "left")[1, 3] == pytest.approx(-model.sole_pose(q, "right")[1, 3], abs=1e-6)


def test_robot_params_come_from_the_model(model):
    p = model.robot_params()
    assert p.name == "talos" and p.dt_s == 0.001
    assert p.mass_kg == model.mass_kg
    assert p.com_height_m == pytest.approx(model.com(model.half_sitting)[2], abs=1e-12)
    assert 0.8 < p.com_height_m < 0.95
    margin = model.sigma_safety_margin_m
    assert p.sigma_x_m == pytest.approx(0.21 / 2 - margin) and p.sigma_y_m == pytest.approx(0.13 / 2 - margin)


def test_placo_ik_maps_by_name_and_reaches_a_moved_com(model):
    from wholebody.body.ik import WholeBodyIK

    q0 = model.half_sitting
    ik = WholeBodyIK(model, q0)
    ik.set_configuration(q0)
    assert np.allclose(ik.configuration(), q0, atol=1e-12)
    # PlaCo's own kinematics agree with pinocchio's for the same named configuration
    T_placo = np.array(ik.robot.get_T_world_frame("left_sole_link"))
    assert T_placo == pytest.approx(model.sole_pose(q0, "left"), abs=1e-9)
    target = model.com(q0) + np.array([0.02, -0.015, -0.01])
    ik.set_targets(com_in_world_m=target, left_sole_in_world=model.sole_pose(q0, "left"),
                   right_sole_in_world=model.sole_pose(q0, "right"), trunk_rotation_in_world=np.eye(3))
    q = ik.solve(100)
    assert np.linalg.norm(model.com(q) - target) < 1e-4   # posture regularisation residual only
    for side in ("left", "right"):
        assert model.sole_pose(q, side) == pytest.approx(model.sole_pose(q0, side), abs=1e-5)
