"""wholebody.analysis, the analysis of scripts/plant_response.py (issue 11, docs/engines.md
"Disagreements, each explained"): the closed-loop frequency-response estimate on known discrete
systems, the touchdown and support-phase bookkeeping, the dither, CoP jumps, step responses, creep,
loaded intervals, the CoM split, the law's terms and MuJoCo's box creep."""

from __future__ import annotations

import numpy as np
from scipy import signal

from wholebody.analysis.box_creep import box_creep
from wholebody.analysis.com_split import com_split
from wholebody.analysis.command_margin import command_margin_m
from wholebody.analysis.contact_phases import falling_edges, rising_edges, support_phase_masks, touchdowns, true_runs
from wholebody.analysis.creep import creep_law_fit, creep_law_predict, stance_creep
from wholebody.analysis.foot_load import loaded_intervals, rms_by_load
from wholebody.analysis.frequency_response import fit_sinusoids, frequency_response
from wholebody.analysis.law_terms import law_terms
from wholebody.analysis.multisine import FREQS_HZ, dither_signal
from wholebody.analysis.step_response import predict_rectangle, rms_split
from wholebody.analysis.zmp_jumps import command_cycle, one_sample_jumps, planar_jumps, running_median


DT = 0.001
FREQS = np.array([2.0, 7.0, 33.0, 100.0, 220.0])


def _plant_step(y_prev: float, u_prev2: float) -> float:
    """y[k] = 0.9 y[k-1] + 0.3 u[k-2]: a first-order lag with two samples of delay."""
    return 0.9 * y_prev + 0.3 * u_prev2


def _plant_exact(f_hz: np.ndarray) -> np.ndarray:
    z = np.exp(1j * 2.0 * np.pi * f_hz * DT)
    return 0.3 * z ** -2 / (1.0 - 0.9 / z)


def test_fit_sinusoids_recovers_phasors_with_offsets_per_segment():
    """Amplitudes and phases of a multisine to 1e-9 over two disjoint windows, each with its own
    constant and trend (what the per-support-phase fit relies on)."""
    t = np.arange(3000) * DT
    true = np.array([1.0 + 0.5j, -0.2j, 0.3, 0.05 - 0.05j, 0.01j])
    y = sum((a * np.exp(1j * 2 * np.pi * f * t)).real for a, f in zip(true, FREQS))
    seg = (t > 1.5).astype(int)
    y = y + np.where(seg == 0, 3.0 + 2.0 * t, -1.0 - 0.5 * t)
    mask = (t < 1.2) | (t > 1.8)
    got = fit_sinusoids(y, t, FREQS, mask, seg)
    assert np.max(np.abs(got - true)) < 1e-9


def test_frequency_response_in_closed_loop_is_the_plant_not_the_loop():
    """A known plant inside a feedback loop (u = r - 0.8 y, as the controller reacts to the dither's
    effect): the indirect estimate Y / U equals the plant's exact frequency response to 1e-6, while
    the naive Y / R (the closed loop) is off by far more."""
    n = 4000
    t = np.arange(n) * DT
    r = dither_signal(t, FREQS, 1e-3, 1e-3, 0.2)
    u, y = np.zeros(n), np.zeros(n)
    for k in range(n):
        y[k] = _plant_step(y[k - 1] if k else 0.0, u[k - 2] if k >= 2 else 0.0)
        u[k] = r[k] - 0.8 * y[k]
    mask = t >= 1.0
    res = frequency_response(r, u, y, t, FREQS, mask)
    exact = _plant_exact(FREQS)
    assert np.max(np.abs(res["P"] / exact - 1.0)) < 1e-6
    assert np.max(np.abs(res["Y"] / res["R"] / exact - 1.0)) > 0.3
    # scipy's own frequency response of the same plant agrees with the closed form
    _, h = signal.freqz([0.0, 0.0, 0.3], [1.0, -0.9], worN=2 * np.pi * FREQS * DT)
    assert np.max(np.abs(h / exact - 1.0)) < 1e-12


