"""PlaCo robot wrappers are reused across IK instances (the URDF load is the cost of an IK),
exclusively, and a reused wrapper gives exactly the numbers of a fresh one."""

from __future__ import annotations

import gc

import numpy as np
import pytest

from wholebody.body import load_robot_model
from wholebody.body import ik as ik_module
from wholebody.body.ik import WholeBodyIK


@pytest.fixture(scope="module")
def model():
    return load_robot_model("talos")


def _solve_to_shifted_com(model, ik: WholeBodyIK) -> np.ndarray:
    q0 = model.q_reference
    ik.set_targets(com_in_world_m=model.com(q0) + np.array([0.02, -0.01, -0.01]))
    return ik.solve(20)


def test_live_ik_instances_never_share_a_wrapper(model):
    a, b = WholeBodyIK(model), WholeBodyIK(model)
    assert a.robot is not b.robot


def test_a_released_wrapper_is_reused_and_gives_identical_numbers(model):
    # IKs of earlier tests held in reference cycles (a TalosRun's) are released by the collection
    # below too: collect them first, so that the only wrapper released there is `first`'s
    gc.collect()
    ik_module._FREE_WRAPPERS.clear()
    first = WholeBodyIK(model)
    q_fresh = _solve_to_shifted_com(model, first)
    wrapper = first.robot
    del first
    gc.collect()
    second = WholeBodyIK(model)
    assert second.robot is wrapper
    q_reused = _solve_to_shifted_com(model, second)
    np.testing.assert_array_equal(q_reused, q_fresh)
    # and the IK did move the CoM toward its target (the comparison is not between two no-ops)
    assert np.linalg.norm(model.com(q_reused) - model.com(model.q_reference)) > 0.01
