#!/usr/bin/env python
"""Issue 12 margins from the realism campaigns (scripts/campaigns/realism_*.yaml): per knob value,
the 0.9 gamma worst case on x and y (peak ZMP error / sigma, ZMP inside) and standing 5 s; the
largest value keeping (a) both worst cases inside with peak <= sigma, (b) standing; curves of
peak / sigma against the knob (PNG).

A knob K has a PyBullet store ``ROOT/realism_K`` and a MuJoCo store ``ROOT/realism_K_mujoco`` (the
same cases with ``engine: mujoco``); with both at hand the engines are printed side by side and
every peak on which they disagree by more than 10 % is marked. The nominal-profile targets on
three seeds and both engines (``realism_targets_{worst_case,rectangle,stand}_seeds``) get a table
of their per-seed values and min-max per engine.

Usage (after `wholebody sweep scripts/campaigns/realism_K.yaml --out out/realism_K` per store):
    python scripts/realism_margins.py out --png docs/realism
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

KNOBS = {
    "delay": ("sensing.delay_ms", "delay [ms] (oracle)"),
    "nominal_delay": ("sensing.delay_ms", "delay [ms] (estimated, nominal noise)"),
    "noise": ("sensing.noise.scale", "noise [x nominal] (estimated, no delay)"),
    "com_offset": ("model_error.com_offset_m", "CoM model offset [m] (both axes)"),
    "com_offset_estimate": ("model_error.com_offset_m", "CoM model offset [m] (both axes), bias estimator from reset"),
    "com_offset_estimate_gated": ("model_error.com_offset_m",
                                  "CoM model offset [m] (both axes), bias estimator with the 15 N gate"),
    "com_offset_integrator": ("model_error.com_offset_m", "CoM model offset [m] (both axes), bias integrator alone"),
    "com_offset_estimate_nominal_3ms": ("model_error.com_offset_m",
                                        "CoM model offset [m] (both axes), bias estimator, nominal profile, 3 ms"),
    "noise_seeds": ("sensing.noise.scale", "noise [x nominal], seed (estimated, no delay)"),
    "nominal_delay_seeds": ("sensing.delay_ms", "delay [ms], seed (estimated, nominal noise)"),
    "payload": ("payload", "payload at the torso [kg]"),
    "model_scale": ("model_error", "controller's LIPM model"),
}

ENGINES = (("pybullet", ""), ("mujoco", "_mujoco"))
"""Engine name and the suffix of its store: ``realism_K`` (PyBullet), ``realism_K_mujoco``."""

DISAGREEMENT = 0.10
"""Relative difference of a peak / sigma between the engines above which a row is marked."""

TARGETS = {
    "worst_case": "0.9 gamma worst case, nominal profile, 3 ms",
    "rectangle": "100 N 0.1 s rectangle, nominal profile, 3 ms",
    "stand": "standing unpushed 5 s, nominal profile, 10 ms",
}

RECTANGLE_RMS_TARGET_M = 0.003
"""Issue 12's target for the commanded-vs-measured ZMP during the 100 N rectangle [m]."""


def _json(raw: Any) -> Any:
    return json.loads(raw) if isinstance(raw, str) else raw


def _value(row: dict, knob: str):
    raw = row[f"grid.{KNOBS[knob][0]}"]
    if knob.endswith("_seeds"):
        return (raw, row["grid.seed"])
    if knob.startswith("com_offset"):
        return _json(raw)[0]
    if knob == "payload":
        return _json(raw)["mass_kg"]
    if knob == "model_scale":
        return ", ".join(f"{k} {v:g}" for k, v in _json(raw).items())
    return raw


def _push_axis(row: dict) -> str | None:
    """The axis of the row's (first) push: ``axis`` of an energy push, the force's direction of a
    ``force_n`` push; None unpushed."""
    raw = row.get("grid.pushes")
    pushes = _json(raw) if raw is not None else json.loads(row["scenario_json"]).get("pushes") or []
    if not pushes:
        return None
    p = pushes[0]
    if p.get("axis"):
        return p["axis"]
    fx, fy = p["force_n"][0], p["force_n"][1]
    return "x" if abs(fx) >= abs(fy) else "y"


