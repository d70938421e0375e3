"""The validation report (``wholebody report --out DIR``): one Markdown page that runs the
library's key scenarios and puts the paper's claim next to what the stack measures.

Sections: (1) synthesis, paper vs certified optimum (Theorem 1, certificate (12));
(2) the LIPM reproduction of Section IV (paper robot, :mod:`wholebody.reproduce`);
(3) the key full-body scenarios of ``scripts/scenarios``; (4) the theory-to-full-body
ratios (measured peak ZMP error / the same push on the LIPM); (5) the full-body controller
comparison (the paper's Tables II/III on the full body); (6) the plots, embedded; (7) the
survival maps of the campaign result stores given with ``--campaign DIR``.

Every number is computed in the run that writes the page; nothing is typed in except the
paper's printed values, which are labelled as such.
"""

from __future__ import annotations

import math
import shlex
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from .exceptions import ParameterError

LIBRARY_DIR = Path(__file__).resolve().parent.parent / "scripts" / "scenarios"
KEY_SCENARIOS = (
    "worst_case_x_0p9_gamma", "worst_case_y_0p9_gamma", "worst_case_y_2p5_gamma",
    "stand_push_y_rectangle", "stand_push_y_torso", "walk_8_steps_lateral_push", "paper_lipm_reproduction",
    "realism/nominal_3ms_worst_case_x", "realism/nominal_3ms_worst_case_y", "realism/nominal_10ms_stand",
    "realism/nominal_3ms_walk_8_steps_lateral_push",
)
COMPARE_SCENARIO = "compare_controllers"
COMPARE_CONTROLLERS = ("robust", "hinf1", "hinf2", "hinf3", "hinf4", "dcm", "rigid")
PAPER_GAMMA = {"x": 507.5, "y": 305.5}
"""The paper's printed maximum gammas (Section IV-A)."""
PAPER_K = {"x": (1.3457, 0.3587), "y": (1.5891, 0.4236)}
"""The paper's printed robust gains (Section IV-A)."""
PAPER_TABLES = {
    "x": {"K": (0.0492, 1.4649, 0.1082), "K_inf,1": (0.0003, 0.0207, 0.4968), "K_inf,2": (0.0017, 0.1030, 0.4806),
          "K_inf,3": (0.0179, 1.0509, 0.2388), "K_inf,4": (0.0252, 0.5075, 0.1703)},
    "y": {"K": (0.0193, 0.4917, 0.0572), "K_inf,1": (0.0002, 0.0094, 0.1705), "K_inf,2": (0.0008, 0.0471, 0.1677),
          "K_inf,3": (0.0087, 0.4833, 0.1003), "K_inf,4": (0.0122, 0.2454, 0.0768)},
}
"""The paper's Tables II/III: ||c~||_inf, ||c~||_2, ||z||_inf [m] (LIPM only)."""
PLOT_NAMES = ("zmp.png", "com.png", "push_force.png", "support_margin.png", "zmp_top_view.png")


@dataclass(frozen=True)
class ReportOptions:
    """What the report runs.

    Attributes:
        scenarios: library scenario names (file stems) of section 3.
        compare_scenario: the scenario run with every controller of section 5 (None: skip).
        controllers: controllers of section 5; those not registered are listed as not built.
        max_duration_s: cut every full-body scenario to this duration (None: as written);
            pushes then start at min(start, 0.3 s), walks take one step.
        n_seeds: random forces per axis in the LIPM reproduction.
        all_plots_for: scenarios whose five plots are embedded (others: the ZMP plot only).
        scenario_dir: where the library lives.
        engine: physics engine of every Talos run (None: each scenario's own ``engine``).
        cross_engine: section 3b, every Talos scenario of section 3 also run on the other
            engine, side by side.
        campaigns: campaign result stores (``wholebody sweep CAMPAIGN --out DIR`` directories),
            one section 7 entry each: survival maps and admissible energies (``--campaign DIR``).
    """

    scenarios: tuple[str, ...] = KEY_SCENARIOS
    compare_scenario: str | None = COMPARE_SCENARIO
    controllers: tuple[str, ...] = COMPARE_CONTROLLERS
    max_duration_s: float | None = None
    n_seeds: int = 100
    all_plots_for: tuple[str, ...] = ("worst_case_y_0p9_gamma",)
    scenario_dir: Path = LIBRARY_DIR
    engine: str | None = None
    cross_engine: bool = True
    campaigns: tuple[Path, ...] = ()


