"""`wholebody report`: a small report (paper LIPM scenario + a short Talos push, a two-controller
comparison) is written, its synthesis numbers match an independent impulse-response computation,
its comparison rows match the runs' own summaries, and every embedded image exists."""

from __future__ import annotations

import re

import numpy as np
import pytest

from wholebody.report import PAPER_K, ReportOptions, write_report


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    options = ReportOptions(scenarios=("paper_lipm_reproduction", "stand_push_y_rectangle"),
                            controllers=("rigid", "robust"), max_duration_s=0.5, n_seeds=5,
                            all_plots_for=("stand_push_y_rectangle",))
    path = write_report(out, options)
    return path, path.read_text()


def _impulse_gamma(K, sigma: float) -> float:
    """sigma / ||z||_l2->linf from the impulse response of (7): sqrt(sum (K A2^k B_wd)^2)."""
    from wholebody.lipm import discretize
    from wholebody.params import load_robot_params

    lipm = discretize(load_robot_params("paper"))
    K = np.asarray(K, dtype=float).reshape(1, 2)
    A2 = lipm.A_d + lipm.B_ud @ K
    x, total = lipm.B_wd.copy(), 0.0
    for _ in range(40000):
        total += float((K @ x)[0, 0]) ** 2
        x = A2 @ x
    return sigma / np.sqrt(total)


