"""Campaigns: grid expansion, stable case ids, the Parquet store, resume after a real
interruption, error rows, the local pool and the Dask LocalCluster paths, summaries.

Fast cases use ``robot: paper`` (LIPM-only runs, milliseconds); one short Talos case covers the
full-body path.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from wholebody.campaign.case import build_scenario, case_id, expand, push_direction_deg
from wholebody.campaign.executor import run_case, run_cases, store_for
from wholebody.campaign.spec import load_campaign, parse_campaign
from wholebody.campaign.store import ResultStore, flatten_summary
from wholebody.campaign.summaries import admissible, write_summaries
from wholebody.exceptions import ScenarioError

WHOLEBODY = [sys.executable, "-m", "wholebody"]
DT_S = 0.001
RESUME_DURATION_S = 3.0  # paper cases long enough that the sweep is still running when killed


@pytest.fixture(scope="module", autouse=True)
def warm_gains():
    """Synthesize the paper gains once in the test process: forked pool workers inherit them."""
    from wholebody.scenario.lipm_runner import preload

    preload(("robust", "hinf1", "hinf2"))


def paper_base(duration_s: float = 2.0) -> dict:
    return {"robot": "paper", "controller": "robust", "duration_s": duration_s, "gait": {"type": "stand"},
            "pushes": [{"start_s": 0.5, "duration_s": 0.1, "profile": "rectangle", "force_n": [0.0, 0.0, 0.0]}]}


def direction_campaign(magnitudes=(20.0, 60.0), directions=(0.0, 90.0), controllers=("robust", "hinf1"),
                       duration_s: float = 2.0) -> dict:
    return {"name": "t", "base": paper_base(duration_s),
            "grid": {"controller": list(controllers), "pushes.0.direction_deg": list(directions),
                     "pushes.0.magnitude_n": list(magnitudes)}}


# ------------------------------------------------------------------------------- expansion
def test_grid_expansion_is_the_cartesian_product_in_file_order():
    spec = parse_campaign(direction_campaign(magnitudes=(10.0, 20.0, 30.0), directions=(0.0, 90.0, 225.0)))
    cases = expand(spec)
    assert len(cases) == 2 * 3 * 3 == spec.n_cases
    # last entry varies fastest
    assert [c.grid_dict["pushes.0.magnitude_n"] for c in cases[:4]] == [10.0, 20.0, 30.0, 10.0]
    assert {c.grid_dict["controller"] for c in cases} == {"robust", "hinf1"}
    for case in cases:
        g = case.grid_dict
        assert case.scenario["controller"] == g["controller"]
        fx, fy, fz = case.scenario["pushes"][0]["force_n"]
        rad = math.radians(g["pushes.0.direction_deg"])
        assert fx == pytest.approx(g["pushes.0.magnitude_n"] * math.cos(rad), abs=1e-8)
        assert fy == pytest.approx(g["pushes.0.magnitude_n"] * math.sin(rad), abs=1e-8)
        assert fz == 0.0
        assert push_direction_deg(case.scenario["pushes"][0]) == pytest.approx(g["pushes.0.direction_deg"], abs=1e-6)
    # every scenario is a valid scenario of the schema (round trip)
    assert cases[0].model().controller == "robust"
    assert len({c.case_id for c in cases}) == len(cases)


def test_sampled_entries_are_seeded_and_independent_of_the_grid():
    data = {"base": paper_base(), "grid": {"controller": ["robust", "hinf1"],
                                           "pushes.0.start_s": {"low": 0.4, "high": 0.8},
                                           "seed": {"low": 0, "high": 9, "integer": True}},
            "samples": 5, "seed": 7}
    cases = expand(parse_campaign(data))
    assert len(cases) == 10
    starts = [c.scenario["pushes"][0]["start_s"] for c in cases]
    assert all(0.4 <= s < 0.8 for s in starts)
    assert all(isinstance(c.scenario["seed"], int) and 0 <= c.scenario["seed"] <= 9 for c in cases)
    # draw i is the same for both controllers, and the same when re-expanded
    assert starts[:5] == starts[5:]
    assert [c.case_id for c in expand(parse_campaign(data))] == [c.case_id for c in cases]
    data2 = dict(data, seed=8)
    assert [c.scenario["pushes"][0]["start_s"] for c in expand(parse_campaign(data2))][:5] != starts[:5]


def test_energy_gamma_grid_and_axis_directions():
    base = {"robot": "paper", "controller": "robust", "duration_s": 2.0,
            "pushes": [{"start_s": 0.5, "axis": "x", "energy_gamma": 0.5, "profile": "worst_case"}]}
    cases = expand(parse_campaign({"base": base, "grid": {"pushes.0.energy_gamma": [0.5, 0.9],
                                                          "pushes.0.axis": ["x", "y"]}}))
    assert [(c.scenario["pushes"][0]["energy_gamma"], c.scenario["pushes"][0]["axis"]) for c in cases] == \
        [(0.5, "x"), (0.5, "y"), (0.9, "x"), (0.9, "y")]
    assert [push_direction_deg(c.scenario["pushes"][0]) for c in cases] == [0.0, 90.0, 0.0, 90.0]


@pytest.mark.parametrize("data, field", [
    ({"grid": {"controller": ["robust"]}}, "base"),
    ({"base": {**paper_base(), "controller": "nope"}}, "base.controller"),
    ({"base": paper_base(), "grid": {"pushes.3.energy_gamma": [1.0]}}, "grid.pushes.3.energy_gamma"),
    ({"base": paper_base(), "grid": {"gait.n_steps.x": [1]}}, "grid.gait.n_steps.x"),
    ({"base": paper_base(), "grid": {"controller": []}}, "grid.controller"),
    ({"base": paper_base(), "grid": {"controller": ["robust", "robust"]}}, "grid.controller"),
    ({"base": paper_base(), "grid": {"controller": ["robust", "warp_drive"]}}, "grid.controller"),
    ({"base": paper_base(), "grid": {"duration_s": [1.0, -1.0]}}, "grid.duration_s"),
    ({"base": paper_base(), "grid": {"duration_s": {"low": 2, "high": 1}}, "samples": 2}, "grid.duration_s"),
    ({"base": paper_base(), "grid": {"duration_s": {"low": 1, "high": 2}}}, "grid.duration_s"),
    ({"base": paper_base(), "grid": {"controller": ["rigid"]}, "samples": 3}, "samples"),
    ({"base": paper_base(), "grid": {"duration_s": [1.0]}, "seed": -1}, "seed"),
    ({"base": paper_base(), "grid": {"controller.direction_deg": [1.0]}}, "grid.controller.direction_deg"),
    ({"base": paper_base(), "gird": {}}, "gird"),
])
def test_bad_campaigns_name_the_field(data, field):
    with pytest.raises(ScenarioError) as info:
        expand(parse_campaign(data))
    assert info.value.field == field, str(info.value)
    assert "\n" not in str(info.value)


def test_bad_campaign_file_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"base": paper_base(), "grid": {"pushes.2.start_s": [1.0]}}))
    proc = subprocess.run(WHOLEBODY + ["sweep", str(path), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert lines[-1].startswith("error: grid.pushes.2.start_s: base has no pushes[2]"), proc.stderr
    assert "Traceback" not in proc.stderr


# ------------------------------------------------------------------------------- case ids
ID_SCRIPT = """
import json, sys
from wholebody.campaign.case import expand
from wholebody.campaign.spec import parse_campaign
print(json.dumps([c.case_id for c in expand(parse_campaign(json.loads(sys.argv[1])))]))
"""


def test_case_ids_are_stable_across_processes_and_spellings():
    data = direction_campaign()
    ids_here = [c.case_id for c in expand(parse_campaign(data))]
    env = dict(os.environ, PYTHONHASHSEED="12345")
    out = subprocess.run([sys.executable, "-c", ID_SCRIPT, json.dumps(data)], capture_output=True,
                         text=True, check=True, env=env, timeout=60)
    assert json.loads(out.stdout) == ids_here
    # the id is the content: same scenario spelled differently (int vs float, default written out,
    # different grid order) -> same id; a different value -> different id
    a = build_scenario(paper_base(), (("controller", "hinf2"), ("pushes.0.magnitude_n", 40)))
    b_base = {**paper_base(), "seed": 0}
    b = build_scenario(b_base, (("pushes.0.magnitude_n", 40.0), ("controller", "hinf2")))
    c = build_scenario(paper_base(), (("controller", "hinf2"), ("pushes.0.magnitude_n", 40.5)))
    assert case_id(a) == case_id(b) != case_id(c)
    assert len(case_id(a)) == 16 and int(case_id(a), 16) >= 0


# ------------------------------------------------------------------------------- store
def test_store_schema_error_rows_and_dedupe(tmp_path):
    spec = parse_campaign(direction_campaign())
    cases = expand(spec)
    store = store_for(spec, tmp_path)
    summary = {"robot": "paper", "fell": False, "fall_time_s": None, "zmp": {"x": {"peak_error_m": 0.01}},
               "pushes": [{"energy_l2": 200.0}], "status": "clash"}
    rows = [store.make_row(case_id=cases[0].case_id, case_index=0, grid_values=cases[0].grid_values, status="ok",
                           error=None, wall_time_s=0.5, worker="h:1", scenario=cases[0].scenario, summary=summary),
            store.make_row(case_id=cases[1].case_id, case_index=1, grid_values=cases[1].grid_values,
                           status="error", error="RuntimeError: boom", wall_time_s=0.1, worker="h:1",
                           scenario=cases[1].scenario, summary=None)]
    store.append(rows[:1])
    store.append(rows[1:])
    (store.path / ".part-x.parquet.tmp").write_bytes(b"half-written")  # an interrupted write is ignored
    table = store.read()
    assert table.num_rows == 2
    by_id = {r["case_id"]: r for r in table.to_pylist()}
    ok, err = by_id[cases[0].case_id], by_id[cases[1].case_id]
    assert ok["status"] == "ok" and ok["error"] is None and ok["fell"] is False
    assert ok["zmp.x.peak_error_m"] == 0.01 and ok["pushes.0.energy_l2"] == 200.0 and ok["fall_time_s"] is None
    assert ok["summary.status"] == "clash"  # summary keys never overwrite the fixed columns
    assert err["status"] == "error" and err["error"] == "RuntimeError: boom" and err["fell"] is None
    assert ok["grid.controller"] == "robust" and ok["grid.pushes.0.magnitude_n"] == 20.0
    schema = table.schema
    assert str(schema.field("grid.pushes.0.magnitude_n").type) == "double"
    assert str(schema.field("case_id").type) == "string"
    assert str(schema.field("finished_at_utc").type) == "timestamp[us, tz=UTC]"
    assert json.loads(ok["scenario_json"]) == cases[0].scenario
    # a rewritten row (retry) replaces the old one; compact leaves one file with the same rows
    store.append([dict(rows[1], status="ok", error=None)])
    assert store.read().num_rows == 2
    store.compact()
    assert len(store.parts()) == 1
    final = {r["case_id"]: r["status"] for r in pq.read_table(store.parts()[0]).to_pylist()}
    assert final == {cases[0].case_id: "ok", cases[1].case_id: "ok"}


def test_flatten_summary():
    assert flatten_summary({"a": {"b": 1, "c": [2.0, {"d": None}]}, "e": True}) == \
        {"a.b": 1, "a.c.0": 2.0, "a.c.1.d": None, "e": True}


# ------------------------------------------------------------------------------- execution
def failing_runner(scenario):
    """The real runner, except that every hinf1 case raises (module level: picklable)."""
    if scenario.controller == "hinf1":
        raise RuntimeError("synthetic failure for hinf1")
    from wholebody.campaign.executor import default_runner
    return default_runner(scenario)


def worker_killing_runner(scenario):
    """The real runner, except that the 60 N push at 90 deg SIGKILLs its worker process: once
    (a marker file remembers it) or, with WB_TEST_KILL_ALWAYS, every time."""
    force = scenario.pushes[0].force_n
    if abs(force[1] - 60.0) < 1e-9 and abs(force[0]) < 1e-9:
        marker = Path(os.environ["WB_TEST_KILL_DIR"]) / f"killed-{os.getpid()}"
        if os.environ.get("WB_TEST_KILL_ALWAYS") or not any(marker.parent.glob("killed-*")):
            marker.touch()
            os.kill(os.getpid(), signal.SIGKILL)
    from wholebody.campaign.executor import default_runner
    return default_runner(scenario)


@pytest.fixture(scope="module")
def pool_results(tmp_path_factory):
    """The direction campaign run on a 2-worker local pool, with the CLI (progress bar, summaries)."""
    out = tmp_path_factory.mktemp("pool")
    path = out / "campaign.yaml"
    path.write_text(yaml.safe_dump(direction_campaign(magnitudes=(20.0, 60.0, 400.0), directions=(0.0, 90.0, 180.0))))
    proc = subprocess.run(WHOLEBODY + ["sweep", str(path), "--out", str(out), "--workers", "2", "--json"],
                          capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr
    return out, json.loads(proc.stdout), proc.stderr


def test_sweep_writes_one_row_per_case_with_the_run_summary(pool_results):
    out, report, stderr = pool_results
    assert report == {**report, "total": 18, "ok": 18, "errors": 0, "not_run": 0, "skipped": 0}
    assert "18/18" in stderr  # the progress bar reached done/total
    assert re.search(r"\d+/18 \[\d\d:\d\d<\d\d:\d\d", stderr)  # elapsed<ETA
    table = ResultStore(out).read()
    assert table.num_rows == 18
    rows = table.to_pylist()
    for row in rows:
        assert row["status"] == "ok" and row["wall_time_s"] > 0
        assert row["controller"] == row["grid.controller"] and row["robot"] == "paper"
        # paper-sense energy of a 0.1 s rectangle sampled at 1 ms: ||f||_2 = F sqrt(100)
        assert row["pushes.0.energy_l2"] == pytest.approx(10.0 * row["grid.pushes.0.magnitude_n"], rel=1e-6)
        assert isinstance(row["fell"], bool) and isinstance(row["zmp_left_support"], bool)
        assert row["zmp.x.sigma_m"] > 0 and row["zmp.y.sigma_m"] > 0
    # a rerun skips every stored case
    proc = subprocess.run(WHOLEBODY + ["sweep", str(out / "campaign.yaml"), "--out", str(out), "--json",
                                       "--no-summary"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["skipped"] == 18 and json.loads(proc.stdout)["ok"] == 0
    assert ResultStore(out).read().num_rows == 18


def test_summaries_match_an_independent_count(pool_results):
    out, _, _ = pool_results
    rows = ResultStore(out).read().to_pylist()
    for ctrl in ("robust", "hinf1"):
        assert (out / f"survival_{ctrl}.png").stat().st_size > 10_000
    md = (out / "summary.md").read_text()
    for ctrl in ("robust", "hinf1"):
        for direction in (0.0, 90.0, 180.0):
            pts = sorted((r["grid.pushes.0.magnitude_n"], not r["zmp_left_support"]) for r in rows
                         if r["grid.controller"] == ctrl and r["grid.pushes.0.direction_deg"] == direction)
            largest = 0.0
            for mag, inside in pts:
                if not inside:
                    break
                largest = mag
            assert admissible([(10.0 * m, ok) for m, ok in pts]).energy == pytest.approx(10.0 * largest)
            assert f"| {ctrl} | {direction:g} | " in md


def test_admissible_known_answers():
    assert admissible([(3.0, True), (1.0, True), (2.0, False), (4.0, True)]).energy == 1.0
    a = admissible([(1.0, True), (2.0, True)])
    assert a.energy == 2.0 and a.first_failure is None and a.text() == ">= 2"
    b = admissible([(1.0, False), (2.0, True)])
    assert b.energy == 0.0 and b.first_failure == 1.0 and b.text() == "< 1"


def test_error_rows_do_not_stop_the_campaign(tmp_path):
    spec = parse_campaign(direction_campaign(magnitudes=(20.0,), directions=(0.0, 90.0)))
    cases = expand(spec)
    report = run_cases(cases, store_for(spec, tmp_path), workers=2, runner=failing_runner)
    assert (report.ok, report.errors, report.not_run) == (2, 2, 0)
    rows = ResultStore(tmp_path).read().to_pylist()
    errors = [r for r in rows if r["status"] == "error"]
    assert {r["grid.controller"] for r in errors} == {"hinf1"}
    assert all(r["error"].startswith("RuntimeError: synthetic failure for hinf1") for r in errors)
    assert all(r["fell"] is None for r in errors)
    assert all(r["status"] == "ok" and r["fell"] is not None for r in rows if r["grid.controller"] == "robust")
    # errors are stored, so a rerun skips them ... unless asked to retry them
    assert run_cases(cases, store_for(spec, tmp_path), workers=1).skipped == 4
    again = run_cases(cases, store_for(spec, tmp_path), workers=1, retry_errors=True)
    assert (again.ok, again.skipped) == (2, 2)
    assert all(r["status"] == "ok" for r in ResultStore(tmp_path).read().to_pylist())


def test_a_killed_worker_loses_no_case(tmp_path, monkeypatch):
    spec = parse_campaign(direction_campaign(magnitudes=(20.0, 60.0), directions=(0.0, 90.0), controllers=("robust",)))
    cases = expand(spec)
    kill_dir = tmp_path / "kills"
    kill_dir.mkdir()
    monkeypatch.setenv("WB_TEST_KILL_DIR", str(kill_dir))
    report = run_cases(cases, store_for(spec, tmp_path / "once"), workers=2, runner=worker_killing_runner)
    assert len(list(kill_dir.glob("killed-*"))) == 1  # a worker really died
    assert (report.ok, report.errors, report.not_run) == (4, 0, 0)
    assert ResultStore(tmp_path / "once").read().num_rows == 4
    # a case that kills its worker every time ends up as an error row; the others are fine
    monkeypatch.setenv("WB_TEST_KILL_ALWAYS", "1")
    report = run_cases(cases, store_for(spec, tmp_path / "always"), workers=2, runner=worker_killing_runner)
    assert (report.ok, report.errors, report.not_run) == (3, 1, 0)
    (err,) = [r for r in ResultStore(tmp_path / "always").read().to_pylist() if r["status"] == "error"]
    assert err["error"].startswith("WorkerDied") and err["grid.pushes.0.magnitude_n"] == 60.0


def _parts(out: Path) -> list[Path]:
    return sorted((out / "results.parquet").glob("part-*.parquet")) if (out / "results.parquet").is_dir() else []


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_resume_after_a_real_interruption(tmp_path, sig):
    """Kill the sweep (SIGKILL: driver and workers die at once; SIGINT: Ctrl-C) mid-way, then
    resume: every stored case is kept as it was, the rest run, nothing is duplicated."""
    n_mag = 40
    data = direction_campaign(magnitudes=[float(5 + 5 * k) for k in range(n_mag)], directions=(0.0,),
                              controllers=("robust",), duration_s=RESUME_DURATION_S)
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    proc = subprocess.Popen(WHOLEBODY + ["sweep", str(path), "--out", str(out), "--workers", "1", "--no-summary"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while len(_parts(out)) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(proc.pid, sig)
    _, stderr = proc.communicate(timeout=60)
    if sig == signal.SIGINT:
        assert proc.returncode == 130, stderr
        assert "interrupted:" in stderr and "Traceback" not in stderr
    else:
        assert proc.returncode == -signal.SIGKILL
    before = {r["case_id"]: r["finished_at_utc"] for r in ResultStore(out).read().to_pylist()}
    assert 3 <= len(before) < n_mag, "the sweep was not interrupted mid-way"
    proc = subprocess.run(WHOLEBODY + ["sweep", str(path), "--out", str(out), "--workers", "2", "--json",
                                       "--no-summary"], capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert report["skipped"] == len(before) and report["ok"] == n_mag - len(before)
    after = ResultStore(out).read().to_pylist()
    assert len(after) == n_mag == len({r["case_id"] for r in after})
    assert {r["case_id"] for r in after} == {c.case_id for c in expand(parse_campaign(data))}
    kept = {r["case_id"]: r["finished_at_utc"] for r in after if r["case_id"] in before}
    assert kept == before  # stored cases were not rerun


def test_local_cluster_gives_the_same_rows_as_the_pool(pool_results, tmp_path):
    """`wholebody sweep --scheduler ADDRESS` on a Dask LocalCluster: same cases, same numbers."""
    distributed = pytest.importorskip("distributed")
    out, _, _ = pool_results
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster:
        proc = subprocess.run(WHOLEBODY + ["sweep", str(out / "campaign.yaml"), "--out", str(tmp_path), "--json",
                                           "--no-summary", "--scheduler", cluster.scheduler_address],
                              capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert (report["ok"], report["errors"], report["not_run"]) == (18, 0, 0)
    dask_rows = {r["case_id"]: r for r in ResultStore(tmp_path).read().to_pylist()}
    pool_rows = {r["case_id"]: r for r in ResultStore(out).read().to_pylist()}
    assert set(dask_rows) == set(pool_rows)
    for cid, row in dask_rows.items():
        for key in ("fell", "zmp_left_support", "zmp.x.peak_error_m", "zmp.y.peak_error_m",
                    "min_support_margin_m", "pushes.0.energy_l2"):
            assert row[key] == pool_rows[cid][key], key  # deterministic: same case, same numbers


def test_run_case_turns_exceptions_into_error_outcomes():
    out = run_case("x", {"robot": "paper", "controller": "robust", "duration_s": -1.0})
    assert out.status == "error" and out.error.startswith("ScenarioError: duration_s")


def test_lipm_runner_matches_simulate_tracking_and_the_certified_bound():
    """The paper runner's scalar loop against wholebody.lipm.simulate_tracking (independent
    recursion), and the worst-case push at 0.9 gamma giving 0.9 sigma (Theorem 1 is tight)."""
    import numpy as np

    from wholebody.lipm import discretize, simulate_tracking
    from wholebody.scenario.lipm_runner import controller_gain, paper_params, run_paper_scenario
    from wholebody.scenario.schema import validate_scenario

    s = validate_scenario({**paper_base(2.0), "controller": "hinf2",
                           "pushes": [{"start_s": 0.5, "duration_s": 0.1, "force_n": [30.0, -20.0, 0.0]}]})
    r = run_paper_scenario(s)
    lipm = discretize(paper_params())
    for j, axis in enumerate("xy"):
        w = r.timeseries["push_force_n"][:, j]
        ref = simulate_tracking(lipm, controller_gain("hinf2", axis), np.zeros((w.size + 1, 2)), np.zeros(w.size), w)
        assert np.max(np.abs(ref.u - r.timeseries["zmp_cmd_m"][:, j])) < 1e-12
        assert r.summary["zmp"][axis]["peak_error_m"] == pytest.approx(np.max(np.abs(ref.z)), abs=1e-12)
    wc = validate_scenario({**paper_base(5.0), "pushes": [{"start_s": 0.5, "axis": "y", "energy_gamma": 0.9,
                                                           "profile": "worst_case"}]})
    z = run_paper_scenario(wc).summary["zmp"]["y"]
    assert z["peak_error_m"] / z["sigma_m"] == pytest.approx(0.9, rel=1e-6)


def model_cache_probe_runner(scenario):
    """The real runner; the summary also reports the worker's load_robot_model cache counters."""
    from wholebody.body import load_robot_model
    from wholebody.campaign.executor import default_runner

    summary = dict(default_runner(scenario).summary)
    info = load_robot_model.cache_info()
    summary.update(model_cache_misses=info.misses, model_cache_hits=info.hits)
    return summary