@dataclass
class _Page:
    lines: list[str] = field(default_factory=list)

    def add(self, *lines: str) -> None:
        self.lines.extend(lines)

    def table(self, header: list[str], rows: Iterable[list[str]]) -> None:
        self.lines.append("| " + " | ".join(header) + " |")
        self.lines.append("|" + "---|" * len(header))
        self.lines.extend("| " + " | ".join(r) + " |" for r in rows)
        self.lines.append("")


def _f(value: Any, fmt: str = "{:.3f}", scale: float = 1.0) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return fmt.format(float(value) * scale)


def shorten(scenario: Any, duration_s: float) -> Any:
    """The scenario cut to ``duration_s`` (pushes at min(start, 0.3 s), 0.1 s long; walks one step)."""
    from .scenario.schema import scenario_to_dict, validate_scenario

    data = scenario_to_dict(scenario)
    if data["duration_s"] <= duration_s:
        return scenario
    data["duration_s"] = duration_s
    for push in data.get("pushes", []):
        push["start_s"] = min(push["start_s"], 0.3)
        if "duration_s" in push:
            push["duration_s"] = min(push["duration_s"], 0.1)
    if data.get("gait", {}).get("type") == "walk":
        data["gait"].update(n_steps=1, step_duration_s=0.6, double_support_s=0.1, start_s=0.1)
        if data["gait"].get("zmp_transfer_s") is not None:  # the cut's double support is 0.1 s
            data["gait"]["zmp_transfer_s"] = min(data["gait"]["zmp_transfer_s"], 0.1)
        data["duration_s"] = max(duration_s, 1.0)
    return validate_scenario(data)


def _load(name: str, options: ReportOptions) -> Any:
    from .scenario.loader import load_scenario

    path = Path(options.scenario_dir) / f"{name}.yaml"
    if not path.is_file():
        raise ParameterError("scenarios", f"no library scenario {name!r} ({path} not found)")
    scenario = load_scenario(path)
    if options.max_duration_s is not None and scenario.robot == "talos":
        scenario = shorten(scenario, options.max_duration_s)
    if scenario.robot == "talos":
        from .scenario.schema import with_engine

        scenario = with_engine(scenario, options.engine)
    return scenario


def _ratio(summary: dict, axis: str, key: str) -> float | None:
    z = (summary.get("zmp") or {}).get(axis) or {}
    value, sigma = z.get(key), z.get("sigma_m")
    if value is None or not sigma:
        return None
    return float(value) / float(sigma)


def _synthesis_section(page: _Page) -> dict:
    from .lipm import discretize
    from .params import load_robot_params
    from .synthesis import gamma_certified, synthesize_robust

    page.add("## 1. Synthesis: the paper's gains vs the certified optimum (Theorem 1)", "")
    page.add("gamma certified = sigma / sqrt(K X K^T) from the Lyapunov certificate (12), computed "
             "independently of the SDP solver; the paper's values are its printed numbers.", "")
    out: dict = {}
    rows = []
    paper = load_robot_params("paper")
    lipm = discretize(paper)
    for axis in ("x", "y"):
        sigma = paper.sigma_x_m if axis == "x" else paper.sigma_y_m
        r = synthesize_robust(paper, axis)
        g_paper_K = gamma_certified(list(PAPER_K[axis]), lipm, sigma)
        out[("paper", axis)] = r
        rows.append(["paper (Table I)", axis, f"{sigma:.3f}", f"[{PAPER_K[axis][0]:.4f}, {PAPER_K[axis][1]:.4f}]",
                     f"{PAPER_GAMMA[axis]:.1f}", f"{g_paper_K:.1f}", f"[{r.K[0]:.4f}, {r.K[1]:.4f}]",
                     f"{r.gamma_max:.1f}", f"{r.gamma_certified:.1f}", f"{r.gamma_certified / PAPER_GAMMA[axis]:.3f}"])
    try:
        from .body import load_robot_model

        talos = load_robot_model("talos").robot_params()
        for axis in ("x", "y"):
            r = synthesize_robust(talos, axis)
            out[("talos", axis)] = r
            rows.append(["talos (from the model)", axis, f"{r.sigma_m:.3f}", "--", "--", "--",
                         f"[{r.K[0]:.4f}, {r.K[1]:.4f}]", f"{r.gamma_max:.1f}", f"{r.gamma_certified:.1f}", "--"])
    except Exception as exc:  # the full-body model is optional for this section
        page.add(f"(Talos synthesis skipped: {exc})", "")
    page.table(["robot", "axis", "sigma [m]", "paper K", "paper gamma", "gamma certified (paper K)",
                "optimum K (this)", "gamma max (LMI)", "gamma certified (optimum)", "optimum / paper gamma"], rows)
    return out


