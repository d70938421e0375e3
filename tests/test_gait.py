"""Gait references: footsteps, ZMP inside the support region, CoM reference satisfying (5)."""

import numpy as np
import pytest

from wholebody.exceptions import ParameterError
from wholebody.gait import com_reference, plan_footsteps, reference_residual, zmp_reference
from wholebody.lipm import discretize
from wholebody.params import RobotParams


def test_plan_geometry():
    plan = plan_footsteps(n_steps=4, step_length_m=0.25, step_width_m=0.2, step_duration_s=1.0,
                          double_support_s=0.3, initial_stand_s=0.5, final_stand_s=0.5)
    assert len(plan.footsteps) == 2 + 4
    xs = [f.position_m[0] for f in plan.footsteps]
    assert xs == pytest.approx([0, 0, 0.25, 0.5, 0.75, 0.75])
    sides = [f.side for f in plan.footsteps[2:]]
    assert sides == ["left", "right", "left", "right"]
    assert plan.duration_s == pytest.approx(0.5 + 4 * 1.0 + 0.3 + 0.5)
    # Phases are contiguous; single supports have one foot and a swing target.
    for a, b in zip(plan.phases, plan.phases[1:]):
        assert a.end_s == pytest.approx(b.start_s)
    singles = [p for p in plan.phases if not p.is_double_support]
    assert len(singles) == 4 and all(p.swing_target is not None for p in singles)
    assert plan.phase_at(0.6).is_double_support and not plan.phase_at(1.0).is_double_support


def test_zmp_inside_support_and_reaches_foot_centres(lipm):
    plan = plan_footsteps()
    ref = zmp_reference(plan, lipm.dt_s)
    assert ref.zmp_m.shape == (7500, 2)
    for i, axis in enumerate("xy"):
        assert ref.inside(ref.zmp_m[:, i], axis).all()
    # Margin to the support boundary: single support has the ZMP at the foot centre.
    single = ref.n_feet == 1
    margin_x = np.minimum(ref.zmp_m[:, 0] - ref.support_min_m[:, 0], ref.support_max_m[:, 0] - ref.zmp_m[:, 0])
    assert margin_x[single] == pytest.approx(0.115, abs=1e-12)
    assert np.max(np.abs(np.diff(ref.zmp_m, axis=0))) < 0.2 / 200 + 1e-12   # continuous, ramps in 0.2 s
    assert set(np.round(ref.zmp_m[single, 1], 12)) == {-0.09, 0.09}


def test_com_reference_satisfies_eq5_and_is_bounded(lipm):
    ref = zmp_reference(plan_footsteps(), lipm.dt_s)
    for i in range(2):
        mu = ref.zmp_m[:, i]
        phi = com_reference(mu, lipm)
        assert phi.shape == (mu.size + 1, 2)
        assert reference_residual(phi, mu, lipm) < 1e-12
        assert phi[0, 1] == pytest.approx(0.0, abs=1e-15)               # starts at rest
        assert mu.min() - 1e-3 <= phi[:, 0].min() and phi[:, 0].max() <= mu.max() + 1e-3
    # y: the CoM sways less than the ZMP (LIPM), but does sway.
    phi_y = com_reference(ref.zmp_m[:, 1], lipm)
    assert 0.03 < np.max(np.abs(phi_y[:, 0])) < 0.09


def test_com_reference_other_robot_and_constant_zmp():
    lip = discretize(RobotParams("t", 93.0, 0.87, 0.05, 0.03, dt_s=0.002))
    phi = com_reference(np.full(1000, 0.3), lip)
    np.testing.assert_allclose(phi[:, 0], 0.3, atol=1e-12)
    np.testing.assert_allclose(phi[:, 1], 0.0, atol=1e-12)


def test_bad_inputs(lipm):
    with pytest.raises(ParameterError, match=r"^n_steps: must be an integer >= 1, got 0$"):
        plan_footsteps(n_steps=0)
    with pytest.raises(ParameterError, match=r"^double_support_s: must be shorter than step_duration_s=0.8, got 0.9$"):
        plan_footsteps(double_support_s=0.9)
    with pytest.raises(ParameterError, match=r"^step_width_m: must exceed foot_width_m=0.14"):
        plan_footsteps(step_width_m=0.1)
    with pytest.raises(ParameterError, match=r"^mu: must be a finite 1-D array"):
        com_reference(np.zeros((3, 2)), lipm)
    with pytest.raises(ParameterError, match=r"^dt_s: must be a finite positive number, got 0$"):
        zmp_reference(plan_footsteps(), 0)


def test_zmp_transfer_reaches_the_stance_foot_before_the_lift_off():
    """``zmp_transfer_s`` (issue 10): mu moves over the first 0.1 s of each step's 0.2 s double
    support and stays on the stance foot until the lift-off; without it mu arrives at the lift-off."""
    dt = 0.001
    whole = zmp_reference(plan_footsteps(n_steps=2), dt)
    early = zmp_reference(plan_footsteps(n_steps=2, zmp_transfer_s=0.1), dt)
    k0 = 1000  # the first double support: 1.0-1.2 s (initial stand 1 s), right foot at y = -0.09
    assert early.zmp_m[k0 + 50, 1] == pytest.approx(-0.045, abs=1e-12)   # half-way at half the transfer
    assert early.zmp_m[k0 + 100:k0 + 200, 1] == pytest.approx(-0.09, abs=1e-12)
    assert whole.zmp_m[k0 + 100, 1] == pytest.approx(-0.045, abs=1e-12)
    assert whole.zmp_m[k0 + 199, 1] == pytest.approx(-0.09 * 199 / 200, abs=1e-12)
    assert (early.inside(early.zmp_m[:, 1], "y")).all()
    k_ss = 1200  # single support and everything after the first step's transfer: unchanged
    assert early.zmp_m[k_ss:k_ss + 600] == pytest.approx(whole.zmp_m[k_ss:k_ss + 600], abs=1e-12)
    with pytest.raises(ParameterError, match="zmp_transfer_s"):
        plan_footsteps(n_steps=2, zmp_transfer_s=0.25)
