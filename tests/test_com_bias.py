"""Issue 12: the CoM model bias estimator (wholebody/control/com_bias.py): the integrator's
time constant and cap, the rest gates, the options validated, and on Talos a biased CoM model
whose 2 b ZMP offset the estimator removes (docs/realism.md "CoM model bias")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wholebody.control.com_bias import ComBiasConfig, ComBiasEstimator
from wholebody.exceptions import ParameterError, ScenarioError
from wholebody.scenario.loader import load_scenario_text
from wholebody.scenario.schema import validate_scenario

M, W2, DT = 90.0, 11.0, 1e-3


def _closed_loop(est: ComBiasEstimator, b: np.ndarray, f_n: np.ndarray, n: int, speed: float = 0.0) -> list:
    """At rest, the observer sees f_hat = f - m omega0^2 (b - b_hat) (module docstring)."""
    out = []
    for _ in range(n):
        f_hat = f_n - M * W2 * (b - est.bias_m)
        est.update(f_hat, np.array([speed, 0.0, 0.0]))
        out.append(est.bias_m.copy())
    return out


def test_estimate_is_a_first_order_lag_on_the_bias():
    est = ComBiasEstimator(ComBiasConfig(com_bias_time_constant_s=0.5), M, math.sqrt(W2), DT)
    b = np.array([0.01, -0.02])
    traj = _closed_loop(est, b, np.zeros(2), 5000)
    # after tau: 1 - e^-1 of the way (discrete: (1 - T/tau)^500), within 0.1 %
    assert np.allclose(traj[499], b * (1.0 - (1.0 - DT / 0.5) ** 500), rtol=1e-9)
    assert np.allclose(traj[499] / b, 1.0 - math.exp(-1.0), atol=1e-3)
    assert np.allclose(traj[-1], b, atol=1e-4)
    # a constant force is read as a bias of -f / (m omega0^2): the trade of the docs
    est2 = ComBiasEstimator(ComBiasConfig(com_bias_time_constant_s=0.5), M, math.sqrt(W2), DT)
    traj2 = _closed_loop(est2, np.zeros(2), np.array([0.0, 20.0]), 5000)
    assert np.allclose(traj2[-1], [0.0, -20.0 / (M * W2)], atol=1e-6)


def test_cap_gates_reset_and_off():
    cfg = ComBiasConfig(com_bias_time_constant_s=0.2, com_bias_max_m=0.01)
    est = ComBiasEstimator(cfg, M, math.sqrt(W2), DT)
    assert np.allclose(_closed_loop(est, np.array([0.05, 0.0]), np.zeros(2), 3000)[-1], [0.01, 0.0])
    moving = ComBiasEstimator(ComBiasConfig(com_bias_time_constant_s=0.2, com_bias_rest_speed_mps=0.005),
                              M, math.sqrt(W2), DT)
    assert np.all(_closed_loop(moving, np.array([0.01, 0.0]), np.zeros(2), 100, speed=0.006)[-1] == 0.0)
    assert _closed_loop(moving, np.array([0.01, 0.0]), np.zeros(2), 100, speed=0.004)[-1][0] > 0.0
    pushed = ComBiasEstimator(ComBiasConfig(com_bias_time_constant_s=0.2, com_bias_rest_force_n=50.0),
                              M, math.sqrt(W2), DT)
    assert np.all(_closed_loop(pushed, np.zeros(2), np.array([60.0, 0.0]), 100)[-1] == 0.0)
    # reset at rest: the static equilibrium c - p, capped; corrected / commanded are inverse
    est.reset(np.array([0.013, -0.004, 0.88]), np.array([0.001, 0.0]))
    assert np.allclose(est.bias_m, [0.01, -0.004])
    c = est.corrected(np.array([0.2, 0.1, 0.88]))
    assert np.allclose(c, [0.19, 0.104, 0.88]) and np.allclose(est.commanded(c[:2]), [0.2, 0.1])
    off = ComBiasEstimator(ComBiasConfig(), M, math.sqrt(W2), DT)
    x = np.array([0.2, 0.1, 0.88])
    off.reset(x, np.zeros(2))
    assert off.corrected(x) is x and off.update(np.ones(2), np.zeros(3)) is None and not off.bias_m.any()


@pytest.mark.parametrize("options, message", [
    ("{com_bias_time_constant_s: -1}", "controller_options.com_bias_time_constant_s: must be a finite number >= 0"),
    ("{com_bias_time_constant_s: 0.01}", "controller_options.com_bias_time_constant_s: must be 0 (off) or >= 0.05 s"),
    ("{com_bias_time_constant_s: fast}", "controller_options.com_bias_time_constant_s: must be a number, got 'fast'"),
    ("{com_bias_max_m: -0.1}", "controller_options.com_bias_max_m: must be a finite number >= 0"),
    ("{com_bias_rest_speed_mps: -1}", "controller_options.com_bias_rest_speed_mps: must be a finite number >= 0"),
    ("{com_bias_initialise: 1}", "controller_options.com_bias_initialise: must be true or false"),
])
def test_bad_option_is_one_line_naming_it(options, message):
    text = f"robot: talos\ncontroller: robust\nduration_s: 1.0\ncontroller_options: {options}\n"
    with pytest.raises((ScenarioError, ParameterError)) as exc:
        load_scenario_text(text)
        from wholebody.control.tracking_controller import TrackingController
        TrackingController("robust", None, **load_scenario_text(text).controller_options)
    assert str(exc.value).startswith(message), str(exc.value)
    assert "\n" not in str(exc.value)


def _stand(options: dict, b_y: float, duration_s: float = 1.5):
    from wholebody.scenario.runner import run_scenario

    return run_scenario(validate_scenario({"robot": "talos", "controller": "robust", "duration_s": duration_s,
                                           "model_error": {"com_offset_m": [0.0, b_y]},
                                           "controller_options": options}))


@pytest.mark.physics
def test_the_estimator_removes_the_biased_models_zmp_offset():
    # without it the ZMP settles 2 b = 20 mm off the reference (tests/test_realism.py); with the
    # static-equilibrium start it is gone at once, with the integrator alone it decays with tau
    def offset(r):
        p = r.timeseries["zmp_contacts_m"][-200:, 1] - r.timeseries["zmp_ref_m"][-200:, 1]
        return abs(float(np.mean(p)))

    init = _stand({"com_bias_time_constant_s": 0.5}, 0.01)
    assert not init.fell and offset(init) < 1e-3                       # measured 0.018 mm (peak 0.35 mm)
    assert float(np.nanmax(np.abs(init.timeseries["zmp_contacts_m"][:, 1] - init.timeseries["zmp_ref_m"][:, 1]))) < 2e-3
    slow = _stand({"com_bias_time_constant_s": 0.3, "com_bias_initialise": False}, 0.01)
    assert not slow.fell and offset(slow) < 3e-3                        # measured 1.4 mm (peak 15.3), off: 19.9
    again = _stand({"com_bias_time_constant_s": 0.3, "com_bias_initialise": False}, 0.01)
    assert np.array_equal(again.timeseries["zmp_contacts_m"], slow.timeseries["zmp_contacts_m"])


def test_the_new_realism_campaigns_expand():
    # the MuJoCo delay margins, the three-seed noise knob and the com_offset runs with the estimator
    from pathlib import Path

    from wholebody.campaign.case import expand
    from wholebody.campaign.spec import load_campaign

    root = Path(__file__).resolve().parent.parent / "scripts" / "campaigns"
    mj = expand(load_campaign(root / "realism_delay_mujoco.yaml"))
    assert len(mj) == 18 and {c.model().engine for c in mj} == {"mujoco"}  # 3 pushes x 6 delays
    seeds = expand(load_campaign(root / "realism_noise_seeds.yaml"))
    assert len({c.case_id for c in seeds}) == 36 and {c.model().seed for c in seeds} == {0, 1, 2}  # 3 pushes x 4 scales x 3 seeds
    for name, init in (("realism_com_offset_estimate.yaml", True), ("realism_com_offset_integrator.yaml", False)):
        cases = expand(load_campaign(root / name))
        assert len(cases) == 18
        assert {c.model().controller_options["com_bias_initialise"] for c in cases} == {init}


@pytest.mark.physics
def test_the_estimator_works_on_the_estimated_delayed_state():
    # nominal profile with 3 ms: the start from c - p uses a noisy ZMP and a delayed loop follows
    from wholebody.scenario.runner import run_scenario

    r = run_scenario(validate_scenario({"robot": "talos", "controller": "robust", "duration_s": 1.0,
                                        "model_error": {"com_offset_m": [0.0, 0.01]},
                                        "sensing": {"estimator": "estimated", "noise": "nominal", "delay_ms": 3},
                                        "controller_options": {"com_bias_time_constant_s": 0.5}}))
    e = r.timeseries["zmp_contacts_m"][:, 1] - r.timeseries["zmp_ref_m"][:, 1]
    assert not r.fell
    # measured: mean of the last 0.2 s 0.37 mm, peak 3.9 mm (quiet standing under this profile peaks at
    # 4-5 mm from the noise alone); without the estimator the offset is 2 b = 20 mm
    assert abs(float(np.mean(e[-200:]))) < 1.5e-3 and float(np.nanmax(np.abs(e))) < 7e-3