def _lipm_section(page: _Page, out_dir: Path, options: ReportOptions) -> None:
    from .params import load_robot_params
    from .reproduce import reproduce, summary_dict, write_outputs

    page.add("## 2. LIPM reproduction of Section IV (paper robot)", "")
    rep = reproduce(load_robot_params("paper"), n_seeds=options.n_seeds)
    written = write_outputs(rep, out_dir / "lipm")
    s = summary_dict(rep)
    rows = []
    for axis in ("x", "y"):
        a = s["axes"][axis]
        wc, rnd, frac = a["worst_case_peak_over_sigma"], a["random_max_peak_over_sigma"], a["random_fraction_exceeding_sigma"]
        rows.append([axis, f"{a['gamma_certified']:.1f}", f"{wc['1gamma']:.4f}", f"{wc['2gamma']:.4f}",
                     f"{rnd['1gamma']:.4f}", f"{frac['2gamma']:.2f}", str(a["random_n_seeds"])])
    page.table(["axis", "gamma certified", "worst case 1 gamma: peak / sigma", "worst case 2 gamma: peak / sigma",
                "random forces at gamma: max peak / sigma", "random at 2 gamma: fraction > sigma", "seeds"], rows)
    for axis in ("x", "y"):
        a = s["axes"][axis]
        tables = a.get("tables") or {"": a.get("table", [])}
        for dist, table in tables.items():
            what = f", disturbance `{dist}`" if dist else ""
            page.add(f"Table {'II' if axis == 'x' else 'III'} analog ({axis}-axis{what}): this stack; the paper's "
                     "printed values (its own, unpublished disturbance) beside it.", "")
            rows = []
            for t in table:
                key = None
                if t["controller"].startswith("K (this"):
                    key = "K"
                elif t["controller"].startswith("K_inf,") and "(this)" in t["controller"]:
                    key = t["controller"].split(" ")[0]
                p = PAPER_TABLES[axis].get(key) if key else None
                rows.append([t["controller"], f"{t['com_error_inf_m']:.4f}", f"{t['com_error_l2_m']:.4f}",
                             f"{t['zmp_error_inf_m']:.4f}", "yes" if t["inside_support"] else "NO",
                             f"{t['gamma_certified']:.1f}",
                             *([f"{v:.4f}" for v in p] if p else ["--", "--", "--"])])
            page.table(["controller", "||c~||_inf [m]", "||c~||_2 [m]", "||z||_inf [m]", "ZMP in support",
                        "gamma certified", "paper ||c~||_inf", "paper ||c~||_2", "paper ||z||_inf"], rows)
    for path in written:
        if path.suffix == ".png":
            page.add(f"![{path.stem}](lipm/{path.name})", "")


def _run(scenario: Any, progress: bool) -> Any:
    from .scenario.runner import run_scenario

    return run_scenario(scenario, progress=progress)