def test_synthesis_rows_match_an_independent_computation(report):
    _, text = report
    for axis, sigma in (("x", 0.11), ("y", 0.06)):
        row = next(line for line in text.splitlines() if line.startswith(f"| paper (Table I) | {axis} |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert float(cells[5]) == pytest.approx(_impulse_gamma(PAPER_K[axis], sigma), abs=0.06)
        K_opt = [float(v) for v in cells[6].strip("[]").split(",")]
        assert float(cells[8]) == pytest.approx(_impulse_gamma(K_opt, sigma), rel=2e-4)  # K printed to 4 digits
        assert float(cells[8]) > float(cells[4])  # the certified optimum beats the paper's printed gamma


def test_sections_and_images(report):
    path, text = report
    for heading in ("## 1. Synthesis", "## 2. LIPM reproduction", "## 3. Full-body scenarios",
                    "## 4. Theory-to-full-body ratios", "## 5. Controller comparison", "## 6. Plots"):
        assert heading in text
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert len(images) >= 5 + 1 + 5  # LIPM figures, paper run, five plots of the Talos run
    for rel in images:
        assert (path.parent / rel).is_file(), rel
    # the paper robot at exactly 1.0 gamma worst case: peak = sigma on both axes (the bound is tight)
    row = next(line for line in text.splitlines() if line.startswith("| paper_lipm_reproduction | paper |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[6] == "1.000" and cells[7] == "1.000"
    verdicts = [line for line in text.splitlines() if line.startswith("- `paper_lipm_reproduction`")]
    assert len(verdicts) == 2 and all(v.endswith("**bound holds**") for v in verdicts)
    assert text.index("## Verdict") < text.index("## 1. Synthesis")
    from wholebody.report import CAMPAIGN_HINT

    assert CAMPAIGN_HINT in text  # no --campaign: one line says which command adds section 7


def test_comparison_rows_match_the_runs(report):
    from wholebody.report import LIBRARY_DIR, shorten
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario

    _, text = report
    base = shorten(load_scenario(LIBRARY_DIR / "compare_controllers.yaml"), 0.5)
    result = run_scenario(base.model_copy(update={"controller": "rigid"}))
    row = next(line for line in text.splitlines() if line.startswith("| rigid |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    ts, s = result.timeseries, result.summary
    for i, axis in enumerate("xy"):  # peak |ZMP - mu| / sigma straight from the time series
        peak = np.nanmax(np.abs(ts["zmp_contacts_m"][:, i] - ts["zmp_ref_m"][:, i]))
        assert float(cells[1 + i]) == pytest.approx(peak / s["zmp"][axis]["sigma_m"], abs=6e-4)
        e = ts["com_meas_m"][:, i] - ts["com_ref_m"][:, i]
        assert float(cells[6 + 2 * i]) == pytest.approx(1e3 * np.max(np.abs(e)), abs=6e-3)  # ||c~||_inf [mm]
        assert float(cells[7 + 2 * i]) == pytest.approx(np.sqrt(np.sum(e ** 2)), abs=6e-5)  # ||c~||_2 [m]
    assert "| robust |" in text


def test_report_cli_rejects_bad_options(tmp_path, capsys):
    from wholebody.cli import main

    assert main(["report", "--out", str(tmp_path), "--seeds", "0"]) == 2
    assert capsys.readouterr().err.strip() == "error: seeds: must be an integer >= 1, got 0"
    assert main(["report", "--out", str(tmp_path), "--scenarios", "nope"]) == 2
    assert "error: scenarios: no library scenario 'nope'" in capsys.readouterr().err


def test_verdict_lines():
    from wholebody.report import _verdicts
    from wholebody.scenario.loader import load_scenario_text

    sc = load_scenario_text("robot: talos\ncontroller: robust\nduration_s: 4.5\n"
                            "pushes:\n  - {start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}\n")
    s = {"fell": False, "zmp_left_support": False, "min_support_margin_m": 0.0902,
         "zmp": {"y": {"peak_error_m": 0.0475, "sigma_m": 0.055, "lipm_peak_error_m": 0.0495}},
         "pushes": [{"index": 0, "lipm_equivalent_energy_l2": 608.67, "gamma_certified": 676.3}]}
    assert _verdicts("w", sc, s) == [
        "- `w` (talos, robust): worst_case push of 0.9 gamma_y -> peak ZMP error 0.864 sigma_y, same push on the "
        "LIPM 0.900 sigma; min support margin 90.2 mm: **bound holds**"]
    s["pushes"][0]["lipm_equivalent_energy_l2"] = 431.0  # the run ended before the push did
    s["zmp"]["y"]["peak_error_m"] = 0.056
    line = _verdicts("w", sc, s)[0]
    assert "(the run ended before the push did: only 0.637 gamma delivered)" in line
    assert line.endswith("**BOUND VIOLATED**")


def test_cross_engine_section_rows_are_the_runs(report):
    """Section 3b: the Talos scenario on both engines; the MuJoCo row is that of a direct
    ``engine: mujoco`` run of the same (shortened) scenario."""
    from pathlib import Path

    from wholebody.report import LIBRARY_DIR, shorten
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import with_engine

    _, text = report
    assert "## 3b. Cross-engine agreement" in text
    rows = {cells[2]: cells for line in text.splitlines()
            if line.startswith("| stand_push_y_rectangle | ") and len(cells := [c.strip() for c in line.split("|")]) > 12}
    assert set(rows) >= {"pybullet", "mujoco"}
    scenario = shorten(load_scenario(Path(LIBRARY_DIR) / "stand_push_y_rectangle.yaml"), 0.5)
    s = run_scenario(with_engine(scenario, "mujoco")).summary
    assert rows["mujoco"][5] == f"{s['zmp']['y']['peak_error_m'] / s['zmp']['y']['sigma_m']:.3f}"


def test_scenario_rows_state_the_contact_figures(report):
    """Section 3 carries the run summary's contact fields: a Talos run has numbers within their
    physical ranges (friction ratio in [0, 2], chatter fraction in [0, 1]); the LIPM-only run has none."""
    _, text = report
    header = next(line for line in text.splitlines() if line.startswith("| scenario | robot | controller | fell |"))
    names = [c.strip() for c in header.strip("|").split("|")]
    col = {n: i for i, n in enumerate(names)}
    for key in ("peak friction ratio", "peak internal force [N]", "max slip [mm]", "chatter"):
        assert key in col
    talos = next(line for line in text.splitlines() if line.startswith("| stand_push_y_rectangle | talos |"))
    cells = [c.strip() for c in talos.strip("|").split("|")]
    assert len(cells) == len(names)
    assert 0.0 <= float(cells[col["peak friction ratio"]]) <= 2.0
    assert float(cells[col["peak internal force [N]"]]) >= 0.0
    assert 0.0 <= float(cells[col["chatter"]]) <= 1.0
    paper = next(line for line in text.splitlines() if line.startswith("| paper_lipm_reproduction | paper |"))
    assert [c.strip() for c in paper.strip("|").split("|")][col["peak friction ratio"]] == "n/a"
