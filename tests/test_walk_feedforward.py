"""Walking with sensing delay: the plan lead and the double-support gain (control/walk_feedforward.py)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wholebody.control.walk_feedforward import (DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE, DEFAULT_PLAN_LEAD_S,
                                                 WalkFeedforward, WalkFeedforwardConfig)
from wholebody.exceptions import ParameterError


def _reference(n: int = 100):
    com = np.column_stack([np.linspace(0.0, 0.099, n + 1), np.zeros(n + 1)])
    left = np.ones(n, dtype=bool)
    left[40:60] = False
    return SimpleNamespace(n=n, com_m=com, in_contact={"left": left, "right": np.ones(n, dtype=bool)})


def test_defaults_on_only_for_a_delayed_walk():
    cfg = WalkFeedforwardConfig()
    on = WalkFeedforward(cfg, delay_samples=3, is_walking=True, dt_s=1e-3)
    assert on.lead_samples == round(DEFAULT_PLAN_LEAD_S / 1e-3) == 20
    assert on.double_support_gain_scale == DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE
    for delay, walking in ((0, True), (3, False), (0, False)):
        off = WalkFeedforward(cfg, delay_samples=delay, is_walking=walking, dt_s=1e-3)
        assert not off.active and off.com_lead(_reference(), 10) is None
    # given explicitly, they act without delay too; 0 and 1 turn them off with delay
    given = WalkFeedforward(WalkFeedforwardConfig(0.02, 0.5), delay_samples=0, is_walking=True, dt_s=1e-3)
    assert given.lead_samples == 20 and given.double_support_gain_scale == 0.5
    assert not WalkFeedforward(WalkFeedforwardConfig(0.0, 1.0), 3, True, 1e-3).active


def test_com_lead_is_the_planned_com_advanced():
    ref = _reference()
    ff = WalkFeedforward(WalkFeedforwardConfig(), delay_samples=3, is_walking=True, dt_s=1e-3)
    np.testing.assert_allclose(ff.com_lead(ref, 10), ref.com_m[30] - ref.com_m[10], atol=1e-15)
    np.testing.assert_allclose(ff.com_lead(ref, 10), [0.099 * 20 / 100, 0.0], rtol=1e-9)  # 20 ms of a 0.99 m/s ramp
    np.testing.assert_allclose(ff.com_lead(ref, 100), [0.0, 0.0], atol=1e-15)  # the end of the plan: no advance


def test_double_support_scales_the_inner_gains_and_single_support_restores_them():
    ref = _reference()
    inner = SimpleNamespace(k_z=np.array([0.5, 0.5]), k_zmp=np.array([4.0, 0.0]))
    ff = WalkFeedforward(WalkFeedforwardConfig(walk_double_support_gain_scale=0.5), 3, True, 1e-3)
    ff.set_gains(inner, ref, 10)
    np.testing.assert_allclose(inner.k_z, [0.25, 0.25])
    np.testing.assert_allclose(inner.k_zmp, [2.0, 0.0])
    ff.set_gains(inner, ref, 45)  # left foot swinging
    np.testing.assert_allclose(inner.k_z, [0.5, 0.5])
    np.testing.assert_allclose(inner.k_zmp, [4.0, 0.0])
    ff.set_gains(inner, ref, 70)
    np.testing.assert_allclose(inner.k_z, [0.25, 0.25])


@pytest.mark.parametrize("key,value", [("walk_plan_lead_s", -0.01), ("walk_double_support_gain_scale", float("nan")),
                                       ("walk_double_support_gain_scale", True)])
def test_bad_values_name_the_option(key, value):
    with pytest.raises(ParameterError, match=f"controller_options.{key}"):
        WalkFeedforwardConfig(**{key: value})
    from wholebody.control.tracking_controller import TrackingController

    with pytest.raises(ParameterError, match=f"controller_options.{key}"):
        TrackingController("robust", **{key: value})


def _walk(options: dict):
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    data = {"robot": "talos", "controller": "robust", "duration_s": 2.5,
            "gait": {"type": "walk", "n_steps": 8, "step_length_m": 0.1, "step_duration_s": 0.8},
            "sensing": {"delay_ms": 3}, "controller_options": options}
    ts = run_scenario(validate_scenario(data)).timeseries
    t = ts["time_s"]
    early = t < 2.2  # the reference of a run cut at 2.5 s anticipates its end from ~2.2 s on
    peak = np.nanmax(np.abs(ts["zmp_contacts_m"] - ts["zmp_ref_m"])[early], axis=0) / [0.095, 0.055]
    e = np.nan_to_num(ts["zmp_contacts_m"] - ts["zmp_cmd_m"])
    smooth = np.apply_along_axis(lambda a: np.convolve(a, np.ones(9) / 9, mode="same"), 0, e)
    ringing = np.sqrt(np.mean((e - smooth)[(t > 1.0) & early] ** 2, axis=0))
    return peak, ringing


@pytest.mark.physics
def test_the_delayed_walk_stops_ringing_and_keeps_the_bound():
    # PyBullet (friction anchors, main's default), oracle, 3 ms, the first 2.2 s of the 8-step walk
    # (two transfers), measured: off: peak 0.602 / 0.743 sigma, ZMP error above ~50 Hz 4.01 / 3.03 mm
    # RMS (the 70 Hz ringing); on (the defaults, lead 20 ms): 0.287 / 0.922 sigma, 1.48 / 1.67 mm
    # (lead 15 ms: 0.339 / 0.554, 1.66 / 1.76 mm; anchors off, lead 15: off 0.722 / 0.911, 5.75 / 4.19 mm,
    # on 0.319 / 0.956, 1.66 / 1.66 mm).
    off_peak, off_ringing = _walk({"walk_plan_lead_s": 0.0, "walk_double_support_gain_scale": 1.0})
    on_peak, on_ringing = _walk({})
    assert np.all(off_ringing > 2.7e-3) and off_peak[0] > 0.55
    assert np.all(on_ringing < 2.2e-3) and np.all(on_ringing < 0.7 * off_ringing)
    assert on_peak[0] < 0.45 and on_peak[1] < 1.0