def _verdicts(name: str, scenario: Any, s: dict) -> list[str]:
    """One line per energy push: the paper's bound (peak ZMP error <= sigma for l2 energy <= gamma,
    (11)) checked on this run."""
    lines = []
    pushed = {int(p.get("index", i)): p for i, p in enumerate(s.get("pushes") or [])}
    for i, push in enumerate(scenario.pushes):
        if push.energy_gamma is None:
            continue
        axis, e = push.axis, float(push.energy_gamma)
        applied = pushed.get(i, {})
        delivered = None
        if applied.get("lipm_equivalent_energy_l2") is not None and applied.get("gamma_certified"):
            delivered = float(applied["lipm_equivalent_energy_l2"]) / float(applied["gamma_certified"])
        cut = "" if delivered is None or abs(delivered - e) <= 0.01 * e else (
            f" (the run ended before the push did: only {delivered:.3f} gamma delivered)")
        peak, lipm = _ratio(s, axis, "peak_error_m"), _ratio(s, axis, "lipm_peak_error_m")
        if peak is None:
            continue
        inside = not s.get("zmp_left_support") and not s.get("fell")
        if e <= 1.0:
            ok = peak <= 1.0 + 1e-6 and inside
            verdict = "bound holds" if ok else "BOUND VIOLATED"
        else:
            verdict = ("ZMP reached the support edge" if s.get("zmp_left_support") else
                       "ZMP stayed inside (the bound is conservative here)")
        lipm_txt = "" if lipm is None else f", same push on the LIPM {lipm:.3f} sigma"
        fell = ", FELL" if s.get("fell") else ""
        lines.append(f"- `{name}` ({scenario.robot}, {scenario.controller}): {push.profile} push of {e:g} gamma_{axis}{cut} "
                     f"-> peak ZMP error {peak:.3f} sigma_{axis}{lipm_txt}; min support margin "
                     f"{_f(s.get('min_support_margin_m'), '{:.1f}', 1e3)} mm{fell}: **{verdict}**")
    return lines


def _write_plots(result: Any, run_dir: Path, names: tuple[str, ...]) -> list[str]:
    from .record.plots import write_plots
    from .record.run_dir import canonical_json, split_summary

    run_dir.mkdir(parents=True, exist_ok=True)
    summary, _ = split_summary(dict(result.summary))
    (run_dir / "summary.json").write_text(canonical_json(summary))
    paths = write_plots(result.timeseries, summary, dict(result.metadata), run_dir)
    keep = [p for p in paths if p.name in names]
    for p in paths:
        if p.name not in names:
            p.unlink()
    return [p.name for p in keep]


def _scenarios_section(page: _Page, out_dir: Path, options: ReportOptions, log: Callable[[str], None],
                       progress: bool) -> dict:
    engine = {"pybullet": "PyBullet", "mujoco": "MuJoCo", None: "each scenario's engine"}[options.engine]
    page.add(f"## 3. Full-body scenarios (Talos in {engine}) and the paper robot through the runner", "")
    if options.max_duration_s is not None:
        page.add(f"Shortened report: Talos scenarios cut to {options.max_duration_s:g} s "
                 "(pushes at min(start, 0.3 s), walks one step); not the library's full runs.", "")
    results: dict = {}
    rows, ratio_rows = [], []
    for name in options.scenarios:
        scenario = _load(name, options)
        log(f"report: running {name} ({scenario.robot}, {scenario.controller}, {scenario.duration_s:g} s)")
        try:
            result = _run(scenario, progress)
        except ParameterError as exc:
            rows.append([name, scenario.robot, scenario.controller, f"not run: {exc}"] + ["--"] * 11)
            continue
        results[name] = result
        s = result.summary
        results.setdefault("_verdicts", []).extend(_verdicts(name, scenario, s))
        rows.append([name, scenario.robot, scenario.controller, "yes" if s.get("fell") else "no",
                     "yes" if s.get("zmp_left_support") else "no", _f(s.get("min_support_margin_m"), "{:.1f}", 1e3),
                     _f(_ratio(s, "x", "peak_error_m")), _f(_ratio(s, "y", "peak_error_m")),
                     _f(_ratio(s, "x", "lipm_peak_error_m")), _f(_ratio(s, "y", "lipm_peak_error_m")),
                     *_contact_cells(s), _f(s.get("realtime_factor"), "{:.2f}")])
        for axis in ("x", "y"):
            full, lipm = _ratio(s, axis, "peak_error_m"), _ratio(s, axis, "lipm_peak_error_m")
            cmd = ((s.get("zmp") or {}).get(axis) or {}).get("commanded_vs_measured_rms_m")
            axes_pushed = {p.axis for p in scenario.pushes if p.axis} | {
                "xy"[int(abs(p.force_n[1]) > abs(p.force_n[0]))] for p in scenario.pushes if p.force_n}
            if axis in axes_pushed and full is not None and lipm:
                ratio_rows.append([name, axis, f"{lipm:.3f}", f"{full:.3f}", f"{full / lipm:.3f}",
                                   _f(cmd, "{:.2f}", 1e3)])
        names = PLOT_NAMES if name in options.all_plots_for else ("zmp.png",)
        for png in _write_plots(result, out_dir / "runs" / name, names):
            results.setdefault("_plots", []).append((name, png))
    page.table(["scenario", "robot", "controller", "fell", "ZMP left support", "min margin [mm]",
                "peak err x / sigma", "peak err y / sigma", "LIPM x / sigma", "LIPM y / sigma", "peak friction ratio",
                "peak internal force [N]", "max slip [mm]", "chatter", "real-time factor"], rows)
    page.add("", "Contact columns (`contact` of the run summary, docs/contact.md): peak |f_t| / f_n of a loaded foot, "
             "peak tangential internal force between the feet in double support, largest horizontal travel of a "
             "loaded foot, fraction of samples where a loaded foot drops to < 2 % of the weight (planned "
             "lift-offs and touch-downs excluded).", "")
    page.add("## 4. Theory-to-full-body ratios", "",
             "Peak |measured ZMP - reference| over sigma on the full body, next to the same push and controller on "
             "the robot's own LIPM (`lipm_peak_error_m` of the runner); ratio > 1: the full body does worse than "
             "the theory predicts.", "")
    page.table(["scenario", "axis", "LIPM peak / sigma", "full body peak / sigma", "full body / LIPM",
                "commanded vs measured ZMP RMS [mm]"], ratio_rows)
    return results


