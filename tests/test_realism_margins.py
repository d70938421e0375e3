"""scripts/realism_margins.py: the margin tables, the engines side by side and the seed spread,
built on small synthetic campaign stores whose peaks are known (no simulation)."""

from __future__ import annotations

import io
import sys
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from wholebody.campaign.store import ResultStore, read_results

SIGMA_X, SIGMA_Y = 0.095, 0.055
WC = {ax: [{"start_s": 0.5, "axis": ax, "energy_gamma": 0.9, "profile": "worst_case"}] for ax in "xy"}


@pytest.fixture(scope="module")
def rm(load_script):
    return load_script("realism_margins")


def _summary(engine: str, peak_x: float, peak_y: float, *, fell: bool = False, left: bool = False,
             seed: int = 0, margin_m: float = 0.02, rms_m: float = 0.001) -> dict:
    return {"engine": engine, "seed": seed, "fell": fell, "fall_time_s": 1.25 if fell else None,
            "zmp_left_support": left, "min_support_margin_m": margin_m,
            "zmp": {"x": {"peak_error_m": peak_x * SIGMA_X, "sigma_m": SIGMA_X, "commanded_vs_measured_rms_pushes_m": rms_m},
                    "y": {"peak_error_m": peak_y * SIGMA_Y, "sigma_m": SIGMA_Y, "commanded_vs_measured_rms_pushes_m": rms_m}}}


def _write_store(out_dir: Path, axis_path: str, kind: str, cases: list[tuple]) -> None:
    """cases: (knob value, pushes, summary[, seed]) -> one ok row each."""
    types = {"pushes": "json", axis_path: kind}
    if any(len(c) > 3 for c in cases):
        types["seed"] = "int64"
    store = ResultStore(out_dir, grid_types=types)
    rows = []
    for i, case in enumerate(cases):
        value, pushes, summary = case[:3]
        grid = [("pushes", pushes), (axis_path, value)] + ([("seed", case[3])] if len(case) > 3 else [])
        rows.append(store.make_row(case_id=f"c{i:04d}", case_index=i, grid_values=grid, status="ok", error=None,
                                   wall_time_s=1.0, worker="test", scenario={"pushes": pushes}, summary=summary))
    store.append(rows)


def _delay_cases(engine: str, peaks: dict[int, tuple[float, float]], fell_at: int | None = None) -> list[tuple]:
    out = []
    for d, (px, py) in peaks.items():
        out += [(d, WC["x"], _summary(engine, px, 0.01)), (d, WC["y"], _summary(engine, 0.01, py)),
                (d, [], _summary(engine, 0.02, 0.03, fell=(d == fell_at)))]
    return out


def test_table_criteria_and_largest(rm, tmp_path):
    _write_store(tmp_path / "s", "sensing.delay_ms", "int64",
                 _delay_cases("pybullet", {0: (0.854, 0.867), 5: (0.855, 0.99), 10: (0.862, 1.02), 20: (0.8, 0.9)},
                              fell_at=20))
    lines, curve = rm.table("delay", read_results(tmp_path / "s").to_pylist())
    assert [v for v, *_ in curve] == [0, 5, 10, 20]
    v0 = curve[0]
    assert v0[1] == pytest.approx([0.854, 0.867], abs=1e-12)
    # (a) fails at 10 ms (1.02 sigma_y); 20 ms passes (a) again but the margin stops at the first failure
    assert [c[2] for c in curve] == [True, True, False, True]
    assert [c[3] for c in curve] == [True, True, True, False]
    assert rm.largest(curve, 0, True) == 5 and rm.largest(curve, 1, True) == 10
    assert "| 20 | 0.800 | yes | 0.900 | yes | yes | fell at 1.25 s | no |" in lines


def test_zmp_left_support_fails_a(rm):
    rows = [dict(status="ok", **{"grid.sensing.delay_ms": 3, "grid.pushes": WC[ax]},
                 **{k: v for k, v in _flat(_summary("pybullet", 0.5, 0.5, left=(ax == "x"))).items()})
            for ax in "xy"]
    _, curve = rm.table("delay", rows)
    assert curve[0][2] is False  # peak 0.5 sigma but the ZMP left the support


def _flat(summary: dict) -> dict:
    from wholebody.campaign.store import flatten_summary

    return flatten_summary(summary)


def test_largest_signed(rm):
    curve = [(-0.03, None, False, True), (-0.005, None, False, True), (0.002, None, True, True),
             (0.01, None, True, True), (0.03, None, False, True)]
    assert rm.largest_signed(curve, 0) == (None, 0.01)
    assert rm.largest_signed(curve, 1) == (-0.03, 0.03)
    assert rm.margin_of("com_offset", curve) == ("fails at -0.005 / +0.01", "-0.03 / +0.03")