def test_a_talos_case_runs_through_the_pool(tmp_path):
    base = {"robot": "talos", "controller": "rigid", "duration_s": 0.3, "gait": {"type": "stand"},
            "pushes": [{"start_s": 0.1, "duration_s": 0.1, "profile": "rectangle", "force_n": [0.0, 0.0, 0.0]}]}
    spec = parse_campaign({"base": base, "grid": {"pushes.0.direction_deg": [0.0, 90.0], "pushes.0.magnitude_n": [30.0]}})
    report = run_cases(expand(spec), store_for(spec, tmp_path), workers=1, runner=model_cache_probe_runner)
    rows = ResultStore(tmp_path).read().to_pylist()
    assert (report.ok, report.errors) == (2, 0), [r["error"] for r in rows]
    # the worker loaded the model once (in its initializer) and both cases reused it
    assert [r["model_cache_misses"] for r in rows] == [1, 1]
    assert [r["model_cache_hits"] >= 1 for r in rows] == [True, True]
    for row in rows:
        assert row["robot"] == "talos" and row["fell"] is False and row["zmp_left_support"] is False
        assert row["pushes.0.energy_l2"] == pytest.approx(300.0, rel=1e-6)
        assert row["realtime_factor"] > 0
    assert len({r["worker"] for r in rows}) == 1  # one worker process, model loaded once