def _contact_cells(s: dict) -> list[str]:
    """The run summary's ``contact`` fields as table cells ("--" for runs without contacts: the LIPM)."""
    c = s.get("contact") or {}
    return [_f(c.get("peak_friction_ratio")), _f(c.get("peak_internal_force_n"), "{:.1f}"),
            _f(c.get("max_slip_m"), "{:.3f}", 1e3), _f(c.get("chatter_fraction"), "{:.4f}")]


def _cross_engine_section(page: _Page, options: ReportOptions, results: dict, log: Callable[[str], None],
                          progress: bool) -> None:
    """Section 3b: each Talos scenario of section 3 on both engines (the run of section 3 is
    reused for its own engine); a row per engine, flagged where a figure differs by > 10 %."""
    from .scenario.schema import ENGINES, Sim, with_engine

    page.add("## 3b. Cross-engine agreement (PyBullet and MuJoCo)", "",
             "The same scenario on both physics engines (docs/engines.md: servo and contact models, why they "
             "differ). `> 10 %`: the fields that differ by more than 10 % (and more than 0.02 sigma / 1 mm).", "")
    rows = []
    for name in options.scenarios:
        if name not in results:
            continue
        scenario = _load(name, options)
        if scenario.robot != "talos":
            continue
        summaries = {scenario.engine: results[name].summary}
        for engine in ENGINES:
            if engine not in summaries:
                log(f"report: running {name} on {engine}")
                # PyBullet's own settings (scenario key sim: friction anchors) have no MuJoCo counterpart
                other = scenario if engine == "pybullet" else scenario.model_copy(update={"sim": Sim()})
                summaries[engine] = _run(with_engine(other, engine), progress).summary
        vals = {e: _engine_row_values(summaries[e]) for e in ENGINES}
        flags = _differing(vals[ENGINES[0]], vals[ENGINES[1]])
        for engine in ENGINES:
            v = vals[engine]
            rows.append([name, engine, "yes" if v["fell"] else "no", _f(v["peak_x_sigma"]), _f(v["peak_y_sigma"]),
                         _f(v["min_margin_mm"], "{:.1f}"), _f(v["cmd_rms_x_mm"], "{:.2f}"), _f(v["cmd_rms_y_mm"], "{:.2f}"),
                         _f(v["friction_ratio"]), _f(v["chatter"]), ", ".join(flags) if engine == ENGINES[1] else ""])
    page.table(["scenario", "engine", "fell", "peak x / sigma", "peak y / sigma", "min margin [mm]",
                "cmd-vs-meas ZMP RMS x [mm]", "cmd-vs-meas ZMP RMS y [mm]", "peak friction ratio", "chatter",
                "> 10 %"], rows)
    page.add("")


