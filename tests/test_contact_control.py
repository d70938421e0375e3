"""Stance anchor, tangential internal force admittance and ZMP low-pass (issue 10), without a simulator."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from wholebody.control.foot_admittance import FootAdmittance, FootAdmittanceConfig
from wholebody.control.stance_anchor import StanceAnchor, StanceAnchorConfig
from wholebody.control.zmp_filter import ZmpFilterConfig, ZmpLowPass
from wholebody.exceptions import ParameterError


class _Ref:
    """A plan of n samples: the right foot swings over [40, 60) from x = 0 to x = 0.1."""

    def __init__(self, n: int = 100) -> None:
        self.n = n
        self.in_contact = {"left": np.ones(n, bool), "right": np.ones(n, bool)}
        self.in_contact["right"][40:60] = False
        self.pos = {"left": np.tile([0.0, 0.1, 0.0], (n, 1)), "right": np.tile([0.0, -0.1, 0.0], (n, 1))}
        tau = np.clip((np.arange(n) - 40) / 20.0, 0.0, 1.0)
        self.pos["right"][:, 0] = 0.1 * tau

    def sole_pose(self, side: str, k: int) -> np.ndarray:
        T = np.eye(4)
        T[:3, 3] = self.pos[side][min(k, self.n - 1)]
        return T


def _pose(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = (x, y)
    return T


def test_stance_soles_are_held_at_their_measured_pose_and_the_swing_lands_on_the_plan():
    ref = _Ref()
    anchor = StanceAnchor(StanceAnchorConfig(stance_anchor=True, stance_anchor_delay_s=0.005), dt_s=0.001)
    state = SimpleNamespace(left_sole_in_world=_pose(0.001, 0.1, 0.002), right_sole_in_world=_pose(-0.002, -0.1))
    anchor.reset(ref, state)
    assert anchor.sole_target("left", 0, ref) == pytest.approx(state.left_sole_in_world)
    for k in range(1, 40):
        anchor.update(k, ref, state)
    assert anchor.sole_target("right", 39, ref)[0, 3] == pytest.approx(-0.002)  # held, not the plan's 0
    anchor.update(40, ref, state)  # lift-off: the offset -2 mm is blended out over the swing
    assert anchor.sole_target("right", 40, ref)[0, 3] == pytest.approx(-0.002, abs=1e-9)
    mid = anchor.sole_target("right", 50, ref)[0, 3]
    assert mid == pytest.approx(ref.pos["right"][50, 0] - 0.001, abs=1e-9)  # smoothstep(1/2) = 1/2
    assert anchor.sole_target("right", 59, ref)[0, 3] == pytest.approx(ref.pos["right"][59, 0], abs=2e-5)
    landed = SimpleNamespace(left_sole_in_world=_pose(0.001, 0.1, 0.002), right_sole_in_world=_pose(0.1015, -0.1))
    for k in range(41, 70):
        anchor.update(k, ref, landed)
        if k == 62:  # touch-down at 60, anchored at 65: the plan's landing pose until then
            assert anchor.sole_target("right", k, ref)[0, 3] == pytest.approx(0.1)
    assert anchor.sole_target("right", 69, ref)[0, 3] == pytest.approx(0.1015)
    assert [a[0] for a in anchor.anchors] == [0, 0, 65, 65]
    off = StanceAnchor(StanceAnchorConfig(stance_anchor=False), 0.001)
    off.reset(ref, state)
    assert off.sole_target("left", 0, ref) == pytest.approx(ref.sole_pose("left", 0))


def test_internal_force_admittance_moves_the_soles_along_the_floor_force_and_forgets_in_swing():
    ref = _Ref()
    cfg = FootAdmittanceConfig(internal_force_admittance_mps_per_n=1e-4, internal_force_max_offset_m=0.002)
    adm = FootAdmittance(cfg, weight_n=900.0, dt_s=0.001)
    # squeeze: the floor pushes the left foot +x, the right foot -x by 20 N, equal loads
    state = SimpleNamespace(force_left_n=np.array([20.0, 0.0, 450.0]), force_right_n=np.array([-20.0, 0.0, 450.0]))
    for k in range(10):
        adm.update(k, ref, state)
    assert adm.offset_m("left") == pytest.approx([10 * 1e-4 * 1e-3 * 20.0, 0.0])
    assert adm.offset_m("right") == pytest.approx(-adm.offset_m("left"))
    for k in range(10, 40):
        adm.update(k, ref, state)
    big = SimpleNamespace(force_left_n=np.array([2e4, 0.0, 450.0]), force_right_n=np.array([-2e4, 0.0, 450.0]))
    adm.update(39, ref, big)
    assert np.linalg.norm(adm.offset_m("left")) == pytest.approx(0.002)  # capped
    before = adm.offset_m("right").copy()
    adm.update(40, ref, state)  # right foot in swing: no update, decay
    assert adm.offset_m("right") == pytest.approx(before * math.exp(-1e-3 / cfg.swing_decay_s))
    unloaded = SimpleNamespace(force_left_n=np.array([20.0, 0.0, 850.0]), force_right_n=np.array([0.0, 0.0, 50.0]))
    left = adm.offset_m("left").copy()
    adm.update(10, ref, unloaded)  # right foot below 10 % of the weight: held
    assert adm.offset_m("left") == pytest.approx(left)
    with pytest.raises(ParameterError, match="controller_options.internal_force_admittance_mps_per_n"):
        FootAdmittanceConfig(internal_force_admittance_mps_per_n=-1.0)


def test_zmp_low_pass_is_first_order_and_switches_on_at_a_capture_step():
    f = ZmpLowPass(ZmpFilterConfig(zmp_lowpass_hz=None, zmp_lowpass_after_step_hz=100.0), 0.001)
    assert f(np.array([0.0, 0.0])) == pytest.approx([0.0, 0.0])
    assert f(np.array([0.1, 0.0])) == pytest.approx([0.1, 0.0])  # identity before the step
    f.on_capture_step()
    a = 0.001 / (0.001 + 1.0 / (2 * math.pi * 100.0))
    assert f(np.array([0.0, 0.0])) == pytest.approx([0.1 * (1 - a), 0.0])
    assert np.all(np.isnan(f(np.array([np.nan, np.nan]))))  # no contact: passes, state kept
    assert f(np.array([0.0, 0.0])) == pytest.approx([0.1 * (1 - a) ** 2, 0.0])
    # a 500 Hz alternation (the chatter) is attenuated to |H| = a / |1 - (1 - a) e^{-i pi}| = a / (2 - a)
    g = ZmpLowPass(ZmpFilterConfig(zmp_lowpass_hz=100.0), 0.001)
    out = [g(np.array([(-1.0) ** k, 0.0]))[0] for k in range(200)]
    assert max(abs(v) for v in out[100:]) == pytest.approx(a / (2 - a), rel=1e-3)
    with pytest.raises(ParameterError, match="controller_options.zmp_lowpass_hz"):
        ZmpFilterConfig(zmp_lowpass_hz=0.0)


def test_options_reach_the_controller_and_are_validated():
    from wholebody.control.tracking_controller import TrackingController

    TrackingController("robust", stance_anchor=False, zmp_lowpass_hz=50.0, internal_force_admittance_mps_per_n=0.0)
    with pytest.raises(ParameterError, match="controller_options.stance_anchor_delay_s"):
        TrackingController("robust", stance_anchor_delay_s=-1.0)


def test_force_difference_control_lowers_the_foot_that_should_carry_more():
    from wholebody.control.force_difference import ForceDifferenceConfig, ForceDifferenceControl, left_share

    centres = {"left": np.array([0.0, 0.1]), "right": np.array([0.0, -0.1])}
    assert left_share(np.array([0.0, 0.05]), centres["left"], centres["right"]) == pytest.approx(0.75)
    assert left_share(np.array([0.3, 0.5]), centres["left"], centres["right"]) == 1.0  # clipped
    cfg = ForceDifferenceConfig(force_difference_gain_mps_per_n=1e-5, force_difference_leak_s=1.0)
    fd = ForceDifferenceControl(cfg, weight_n=900.0, dt_s=0.001)
    even = SimpleNamespace(force_left_n=np.array([0.0, 0.0, 450.0]), force_right_n=np.array([0.0, 0.0, 450.0]))
    fd.update(True, np.array([0.0, 0.05]), centres, even)  # u wants 675 / 225 N: left down, right up
    assert fd.z_m == pytest.approx(1e-3 * 1e-5 * (0.5 * 900.0))
    assert fd.offset_m("left") == pytest.approx(-0.5 * fd.z_m) and fd.offset_m("right") == pytest.approx(0.5 * fd.z_m)
    z = fd.z_m
    fd.update(False, np.array([0.0, 0.05]), centres, even)  # single support: leaks
    assert fd.z_m == pytest.approx(z * (1 - 1e-3))
    off = ForceDifferenceControl(ForceDifferenceConfig(), 900.0, 0.001)
    off.update(True, np.array([0.0, 0.05]), centres, even)
    assert off.z_m == 0.0  # off by default (docs/contact.md: it does not help measurably)


def test_contact_stage_takes_its_parts_options_and_composes_the_sole_targets():
    from wholebody.control.contact_stage import PART_CONFIGS, ContactStage, ContactStageConfig

    options = {"stance_anchor": True, "zmp_lowpass_after_step_hz": 50.0,
               "force_difference_gain_mps_per_n": 1e-5, "k_zmp": 8.0}
    cfg = ContactStageConfig.pop_from(options)
    assert options == {"k_zmp": 8.0}  # only the parts' fields are taken
    assert [type(getattr(cfg, f)) for f in ("stance_anchor", "zmp_filter", "foot_admittance", "force_difference",
                                            "distribution", "cop_admittance")] == list(PART_CONFIGS)
    with pytest.raises(ParameterError, match="controller_options.stance_anchor_delay_s"):
        ContactStageConfig.pop_from({"stance_anchor_delay_s": 2.0})
    ref = _Ref()
    ref.sole_position_m = ref.pos
    ref.foot_corners_in_sole_m = {s: np.array([[0.1, 0.05, 0], [0.1, -0.05, 0], [-0.1, -0.05, 0], [-0.1, 0.05, 0]])
                                  for s in ("left", "right")}
    stage = ContactStage(cfg, mass_kg=90.0, omega0_per_s=3.5, dt_s=0.001)
    state = SimpleNamespace(left_sole_in_world=_pose(0.001, 0.1), right_sole_in_world=_pose(-0.002, -0.1),
                            force_left_n=np.array([0.0, 0.0, 600.0]), force_right_n=np.array([0.0, 0.0, 300.0]))
    stage.reset(ref, state)
    out = SimpleNamespace(zmp_cmd_in_world_m=np.array([0.0, 0.0]), com_cmd_in_world_m=np.array([0.0, 0.0, 0.9]))
    for k in range(1, 11):
        stage.update(k, ref, state, out)
    soles = stage.sole_targets(10, ref)
    # the commanded ZMP midway asks for 450 / 450 N: the overloaded left sole rises, the right lowers
    dz = 0.5 * sum(0.001 * (1.0 - 0.001) ** (10 - i) * 1e-5 * 300.0 for i in range(1, 11))
    assert soles["left"][2, 3] == pytest.approx(dz, rel=1e-9)
    assert soles["right"][2, 3] == pytest.approx(-dz, rel=1e-9)
    assert soles["left"][0, 3] == pytest.approx(0.001) and soles["right"][0, 3] == pytest.approx(-0.002)  # anchored
    assert stage.last_distribution is None  # wrench_distribution off
    stage.on_capture_step()
    assert stage.zmp_filter.alpha == pytest.approx(0.001 / (0.001 + 1.0 / (2.0 * math.pi * 50.0)))
