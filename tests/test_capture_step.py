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


def test_settle_at_starts_at_the_capture_point_and_recentres_as_the_lipm():
    ctx = _context(4.0)
    lipm = discretize(ctx.params)
    ref, _ = with_capture_step(standing_reference(ctx, lipm), 500, "right", np.array([0.191, -0.085]),
                               0.35, 0.04, 0.001)
    w0 = ctx.params.omega0
    settled = settle_at(ref, 850, np.array([0.15, 0.0]), w0, 0.001, recentre_s=1.5)
    # starts at the DCM at rest, ends at rest between the feet
    assert np.allclose(settled.com_m[850], [0.15, 0.0]) and np.all(settled.com_vel_mps[850] == 0.0)
    goal = 0.5 * (np.array([-0.009, 0.085]) + np.array([0.191, -0.085]))
    assert np.allclose(settled.com_m[2400:], goal) and np.allclose(settled.zmp_m[2400:], goal)
    assert np.array_equal(settled.zmp_m[:850], ref.zmp_m[:850])
    # phi is the LIPM's for mu: the discrete (5) residual is the quintic's discretisation error
    x = np.stack([settled.com_m[850:], settled.com_vel_mps[850:]], axis=-1)  # (n, 2 axes, 2)
    A, B = lipm.A_d, lipm.B_ud.reshape(2)
    pred = np.einsum("ij,naj->nai", A, x[:-1]) + B[None, None, :] * settled.zmp_m[850:][:, :, None]
    assert np.abs(pred - x[1:]).max() < 1e-6
    # mu stays inside the double support
    hull = sr.clean_vertices(ref.support_polygon(900))
    assert min(sr.signed_margin(settled.zmp_m[i], hull) for i in range(850, 2400, 50)) > 0.02
    # a DCM beyond the new toe: clamped 3 cm inside the hull
    far = settle_at(ref, 850, np.array([0.5, 0.0]), w0, 0.001)
    assert sr.signed_margin(far.com_m[850], hull) == pytest.approx(0.03, abs=1e-9)