_CROSS_FLOORS = {"peak_x_sigma": 0.02, "peak_y_sigma": 0.02, "min_margin_mm": 1.0, "cmd_rms_x_mm": 0.1,
                 "cmd_rms_y_mm": 0.1}


def _engine_row_values(s: dict) -> dict:
    c = s.get("contact") or {}
    z = s.get("zmp") or {}

    def mm(x: Any) -> float | None:
        return None if x is None else 1e3 * float(x)

    return {"fell": bool(s.get("fell")), "peak_x_sigma": _ratio(s, "x", "peak_error_m"),
            "peak_y_sigma": _ratio(s, "y", "peak_error_m"), "min_margin_mm": mm(s.get("min_support_margin_m")),
            "cmd_rms_x_mm": mm((z.get("x") or {}).get("commanded_vs_measured_rms_pushes_m")),
            "cmd_rms_y_mm": mm((z.get("y") or {}).get("commanded_vs_measured_rms_pushes_m")),
            "friction_ratio": c.get("peak_friction_ratio"), "chatter": c.get("chatter_fraction")}


def _differing(a: dict, b: dict, rel: float = 0.10) -> list[str]:
    out = ["fell"] if a["fell"] != b["fell"] else []
    for key, floor in _CROSS_FLOORS.items():
        x, y = a[key], b[key]
        if x is not None and y is not None and abs(x - y) > max(rel * max(abs(x), abs(y)), floor):
            out.append(key)
    return out


def _compare_section(page: _Page, out_dir: Path, options: ReportOptions, log: Callable[[str], None],
                     progress: bool) -> None:
    if not options.compare_scenario:
        return
    from .scenario.comparison import compare, format_table

    base = _load(options.compare_scenario, options)
    page.add("## 5. Controller comparison on the full body (paper Tables II/III analog)", "",
             f"Scenario `{options.compare_scenario}` ({base.duration_s:g} s), same pushes for every controller "
             "(`wholebody compare`). The paper's claim (LIPM only): the H-infinity designs track the CoM better "
             "but their ZMP leaves the support; the robust controller keeps it inside.", "")
    log(f"report: comparison of {', '.join(options.controllers)}")
    rows = compare(base, list(options.controllers), progress=progress)
    page.add(format_table(rows), "")


def _delay_section(page: _Page, delays: tuple[int, ...] = (0, 1, 3, 5, 10)) -> None:
    """Issue 12: Theorem 1 on the delay-augmented LIPM (certified), next to the full-body rows of
    the realism scenarios (section 3: nominal sensing with 3 / 10 ms of delay; docs/realism.md)."""
    from .body.model import load_robot_model
    from .lipm import discretize
    from .synthesis import synthesize_robust
    from .synthesis.delay import certify_delayed, max_gamma_delayed

    params = load_robot_model("talos").robot_params()
    lipm = discretize(params)
    page.add("## 5b. Sensing delay on the LIPM (Talos; delay-augmented Theorem 1)", "",
             "Certified gamma of the delay-aware optimum and of the undelayed K applied with the delay "
             "(Lyapunov certificate on the augmented model). The full-body rows with delay are the "
             "`realism/...` scenarios of section 3 (estimated state, nominal noise; delay-scheduled inner loop).", "")
    rows = []
    for axis in ("x", "y"):
        sigma = params.sigma(axis)
        K0 = synthesize_robust(params, axis).K
        for d in delays:
            r = max_gamma_delayed(lipm, sigma, d)
            rows.append([axis, str(d), f"{r.gamma_certified:.1f}", f"[{r.K[0]:.4f}, {r.K[1]:.4f}]",
                         f"{certify_delayed(K0, lipm, d).gamma(sigma):.1f}"])
    page.table(["axis", "delay [ms]", "gamma* certified", "K_e", "undelayed K: gamma certified"], rows)


