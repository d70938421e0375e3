"""Capture step inserted into a standing reference (wholebody.gait.capture_step): the swing foot
leaves and lands where planned, the support polygon follows the contacts, and the settled
reference is a fixed point of (5) inside the new double support."""

from __future__ import annotations

import numpy as np
import pytest

from test_walking import _context

from wholebody.exceptions import ParameterError
from wholebody.gait import support_region as sr
from wholebody.gait.capture_step import settle_at, with_capture_step
from wholebody.gait.walking import standing_reference
from wholebody.lipm import discretize


def _stand():
    ctx = _context(2.0)
    return standing_reference(ctx, discretize(ctx.params))


def test_capture_step_moves_the_swing_foot_and_the_polygon():
    ref = _stand()
    new, step = with_capture_step(ref, 500, "right", np.array([0.191, -0.085]), 0.35, 0.04, 0.001)
    assert (step.start_sample, step.touchdown_sample) == (500, 850)
    # the input reference is untouched (a new one is returned)
    assert ref.in_contact["right"].all() and np.allclose(ref.sole_position_m["right"][-1], [-0.009, -0.085, 0.0])
    right = new.sole_position_m["right"]
    assert np.allclose(right[:500], [-0.009, -0.085, 0.0])
    assert not new.in_contact["right"][500:850].any() and new.in_contact["right"][850:].all()
    assert right[675, 2] == pytest.approx(0.04, abs=2e-4)  # mid-swing height
    assert np.allclose(right[849], [0.191, -0.085, 0.0], atol=1e-9) and np.allclose(right[850:], [0.191, -0.085, 0.0])
    assert np.all(np.diff(right[500:850, 0]) >= -1e-12)  # monotone forward
    # single support: the left foot alone; after touch-down the hull reaches the new toe
    single = sr.clean_vertices(new.support_polygon(600))
    assert single[:, 1].min() == pytest.approx(0.02) and single[:, 0].max() == pytest.approx(0.096)
    double = sr.clean_vertices(new.support_polygon(900))
    assert double[:, 0].max() == pytest.approx(0.296) and double[:, 1].min() == pytest.approx(-0.15)
    # mu and phi are not changed by the step itself
    assert np.array_equal(new.zmp_m, ref.zmp_m) and np.array_equal(new.com_m, ref.com_m)
    with pytest.raises(ParameterError, match="swing_side"):
        with_capture_step(ref, 500, "middle", np.zeros(2), 0.35, 0.04, 0.001)


def test_settle_at_clamps_the_capture_point_into_the_new_support():
    ref, _ = with_capture_step(_stand(), 500, "right", np.array([0.191, -0.085]), 0.35, 0.04, 0.001)
    # a DCM inside the new double support: mu = phi = the DCM, zero velocity, a fixed point of (5)
    settled = settle_at(ref, 850, np.array([0.15, 0.0]))
    assert np.allclose(settled.zmp_m[850:], [0.15, 0.0]) and np.allclose(settled.com_m[850:], [0.15, 0.0])
    assert np.all(settled.com_vel_mps[850:] == 0.0) and np.array_equal(settled.zmp_m[:850], ref.zmp_m[:850])
    # a DCM beyond the new toe: clamped 3 cm inside the hull
    far = settle_at(ref, 850, np.array([0.5, 0.0]))
    hull = sr.clean_vertices(ref.support_polygon(850))
    assert sr.signed_margin(far.zmp_m[900], hull) == pytest.approx(0.03, abs=1e-9)
