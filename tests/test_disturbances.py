"""Push profiles: pure functions of time, 1 ms sampling, impulse and l2 energy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wholebody.disturbances import (HalfSineProfile, RectangleProfile, SampledProfile, energy_l2, impulse_ns,
                                    lipm_equivalent_scale, sample_profile, unit_shape_energy)
from wholebody.exceptions import ParameterError


def test_rectangle_covers_exactly_duration_over_dt_steps():
    r = RectangleProfile(1.0, 0.1, (0.0, 110.0, 0.0))
    s = sample_profile(r, 0.001, 3000)
    on = np.nonzero(s[:, 1])[0]
    assert on[0] == 1000 and on[-1] == 1099 and len(on) == 100
    assert impulse_ns(s, 0.001) == pytest.approx([0.0, 11.0, 0.0], abs=1e-12)
    assert energy_l2(s) == pytest.approx(110.0 * 10.0, rel=1e-12)   # sqrt(100 * 110^2)
    assert r.force_at(0.999) == (0.0, 0.0, 0.0) and r.force_at(1.05) == (0.0, 110.0, 0.0)


def test_half_sine_impulse_and_energy():
    h = HalfSineProfile(0.5, 0.2, (100.0, 0.0, 0.0))
    s = sample_profile(h, 0.001, 1000)
    # midpoint rule on sin: impulse -> 2 F D / pi, energy^2 -> F^2 N / 2
    # midpoint-rule error (pi / N)^2 / 24 = 1.0e-5 for N = 200
    assert impulse_ns(s, 0.001)[0] == pytest.approx(2 * 100.0 * 0.2 / math.pi * (1 + (math.pi / 200) ** 2 / 24), rel=1e-7)
    assert energy_l2(s) == pytest.approx(100.0 * math.sqrt(200 / 2), rel=1e-9)
    assert s.max() <= 100.0 and s.min() >= 0.0
    assert unit_shape_energy("half_sine", 0.2) == pytest.approx(math.sqrt(100), rel=1e-9)
    assert unit_shape_energy("rectangle", 0.1) == pytest.approx(math.sqrt(100), rel=1e-12)


def test_sampled_profile_reproduces_its_samples():
    w = np.linspace(0.0, 50.0, 37)
    p = SampledProfile.along_axis(0.25, w, "y")
    s = sample_profile(p, 0.001, 400)
    assert np.array_equal(s[250:287, 1], w) and not s[:250].any() and not s[287:].any()
    assert energy_l2(s) == pytest.approx(np.linalg.norm(w), rel=1e-14)
    assert p.end_s == pytest.approx(0.287)


def test_profiles_are_pure_functions_of_time():
    h = HalfSineProfile(0.0, 0.1, (0.0, 10.0, 0.0))
    assert h.force_at(0.03) == h.force_at(0.03)
    assert h.force_at(0.05) == pytest.approx((0.0, 10.0, 0.0))


def test_lipm_equivalent_scale_is_point_over_com_height():
    assert lipm_equivalent_scale(1.258, 0.88) == pytest.approx(1.258 / 0.88)


@pytest.mark.parametrize("make, field", [
    (lambda: RectangleProfile(-1.0, 0.1, (0, 1, 0)), "start_s"),
    (lambda: RectangleProfile(0.0, 0.0, (0, 1, 0)), "duration_s"),
    (lambda: RectangleProfile(0.0, 0.1, (0, 1)), "force_n"),
    (lambda: HalfSineProfile(0.0, 0.1, (0, math.nan, 0)), "force_n"),
    (lambda: SampledProfile(0.0, np.zeros((0, 3))), "samples"),
])
def test_bad_profiles_raise_parameter_errors(make, field):
    with pytest.raises(ParameterError) as info:
        make()
    assert info.value.field == field
