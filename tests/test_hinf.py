"""H-infinity baselines z_inf,1..4: LMI value vs frequency sweep, optimality, bad inputs."""

import math

import numpy as np
import pytest
from scipy.signal import dlsim

from wholebody.exceptions import ParameterError
from wholebody.synthesis.hinf import (OUTPUTS, frequency_response_norm, hinf_norm, output_matrices,
                                      synthesize_hinf)

PAPER_KINF = {1: [1.0736, 71.0503], 2: [1.3368, 13.5841], 3: [1.0656, 1.2533], 4: [2.5021, 0.6655]}


@pytest.fixture(scope="module")
def results(params):
    return {o: synthesize_hinf(params, "x", o) for o in OUTPUTS}


def test_lmi_matches_frequency_sweep(results):
    for o, r in results.items():
        assert r.spectral_radius < 1.0
        assert r.relative_gap < 1e-4, o


def test_lmi_optimum_beats_paper_gains_and_perturbations(results, lipm):
    for o, r in results.items():
        assert r.hinf_norm_certified <= hinf_norm(PAPER_KINF[o], lipm, o) * (1 + 1e-6)
        for dk in ([1e-2, 0], [0, 1e-2], [-1e-2, 0], [0, -1e-2]):
            K = r.K * (1 + np.array(dk))
            assert hinf_norm(K, lipm, o) >= r.hinf_norm_certified * (1 - 1e-5), (o, dk)


def test_z1_attains_one_step_lower_bound(results, lipm):
    # e[k+1] = ... - B_wd w[k]: no feedback can act within one sample, so ||T|| >= ||B_wd||.
    assert results[1].hinf_norm_certified == pytest.approx(np.linalg.norm(lipm.B_wd), rel=1e-3)


def test_sweep_against_time_domain_sinusoid(lipm):
    # Steady-state amplitude of z_inf,4 under a sinusoidal force equals the frequency response.
    K = np.array(PAPER_KINF[4])
    theta = 2 * math.pi * 1.0 * lipm.dt_s  # 1 Hz
    n = 20000
    w = np.sin(theta * np.arange(n))
    A2 = lipm.closed_loop(K)
    _, y, _ = dlsim((A2, -lipm.B_wd, K.reshape(1, 2), np.zeros((1, 1)), lipm.dt_s), w)
    amp = np.max(np.abs(y[-2000:]))
    assert amp == pytest.approx(frequency_response_norm(K, lipm, 4, np.array([theta]))[0], rel=2e-3)


def test_unstable_gain_norm_is_infinite(lipm):
    assert hinf_norm([0.5, 0.1], lipm, 1) == math.inf


def test_bad_output(params):
    with pytest.raises(ParameterError, match=r"^output: must be one of 1, 2, 3, 4 \(z_inf,1..4\), got 5$"):
        synthesize_hinf(params, "x", 5)
    with pytest.raises(ParameterError, match=r"^axis:"):
        synthesize_hinf(params, "q", 1)
    C, D = output_matrices(2)
    assert C.shape == (3, 2) and D[2, 0] == 0.1
