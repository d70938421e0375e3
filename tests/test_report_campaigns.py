"""`wholebody report --campaign DIR`: section 7 of the report holds each result store's facts,
its admissible energy per controller and direction (the numbers the campaign summaries compute
from the same store, and an independent count from the grid) and its survival maps; a missing or
non-store DIR is a one-line error naming --campaign, exit 2, nothing written.

Two tiny real campaigns: the paper robot (LIPM runs) and Talos on MuJoCo (see ``stores``)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from wholebody.campaign.store import read_results
from wholebody.campaign.summaries import case_views, survival_table
from wholebody.report import CAMPAIGN_HINT, ReportOptions, write_report

WHOLEBODY = [sys.executable, "-m", "wholebody"]
MAGNITUDES_N = (20.0, 60.0, 400.0)
DIRECTIONS_DEG = (0.0, 90.0)
CONTROLLERS = ("robust", "hinf1")


def _sweep(out: Path, name: str, base: dict, grid: dict) -> Path:
    (out / f"{name}.yaml").write_text(yaml.safe_dump({"name": name, "base": base, "grid": grid}))
    proc = subprocess.run(WHOLEBODY + ["sweep", str(out / f"{name}.yaml"), "--out", str(out / name), "--workers", "1",
                                       "--no-progress", "--no-summary"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return out / name


@pytest.fixture(scope="module")
def stores(tmp_path_factory) -> dict[str, Path]:
    """Two real campaigns: the paper robot (LIPM, 2 controllers x 2 directions x 3 magnitudes) and
    Talos on MuJoCo (robust, 2 directions x 2 magnitudes, 0.6 s runs: too short to see a fall)."""
    out = tmp_path_factory.mktemp("campaigns")
    push = {"duration_s": 0.1, "profile": "rectangle", "force_n": [0.0, 0.0, 0.0]}
    paper = _sweep(out, "tiny paper directions",
                   {"robot": "paper", "controller": "robust", "duration_s": 2.0, "gait": {"type": "stand"},
                    "pushes": [{"start_s": 0.5, **push}]},
                   {"controller": list(CONTROLLERS), "pushes.0.direction_deg": list(DIRECTIONS_DEG),
                    "pushes.0.magnitude_n": list(MAGNITUDES_N)})
    talos = _sweep(out, "tiny_talos_mujoco",
                   {"robot": "talos", "controller": "robust", "engine": "mujoco", "duration_s": 0.6,
                    "gait": {"type": "stand"}, "pushes": [{"start_s": 0.3, **push}]},
                   {"pushes.0.direction_deg": list(DIRECTIONS_DEG), "pushes.0.magnitude_n": [100.0, 600.0]})
    return {"paper": paper, "talos": talos}


@pytest.fixture(scope="module")
def report(stores, tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    options = ReportOptions(scenarios=(), compare_scenario=None, cross_engine=False, n_seeds=2,
                            campaigns=(stores["paper"], stores["talos"]))
    path = write_report(out, options)
    return path, path.read_text()


def _subsection(text: str, name: str) -> str:
    section = text[text.index("## 7. Campaign survival maps"):]
    start = section.index(f"### {name}\n")
    end = section.find("\n### ", start + 1)
    return section[start:] if end < 0 else section[start:end]


def _table_rows(subsection: str) -> dict[tuple[str, float], list[str]]:
    rows = {}
    for line in subsection.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("| ") and cells[0] in CONTROLLERS:
            rows[(cells[0], float(cells[1]))] = cells
    return rows


@pytest.mark.parametrize("which, name, controllers, magnitudes",
                         [("paper", "tiny paper directions", CONTROLLERS, MAGNITUDES_N),
                          ("talos", "tiny_talos_mujoco", ("robust",), (100.0, 600.0))])
def test_table_is_what_the_summaries_compute_from_the_store(stores, report, which, name, controllers, magnitudes):
    _, text = report
    rows = _table_rows(_subsection(text, name))
    assert sorted(rows) == sorted((c, d) for c in controllers for d in DIRECTIONS_DEG)
    stored = read_results(stores[which]).to_pylist()
    views = case_views(stored)
    l2, gamma = survival_table(views, units="l2"), survival_table(views, units="gamma")
    n_bounded = 0
    for (ctrl, direction), cells in rows.items():
        adm, adm_g = l2[ctrl][direction], gamma[ctrl][direction]
        assert cells[2:7] == [adm["inside"].text(), adm["survived"].text(), str(len(magnitudes)),
                              adm_g["inside"].text(), adm_g["survived"].text()]
        # independent of the summaries: a 0.1 s rectangle of F newtons at 1 ms has energy_l2 = 10 F
        for key, col in (("zmp_left_support", 2), ("fell", 3)):
            pts = sorted((r["grid.pushes.0.magnitude_n"], not r[key]) for r in stored
                         if r["controller"] == ctrl and r["grid.pushes.0.direction_deg"] == direction)
            largest, failed = 0.0, False
            for magnitude, passed in pts:
                if not passed:
                    failed = True
                    break
                largest = magnitude
            number = float(re.sub(r"^(>=|<) ", "", cells[col]))
            if not failed:
                assert cells[col].startswith(">= ")
            if largest > 0:
                assert number == pytest.approx(10.0 * largest, rel=5e-3)  # printed to 3 digits
                n_bounded += failed
            else:
                assert cells[col] == f"< {10.0 * pts[0][0]:.3g}"
    assert n_bounded >= 2  # the grids bracket a limit somewhere (not only lower bounds)


def test_sections_state_the_campaigns_and_embed_the_maps(stores, report):
    path, text = report
    paper, talos = _subsection(text, "tiny paper directions"), _subsection(text, "tiny_talos_mujoco")
    assert "engine LIPM" in paper and "push profile rectangle" in paper
    assert "controllers hinf1, robust" in paper and "12 cases (12 ok, 0 error)" in paper
    assert "Robot talos; engine mujoco;" in talos and "4 cases (4 ok, 0 error)" in talos
    for sub, store, pngs in ((paper, stores["paper"], ["admissible_vs_gamma.png", "survival_hinf1.png",
                                                       "survival_robust.png"]),
                             (talos, stores["talos"], ["admissible_vs_gamma.png", "survival_robust.png"])):
        row = read_results(store).to_pylist()[0]
        assert row["code_version"] and row["code_source_hash"]
        assert f"Code version of the rows: {row['code_version']} (source {row['code_source_hash']}, " in sub
        images = re.findall(r"!\[[^\]]*\]\((campaigns/[^)]+)\)", sub)
        assert sorted(Path(i).name for i in images) == pngs
        for rel in images:
            assert (path.parent / rel).stat().st_size > 10_000, rel
        assert not any(store.glob("*.png"))  # drawn into the report's folder, not the store
    assert CAMPAIGN_HINT not in text


@pytest.mark.parametrize("kind", ["missing", "not_a_store"])
def test_bad_campaign_dir_is_a_one_line_error(tmp_path, kind):
    bad = tmp_path / "nowhere"
    if kind == "not_a_store":
        bad.mkdir()
        (bad / "results.parquet").mkdir()  # empty: no part written
    out = tmp_path / "rep"
    proc = subprocess.run(WHOLEBODY + ["report", "--out", str(out), "--campaign", str(bad)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "campaign" in lines[0] and str(bad) in lines[0]
    assert not out.exists()