def test_rising_edges_and_support_phases():
    left = np.array([1, 1, 0, 0, 1, 1, 1, 1, 0, 1], dtype=bool)
    right = np.array([1, 1, 1, 1, 1, 0, 0, 1, 1, 1], dtype=bool)
    assert list(rising_edges(left)) == [4, 9]
    assert list(rising_edges(right)) == [7]
    assert list(falling_edges(left)) == [2, 8]
    assert [(int(a), int(b)) for a, b in true_runs(left)] == [(0, 2), (4, 8), (9, 10)]
    assert true_runs(np.zeros(4, dtype=bool)) == []
    ts = {"time_s": np.arange(10) * DT, "contact_left": left, "contact_right": right}
    assert list(touchdowns(ts)) == [4, 7, 9]
    ph = support_phase_masks(ts, 0.0)
    single, seg = ph["single"]
    assert list(np.flatnonzero(single)) == [2, 3, 5, 6, 8]
    assert len(np.unique(seg[single])) == 3  # three separate single-support stretches
    assert list(np.flatnonzero(ph["double"][0])) == [0, 1, 4, 7, 9]


def test_dither_signal_ramp_and_amplitudes():
    """0 before the start, the full multisine after the 0.1 s ramp: its phasors are the stated
    amplitudes (10 um below 20 Hz, 2 um from 20 Hz)."""
    t = np.arange(2000) * DT
    r = dither_signal(t, FREQS_HZ, 2e-6, 10e-6, 0.5)
    assert np.all(r[t <= 0.5] == 0.0)
    amp = np.abs(fit_sinusoids(r, t, FREQS_HZ, t >= 0.6))
    expected = np.where(FREQS_HZ < 20.0, 10e-6, 2e-6)
    assert np.max(np.abs(amp - expected)) < 1e-12


def test_one_sample_jumps_and_running_median_remove_a_rattle():
    """A smooth 50 mm bump with a 3-sample, 40 mm rattle on it: the jumps are found where the
    rattle switches, and the 11-sample running median peaks at the bump (within 0.5 mm), not at
    bump + rattle."""
    t = np.arange(400) * DT
    smooth = 0.05 * np.exp(-((t - 0.2) / 0.05) ** 2)
    z = smooth.copy()
    z[198:201] += 0.04
    assert list(one_sample_jumps(z)) == [198, 201]
    planar = np.stack([np.zeros_like(z), z], axis=1)
    planar[50, 0] = 0.02  # an x spike: jumps in and out at 50, 51
    assert list(planar_jumps(planar)) == [50, 51, 198, 201]
    assert abs(np.max(z) - 0.09) < 1e-3
    assert abs(np.max(running_median(z)) - 0.05) < 5e-4


def test_rectangle_predicted_from_a_step_response_of_a_linear_system():
    """On a linear discrete system (a lightly damped 5.6 Hz mode, 1 ms) the response to an 80 N,
    0.1 s rectangle over the pushed samples equals 80 x the unit step response (1e-12), and
    rms_split splits its RMS into the first 10 samples and the rest consistently."""
    w, zeta = 2 * np.pi * 5.6, 0.2
    sys_d = signal.cont2discrete(([w * w * 1e-5], [1.0, 2 * zeta * w, w * w]), DT)
    b, a = np.ravel(sys_d[0]), sys_d[1]
    n = 400
    step = signal.lfilter(b, a, np.ones(n))
    rect = signal.lfilter(b, a, np.where(np.arange(n) < 100, 80.0, 0.0))
    pred = predict_rectangle(step, 80.0, 100)
    assert np.max(np.abs(pred - rect[:100])) < 1e-12
    # with the falling edge: the whole response, after the push too
    assert np.max(np.abs(predict_rectangle(step, 80.0, 100, 400) - rect)) < 1e-12
    total, onset, rest = rms_split(pred, 10)
    assert abs(total ** 2 - (10 * onset ** 2 + 90 * rest ** 2) / 100) < 1e-15


