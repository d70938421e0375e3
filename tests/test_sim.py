"""PyBullet backend: floating-base conventions, standing, pushes, falls, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from wholebody.body import load_robot_model
from wholebody.scenario.loader import load_scenario_text
from wholebody.scenario.runner import run_scenario
from wholebody.scenario.summary import NONDETERMINISTIC_FIELDS

pytestmark = pytest.mark.physics


@pytest.fixture(scope="module")
def model():
    return load_robot_model("talos")


@pytest.fixture(scope="module")
def backend(model):
    from wholebody.sim.backend import PyBulletBackend

    b = PyBulletBackend(model, model.half_sitting)
    yield b
    b.close()


def _random_state(model, seed):
    import pinocchio as pin

    rng = np.random.default_rng(seed)
    q = np.array(pin.randomConfiguration(model.model, -np.ones(model.nq), np.ones(model.nq)))
    q[:3] = rng.uniform(-0.5, 0.5, 3) + [0, 0, 1.5]
    q[3:7] = rng.normal(size=4)
    q[3:7] /= np.linalg.norm(q[3:7])
    q[3:7] *= np.sign(q[6])
    v = rng.normal(size=model.nv)
    return q, v


def test_link_poses_agree_with_pinocchio_for_a_random_configuration(model, backend):
    import pinocchio as pin

    q, v = _random_state(model, 3)
    backend.reset_configuration(q, v)
    pin.framesForwardKinematics(model.model, model.data, q)
    worst = 0.0
    for link in backend.link_index:
        if not model.model.existFrame(link):
            continue
        T_pb = backend.link_pose(link)
        T_pin = model.data.oMf[model.model.getFrameId(link)].homogeneous
        worst = max(worst, float(np.abs(T_pb - T_pin).max()))
    assert worst < 1e-6


def test_state_readout_round_trips_pose_and_local_velocity(model, backend):
    q, v = _random_state(model, 4)
    backend.reset_configuration(q, v)
    q_out, v_out = np.zeros(model.nq), np.zeros(model.nv)
    backend.read(q_out, v_out)
    assert q_out == pytest.approx(q, abs=1e-9)
    assert v_out == pytest.approx(v, abs=1e-9)


def test_link_velocities_agree_with_pinocchio(model, backend):
    """PyBullet's world-frame link velocities = pinocchio's frame velocity (LOCAL_WORLD_ALIGNED)
    for the state written in pinocchio's conventions (root frame, local base velocity)."""
    import pinocchio as pin

    q, v = _random_state(model, 5)
    backend.reset_configuration(q, v)
    pin.forwardKinematics(model.model, model.data, q, v)
    pin.updateFramePlacements(model.model, model.data)
    p = backend.p
    for link in ("torso_2_link", "leg_left_6_link", "arm_right_4_link"):
        idx = backend.link_index[link]
        st = p.getLinkState(backend.robot, idx, computeLinkVelocity=1, computeForwardKinematics=1,
                            physicsClientId=backend.client)
        # PyBullet reports the velocity of the link's centre of mass (st[0]); pinocchio's frame
        # velocity is at the frame origin: shift it to the same point.
        fid = model.model.getFrameId(link)
        vel = pin.getFrameVelocity(model.model, model.data, fid, pin.LOCAL_WORLD_ALIGNED)
        lin = vel.linear + np.cross(vel.angular, np.array(st[0]) - model.data.oMf[fid].translation)
        assert np.array(st[6]) == pytest.approx(lin, abs=1e-6)
        assert np.array(st[7]) == pytest.approx(vel.angular, abs=1e-6)


def _scenario(text: str):
    return load_scenario_text(text)


@pytest.fixture(scope="module")
def standing():
    """Standing still 10 s with the rigid posture (the one long physics run of this file)."""
    return run_scenario(_scenario("robot: talos\ncontroller: rigid\nduration_s: 10.0\n"))


def test_standing_10_s_drifts_less_than_1_mm(standing):
    q = standing.timeseries["q_pin"]
    assert not standing.fell and len(q) == 10000
    drift = np.linalg.norm(q[-1, :3] - q[0, :3])
    assert drift < 1e-3
    assert standing.summary["base_drift_m"] == pytest.approx(drift)


def test_static_zmp_equals_com_ground_projection(standing):
    ts = standing.timeseries
    late = ts["time_s"] > 5.0
    err = np.abs(ts["zmp_contacts_m"][late] - ts["com_meas_m"][late, :2])
    assert err.max() < 1e-3
    assert np.abs(ts["com_vel_meas_mps"][late]).max() < 1e-3


