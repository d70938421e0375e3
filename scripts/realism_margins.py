#!/usr/bin/env python
"""Issue 12 margins from the realism campaigns (scripts/campaigns/realism_*.yaml): per knob value,
the 0.9 gamma worst case on x and y (peak ZMP error / sigma, ZMP inside) and standing 5 s; the
largest value keeping (a) both worst cases inside with peak <= sigma, (b) standing; curves of
peak / sigma against the knob (PNG).

Usage (after `wholebody sweep scripts/campaigns/realism_K.yaml --out out/realism_K` per knob K):
    python scripts/realism_margins.py out --png docs/realism
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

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
    "delay_mujoco": ("sensing.delay_ms", "delay [ms] (oracle, MuJoCo)"),
    "nominal_delay_mujoco": ("sensing.delay_ms", "delay [ms] (estimated, nominal noise, MuJoCo)"),
    "noise_seeds": ("sensing.noise.scale", "noise [x nominal], seed (estimated, no delay)"),
    "payload": ("payload", "payload at the torso [kg]"),
    "model_scale": ("model_error", "controller's LIPM model"),
}


def _value(row: dict, knob: str):
    raw = row[f"grid.{KNOBS[knob][0]}"]
    if knob == "noise_seeds":
        return (raw, row["grid.seed"])
    if knob.startswith("com_offset"):
        return json.loads(raw)[0] if isinstance(raw, str) else raw[0]
    if knob == "payload":
        return (json.loads(raw) if isinstance(raw, str) else raw)["mass_kg"]
    if knob == "model_scale":
        d = json.loads(raw) if isinstance(raw, str) else raw
        return ", ".join(f"{k} {v:g}" for k, v in d.items())
    return raw


def _case(row: dict) -> str:
    pushes = json.loads(row["grid.pushes"]) if isinstance(row["grid.pushes"], str) else row["grid.pushes"]
    return "stand" if not pushes else f"wc{pushes[0]['axis']}"


def table(knob: str, rows: list[dict]) -> tuple[list[str], list]:
    by: dict = {}
    for r in rows:
        if r["status"] != "ok":
            continue
        by.setdefault(_value(r, knob), {})[_case(r)] = r
    lines = [f"| {KNOBS[knob][1]} | wc x peak / sigma_x | wc x ZMP inside | wc y peak / sigma_y | wc y ZMP inside | "
             "(a) holds | standing 5 s | (b) holds |", "|---|---|---|---|---|---|---|---|"]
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
            ratio = r[f"zmp.{ax}.peak_error_m"] / r[f"zmp.{ax}.sigma_m"]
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


def largest(curve: list, index: int, numeric: bool):
    """The largest knob value with every value of the same sign up to it passing (numeric knobs)."""
    if not numeric:
        return None
    best = None
    for v, _, a, b in sorted(curve, key=lambda t: abs(t[0])):
        if not (a if index == 0 else b):
            break
        best = v
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", help="directory holding out/realism_<knob> stores")
    ap.add_argument("--png", help="write the peak / sigma curves here")
    a = ap.parse_args()
    from wholebody.campaign.store import read_results

    for knob in KNOBS:
        d = Path(a.root) / f"realism_{knob}"
        if not (d / "results.parquet").exists():
            continue
        rows = read_results(d).to_pylist()
        lines, curve = table(knob, rows)
        print(f"\n### {knob}\n")
        print("\n".join(lines))
        numeric = all(isinstance(v, (int, float)) for v, *_ in curve)
        if numeric and not knob.startswith("com_offset"):
            print(f"\nlargest value keeping (a): {largest(curve, 0, True)}; (b): {largest(curve, 1, True)}")
        if knob == "noise_seeds":  # per noise scale over the seeds: the worst peak, (a) and (b) on every seed
            print("\n| noise [x nominal] | seeds | wc x peak / sigma_x (min-max) | wc y peak / sigma_y (min-max) | "
                  "(a) on every seed | (b) on every seed |\n|---|---|---|---|---|---|")
            for scale in sorted({v[0] for v, *_ in curve}):
                cs = [c for c in curve if c[0][0] == scale]
                px = [c[1][0] for c in cs if c[1][0] is not None]
                py = [c[1][1] for c in cs if c[1][1] is not None]
                print(f"| {scale} | {', '.join(str(c[0][1]) for c in cs)} | {min(px):.3f}-{max(px):.3f} | "
                      f"{min(py):.3f}-{max(py):.3f} | {'yes' if all(c[2] for c in cs) else 'no'} | "
                      f"{'yes' if all(c[3] for c in cs) else 'no'} |")
        if a.png and numeric:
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
            Path(a.png).mkdir(parents=True, exist_ok=True)
            fig.savefig(Path(a.png) / f"margin_{knob}.png", dpi=110)
            plt.close(fig)


if __name__ == "__main__":
    main()