def test_command_cycle_counts_a_period_two_alternation():
    """A command doubling and alternating each sample (an unstable loop at the Nyquist rate) then
    held at +-140 mm by a clamp is all alternation; a smooth ramp is none."""
    u = np.clip(0.001 * (-2.0) ** np.arange(40), -0.14, 0.14)
    assert command_cycle(u[8:]) == 1.0
    assert command_cycle(np.linspace(0.0, 0.1, 50)) == 0.0


def test_stance_creep_measures_the_loaded_sole_motion_and_friction_ratio():
    """One left stance: loaded (300 N, tangential 30 N) from sample 10 to 89 while the sole slides
    0.5 mm in x; unloaded before and after. Creep 0.5 mm, ratio 0.1; the right foot never loads."""
    n = 120
    contact = np.zeros(n, dtype=bool)
    contact[5:95] = True
    force = np.zeros((n, 3))
    force[10:90] = (30.0, 0.0, 300.0)
    sole = np.zeros((n, 3))
    sole[10:90, 0] = np.linspace(0.0, 5e-4, 80)
    ts = {"time_s": np.arange(n) * DT, "contact_left": contact, "contact_right": np.zeros(n, dtype=bool),
          "sole_left_m": sole, "sole_right_m": np.zeros((n, 3)), "force_left_n": force, "force_right_n": np.zeros((n, 3))}
    rows = stance_creep(ts)
    assert len(rows) == 1 and rows[0]["side"] == "left"
    assert abs(rows[0]["creep_mm"] - 0.5) < 1e-12 and abs(rows[0]["max_ratio"] - 0.1) < 1e-12
    assert abs(rows[0]["touchdown_s"] - 0.005) < 1e-12


def test_com_split_separates_the_feet_on_the_floor_from_the_joints():
    """On Talos' model: moving and turning the whole robot (the free-flyer) is the feet's share
    alone; bending an arm (the feet still) is the joints' share alone; the two add up to the CoM's
    displacement in every case, to 1e-12 m."""
    from scipy.spatial.transform import Rotation

    from wholebody.body.model import load_robot_model

    model = load_robot_model("talos")
    q0 = model.half_sitting.copy()
    moved = q0.copy()
    moved[:3] += [0.002, -0.001, 0.0]
    turned = q0.copy()
    turned[3:7] = (Rotation.from_quat(q0[3:7]) * Rotation.from_euler("y", 0.003)).as_quat()
    bent = q0.copy()
    j = model.model.joints[model.model.getJointId("arm_left_1_joint")].idx_q
    bent[j] += 0.2
    for q1, feet_only in ((moved, True), (turned, True), (bent, False)):
        qs = np.stack([q0, q1])
        r = com_split(model, qs, 0, 1)
        np.testing.assert_allclose(r["contact"] + r["joints"], r["total"], atol=1e-12)
        share = r["contact"] if feet_only else r["joints"]
        other = r["joints"] if feet_only else r["contact"]
        np.testing.assert_allclose(share, r["total"], atol=1e-12)
        np.testing.assert_allclose(other, 0.0, atol=1e-12)
        assert np.linalg.norm(r["total"]) > 2e-4
    np.testing.assert_allclose(com_split(model, np.stack([q0, moved]), 0, 1)["contact"], [0.002, -0.001, 0.0], atol=1e-12)