def _case(row: dict) -> str:
    axis = _push_axis(row)
    return "stand" if axis is None else f"wc{axis}"


def peak_ratio(row: dict, axis: str) -> float:
    """Peak measured-ZMP error over sigma on ``axis`` (the bound (8) holds at <= 1)."""
    return row[f"zmp.{axis}.peak_error_m"] / row[f"zmp.{axis}.sigma_m"]


def table(knob: str, rows: list[dict], label: str | None = None) -> tuple[list[str], list]:
    """Per knob value: the two worst cases' peak / sigma and inside, standing; criteria (a), (b).

    Returns the markdown lines and the curve: ``(value, [peak_x, peak_y], a_holds, b_holds)`` per
    value, sorted (a missing case is None and fails its criterion).
    """
    by: dict = {}
    for r in rows:
        if r["status"] != "ok":
            continue
        by.setdefault(_value(r, knob), {})[_case(r)] = r
    lines = [f"| {label or KNOBS[knob][1]} | wc x peak / sigma_x | wc x ZMP inside | wc y peak / sigma_y | "
             "wc y ZMP inside | (a) holds | standing 5 s | (b) holds |", "|---|---|---|---|---|---|---|---|"]
    curve = []
    for v in sorted(by, key=lambda x: (isinstance(x, str), x)):
        c = by[v]
        cells, ok_a = [], True
        peaks = []
        for ax in "xy":
            r = c.get(f"wc{ax}")
            if r is None:
                cells += ["-", "-"]
                ok_a = False
                peaks.append(None)
                continue
            ratio = peak_ratio(r, ax)
            inside = not r["zmp_left_support"] and not r["fell"]
            ok_a &= inside and ratio <= 1.0
            cells += [f"{ratio:.3f}", "yes" if inside else ("fell" if r["fell"] else "no")]
            peaks.append(ratio)
        st = c.get("stand")
        ok_b = st is not None and not st["fell"]
        lines.append(f"| {v} | " + " | ".join(cells) + f" | {'yes' if ok_a else 'no'} | "
                     f"{'-' if st is None else ('fell at %.2f s' % st['fall_time_s'] if st['fell'] else 'yes')} | "
                     f"{'yes' if ok_b else 'no'} |")
        curve.append((v, peaks, ok_a, ok_b))
    return lines, curve


def tracking(knob: str, rows: list[dict]) -> dict:
    """Per knob value: the commanded-vs-measured ZMP RMS while the push acts [m], on x for the x
    worst case and on y for the y worst case (None where absent)."""
    out: dict = {}
    for r in rows:
        case = _case(r)
        if r["status"] != "ok" or case == "stand":
            continue
        out.setdefault(_value(r, knob), [None, None])["xy".index(case[2])] = \
            r.get(f"zmp.{case[2]}.commanded_vs_measured_rms_pushes_m")
    return out


def largest(curve: list, index: int, numeric: bool):
    """The largest |knob value| with every value of smaller magnitude passing (numeric knobs);
    criterion (a) for ``index`` 0, (b) for 1; None if the smallest value fails or not numeric."""
    if not numeric:
        return None
    best = None
    for v, _, a, b in sorted(curve, key=lambda t: abs(t[0])):
        if not (a if index == 0 else b):
            break
        best = v
    return best


def largest_signed(curve: list, index: int) -> tuple[Any, Any]:
    """For a signed knob (the CoM offset): the most negative and the most positive tested value
    with every value between it and zero passing (None on a side whose smallest value fails)."""
    out = []
    for side in (-1, 1):
        best = None
        for v, _, a, b in sorted((c for c in curve if c[0] * side > 0), key=lambda t: abs(t[0])):
            if not (a if index == 0 else b):
                break
            best = v
        out.append(best)
    return out[0], out[1]


def seed_curve(curve: list) -> list:
    """The noise_seeds curve reduced over the seeds, per noise scale: ``(scale, seeds, [(min_x,
    max_x), (min_y, max_y)], a on every seed, b on every seed, [mean_x, mean_y])``."""
    out = []
    for scale in sorted({v[0] for v, *_ in curve}):
        cs = [c for c in curve if c[0][0] == scale]
        spans, means = [], []
        for i in range(2):
            p = [c[1][i] for c in cs if c[1][i] is not None]
            spans.append((min(p), max(p)) if p else None)
            means.append(sum(p) / len(p) if p else None)
        out.append((scale, [c[0][1] for c in cs], spans, all(c[2] for c in cs), all(c[3] for c in cs), means))
    return out