def write_report(out_dir: str | Path, options: ReportOptions = ReportOptions(), *,
                 log: Callable[[str], None] = lambda line: None, progress: bool = False,
                 command: list[str] | None = None) -> Path:
    """Run everything and write ``out_dir/report.md`` (with ``lipm/`` and ``runs/<name>/`` plots)."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ParameterError("out", f"{out} exists and is not a directory")
    for name in (*options.scenarios, *([options.compare_scenario] if options.compare_scenario else [])):
        _load(name, options)  # fail on a bad name before the long runs
    for store_dir in options.campaigns:
        check_campaign_store(store_dir)
    out.mkdir(parents=True, exist_ok=True)
    from . import __version__

    page = _Page()
    cmd = " ".join(shlex.quote(a) for a in (command or ["wholebody", "report", "--out", str(out)]))
    page.add("# wholebody validation report", "",
             f"Generated by `{cmd}` (wholebody {__version__}, Python {sys.version.split()[0]}). "
             "Numbers are measured in that run; the paper's printed values are labelled as such.", "")
    verdict_at = len(page.lines)
    _synthesis_section(page)
    log("report: LIPM reproduction")
    _lipm_section(page, out, options)
    results = _scenarios_section(page, out, options, log, progress)
    if options.cross_engine:
        _cross_engine_section(page, options, results, log, progress)
    _compare_section(page, out, options, log, progress)
    _delay_section(page)
    verdicts = results.get("_verdicts", [])
    if verdicts:
        page.lines[verdict_at:verdict_at] = ["## Verdict", "",
                                             "Energy pushes in units of the certified gamma: for E <= 1 the paper "
                                             "guarantees peak ZMP error <= sigma (E sigma for the worst case on the "
                                             "LIPM), i.e. the ZMP inside the support.",
                                             "", *verdicts, ""]
    page.add("## 6. Plots", "")
    for name, png in results.get("_plots", []):
        page.add(f"### {name}: {png[:-4].replace('_', ' ')}", "", f"![{name} {png}](runs/{name}/{png})", "")
    _campaigns_section(page, out, options.campaigns)
    path = out / "report.md"
    path.write_text("\n".join(page.lines).rstrip() + "\n")
    return path


CAMPAIGN_HINT = ("No campaign survival maps in this report: `wholebody report --campaign DIR` (repeatable) adds "
                 "one section per result store of `wholebody sweep CAMPAIGN --out DIR`.")


def check_campaign_store(store_dir: str | Path) -> Path:
    """``store_dir`` if it is a campaign result store with at least one stored part, else the
    one-line :class:`ParameterError` naming ``campaign``."""
    from .campaign.store import PART_GLOB, RESULTS_NAME

    path = Path(store_dir)
    if not path.is_dir():
        raise ParameterError("campaign", f"{path} is not a directory (give the --out DIR of `wholebody sweep`)")
    results = path / RESULTS_NAME
    if not results.is_dir() or not any(results.glob(PART_GLOB)):
        raise ParameterError("campaign", f"{path} is not a campaign result store (no {RESULTS_NAME}/{PART_GLOB}; "
                                         "write one with `wholebody sweep CAMPAIGN --out DIR`)")
    return path


@dataclass(frozen=True)
class CampaignFacts:
    """What a result store's rows say about the campaign (for the section header).

    Attributes:
        name: ``campaign.json``'s name (the directory name when absent).
        robots, engines, profiles, controllers: distinct values over the rows (engine ``LIPM``
            for ``robot: paper``, which runs no physics engine; the push profile of push 0).
        n_cases, n_ok, n_error: row counts.
        code_versions: distinct (code_version, code_source_hash, code_git_commit) -> row count.
    """

    name: str
    robots: tuple[str, ...]
    engines: tuple[str, ...]
    profiles: tuple[str, ...]
    controllers: tuple[str, ...]
    n_cases: int
    n_ok: int
    n_error: int
    code_versions: tuple[tuple[tuple[str | None, str | None, str | None], int], ...]


def campaign_facts(store_dir: Path, rows: list[dict[str, Any]]) -> CampaignFacts:
    """:class:`CampaignFacts` of the result rows ``rows`` of ``store_dir``."""
    import json

    from .scenario.schema import DEFAULT_ENGINE

    name = store_dir.name
    record = store_dir / "campaign.json"
    if record.is_file():
        try:
            name = str(json.loads(record.read_text()).get("name") or name)
        except (ValueError, AttributeError):
            pass
    robots, engines, profiles, controllers = set(), set(), set(), set()
    versions: dict[tuple[str | None, str | None, str | None], int] = {}
    for row in rows:
        scenario = json.loads(row["scenario_json"]) if row.get("scenario_json") else {}
        robot = str(scenario.get("robot", "?"))
        robots.add(robot)
        engines.add("LIPM" if robot == "paper" else str(scenario.get("engine") or DEFAULT_ENGINE))
        pushes = scenario.get("pushes") or []
        if pushes:
            profiles.add(str(pushes[0].get("profile", "rectangle")))
        controllers.add(str(row.get("controller") or scenario.get("controller") or "?"))
        key = (row.get("code_version"), row.get("code_source_hash"), row.get("code_git_commit"))
        versions[key] = versions.get(key, 0) + 1
    n_ok = sum(row.get("status") == "ok" for row in rows)
    return CampaignFacts(name=name, robots=tuple(sorted(robots)), engines=tuple(sorted(engines)),
                         profiles=tuple(sorted(profiles)), controllers=tuple(sorted(controllers)),
                         n_cases=len(rows), n_ok=n_ok, n_error=len(rows) - n_ok,
                         code_versions=tuple(sorted(versions.items(), key=lambda kv: -kv[1])))


def _campaigns_section(page: _Page, out_dir: Path, campaigns: tuple[Path, ...]) -> None:
    """Section 7: per result store, its facts, the admissible energy per controller and direction
    (:func:`wholebody.campaign.summaries.survival_table`, both criteria) and the survival maps
    drawn by :func:`wholebody.campaign.summaries.write_plots` into ``out_dir/campaigns/<name>/``."""
    if not campaigns:
        page.add("## 7. Campaign survival maps", "", CAMPAIGN_HINT)
        return
    from .campaign.store import read_results
    from .campaign.summaries import case_views, survival_table, write_plots

    page.add("## 7. Campaign survival maps", "",
             "Admissible push energy (energy_l2 of push 0, paper sense) per controller and direction: the largest "
             "tested energy with every smaller tested energy passing, pooled over the other grid entries "
             "(docs/campaigns.md, Summaries); `>=`: nothing failed (lower bound), `<`: the smallest tested "
             "energy failed. ZMP inside: the measured ZMP stayed strictly inside the support polygon; "
             "survived: no fall.", "")
    used: set[str] = set()
    for store_dir in campaigns:
        store_dir = check_campaign_store(store_dir)
        rows = read_results(store_dir).to_pylist()
        facts = campaign_facts(store_dir, rows)
        views = case_views(rows)
        l2, gamma = survival_table(views, units="l2"), survival_table(views, units="gamma")
        folder = _unique("".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in facts.name), used)
        dest = out_dir / "campaigns" / folder
        dest.mkdir(parents=True, exist_ok=True)
        pngs = write_plots(l2, gamma, dest)
        versions = "; ".join(f"{v or 'unknown'} (source {h or '?'}, git {g or '?'}): {n} row(s)"
                             for (v, h, g), n in facts.code_versions)
        page.add(f"### {facts.name}", "",
                 f"Store `{store_dir}`: {facts.n_cases} cases ({facts.n_ok} ok, {facts.n_error} error). "
                 f"Robot {', '.join(facts.robots)}; engine {', '.join(facts.engines)}; push profile "
                 f"{', '.join(facts.profiles) or '-'}; controllers {', '.join(facts.controllers)}.", "",
                 f"Code version of the rows: {versions}.", "")
        table_rows = []
        for ctrl, by_dir in sorted(l2.items()):
            for direction, adm in by_dir.items():
                g = (gamma.get(ctrl) or {}).get(direction)
                table_rows.append([ctrl, f"{direction:g}", adm["inside"].text(), adm["survived"].text(),
                                   str(adm["inside"].n_tested), g["inside"].text() if g else "-",
                                   g["survived"].text() if g else "-"])
        if table_rows:
            page.table(["controller", "direction [deg]", "ZMP inside: energy_l2", "survived: energy_l2", "tested",
                        "ZMP inside [gamma]", "survived [gamma]"], table_rows)
        else:
            page.add("(no ok row with a push direction and energy: no table)", "")
        for png in pngs:
            page.add(f"![{facts.name} {png.stem}](campaigns/{folder}/{png.name})", "")


def _unique(name: str, used: set[str]) -> str:
    out, k = name or "campaign", 2
    while out in used:
        out, k = f"{name}_{k}", k + 1
    used.add(out)
    return out