def _creeping_feet(c_m_per_s_n: float, n: int = 1500):
    """Left foot loaded 600 N from sample 0 on with a varying tangential force, its sole moving
    by v = c F_t; right foot: 100 N (loaded, below 200 N) on samples 400-499, a 2 mm slide there,
    900 N with (120, -90) N from 500 to 1199 (ratio 1/6) with its sole moving by the same law."""
    t = np.arange(n) * DT
    fl = np.zeros((n, 3))
    fl[:, 0], fl[:, 1], fl[:, 2] = 40.0 * np.sin(2.0 * np.pi * t), 25.0, 600.0
    fr = np.zeros((n, 3))
    fr[400:500] = (60.0, 0.0, 100.0)
    fr[500:1200] = (120.0, -90.0, 900.0)
    sl = np.zeros((n, 3))
    sl[1:, :2] = np.cumsum(c_m_per_s_n * fl[1:, :2] * DT, axis=0)
    sr = np.zeros((n, 3))
    sr[400:500, 0] = np.linspace(0.0, 2e-3, 100)
    sr[500:, :2] = sr[499, :2]
    sr[501:1200, :2] += np.cumsum(c_m_per_s_n * fr[501:1200, :2] * DT, axis=0)
    sr[1200:, :2] = sr[1199, :2]
    return {"time_s": t, "force_left_n": fl, "force_right_n": fr, "sole_left_m": sl, "sole_right_m": sr}


def test_creep_law_fit_recovers_a_viscous_creep_and_predicts_each_stance():
    """Soles moved by v = c F_t with c = -2e-5 m/s/N: the fit recovers c to 1e-9 (relative), the
    prediction equals the measured motion of each stance above 200 N to 1e-9 mm, and the right
    foot's 100 N slide (below 200 N) is left out of both."""
    c = -2e-5
    ts = _creeping_feet(c)
    assert abs(creep_law_fit(ts) / c - 1.0) < 1e-9
    rows = creep_law_predict(ts, c)
    assert [(r["side"], round(r["start_s"], 3), round(r["end_s"], 3)) for r in rows] == [("left", 0.02, 1.499), ("right", 0.52, 1.199)]
    for r in rows:
        assert abs(r["measured_mm"] - r["predicted_mm"]) < 1e-9
        np.testing.assert_allclose(r["measured_end_mm"], r["predicted_end_mm"], atol=1e-9)
    right = rows[1]
    np.testing.assert_allclose(right["measured_end_mm"], 1e3 * c * np.array([120.0, -90.0]) * 0.679, rtol=1e-9)
    assert abs(creep_law_predict(ts, 0.5 * c)[1]["predicted_mm"] - 0.5 * right["measured_mm"]) < 1e-9


def test_loaded_intervals_place_the_slip_and_the_peak_ratio():
    """The right foot's loaded interval (100 N then 900 N, loaded above 5 % of 1000 N): its slip is
    the 2 mm landing slide (reached below 200 N: 2 mm; the creep above 200 N: the law's motion,
    back toward the start), its peak ratio 0.6 at its first sample (60 / 100 N), 0 ms from a planned touchdown
    there; the largest ratio above 200 N is 150 / 900."""
    c = -2e-5
    ts = _creeping_feet(c)
    planned = {"left": np.ones(1500, dtype=bool), "right": np.arange(1500) >= 400}
    rows = loaded_intervals(ts, 1000.0, planned)
    right = [r for r in rows if r["side"] == "right"]
    assert len(right) == 1
    r = right[0]
    assert (round(r["start_s"], 3), round(r["end_s"], 3)) == (0.4, 1.199)
    assert abs(r["landing_mm"] - 2.0) < 1e-9
    creep = 1e3 * abs(c) * np.hypot(120.0, 90.0) * 0.699
    assert abs(r["creep_mm"] - creep) < 1e-9
    end = np.array([2.0, 0.0]) + 1e3 * c * np.array([120.0, -90.0]) * 0.699
    assert np.hypot(*end) < 1.5  # the creep runs back: the farthest point is the slide's end
    assert abs(r["slip_mm"] - 2.0) < 1e-9 and r["slip_ms"] == 99
    assert abs(r["ratio"] - 0.6) < 1e-12 and r["ratio_after_start_ms"] == 0 and r["ratio_force_n"] == 100.0
    assert r["ratio_from_event_ms"] == 0 and r["event"] == "touchdown"
    assert abs(r["heavy_ratio"] - 150.0 / 900.0) < 1e-12


