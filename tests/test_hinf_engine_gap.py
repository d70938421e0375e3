"""The H-infinity designs' x-peak gap between the engines (issue 11, docs/engines.md "Why the
H-infinity designs' x peak doubles on MuJoCo"): the chatter of the high-gain loop on MuJoCo's
default servos, gone with the servo gains halved at the same time constant, which then matches
PyBullet (scripts/hinf_engine_gap.py)."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")


@pytest.mark.physics
def test_hinf1_x_gap_is_the_mujoco_servo_impedance(load_script):
    """hinf1, 50 N x 0.1 s x push, 1.5 s: same push-balancing ZMP on both engines (within 5 mm);
    MuJoCo default chatters (> 5 mm RMS above 20 Hz before the push, peak > 1.5x PyBullet's),
    MuJoCo kv 500 does not (< 0.5 mm) and its peak is within 5 % of PyBullet's."""
    mod = load_script("hinf_engine_gap")
    pb = mod.measure("hinf1", "pybullet")
    mj = mod.measure("hinf1", "mujoco")
    soft = mod.measure("hinf1", "mujoco", mod.MUJOCO_VARIANTS["kv 500"])
    assert not (pb["fell"] or mj["fell"] or soft["fell"])
    assert abs(pb["push_mean_mm"] - mj["push_mean_mm"]) < 5.0 and abs(pb["push_mean_mm"] - soft["push_mean_mm"]) < 5.0
    assert mj["quiet_chatter_mm"] > 5.0 and mj["peak_x_sigma"] > 1.5 * pb["peak_x_sigma"]
    assert soft["quiet_chatter_mm"] < 0.5
    assert abs(soft["peak_x_sigma"] - pb["peak_x_sigma"]) < 0.05 * pb["peak_x_sigma"]