def _rel(mj: float | None, pb: float | None) -> float | None:
    if mj is None or pb is None or pb == 0:
        return None
    return (mj - pb) / pb


def _mark(rel: float | None) -> str:
    return "" if rel is None or abs(rel) <= DISAGREEMENT else "**"


def _fmt(p: float | None, rel: float | None = None) -> str:
    if p is None:
        return "-"
    m = _mark(rel)
    return f"{m}{p:.3f}{m}"


def _diff_cell(rels: dict[str, float | None]) -> str:
    out = [f"{ax}: {rel * 100:+.0f} %" for ax, rel in rels.items() if rel is not None and abs(rel) > DISAGREEMENT]
    return ", ".join(out) if out else "no"


def side_by_side(knob: str, curves: dict[str, list], rms: dict[str, dict] | None = None) -> list[str]:
    """Both engines' peaks per knob value (PyBullet, MuJoCo), the relative difference of MuJoCo
    from PyBullet marked ``**`` where it exceeds 10 %, and (a), (b) per engine; with ``rms``
    (engine -> :func:`tracking`) the worst cases' commanded-vs-measured ZMP RMS during the push."""
    pb = {v: rest for v, *rest in curves["pybullet"]}
    mj = {v: rest for v, *rest in curves["mujoco"]}
    extra = " cmd-vs-meas RMS in the push x, PyBullet / MuJoCo [mm] | same, y |" if rms else ""
    lines = [f"| {KNOBS[knob][1]} | wc x PyBullet | wc x MuJoCo | wc y PyBullet | wc y MuJoCo | "
             "(a) PyBullet / MuJoCo | (b) PyBullet / MuJoCo | engines differ > 10 % |" + extra,
             "|---|---|---|---|---|---|---|---|" + ("---|---|" if rms else "")]

    def mm(engine: str, v: Any, i: int) -> str:
        x = (rms or {}).get(engine, {}).get(v, [None, None])[i]
        return "-" if x is None else f"{x * 1e3:.2f}"
    yn = {True: "yes", False: "no", None: "-"}
    for v in sorted(set(pb) | set(mj), key=lambda x: (isinstance(x, str), x)):
        p, m = pb.get(v), mj.get(v)
        rels = {ax: _rel(m[0][i] if m else None, p[0][i] if p else None) for i, ax in enumerate("xy")}
        cells = []
        for i, ax in enumerate("xy"):
            cells += [_fmt(p[0][i] if p else None), _fmt(m[0][i] if m else None, rels[ax])]
        lines.append(f"| {v} | " + " | ".join(cells) +
                     f" | {yn[p[1] if p else None]} / {yn[m[1] if m else None]}"
                     f" | {yn[p[2] if p else None]} / {yn[m[2] if m else None]} | {_diff_cell(rels)} |" +
                     ("".join(f" {mm('pybullet', v, i)} / {mm('mujoco', v, i)} |" for i in (0, 1)) if rms else ""))
    return lines


def _span(s: tuple[float, float] | None) -> str:
    return "-" if s is None else f"{s[0]:.3f}-{s[1]:.3f}"


def _unseeded(knob: str) -> str:
    """The knob a ``*_seeds`` store repeats over seeds (its label names the axis)."""
    return {"noise_seeds": "noise", "nominal_delay_seeds": "nominal_delay"}.get(knob, knob)


