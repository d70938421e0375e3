"""LIPM reproduction of Section IV: worst case (16), random forces, Tables II/III analog, outputs."""

import csv
import json

import numpy as np
import pytest

from wholebody.cli import main
from wholebody.lipm import discretize, simulate_error, zmp_error_response
from wholebody.reproduce import random_force, reproduce, summary_dict, table_disturbances
from wholebody.synthesis import synthesize_robust


@pytest.fixture(scope="module")
def rep(params):
    return reproduce(params, n_seeds=40, seed=3)


def test_worst_case_in_walk(rep):
    for axis in "xy":
        sigma = rep.robust[axis].sigma_m
        at_gamma, _ = rep.worst_case[axis]["runs"][1.0]
        at_2gamma, _ = rep.worst_case[axis]["runs"][2.0]
        assert at_gamma.zmp_error_inf_m == pytest.approx(sigma, rel=5e-3)
        assert at_gamma.inside_support
        assert at_2gamma.zmp_error_inf_m == pytest.approx(2 * sigma, rel=5e-3)
        assert not at_2gamma.inside_support


def test_random_forces_never_exceed_sigma_at_gamma(params):
    lipm = discretize(params)
    rng = np.random.default_rng(123)
    for axis in "xy":
        r = synthesize_robust(params, axis)
        peaks1, peaks2 = [], []
        for _ in range(150):
            w = random_force(rng, 5000, lipm.dt_s, r.gamma_certified)
            assert np.linalg.norm(w) == pytest.approx(r.gamma_certified, rel=1e-12)
            peaks1.append(np.max(np.abs(zmp_error_response(lipm, r.K, w))))
            w2 = random_force(rng, 5000, lipm.dt_s, 2 * r.gamma_certified)
            peaks2.append(np.max(np.abs(zmp_error_response(lipm, r.K, w2))))
        assert max(peaks1) <= r.sigma_m                      # Proposition 1: guaranteed
        assert np.mean(np.array(peaks2) > r.sigma_m) > 0.2   # Fig. 3 (ii): some exceed at 2 gamma


def test_fast_response_matches_loop(params):
    lipm = discretize(params)
    w = random_force(np.random.default_rng(0), 3000, lipm.dt_s, 500.0)
    for K in ([1.99622, 0.53210], [72.09, 71.09]):
        _, z = simulate_error(lipm, K, w)
        np.testing.assert_allclose(zmp_error_response(lipm, K, w), z, rtol=0, atol=1e-9 * np.max(np.abs(z)))


def test_tables_robust_stays_hinf_leaves_under_impacts(rep):
    for axis in "xy":
        gamma = rep.robust[axis].gamma_certified
        for dist in ("push", "impacts"):
            w = rep.table_w[(axis, dist)]
            assert np.linalg.norm(w) == pytest.approx(0.9 * gamma, rel=1e-12)
            rows = {r.label: r for r in rep.tables[(axis, dist)]}
            robust = rows["K (this, optimum)"]
            assert robust.inside_support and robust.zmp_error_inf_m < rep.robust[axis].sigma_m
            # Independent recomputation of ||z||_inf from (7) and (14) (zero initial error).
            _, z = simulate_error(rep.lipm, robust.K, w)
            assert robust.zmp_error_inf_m == pytest.approx(np.max(np.abs(z)), rel=1e-9)
        imp = {r.label: r for r in rep.tables[(axis, "impacts")]}
        for o in (1, 2, 3, 4):
            assert not imp[f"K_inf,{o} (this)"].inside_support
            # H-inf gains track the CoM far better (Tables II/III), yet the ZMP leaves the support.
            assert imp[f"K_inf,{o} (this)"].com_error_inf_m < 0.1 * imp["K (this, optimum)"].com_error_inf_m


def test_table_disturbances_documented_and_deterministic(rep):
    t = rep.ref.time_s
    a = table_disturbances(t, 100.0, seed=0)
    b = table_disturbances(t, 100.0, seed=0)
    np.testing.assert_array_equal(a["impacts"], b["impacts"])
    assert np.all(a["push"][(t < 4.45) | (t >= 5.45)] == 0)
    assert np.all(a["impacts"][(t < 4.0) | (t >= 5.5)] == 0)


def test_reproduce_cli_writes_figures_and_tables(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["reproduce", "--out", str(out), "--seeds", "10"]) == 0
    assert "worst case peak/sigma 1.000000 at gamma" in capsys.readouterr().out
    for name in ("fig2_reference", "fig3_worst_case_x", "fig3_worst_case_y", "fig3_random",
                 "fig4_disturbance", "fig5_com_push", "fig5_com_impacts", "fig6_zmp_push", "fig6_zmp_impacts"):
        data = (out / f"{name}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    with (out / "table2_x.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 * 10 and {r["disturbance"] for r in rows} == {"push", "impacts"}
    assert "| K (this, optimum) |" in (out / "table3_y.md").read_text()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["axes"]["x"]["random_fraction_exceeding_sigma"]["1gamma"] == 0.0
    assert main(["reproduce", "--out", str(out), "--seeds", "0"]) == 2


def test_deterministic(params, rep):
    again = reproduce(params, n_seeds=40, seed=3)

    def numbers(rp):  # everything but wall-clock times
        d = summary_dict(rp)
        for a in d["axes"].values():
            a.pop("solve_time_s")
        return json.dumps(d, sort_keys=True)

    assert numbers(again) == numbers(rep)
