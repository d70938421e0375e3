"""The ZMP-based push-force observer and its CoM-target lead (issue 12, docs/realism.md)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wholebody.control.inner_loop import InnerLoopGains, ZmpInnerLoop
from wholebody.control.zmp_force_observer import ZmpForceModel, ZmpForceObserver
from wholebody.exceptions import ParameterError


def _plant(model: ZmpForceModel, com_target_m: np.ndarray, force_n: np.ndarray) -> np.ndarray:
    """The ZMP the observer's model predicts, written out independently: the step responses
    P0, P1 rho^(n-1) (commanded CoM) and g0 + g1 n (force) convolved with the input steps, per axis."""
    n = len(force_n)
    p = np.zeros((n, 2))
    lags = np.arange(n)
    for i in range(2):
        own = np.where(lags == 0, model.own_gain_m_per_m[i],
                       model.own_next_m_per_m[i] * model.own_decay_per_sample[i] ** np.maximum(lags - 1, 0))
        push = model.force_jump_m_per_n[i] + model.force_slope_m_per_n[i] * lags
        d_ct = np.diff(com_target_m[:, i], prepend=com_target_m[0, i])
        d_f = np.diff(force_n[:, i], prepend=0.0)
        p[:, i] = np.convolve(d_ct, own)[:n] + np.convolve(d_f, push)[:n]
    return p


@pytest.mark.parametrize("delay", [0, 3])
def test_observer_recovers_a_push_step_from_the_zmp_despite_its_own_commands(delay):
    model = ZmpForceModel()
    n, k0 = 200, 80
    rng = np.random.default_rng(4)
    com_target = np.cumsum(rng.normal(0.0, 2e-6, (n, 2)), axis=0)  # our own CoM moves (um)
    com_target[1] = com_target[0]  # the first target the observer records is its reference
    force = np.zeros((n, 2))
    force[k0:] = (100.0, -60.0)
    p = _plant(model, com_target, force)
    obs = ZmpForceObserver(delay, crossover_hz=3.0, dt_s=1e-3, model=model)
    out = np.zeros((n, 2))
    for k in range(n):
        j = k - delay  # the delayed measurement; the momentum observer is told the true force
        out[k] = obs.update(p[j] if j >= 0 else p[0], force[j] if j >= 0 else np.zeros(2))
        obs.record(com_target[k + 1] if k + 1 < n else com_target[k])
    # the own commands (+-2 um steps are +-0.6 mm of ZMP) are removed exactly: no force before the push
    np.testing.assert_allclose(out[:k0 + delay], 0.0, atol=1e-6)
    # the step is known in the first sample its measurement arrives, and held
    np.testing.assert_allclose(out[k0 + delay:], np.broadcast_to(force[k0], (n - k0 - delay, 2)), rtol=1e-6)


def test_observer_model_error_leaves_only_a_slow_drift_that_the_momentum_estimate_corrects():
    truth = ZmpForceModel()
    wrong = ZmpForceModel(force_jump_m_per_n=(0.8 * 41.2e-6, 0.8 * 30.9e-6))  # 20 % off
    n, k0 = 1500, 100
    force = np.zeros((n, 2))
    force[k0:] = 50.0
    p = _plant(truth, np.zeros((n, 2)), force)
    obs = ZmpForceObserver(0, crossover_hz=3.0, dt_s=1e-3, model=wrong)
    out = np.array([obs.update(p[k], force[k]) for k in range(n)])
    assert out[k0, 0] == pytest.approx(50.0 / 0.8, rel=0.01)  # the onset: off by the model error
    assert out[-1, 0] == pytest.approx(50.0, rel=0.02)  # the crossover (53 ms) pulls it to the momentum estimate


def test_the_lead_is_off_by_default_and_validated():
    loop = ZmpInnerLoop(InnerLoopGains(), 90.0, 3.34, 1e-3, 3)
    assert loop.force_observer is None
    with pytest.raises(ParameterError, match="force_lead_x_s2"):
        InnerLoopGains(force_lead_x_s2=-1e-5)
    with pytest.raises(ParameterError, match="force_lead_crossover_hz"):
        ZmpInnerLoop(InnerLoopGains(force_lead_y_s2=3e-5, force_lead_crossover_hz=0.0), 90.0, 3.34, 1e-3, 3)


@pytest.mark.physics
def test_the_force_lead_shortens_the_rectangle_error_under_3ms_of_delay():
    # oracle sensing, 3 ms, 100 N x rectangle at the CoM: 3.43 mm RMS cmd-vs-measured during the
    # push with the delay schedule alone, 2.27 mm with the lead (docs/realism.md); 0.45 s runs
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    def rms(options):
        sc = validate_scenario({
            "robot": "talos", "controller": "robust", "duration_s": 0.45, "sensing": {"delay_ms": 3},
            "pushes": [{"start_s": 0.3, "duration_s": 0.1, "force_n": [100, 0, 0], "profile": "rectangle"}],
            "controller_options": options})
        r = run_scenario(sc)
        assert not r.fell
        return r.summary["zmp"]["x"]["commanded_vs_measured_rms_pushes_m"]

    # the schedule's PyBullet standing setting (x lead 3e-5) is the default at 3 ms: push_schedule false
    # gives the schedule alone; given explicitly the lead is the same as the default
    base = rms({"push_schedule": False})
    lead, default = rms({"push_schedule": False, "force_lead_x_s2": 3e-5}), rms({})
    assert base == pytest.approx(3.43e-3, abs=0.2e-3)
    assert lead < 2.6e-3 and lead < 0.8 * base
    assert default < 2.6e-3 and default < 0.8 * base


def test_the_identification_recovers_a_known_step_response(load_script):
    # scripts/zmp_force_model_id.py's least squares on a plant with a known answer to the CoM target
    mod = load_script("zmp_force_model_id")
    n, taps = 1600, 30
    rng = np.random.default_rng(2)
    ct = np.zeros((n, 3))
    ct[:, :2] = np.cumsum(2e-6 * np.sign(rng.standard_normal((n, 2))), axis=0)
    lags = np.arange(taps)
    s_true = np.stack([np.where(lags == 0, -299.0, -277.0 * 0.954 ** np.maximum(lags - 1, 0)),
                       np.where(lags == 0, -329.0, -334.0 * 0.945 ** np.maximum(lags - 1, 0))])
    p = np.zeros((n, 2))
    for i in range(2):
        p[:, i] = np.cumsum(np.convolve(np.diff(ct[:, i], prepend=0.0), np.diff(s_true[i], prepend=0.0))[:n])
    ts = {"com_cmd_m": ct, "zmp_contacts_m": p}
    for i in range(2):
        np.testing.assert_allclose(mod.step_response(ts, i, taps), s_true[i], rtol=1e-6, atol=1e-6)


def test_the_lead_acts_only_while_u_is_inside_and_stops_when_dropped():
    square = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
    gains = InnerLoopGains(k_zmp=0.0, k_z_per_s=0.0)

    def targets(lead, u_des, drop_at=None):
        loop = ZmpInnerLoop(replace(gains, force_lead_x_s2=lead), 90.0, 3.34, 1e-3, 3)
        loop.reset(np.zeros(3), np.zeros(3))
        out = []
        for k in range(40):
            if k == drop_at:
                loop.drop_force_lead()
            zmp = np.array([0.004 * max(0, k - 5), 0.0])  # a growing measured-ZMP error: a push
            out.append(loop.step(u_des, zmp, np.zeros(3), np.zeros(3), square).com_cmd_in_world_m)
        return np.array(out)

    inside, outside = np.zeros(2), np.array([0.5, 0.0])  # outside: u clamped to the shrunk square
    assert np.abs(targets(3e-5, inside) - targets(0.0, inside))[:, 0].max() > 1e-6  # the lead acts
    np.testing.assert_array_equal(targets(3e-5, outside), targets(0.0, outside))  # saturated: never
    dropped = targets(3e-5, inside, drop_at=20)
    np.testing.assert_array_equal(dropped[20:], targets(0.0, inside)[20:])
    assert np.abs(dropped[:20] - targets(0.0, inside)[:20])[:, 0].max() > 1e-6


@pytest.mark.physics
def test_walks_do_not_get_the_lead():
    # with it the nominal 3 ms walk fell at 1.7 s (the model is the standing body's, docs/realism.md)
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario

    observers = {}
    for gait in ({"type": "stand"}, {"type": "walk", "n_steps": 2}):
        run = TalosRun(validate_scenario({"robot": "talos", "controller": "robust", "duration_s": 0.1, "gait": gait,
                                          "sensing": {"delay_ms": 3}, "controller_options": {"force_lead_x_s2": 3e-5}}))
        try:
            observers[gait["type"]] = run.controller._inner.force_observer
        finally:
            run.close()
    assert observers["stand"] is not None and observers["walk"] is None


def test_the_standing_push_settings_are_per_engine_and_only_at_the_measured_delay():
    from wholebody.control.delay_schedule import StandingPushSettings, standing_push_settings

    table = {3: StandingPushSettings(k_zmp=(4.0, 3.0), force_lead_s2=(3.0e-5, 2.0e-5))}
    assert standing_push_settings(table, 3) is table[3]
    assert standing_push_settings(table, 0) is None and standing_push_settings(table, 10) is None
    assert standing_push_settings(None, 3) is None
    with pytest.raises(ParameterError, match="observer_order"):
        InnerLoopGains(observer_order=3)


def test_a_second_order_observer_filters_more_and_still_converges():
    # two first-order stages at the same cut-off: the same steady state, less of a white input
    rng = np.random.default_rng(0)
    n = 3000
    out = {}
    for order in (1, 2):
        loop = ZmpInnerLoop(InnerLoopGains(observer_order=order), 90.0, 3.34, 1e-3)
        loop.reset(np.zeros(3), np.zeros(3))
        vel = np.zeros((n, 3))
        vel[:, 0] = rng.normal(0.0, 0.7e-3, n)  # the estimated CoM velocity's white error, ~0.7 mm/s
        zmp = np.zeros((n, 2))
        zmp[:, 1] = 0.01  # a constant 10 mm ZMP offset: f = -m w0^2 c + ... = m w0^2 p in y
        out[order] = np.array([loop.observe(zmp[k], np.zeros(3), vel[k]) for k in range(n)])
    for order in (1, 2):
        assert out[order][-1, 1] == pytest.approx(90.0 * 3.34**2 * 0.01, rel=1e-6)
    noise1, noise2 = np.std(out[1][500:, 0]), np.std(out[2][500:, 0])
    assert noise2 < 0.6 * noise1  # measured ~0.4 x: the differenced white velocity is mostly high frequency


@pytest.mark.physics
@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_the_delay_schedule_applies_the_engine_setting_when_standing_only(engine):
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario, with_engine

    seen = {}
    for name, extra in (("stand 3 ms", {}), ("walk 3 ms", {"gait": {"type": "walk", "n_steps": 2}}),
                        ("stand 0 ms", {"sensing": {"delay_ms": 0}}),
                        ("off", {"controller_options": {"push_schedule": False}})):
        data = {"robot": "talos", "controller": "robust", "duration_s": 0.05, "sensing": {"delay_ms": 3}, **extra}
        run = TalosRun(with_engine(validate_scenario(data), engine))
        try:
            inner = run.controller._inner
            seen[name] = (run.controller.push_settings, inner._axis_observer, tuple(inner.k_zmp),
                          inner.force_observer is not None)
        finally:
            run.close()
    settings = seen["stand 3 ms"][0]
    assert settings is not None and set(run.backend.standing_push_settings) == {3}  # measured at 3 ms only and seen["stand 3 ms"][2] == settings.k_zmp
    # PyBullet: the x lead (and its observer); MuJoCo: a second-order x momentum observer
    assert seen["stand 3 ms"][3] == (engine == "pybullet")
    assert (seen["stand 3 ms"][1] is not None) == (engine == "mujoco")
    if engine == "mujoco":
        assert seen["stand 3 ms"][1][0][0] == 2 and seen["stand 3 ms"][1][1][0] == 1
    for name in ("walk 3 ms", "stand 0 ms", "off"):
        assert seen[name][0] is None and seen[name][1] is None and not seen[name][3]
    assert seen["off"][2] == (4.0, 0.0)  # the schedule alone: k_zmp (4, 0) at 3 ms


def test_the_per_axis_observer_filters_only_the_axis_it_is_set_for():
    rng = np.random.default_rng(1)
    n = 3000
    vel = np.zeros((n, 3))
    vel[:, :2] = rng.normal(0.0, 0.7e-3, (n, 2))
    out = {}
    for name, setting in (("common", None), ("x second order", ((2, 1), (50.0, None)))):
        loop = ZmpInnerLoop(InnerLoopGains(), 90.0, 3.34, 1e-3)
        if setting is not None:
            loop.set_axis_observer(*setting)
        loop.reset(np.zeros(3), np.zeros(3))
        out[name] = np.array([loop.observe(np.zeros(2), np.zeros(3), vel[k]) for k in range(n)])
    np.testing.assert_array_equal(out["x second order"][:, 1], out["common"][:, 1])  # y untouched
    assert np.std(out["x second order"][500:, 0]) < 0.7 * np.std(out["common"][500:, 0])
    with pytest.raises(ParameterError, match="observer_order"):
        ZmpInnerLoop(InnerLoopGains(), 90.0, 3.34, 1e-3).set_axis_observer((3, 1), (None, None))
