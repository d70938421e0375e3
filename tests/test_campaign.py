"""Campaigns: grid expansion, stable case ids, the Parquet store, resume after a real
interruption, error rows, the local pool and the Dask LocalCluster paths, summaries.

Fast cases use ``robot: paper`` (LIPM-only runs, milliseconds); one short Talos case covers the
full-body path.
"""

from __future__ import annotations

import json
import math
import os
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