@pytest.mark.parametrize("path", sorted((Path(__file__).resolve().parent.parent / "scripts" / "campaigns").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_shipped_campaigns_expand_into_valid_scenarios(path):
    spec = load_campaign(path)
    cases = expand(spec)
    assert len(cases) == spec.n_cases  # no accidental duplicates
    assert len({c.case_id for c in cases}) == len(cases)


def test_energy_campaign_summary_against_theorem_1(tmp_path):
    """Worst-case pushes (16) on the LIPM: 0.5 gamma keeps the ZMP inside, 1.1 gamma does not
    (the peak is E/gamma sigma), so the admissible energy per axis is 0.5 gamma exactly."""
    base = {"robot": "paper", "controller": "robust", "duration_s": 5.0,
            "pushes": [{"start_s": 0.5, "axis": "x", "energy_gamma": 0.5, "profile": "worst_case"}]}
    spec = parse_campaign({"base": base, "grid": {"pushes.0.axis": ["x", "y"], "pushes.0.energy_gamma": [0.5, 1.1]}})
    run_cases(expand(spec), store_for(spec, tmp_path), workers=1)
    rows = ResultStore(tmp_path).read().to_pylist()
    for row in rows:
        axis = row["grid.pushes.0.axis"]
        ratio = row[f"zmp.{axis}.peak_error_m"] / row[f"zmp.{axis}.sigma_m"]
        assert ratio == pytest.approx(row["grid.pushes.0.energy_gamma"], rel=1e-6)
        assert row["zmp_left_support"] is (row["grid.pushes.0.energy_gamma"] > 1.0)
    written = write_summaries(tmp_path)
    assert tmp_path / "admissible_vs_gamma.png" in written
    md = (tmp_path / "summary.md").read_text()
    assert "| robust | x | 0.5 |" in md and "| robust | y | 0.5 |" in md


def test_direction_helper_in_the_base_push():
    base = {**paper_base(), "pushes": [{"start_s": 0.5, "duration_s": 0.1, "direction_deg": 90.0, "magnitude_n": 50.0}]}
    cases = expand(parse_campaign({"base": base, "grid": {"pushes.0.magnitude_n": [10.0, 20.0]}}))
    assert [c.scenario["pushes"][0]["force_n"] for c in cases] == [[0.0, 10.0, 0.0], [0.0, 20.0, 0.0]]
    bad = {**paper_base(), "pushes": [{"start_s": 0.5, "duration_s": 0.1, "direction_deg": "north"}]}
    with pytest.raises(ScenarioError) as info:
        parse_campaign({"base": bad})
    assert info.value.field == "base.pushes.0.direction_deg"


def test_a_case_that_kills_its_dask_worker_is_an_error_row(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    import dask

    spec = parse_campaign(direction_campaign(magnitudes=(20.0, 60.0), directions=(90.0,), controllers=("robust",)))
    cases = expand(spec)
    kill_dir = tmp_path / "kills"
    kill_dir.mkdir()
    monkeypatch.setenv("WB_TEST_KILL_DIR", str(kill_dir))
    monkeypatch.setenv("WB_TEST_KILL_ALWAYS", "1")
    # one retry of a task whose worker died, and one task per worker thread at a time, so that
    # only the killing case is on the worker when it dies (innocent queued cases are rerun)
    with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                          "distributed.scheduler.worker-saturation": 1.0}):
        with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                      dashboard_address=":0") as cluster:
            report = run_cases(cases, store_for(spec, tmp_path / "out"), scheduler=cluster.scheduler_address,
                               runner=worker_killing_runner)
    assert (report.ok, report.errors, report.not_run) == (1, 1, 0)
    assert list(kill_dir.glob("killed-*"))  # a worker process really died
    (err,) = [r for r in ResultStore(tmp_path / "out").read().to_pylist() if r["status"] == "error"]
    assert err["error"].startswith("KilledWorker") and err["grid.pushes.0.magnitude_n"] == 60.0