def test_rms_by_load_splits_the_error_by_the_foot_load():
    """Error 1 mm where the foot carries 100 N, 0.1 mm at 500 N, masked samples ignored."""
    err = np.array([1e-3, -1e-3, 1e-4, -1e-4, 5.0])
    load = np.array([100.0, 150.0, 500.0, 200.0, 0.0])
    r = rms_by_load(err, load, np.array([True, True, True, True, False]))
    assert r["below"][0] == 2 and abs(r["below"][1] - 1e-3) < 1e-15
    assert r["above"][0] == 2 and abs(r["above"][1] - 1e-4) < 1e-15
    assert np.isnan(rms_by_load(err, load, np.zeros(5, dtype=bool))["below"][1])


def test_law_terms_add_up_to_the_tracking_law():
    """The position and velocity terms with the robust gain on Talos add up to the project's
    TrackingLaw.zmp_command minus mu on y (1e-15 m), and each is its gain times its error."""
    from wholebody.body.model import load_robot_model
    from wholebody.control.robust import design_gains

    law = design_gains("robust", load_robot_model("talos").robot_params()).law
    rng = np.random.default_rng(3)
    c, cd, r, rd, mu = rng.normal(0.0, 0.01, (5, 50))
    pos, vel = law_terms(law.K_y, c, cd, r, rd)
    for k in range(50):
        u = law.zmp_command(np.array([0.0, mu[k]]), np.array([[0.0, 0.0], [r[k], rd[k]]]), np.array([[0.0, 0.0], [c[k], cd[k]]]))
        assert abs(u[1] - mu[k] - (pos[k] + vel[k])) < 1e-15
    np.testing.assert_allclose(vel, law.K_y[1] * (cd - rd), rtol=1e-15)
    assert law.K_y[1] > 0.1 and law.K_y[0] > 1.0


def test_box_creep_inside_and_outside_the_cone():
    """MuJoCo's free box on the backend's contact settings: at 0.13 x its weight it creeps less
    than 0.05 mm in 0.5 s and noslip cuts that at least 10 x; at 1.2 x its weight (outside the
    cone, friction 1) it slides, its displacement within 10 % of (0.2 g) t^2 / 2; a 1 kg box pressed
    to the same normal load creeps more than 10 x the 45 kg one."""
    inside = box_creep(0.13)
    assert 0.0 < inside < 5e-5
    assert abs(box_creep(0.13, noslip=10)) < 0.1 * inside
    sliding = box_creep(1.2)
    assert abs(sliding / (0.5 * 0.2 * 9.81 * 0.5 ** 2) - 1.0) < 0.1
    light = box_creep(0.13, mass_kg=1.0, normal_n=45.0 * 9.81)
    assert light > 10.0 * inside  # the same loads on a light body: MuJoCo's softness scales with 1 / mass


def test_the_script_dispatches_to_its_modes():
    """scripts/plant_response.py is a thin dispatcher over scripts/engine_gaps/: its imports resolve
    (every mode's module loads) and its help lists the modes."""
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parent.parent / "scripts" / "plant_response.py"
    out = subprocess.run([sys.executable, str(script), "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for flag in ("--push-timing", "--walk-events", "--dither", "--step-prediction", "--rigid-com", "--creep-servo",
                 "--contact-ratios", "--walk-margin", "--unload-split", "--survival-scan", "--inside-check"):
        assert flag in out.stdout


def test_command_margin_is_the_signed_distance_in_the_recorded_polygon():
    """A 0.2 x 0.1 m support rectangle recorded with two NaN padding rows: a command 20 mm from its
    nearest edge reads +0.02 m, one 10 mm outside -0.01 m (1e-15), a NaN command NaN."""
    rect = np.array([[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05], [np.nan, np.nan], [np.nan, np.nan]])
    ts = {"support_polygon_m": np.stack([rect] * 3), "zmp_cmd_m": np.array([[0.0, 0.03], [0.11, 0.0], [np.nan, np.nan]])}
    assert abs(command_margin_m(ts, 0) - 0.02) < 1e-15
    assert abs(command_margin_m(ts, 1) + 0.01) < 1e-15
    assert np.isnan(command_margin_m(ts, 2))