def seed_side_by_side(curves: dict[str, list], label: str = "noise [x nominal]") -> list[str]:
    """noise_seeds on both engines: min-max over the seeds per noise scale, (a) and (b) on every
    seed; engines marked where the seed means differ by more than 10 %."""
    red = {e: {s[0]: s for s in seed_curve(c)} for e, c in curves.items()}
    lines = [f"| {label} | seeds | wc x PyBullet (min-max) | wc x MuJoCo (min-max) | wc y PyBullet (min-max) | "
             "wc y MuJoCo (min-max) | (a) every seed, PyBullet / MuJoCo | (b) every seed, PyBullet / MuJoCo | "
             "engines differ > 10 % (seed means) |", "|---|---|---|---|---|---|---|---|---|"]
    yn = {True: "yes", False: "no", None: "-"}
    for scale in sorted(set(red.get("pybullet", {})) | set(red.get("mujoco", {}))):
        p, m = red.get("pybullet", {}).get(scale), red.get("mujoco", {}).get(scale)
        seeds = sorted(set((p[1] if p else []) + (m[1] if m else [])))
        rels = {}
        cells = []
        for i, ax in enumerate("xy"):
            sp, sm = (p[2][i] if p else None), (m[2][i] if m else None)
            rels[ax] = _rel(m[5][i] if m else None, p[5][i] if p else None)
            cells += [_span(sp), _mark(rels[ax]) + _span(sm) + _mark(rels[ax])]
        lines.append(f"| {scale} | {', '.join(map(str, seeds))} | " + " | ".join(cells) +
                     f" | {yn[p[3] if p else None]} / {yn[m[3] if m else None]}"
                     f" | {yn[p[4] if p else None]} / {yn[m[4] if m else None]} | {_diff_cell(rels)} |")
    return lines


def margin_of(knob: str, curve: list) -> tuple[str, str]:
    """Criteria (a) and (b) as text: the largest value kept (signed knobs: both sides), or for
    a non-numeric knob the values that keep it."""
    if knob.endswith("_seeds"):
        red = [(s, None, a, b) for s, _, _, a, b, _ in seed_curve(curve)]
        return tuple(str(largest(red, i, True)) for i in (0, 1))  # type: ignore[return-value]
    if not all(isinstance(v, (int, float)) for v, *_ in curve):
        return tuple(", ".join(str(v) for v, *ok in curve if ok[i + 1]) or "none" for i in (0, 1))  # type: ignore
    if knob.startswith("com_offset"):
        neg = min((v for v, *_ in curve if v < 0), key=abs, default=None)
        pos = min((v for v, *_ in curve if v > 0), key=abs, default=None)
        out = []
        for i in (0, 1):
            lo, hi = largest_signed(curve, i)
            out.append(f"{lo if lo is not None else f'fails at {neg}'} / "
                       f"{f'+{hi}' if hi is not None else f'fails at +{pos}'}")
        return out[0], out[1]
    return str(largest(curve, 0, True)), str(largest(curve, 1, True))


