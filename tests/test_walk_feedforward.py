"""Walking with sensing delay: the plan lead and the double-support gain (control/walk_feedforward.py)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wholebody.control.walk_feedforward import (DEFAULT_DOUBLE_SUPPORT_GAIN_SCALE, DEFAULT_LANDING_SPEED_MPS,
                                                 DEFAULT_LIFTOFF_SPEED_MPS, DEFAULT_PLAN_LEAD_S,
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
                                       ("walk_landing_speed_mps", -1e-3), ("walk_landing_height_m", float("inf")),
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


# the lead and the double-support gain alone (the soft swing ends and the roll correction off)
_LEAD_AND_SCALE = {"walk_landing_speed_mps": 0.0, "walk_liftoff_speed_mps": 0.0, "walk_swing_roll_gain_per_s": 0.0}


@pytest.mark.physics
def test_the_delayed_walk_stops_ringing_and_keeps_the_bound():
    # PyBullet (friction anchors, main's default), oracle, 3 ms, the first 2.2 s of the 8-step walk
    # (two transfers), measured: off: peak 0.602 / 0.743 sigma, ZMP error above ~50 Hz 4.01 / 3.03 mm
    # RMS (the 70 Hz ringing); lead and scale (lead 20 ms): 0.287 / 0.922 sigma, 1.48 / 1.67 mm
    # (lead 15 ms: 0.339 / 0.554, 1.66 / 1.76 mm; anchors off, lead 15: off 0.722 / 0.911, 5.75 / 4.19 mm,
    # on 0.319 / 0.956, 1.66 / 1.66 mm); all parts (the defaults): 0.459 / 0.620 sigma, 2.25 / 1.89 mm.
    off_peak, off_ringing = _walk({"walk_plan_lead_s": 0.0, "walk_double_support_gain_scale": 1.0, **_LEAD_AND_SCALE})
    on_peak, on_ringing = _walk(_LEAD_AND_SCALE)
    assert np.all(off_ringing > 2.7e-3) and off_peak[0] > 0.55
    assert np.all(on_ringing < 2.2e-3) and np.all(on_ringing < 0.7 * off_ringing)
    assert on_peak[0] < 0.45 and on_peak[1] < 1.0
    # the soft swing ends and the roll correction: y 0.922 -> 0.620 sigma_y, x pays (0.287 -> 0.459)
    # (their touch-down loads are measured on the whole walk in docs/realism.md: the 341-369 N landings go)
    all_peak, all_ringing = _walk({})
    assert all_peak[1] < 0.72 and all_peak[1] < on_peak[1] - 0.2
    assert all_peak[0] < 0.55 and np.all(all_ringing < 0.8 * off_ringing)


def test_soft_landing_ends_in_a_slow_descent_and_starts_with_a_slow_rise():
    from wholebody.gait.swing_foot import soft_landing, swing_positions

    n, dt = 600, 1e-3
    start, end = np.array([0.0, 0.085, 0.0]), np.array([0.2, 0.085, 0.0])
    plan = swing_positions(start, end, 0.05, np.arange(n) / n)
    out = soft_landing(plan, end, n * dt, 1e-4, 4e-3, 2e-4, 3e-3)  # landing 25 ms, lift-off 67 ms
    v = np.diff(np.vstack([out, end]), axis=0) / dt
    # the last 25 ms: straight down at 4 mm/s onto the touch-down point
    np.testing.assert_allclose(v[-25:, 2], -4e-3, rtol=1e-9)
    np.testing.assert_allclose(out[-25:, :2], np.tile(end[:2], (25, 1)), atol=1e-12)
    np.testing.assert_allclose(out[-25, 2], 1e-4, atol=1e-12)
    # the first 67 ms: straight up at 3 mm/s from the lift-off point
    k_u = int(np.ceil(2e-4 / 3e-3 / dt))
    np.testing.assert_allclose(v[:k_u - 1, 2], 3e-3, rtol=1e-9)
    np.testing.assert_allclose(out[:k_u, :2], np.tile(start[:2], (k_u, 1)), atol=1e-12)
    # in between the planned swing, faster: the same peak height (plus the offsets), the same path
    assert abs(out[:, 2].max() - 0.05) < 3e-4
    assert np.all(np.abs(v[:, 2]) < 1.2 * np.abs(np.diff(np.vstack([plan, end]), axis=0)[:, 2] / dt).max())
    np.testing.assert_allclose(out[:, 0].min(), 0.0, atol=1e-12)
    # without a lift-off ramp the swing starts as planned (zero height and speed at lift-off)
    plain = soft_landing(plan, end, n * dt, 1e-4, 4e-3)
    np.testing.assert_allclose(plain[0], start, atol=1e-12)
    assert plain[1, 2] < 1e-6
    with pytest.raises(ParameterError):
        soft_landing(plan, end, n * dt, 0.01, 0.01)  # 1 s of landing in a 0.6 s swing


def _walk_reference(n: int = 1000):
    from wholebody.gait.swing_foot import swing_positions

    left = np.ones(n, dtype=bool)
    left[100:700] = False
    pos_left = np.tile([0.0, 0.085, 0.0], (n, 1))
    pos_left[100:700] = swing_positions(pos_left[99], [0.2, 0.085, 0.0], 0.05, np.arange(600) / 600)
    pos_left[700:] = [0.2, 0.085, 0.0]
    return SimpleNamespace(n=n, sole_position_m={"left": pos_left, "right": np.tile([0.1, -0.085, 0.0], (n, 1))},
                           in_contact={"left": left, "right": np.ones(n, dtype=bool)})


def test_landing_reference_changes_only_the_swings_of_a_delayed_walk():
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class Ref:
        n: int
        sole_position_m: dict
        in_contact: dict

    raw = _walk_reference()
    ref = Ref(raw.n, raw.sole_position_m, raw.in_contact)
    for delay, walking in ((0, True), (3, False)):
        assert WalkFeedforward(WalkFeedforwardConfig(), delay, walking, 1e-3).landing_reference(ref) is ref
    off = WalkFeedforwardConfig(walk_landing_speed_mps=0.0, walk_liftoff_speed_mps=0.0)
    assert WalkFeedforward(off, 3, True, 1e-3).landing_reference(ref) is ref
    soft = WalkFeedforward(WalkFeedforwardConfig(), 3, True, 1e-3).landing_reference(ref)
    left, plan = soft.sole_position_m["left"], ref.sole_position_m["left"]
    np.testing.assert_array_equal(left[:100], plan[:100])
    np.testing.assert_array_equal(left[700:], plan[700:])
    np.testing.assert_array_equal(soft.sole_position_m["right"], ref.sole_position_m["right"])
    assert np.abs(left[100:700] - plan[100:700]).max() > 1e-3
    np.testing.assert_allclose(np.diff(left[680:701, 2]) / 1e-3, -DEFAULT_LANDING_SPEED_MPS, rtol=1e-9)
    np.testing.assert_allclose(np.diff(left[100:160, 2]) / 1e-3, DEFAULT_LIFTOFF_SPEED_MPS, rtol=1e-9)
    with pytest.raises(ParameterError, match="controller_options.walk_landing_height_m"):
        WalkFeedforward(WalkFeedforwardConfig(walk_landing_height_m=0.002), 3, True, 1e-3).landing_reference(ref)
    # a swing too short for the default ends: lowered to a quarter of it, the speeds kept
    short = Ref(raw.n, {"left": raw.sole_position_m["left"].copy(), "right": raw.sole_position_m["right"]},
                {"left": raw.in_contact["left"].copy(), "right": raw.in_contact["right"]})
    short.in_contact["left"][160:700] = True  # a 60 ms swing (100-160)
    short.sole_position_m["left"][160:] = short.sole_position_m["left"][160]
    fast = WalkFeedforward(WalkFeedforwardConfig(), 3, True, 1e-3).landing_reference(short).sole_position_m["left"]
    np.testing.assert_allclose(np.diff(fast[100:104, 2]) / 1e-3, DEFAULT_LIFTOFF_SPEED_MPS, rtol=1e-9)
    np.testing.assert_allclose(np.diff(fast[157:161, 2]) / 1e-3, -DEFAULT_LANDING_SPEED_MPS, rtol=1e-9)


def test_swing_roll_correction_integrates_the_measured_roll_and_decays_in_stance():
    import math

    ref = SimpleNamespace(n=100, in_contact=_reference().in_contact,
                          sole_rotation={"left": np.eye(3), "right": np.eye(3)})
    a = 4e-4  # the swing sole measured rolled by 0.4 mrad about x

    def rx(angle):
        c, s = math.cos(angle), math.sin(angle)
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])

    pose = np.eye(4)
    pose[:3, :3] = rx(a)
    state = SimpleNamespace(left_sole_in_world=pose, right_sole_in_world=np.eye(4))
    ff = WalkFeedforward(WalkFeedforwardConfig(), 3, True, 1e-3)
    for k in range(40, 60):  # the left foot's swing in _reference
        ff.update_roll(state, ref, k)
    np.testing.assert_allclose(ff.roll_rad["left"], -20.0 * 1e-3 * 20 * math.sin(a), rtol=1e-12)
    assert ff.roll_rad["right"] == 0.0
    soles = ff.correct_soles({"left": np.eye(4), "right": np.eye(4)})
    np.testing.assert_allclose(soles["left"][:3, :3], rx(ff.roll_rad["left"]), atol=1e-15)
    np.testing.assert_array_equal(soles["right"], np.eye(4))
    before = ff.roll_rad["left"]
    for k in range(60, 110):  # on the ground: decays with 50 ms
        ff.update_roll(state, ref, k)
    np.testing.assert_allclose(ff.roll_rad["left"], before * math.exp(-50e-3 / 0.05), rtol=1e-9)
    # without delay (or standing) nothing is read or changed
    off = WalkFeedforward(WalkFeedforwardConfig(), 0, True, 1e-3)
    off.update_roll(state, ref, 45)
    targets = {"left": np.eye(4), "right": np.eye(4)}
    assert off.correct_soles(targets) is targets and off.roll_rad["left"] == 0.0
