"""scripts/walk_push_lipm_bound.py (issue 10, docs/contact.md "The walk's 0.5 sigma_y target and the
LIPM"): the LIPM with law (6) and the robust K gives 0.545 sigma_y for the walk's lateral push,
above the issue's 0.5 sigma_y target, by three computations that must agree."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture(scope="module")
def bound(load_script):
    mod = load_script("walk_push_lipm_bound")
    return mod.lipm_walk_push()


def test_the_lipm_itself_exceeds_the_half_sigma_target(bound):
    """Peak |z| of (7) for the 0.7 gamma_y half-sine: 0.5453 sigma_y (29.99 mm of 55 mm), 9 %
    above 0.5 sigma_y; below the 0.7 sigma_y Theorem 1 allows that energy (a half-sine is not the
    worst case (16))."""
    s = bound["sigma_y_m"]
    assert bound["peak_z7_m"] / s == pytest.approx(0.5453, abs=0.002)
    assert bound["peak_z7_m"] > 0.5 * s * 1.08
    assert bound["peak_z7_m"] < 0.7 * s
    assert bound["push_energy_n"] == pytest.approx(0.7 * 676.3, rel=2e-3)  # 0.7 gamma_y (docs/closed_loop.md)


def test_walking_the_plan_on_the_lipm_gives_the_same_peak(bound):
    """The LIPM plant (4) walking the plan under (6) (phi from (5)): without the push the ZMP error
    stays at rounding level, with it the peak equals the error dynamics' to 1e-9 m (the walk adds
    nothing on the LIPM)."""
    assert bound["peak_walk_quiet_m"] < 1e-9
    assert bound["peak_walk_push_m"] == pytest.approx(bound["peak_z7_m"], abs=1e-9)
    assert 3.75 < bound["peak_time_s"] < 4.0  # during / right after the push (3.7-3.9 s)


def test_the_transfer_function_gives_the_same_peak(bound):
    """Third computation: z as scipy's lfilter of K (zI - A_2d)^-1 (-B_wd) (wholebody.lipm)."""
    from wholebody.body import load_robot_model
    from wholebody.lipm import discretize, zmp_error_response
    from wholebody.synthesis import synthesize_robust

    params = load_robot_model("talos").robot_params()
    K = synthesize_robust(params, "y").K
    w = np.concatenate([bound["force_n"], np.zeros(3000)])
    z = zmp_error_response(discretize(params), K, w)
    assert float(np.max(np.abs(z))) == pytest.approx(bound["peak_z7_m"], rel=1e-9)