def target_table(rows_by_target: dict[str, list[dict]]) -> list[str]:
    """The nominal-profile targets per engine over the seeds: per-seed values, min-max, met on
    every seed; MuJoCo's seed mean against PyBullet's, marked above 10 %."""
    lines = ["| target | engine | seeds | per seed | min-max | peak / sigma x; y (min-max) | min margin [mm] (min-max) | "
             "fell (any seed) | met on every seed | MuJoCo vs PyBullet (seed means) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for target, rows in rows_by_target.items():
        groups: dict = {}
        for r in rows:
            if r["status"] != "ok":
                continue
            groups.setdefault((_push_axis(r), r["engine"]), []).append(r)
        for axis in sorted({k[0] for k in groups}, key=lambda a: (a is None, a)):
            means = {}
            for engine, _ in ENGINES:
                rs = sorted(groups.get((axis, engine), []), key=lambda r: r["seed"])
                if not rs:
                    continue
                if target == "rectangle":
                    name = f"{axis} cmd-vs-measured RMS during the push [mm]"
                    vals = [r[f"zmp.{axis}.commanded_vs_measured_rms_pushes_m"] * 1e3 for r in rs]
                    met = [v <= RECTANGLE_RMS_TARGET_M * 1e3 for v in vals]
                    fmt = "{:.2f}"
                elif target == "worst_case":
                    name = f"{axis}: peak / sigma_{axis}"
                    vals = [peak_ratio(r, axis) for r in rs]
                    met = [v <= 1.0 and not r["zmp_left_support"] and not r["fell"] for v, r in zip(vals, rs)]
                    fmt = "{:.3f}"
                else:
                    name = "peak / sigma_y"
                    vals = [peak_ratio(r, "y") for r in rs]
                    met = [not r["fell"] for r in rs]
                    fmt = "{:.3f}"
                means[engine] = sum(vals) / len(vals)
                for ax in ([axis] if target == "rectangle" else ["x"] if target == "stand" else []):
                    means[(engine, ax)] = sum(peak_ratio(r, ax) for r in rs) / len(rs)
                compare = "-"
                if engine == "mujoco" and "pybullet" in means:
                    rel = _rel(means["mujoco"], means["pybullet"])
                    compare = f"{_mark(rel)}{rel * 100:+.1f} %{_mark(rel)}"
                    for key in [k for k in means if isinstance(k, tuple) and k[0] == "mujoco"]:
                        rel_p = _rel(means[key], means.get(("pybullet", key[1])))
                        if rel_p is not None:
                            compare += f"; peak {key[1]} {_mark(rel_p)}{rel_p * 100:+.1f} %{_mark(rel_p)}"
                margins = [r["min_support_margin_m"] * 1e3 for r in rs]
                peaks = "; ".join(_span((min(p), max(p))) for p in ([peak_ratio(r, ax) for r in rs] for ax in "xy"))
                lines.append(
                    f"| {TARGETS[target]}, {name} | {engine} | {', '.join(str(r['seed']) for r in rs)} | "
                    f"{', '.join(fmt.format(v) for v in vals)} | {fmt.format(min(vals))}-{fmt.format(max(vals))} | "
                    f"{peaks} | "
                    f"{min(margins):.1f}-{max(margins):.1f} | {'yes' if any(r['fell'] for r in rs) else 'no'} | "
                    f"{'yes' if all(met) else 'no'} | {compare} |")
    return lines


def store_provenance(rows: list[dict]) -> str:
    """Which engine(s) and code ran a store: the engines, the git commits and their finish times."""
    engines = sorted({r.get("engine") or "pybullet" for r in rows})
    commits = sorted({(r.get("code_git_commit") or "?")[:12] for r in rows})
    times = sorted(str(r["finished_at_utc"])[:16] for r in rows if r.get("finished_at_utc") is not None)
    span = f", finished {times[0]}-{times[-1][11:]} UTC" if times else ""
    pb = [r for r in rows if (r.get("engine") or "pybullet") == "pybullet"]
    anchors = sorted({"not recorded (before the key)" if r.get("sim.friction_anchor") is None
                      else ("on" if r["sim.friction_anchor"] else "off") for r in pb})
    anchor = f"; PyBullet friction anchor {', '.join(anchors)}" if pb else ""
    return f"(engine {', '.join(engines)}; code {', '.join(commits)}{span}{anchor}; {len(rows)} rows)"


def _plot_engines(knob: str, curves: dict[str, list], png_dir: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.6, 3.4))
    styles = {"pybullet": ("o-", 0.0), "mujoco": ("s--", 1.0)}
    colors = {"x": "tab:blue", "y": "tab:orange"}
    for engine, curve in curves.items():
        style, shift = styles[engine]
        if knob.endswith("_seeds"):
            red = seed_curve(curve)
            xs = [s[0] * (1 + 0.02 * (shift - 0.5)) for s in red]
            for i, name in enumerate("xy"):
                lo = [s[2][i][0] for s in red]
                hi = [s[2][i][1] for s in red]
                mid = [s[5][i] for s in red]
                ax.errorbar(xs, mid, yerr=[[max(0.0, m - a) for m, a in zip(mid, lo)], [max(0.0, b - m) for m, b in zip(mid, hi)]],
                            fmt=style, color=colors[name], capsize=3, label=f"{engine}, wc {name} (seed min-max)")
        else:
            xs = [v for v, *_ in curve]
            for i, name in enumerate("xy"):
                ax.plot(xs, [p[i] if p[i] is not None else float("nan") for _, p, *_ in curve], style,
                        color=colors[name], label=f"{engine}, 0.9 gamma worst case {name}")
    ax.axhline(1.0, color="k", lw=0.8, ls=":")
    ax.set_xlabel(KNOBS[_unseeded(knob)][1])
    ax.set_ylabel("peak ZMP error / sigma")
    ax.legend(fontsize=7)
    fig.tight_layout()
    png_dir.mkdir(parents=True, exist_ok=True)
    out = png_dir / f"margin_{knob}_engines.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def _plot_one(knob: str, store: str, curve: list, png_dir: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.2))
    xs = [v for v, *_ in curve]
    for i, name in enumerate(("x", "y")):
        ax.plot(xs, [p[i] if p[i] is not None else float("nan") for _, p, *_ in curve], "o-",
                label=f"0.9 gamma worst case, {name}")
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_xlabel(KNOBS[knob][1])
    ax.set_ylabel("peak ZMP error / sigma")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png_dir.mkdir(parents=True, exist_ok=True)
    fig.savefig(png_dir / f"margin_{store[len('realism_'):]}.png", dpi=110)
    plt.close(fig)