def test_side_by_side_marks_disagreement_above_ten_percent(rm):
    pb = [(10, [0.862, 1.020], False, True), (20, [1.000, 1.000], False, True)]
    # 10 ms: x +9.9 % (not marked), y -14.3 %; 20 ms: x -10.1 % (marked), y +9.5 % (not marked)
    mj = [(10, [0.862 * 1.099, 0.874], True, True), (20, [0.899, 1.095], False, True)]
    lines = rm.side_by_side("delay", {"pybullet": pb, "mujoco": mj})
    row10, row20 = lines[2], lines[3]
    assert row10.startswith("| 10 | 0.862 | 0.947 | 1.020 | **0.874** | no / yes | yes / yes | y: -14 % |")
    assert "**0.899**" in row20 and "**1.095**" not in row20 and "| 1.095 |" in row20 and row20.endswith("| x: -10 % |")


def test_seed_spread_and_engine_side_by_side(rm):
    pb = [((1.0, s), [0.85 + 0.01 * s, 0.86 - 0.01 * s], True, True) for s in range(3)]
    mj = [((1.0, s), [0.95 + 0.01 * s, 0.87], s != 2, True) for s in range(3)]
    red = rm.seed_curve(pb)
    assert red[0][1] == [0, 1, 2]
    assert red[0][2][0] == pytest.approx((0.85, 0.87)) and red[0][2][1] == pytest.approx((0.84, 0.86))
    assert red[0][5] == pytest.approx([0.86, 0.85])
    line = rm.seed_side_by_side({"pybullet": pb, "mujoco": mj})[2]
    # x means 0.86 vs 0.96: +11.6 % marked; y 0.85 vs 0.87: +2.4 % not; (a) fails on MuJoCo's seed 2
    assert "| **0.950-0.970** |" in line and "| 0.870-0.870 |" in line
    assert "| yes / no | yes / yes | x: +12 % |" in line
    assert rm.margin_of("noise_seeds", mj) == ("None", "1.0")


def test_targets_table(rm):
    rect = {ax: [{"start_s": 0.3, "duration_s": 0.1, "force_n": [100 * (ax == "x"), 100 * (ax == "y"), 0],
                  "profile": "rectangle"}] for ax in "xy"}
    rows = []
    for engine, rms in (("pybullet", (0.0039, 0.0041, 0.0040)), ("mujoco", (0.0029, 0.0031, 0.0030))):
        for s in range(3):
            rows.append(dict(status="ok", **{"grid.pushes": rect["x"]},
                             **_flat(_summary(engine, 0.58, 0.01, seed=s, rms_m=rms[s]))))
    lines = rm.target_table({"rectangle": rows})
    pb_line, mj_line = lines[2], lines[3]
    assert "| pybullet | 0, 1, 2 | 3.90, 4.10, 4.00 | 3.90-4.10 | 0.580-0.580; 0.010-0.010 |" in pb_line and pb_line.endswith("| no | no | - |")
    # MuJoCo: seed 1 is over 3 mm (not met on every seed); mean 3.0 vs 4.0 mm: -25 % marked
    assert "| mujoco | 0, 1, 2 | 2.90, 3.10, 3.00 |" in mj_line and mj_line.endswith("| no | no | **-25.0 %**; peak x +0.0 % |")


def test_main_on_stores_both_engines(rm, tmp_path, monkeypatch):
    _write_store(tmp_path / "realism_delay", "sensing.delay_ms", "int64",
                 _delay_cases("pybullet", {0: (0.854, 0.867), 10: (0.862, 1.020)}))
    _write_store(tmp_path / "realism_delay_mujoco", "sensing.delay_ms", "int64",
                 _delay_cases("mujoco", {0: (0.862, 0.874), 10: (0.863, 0.874)}))
    monkeypatch.setattr(sys, "argv", ["realism_margins.py", str(tmp_path), "--png", str(tmp_path / "png")])
    buf = io.StringIO()
    with redirect_stdout(buf):
        rm.main()
    out = buf.getvalue()
    assert "### delay: PyBullet and MuJoCo" in out
    assert "| 10 | 0.862 | 0.863 | 1.020 | **0.874** | no / yes | yes / yes | y: -14 % |" in out
    assert "| delay | pybullet | 0 | 10 |" in out and "| delay | mujoco | 10 | 10 |" in out
    assert (tmp_path / "png" / "margin_delay_engines.png").stat().st_size > 1000
    assert (tmp_path / "png" / "margin_delay_mujoco.png").exists()


def test_wrong_engine_in_store_is_an_error(rm, tmp_path, monkeypatch):
    _write_store(tmp_path / "realism_delay_mujoco", "sensing.delay_ms", "int64",
                 _delay_cases("pybullet", {0: (0.854, 0.867)}))
    monkeypatch.setattr(sys, "argv", ["realism_margins.py", str(tmp_path)])
    with pytest.raises(SystemExit, match="expected engine mujoco"):
        rm.main()


CAMPAIGNS = Path(__file__).resolve().parents[1] / "scripts" / "campaigns"