def test_two_zmp_methods_agree_within_1_mm_standing(standing):
    ts = standing.timeseries
    d = np.hypot(*(ts["zmp_contacts_m"] - ts["zmp_ft_m"]).T)
    assert d.max() < 1e-3
    assert standing.summary["zmp_methods_rms_diff_m"] < 1e-4


def test_standing_zmp_inside_support_with_both_feet(standing):
    s = standing.summary
    assert not s["zmp_left_support"] and s["min_support_margin_m"] > 0.09
    assert standing.timeseries["contact_left"].all() and standing.timeseries["contact_right"].all()
    assert not s["foot_lifted"] and s["upright_at_end"] and s["final_trunk_tilt_rad"] < 1e-3


SMALL_PUSH = """
robot: talos
controller: rigid
duration_s: 1.5
pushes:
  - {start_s: 0.3, duration_s: 0.1, force_n: [0, 40, 0], profile: rectangle}
"""


@pytest.fixture(scope="module")
def small_push():
    return run_scenario(_scenario(SMALL_PUSH))


def test_small_push_survived_and_measured(small_push):
    s = small_push.summary
    assert not s["fell"] and s["fall_time_s"] is None
    push = s["pushes"][0]
    assert push["impulse_ns"] == pytest.approx(4.0, rel=1e-12)
    assert push["energy_l2"] == pytest.approx(40.0 * 10.0, rel=1e-12)
    f = small_push.timeseries["push_force_n"]
    assert int((f[:, 1] == 40.0).sum()) == 100
    # the push moved the measured ZMP in y, and both methods still agree (RMS < 1 mm)
    assert s["zmp"]["y"]["peak_error_m"] > 0.005
    assert s["zmp_methods_rms_diff_pushes_m"] < 1e-3
    # the push point followed the CoM
    pts = small_push.timeseries["push_point_m"]
    on = np.isfinite(pts[:, 0])
    assert np.abs(pts[on] - small_push.timeseries["com_meas_m"][np.where(on)[0] - 1]).max() < 1e-9


def test_two_identical_runs_give_identical_numbers(small_push):
    again = run_scenario(_scenario(SMALL_PUSH))
    for name, arr in small_push.timeseries.items():
        assert np.array_equal(arr, again.timeseries[name], equal_nan=arr.dtype != bool), name
    a = {k: v for k, v in small_push.summary.items() if k not in NONDETERMINISTIC_FIELDS}
    b = {k: v for k, v in again.summary.items() if k not in NONDETERMINISTIC_FIELDS}
    assert a == b


def test_large_push_is_detected_as_a_fall_not_an_exception():
    r = run_scenario(_scenario("""
robot: talos
controller: rigid
duration_s: 4.0
pushes:
  - {start_s: 0.2, duration_s: 0.1, force_n: [1500, 0, 0], profile: rectangle}
"""))
    s = r.summary
    assert r.fell and s["fell"] and s["fall_reason"] in ("trunk_tilt", "base_height")
    assert 0.2 < s["fall_time_s"] < 3.0
    assert s["zmp_left_support"] and not s["upright_at_end"]
    # the run stops 0.5 s after the fall; the series are truncated there
    assert s["simulated_s"] == pytest.approx(s["fall_time_s"] + 0.5, abs=1.5e-3)
    assert len(r.timeseries["time_s"]) == round(s["simulated_s"] * 1000)


def test_energy_push_at_the_torso_has_the_requested_lipm_equivalent_energy():
    """energy_gamma pushes: l2 energy E x gamma_certified (robust K of this robot, Theorem 1) of the
    LIPM-equivalent force; at the torso the physical force is smaller by z_torso / z_CoM."""
    from wholebody.synthesis import synthesize_robust

    r = run_scenario(_scenario("""
robot: talos
controller: rigid
duration_s: 0.6
pushes:
  - {start_s: 0.2, axis: y, energy_gamma: 0.5, profile: rectangle, duration_s: 0.1, link: torso_2_link}
"""))
    push = r.summary["pushes"][0]
    gamma = synthesize_robust(load_robot_model("talos").robot_params(), "y").gamma_certified
    assert push["gamma_certified"] == pytest.approx(gamma, rel=1e-12)
    assert push["lipm_equivalent_energy_l2"] == pytest.approx(0.5 * gamma, rel=1e-3)
    assert 1.3 < push["lipm_equivalent_scale"] < 1.55
    assert push["energy_l2"] == pytest.approx(0.5 * gamma / push["lipm_equivalent_scale"], rel=1e-3)
    f = r.timeseries["push_force_n"]
    assert np.count_nonzero(f[:, 1]) == 100 and not f[:, 0].any()