def _check_engine(rows: list[dict], engine: str, store: Path) -> None:
    wrong = {r.get("engine") for r in rows if (r.get("engine") or "pybullet") != engine}
    if wrong:
        raise SystemExit(f"error: {store}: expected engine {engine}, found rows of {sorted(map(str, wrong))}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", help="directory holding out/realism_<knob>[_mujoco] stores")
    ap.add_argument("--png", help="write the peak / sigma curves here")
    a = ap.parse_args()
    from wholebody.campaign.store import read_results

    root = Path(a.root)
    summary: list[tuple[str, str, tuple[str, str]]] = []
    for knob in KNOBS:
        curves: dict[str, list] = {}
        rms: dict[str, dict] = {}
        for engine, suffix in ENGINES:
            d = root / f"realism_{knob}{suffix}"
            if not (d / "results.parquet").exists():
                continue
            rows = read_results(d).to_pylist()
            _check_engine(rows, engine, d)
            label = KNOBS[knob][1] + (", MuJoCo" if suffix else "")
            lines, curve = table(knob, rows, label)
            curves[engine] = curve
            rms[engine] = tracking(knob, rows)
            print(f"\n### {knob}{suffix}\n\n{store_provenance(rows)}\n")
            print("\n".join(lines))
            numeric = all(isinstance(v, (int, float)) for v, *_ in curve)
            if numeric and not knob.startswith("com_offset"):
                print(f"\nlargest value keeping (a): {largest(curve, 0, True)}; (b): {largest(curve, 1, True)}")
            if knob.endswith("_seeds"):
                print(f"\n| {KNOBS[_unseeded(knob)][1]} | seeds | wc x peak / sigma_x (min-max) | wc y peak / sigma_y (min-max) | "
                      "(a) on every seed | (b) on every seed |\n|---|---|---|---|---|---|")
                for scale, seeds, spans, ok_a, ok_b, _ in seed_curve(curve):
                    print(f"| {scale} | {', '.join(map(str, seeds))} | {_span(spans[0])} | {_span(spans[1])} | "
                          f"{'yes' if ok_a else 'no'} | {'yes' if ok_b else 'no'} |")
            summary.append((knob, engine, margin_of(knob, curve)))
            if a.png and numeric:
                _plot_one(knob, f"realism_{knob}{suffix}", curve, Path(a.png))
        if len(curves) == 2:
            print(f"\n### {knob}: PyBullet and MuJoCo\n")
            print("\n".join(seed_side_by_side(curves, KNOBS[_unseeded(knob)][1]) if knob.endswith("_seeds")
                             else side_by_side(knob, curves, rms)))
            if a.png and (knob.endswith("_seeds") or all(isinstance(v, (int, float)) for v, *_ in curves["pybullet"])):
                _plot_engines(knob, curves, Path(a.png))
    if summary:
        print("\n### margins per engine\n\n| knob | engine | (a) largest value | (b) largest value |\n|---|---|---|---|")
        for knob, engine, (ma, mb) in summary:
            print(f"| {knob} | {engine} | {ma} | {mb} |")
    targets = {}
    for t in TARGETS:
        d = root / f"realism_targets_{t}_seeds"
        if (d / "results.parquet").exists():
            targets[t] = read_results(d).to_pylist()
            print(f"\nrealism_targets_{t}_seeds {store_provenance(targets[t])}")
    if targets:
        print("\n### nominal-profile targets on three seeds, both engines\n")
        print("\n".join(target_table(targets)))


if __name__ == "__main__":
    main()