@pytest.mark.parametrize("knob", ["noise_seeds", "com_offset", "payload", "model_scale", "nominal_delay_seeds"])
def test_mujoco_campaigns_are_the_pybullet_cases_on_mujoco(knob):
    from wholebody.campaign.case import expand
    from wholebody.campaign.spec import load_campaign

    pb = expand(load_campaign(CAMPAIGNS / f"realism_{knob}.yaml"))
    mj = expand(load_campaign(CAMPAIGNS / f"realism_{knob}_mujoco.yaml"))
    assert all("engine" not in c.scenario for c in pb)  # the PyBullet stores' case ids are unchanged
    assert [dict(c.scenario, engine="mujoco") for c in pb] == [c.scenario for c in mj]


def test_target_seed_campaigns_hold_the_target_scenarios():
    from wholebody.campaign.case import case_id, expand
    from wholebody.campaign.spec import load_campaign
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario
    from wholebody.yaml_numbers import load_yaml

    scenarios = Path(__file__).resolve().parents[1] / "scripts" / "scenarios" / "realism"
    for target, names in (("worst_case", ["nominal_3ms_worst_case_x", "nominal_3ms_worst_case_y"]),
                          ("rectangle", ["nominal_3ms_rectangle_x", "nominal_3ms_rectangle_y"]),
                          ("stand", ["nominal_10ms_stand"])):
        cases = expand(load_campaign(CAMPAIGNS / f"realism_targets_{target}_seeds.yaml"))
        assert len(cases) == 6 * len(names)
        assert {(c.scenario.get("engine", "pybullet"), c.scenario["seed"]) for c in cases} == {
            (e, s) for e in ("pybullet", "mujoco") for s in (0, 1, 2)}
        ids = {c.case_id for c in cases}
        for name in names:  # seed 0 on PyBullet is the scenario file itself
            data = load_yaml((scenarios / f"{name}.yaml").read_text())
            assert case_id(scenario_to_dict(validate_scenario(data))) in ids


def test_peak_split_on_a_synthetic_series(load_script):
    mod = load_script("realism_peak_split")
    n = 2000
    t = np.arange(n) * 0.001
    mu = np.zeros(n)
    u = np.where((t >= 0.5) & (t < 1.0), 0.04 * np.sin(np.pi * (t - 0.5) / 0.5) ** 2, 0.0)  # a smooth 0.5 s bump
    z = u + 0.002 * np.sin(2 * np.pi * 100 * t) * (t > 1.1)  # a 100 Hz, 2 mm ringing after the push
    z[1050] = 0.05  # the peak: 50 mm measured, command 0 there
    force = np.zeros((n, 3))
    force[(t >= 0.5) & (t < 1.0), 1] = 80.0
    ts = {"time_s": t, "zmp_contacts_m": np.stack([0 * t, z], 1), "zmp_ref_m": np.stack([0 * t, mu], 1),
          "zmp_cmd_m": np.stack([0 * t, u], 1), "push_force_n": force}
    s = mod.peak_split(ts, "y", 0.055)
    assert s["t_peak_s"] == pytest.approx(1.05) and s["peak_over_sigma"] == pytest.approx(0.05 / 0.055)
    assert s["u_minus_mu_m"] == 0.0 and s["meas_minus_u_m"] == pytest.approx(0.05)
    assert s["peak_abs_u_minus_mu_m"] == pytest.approx(0.04)
    assert s["hf_rms_after_m"] == pytest.approx(0.002 / np.sqrt(2), rel=0.05)  # sine RMS, the 20 Hz high-pass passes it
    assert s["hf_rms_push_m"] < 2e-4  # the bump is below 20 Hz
    assert s["onset_max_abs_meas_minus_u_m"] == 0.0  # z = u in the first 0.1 s of the push
    assert s["end_max_abs_meas_minus_u_m"] == pytest.approx(0.05)  # the peak sample, 50 ms after the end


def test_noise_seed_curve_plots_with_equal_seeds(rm, tmp_path):
    # scale 0 draws nothing: three equal peaks, whose float mean may sit an ulp above their max
    curve = {e: [((0.0, s), [0.1 + 0.2, 0.3], True, True) for s in range(3)] +
             [((1.0, s), [0.85 + 0.01 * s, 0.86], True, True) for s in range(3)] for e in ("pybullet", "mujoco")}
    out = rm._plot_engines("noise_seeds", curve, tmp_path)
    assert out.name == "margin_noise_seeds_engines.png" and out.stat().st_size > 1000


def test_seed_campaigns_hold_their_seed_zero_knob_cases():
    from wholebody.campaign.case import expand
    from wholebody.campaign.spec import load_campaign

    for seeded, knob in (("nominal_delay_seeds", "nominal_delay"), ("noise_seeds", "noise")):
        ids = {c.case_id for c in expand(load_campaign(CAMPAIGNS / f"realism_{seeded}.yaml"))}
        base = {c.case_id: c for c in expand(load_campaign(CAMPAIGNS / f"realism_{knob}.yaml"))}
        kept = {cid for cid, c in base.items() if c.scenario.get("sensing", {}).get("delay_ms", 0) != 20}
        assert kept and kept <= ids  # seed 0 of the seeded campaign is the knob's own case (same id)
