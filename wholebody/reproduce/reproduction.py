"""Reproduction of the paper's Section IV on the LIPM (Figs. 2-6, Tables II-III).

Everything runs on the discretized LIPM (4) of a :class:`~wholebody.params.RobotParams` with the
tracking law (6); the error obeys (7) and the ZMP error is z = K e (14).

* Reference (Fig. 2): :func:`wholebody.gait.plan_footsteps` (6 steps, feet of Table I) ->
  reference ZMP in the support region -> reference CoM satisfying (5) exactly.
* Worst case (Fig. 3): the disturbance (16) of l2 norm gamma and 2 gamma on each axis, timed so
  its peak falls in the middle of a single support.
* Random forces (Fig. 3 analog, many seeds): see :func:`random_force`; at gamma none may exceed
  sigma (Proposition 1), at 2 gamma some do.
* Tables II/III analog: the robust K and the H-infinity K_inf,1..4 (synthesised here), plus the
  paper's printed gains, under the two documented disturbances of :func:`table_disturbances`
  (the paper's Fig. 4 signal is not published).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..exceptions import ParameterError
from ..gait import com_reference, plan_footsteps, zmp_reference
from ..gait.zmp_reference import ZmpReference
from ..lipm import DiscreteLipm, discretize, simulate_tracking, zmp_error_response
from ..params import RobotParams
from ..synthesis import (energy_to_peak_gain, gamma_certified, hinf_norm, synthesize_hinf,
                        synthesize_robust, worst_case_disturbance)

PAPER_GAINS = {
    "K_x (paper)": [1.3457, 0.3587],
    "K_y (paper)": [1.5891, 0.4236],
    "K_inf,1 (paper)": [1.0736, 71.0503],
    "K_inf,2 (paper)": [1.3368, 13.5841],
    "K_inf,3 (paper)": [1.0656, 1.2533],
    "K_inf,4 (paper)": [2.5021, 0.6655],
}
"""The gains printed in Section IV (evaluated, never used as results)."""

AXES = ("x", "y")
TABLE_ENERGY_FRACTION = 0.9
"""The table disturbance has l2 norm 0.9 gamma_axis of the robust optimum."""


def random_force(rng: np.random.Generator, n_samples: int, dt_s: float, energy_l2: float) -> np.ndarray:
    """A random finite-energy force of ``n_samples`` samples with ||w||_2 = energy_l2.

    Sum of 1 to 3 pulses; each pulse has a random shape (rectangle, half-sine, or white noise
    smoothed by a random first-order filter), duration U(0.02, 1.5) s, start U(0, 60 % of the
    horizon) and sign; amplitudes U(0.2, 1) before the common normalisation.
    """
    t_total = n_samples * dt_s
    w = np.zeros(n_samples)
    for _ in range(int(rng.integers(1, 4))):
        dur = float(rng.uniform(0.02, 1.5))
        start = int(rng.uniform(0.0, 0.6 * t_total) / dt_s)
        n = max(2, min(int(dur / dt_s), n_samples - start))
        shape = int(rng.integers(0, 3))
        if shape == 0:
            p = np.ones(n)
        elif shape == 1:
            p = np.sin(np.pi * (np.arange(n) + 0.5) / n)
        else:
            alpha = math.exp(-dt_s / float(rng.uniform(0.005, 0.3)))
            noise = rng.normal(size=n)
            p = np.empty(n)
            acc = 0.0
            for i in range(n):
                acc = alpha * acc + (1 - alpha) * noise[i]
                p[i] = acc
        w[start:start + n] += float(rng.choice([-1.0, 1.0])) * float(rng.uniform(0.2, 1.0)) * p / np.linalg.norm(p)
    return energy_l2 * w / np.linalg.norm(w)


DISTURBANCES = ("push", "impacts")


def table_disturbances(time_s: np.ndarray, gamma: float, seed: int = 0) -> dict[str, np.ndarray]:
    """The two documented Tables II/III disturbances of one axis, each scaled to
    ||w||_2 = 0.9 gamma (inside the admissible bound of the robust controller):

    * ``push``: a half-sine push of 0.3 s starting at t = 4.45 s (single support 4.4-5.0 s)
      followed by a rectangular pull of 0.2 s at t = 5.25 s with half its amplitude;
    * ``impacts``: 10 short rectangular impacts (2-10 ms each, random signs, amplitudes U(0.5, 1)
      before scaling) at random instants in [4.0, 5.5) s, numpy default_rng(seed).
    """
    w = np.zeros(time_s.size)
    a = (time_s >= 4.45) & (time_s < 4.75)
    w[a] = np.sin(np.pi * (time_s[a] - 4.45) / 0.3)
    b = (time_s >= 5.25) & (time_s < 5.45)
    w[b] = -0.5
    rng = np.random.default_rng(seed)
    v = np.zeros(time_s.size)
    k0, k1 = np.searchsorted(time_s, 4.0), np.searchsorted(time_s, 5.5)
    for _ in range(10):
        d = int(rng.integers(2, 11))
        start = int(rng.integers(k0, k1 - d))
        v[start:start + d] += float(rng.choice([-1.0, 1.0])) * float(rng.uniform(0.5, 1.0))
    scale = TABLE_ENERGY_FRACTION * gamma
    return {"push": scale * w / np.linalg.norm(w), "impacts": scale * v / np.linalg.norm(v)}


@dataclass(frozen=True)
class AxisRun:
    """One closed-loop run on one axis: gain label, K, and the metrics of Tables II/III."""

    label: str
    K: np.ndarray
    com_error_inf_m: float
    com_error_l2_m: float
    zmp_error_inf_m: float
    inside_support: bool
    min_margin_m: float
    gamma_certified: float
    x: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)


@dataclass
class Reproduction:
    """All numbers of the reproduction (figures and tables are drawn from it)."""

    params: RobotParams
    lipm: DiscreteLipm
    ref: ZmpReference
    phi: dict
    robust: dict
    hinf: dict
    worst_case: dict
    random: dict
    table_w: dict
    tables: dict


def _margin(ref: ZmpReference, u: np.ndarray, i: int) -> np.ndarray:
    return np.minimum(u - ref.support_min_m[: u.size, i], ref.support_max_m[: u.size, i] - u)


def run_axis(lipm: DiscreteLipm, ref: ZmpReference, phi: np.ndarray, axis: str, label: str, K, w,
             sigma: float) -> AxisRun:
    """Simulate (4) + (6) on ``axis`` and compute ||c~||_inf, ||c~||_2 (discrete), ||z||_inf."""
    i = 0 if axis == "x" else 1
    mu = ref.zmp_m[:, i]
    run = simulate_tracking(lipm, K, phi, mu, w=w)
    c_err = run.e[:-1, 0]
    margin = _margin(ref, run.u, i)
    return AxisRun(label=label, K=np.asarray(K, dtype=float), com_error_inf_m=float(np.max(np.abs(c_err))),
                   com_error_l2_m=float(np.linalg.norm(c_err)), zmp_error_inf_m=float(np.max(np.abs(run.z))),
                   inside_support=bool(np.all(margin >= 0)), min_margin_m=float(np.min(margin)),
                   gamma_certified=gamma_certified(K, lipm, sigma), x=run.x, u=run.u)


def reproduce(params: RobotParams, n_seeds: int = 200, seed: int = 0) -> Reproduction:
    """Compute everything of Section IV on the LIPM of ``params`` (deterministic for a seed)."""
    if isinstance(n_seeds, bool) or not isinstance(n_seeds, int) or n_seeds < 1:
        raise ParameterError("n_seeds", f"must be an integer >= 1, got {n_seeds!r}")
    lipm = discretize(params)
    foot_l = params.foot_length_m or 2 * (params.sigma_x_m + 0.005)
    foot_w = params.foot_width_m or 2 * (params.sigma_y_m + 0.01)
    plan = plan_footsteps(foot_length_m=foot_l, foot_width_m=foot_w, step_width_m=max(0.18, foot_w + 0.04))
    ref = zmp_reference(plan, lipm.dt_s)
    phi = {axis: com_reference(ref.zmp_m[:, j], lipm) for j, axis in enumerate(AXES)}
    robust = {axis: synthesize_robust(params, axis) for axis in AXES}
    hinf = {o: synthesize_hinf(params, "x", o) for o in (1, 2, 3, 4)}
    n = ref.time_s.size

    # Fig. 3: worst case (16) at gamma and 2 gamma, peak in the single support 4.4-5.0 s.
    worst = {}
    for j, axis in enumerate(AXES):
        r = robust[axis]
        w_unit = worst_case_disturbance(r.K, lipm, 1.0)
        k_peak = int(round(4.7 / lipm.dt_s))
        start = k_peak - w_unit.size
        if start < 0:
            raise ParameterError("params", f"worst-case disturbance ({w_unit.size} samples) longer than the walk")
        runs = {}
        for scale in (1.0, 2.0):
            w = np.zeros(n)
            w[start:k_peak] = scale * r.gamma_certified * w_unit
            runs[scale] = (run_axis(lipm, ref, phi[axis], axis, f"worst case {scale:g} gamma", r.K, w, r.sigma_m), w)
        worst[axis] = {"k_peak": k_peak, "runs": runs}

    # Fig. 3 analog: random finite-energy forces at gamma and 2 gamma (error dynamics (7) only).
    rng = np.random.default_rng(seed)
    horizon = 6000
    rand = {}
    for axis in AXES:
        r = robust[axis]
        peaks: dict[float, list[float]] = {1.0: [], 2.0: []}
        for scale in (1.0, 2.0):
            for _ in range(n_seeds):
                w = random_force(rng, horizon, lipm.dt_s, scale * r.gamma_certified)
                peaks[scale].append(float(np.max(np.abs(zmp_error_response(lipm, r.K, w)))) / r.sigma_m)
        rand[axis] = {s: np.array(v) for s, v in peaks.items()}

    # Tables II/III analog, for each documented disturbance.
    table_w, tables = {}, {}
    for axis in AXES:
        r = robust[axis]
        gains = [("K (this, optimum)", r.K)]
        gains += [(f"K_inf,{o} (this)", hinf[o].K) for o in (1, 2, 3, 4)]
        gains += [(name, K) for name, K in PAPER_GAINS.items()
                  if not (axis == "x" and name.startswith("K_y")) and not (axis == "y" and name.startswith("K_x"))]
        for dist, w in table_disturbances(ref.time_s, r.gamma_certified, seed).items():
            table_w[(axis, dist)] = w
            tables[(axis, dist)] = [run_axis(lipm, ref, phi[axis], axis, name, K, w, r.sigma_m) for name, K in gains]
    return Reproduction(params=params, lipm=lipm, ref=ref, phi=phi, robust=robust, hinf=hinf, worst_case=worst,
                        random=rand, table_w=table_w, tables=tables)


# ----------------------------------------------------------------------------- output files
TABLE_HEADER = ["controller", "K", "||c~||_inf [m]", "||c~||_2 [m]", "||z||_inf [m]", "ZMP in support",
                "min margin [m]", "certified gamma"]


def _table_rows(runs: list[AxisRun]) -> list[list[str]]:
    return [[r.label, f"[{r.K[0]:.4f} {r.K[1]:.4f}]", f"{r.com_error_inf_m:.4f}", f"{r.com_error_l2_m:.4f}",
             f"{r.zmp_error_inf_m:.4f}", "yes" if r.inside_support else "NO", f"{r.min_margin_m:+.4f}",
             f"{r.gamma_certified:.1f}"] for r in runs]


def _markdown(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def summary_dict(rep: Reproduction) -> dict:
    """Machine-readable numbers of the reproduction (written as summary.json)."""
    out: dict = {"robot": rep.params.name, "axes": {}, "hinf": {}}
    for axis in AXES:
        r = rep.robust[axis]
        wc = rep.worst_case[axis]["runs"]
        rnd = rep.random[axis]
        out["axes"][axis] = {
            **r.as_dict(),
            "worst_case_peak_over_sigma": {f"{s:g}gamma": wc[s][0].zmp_error_inf_m / r.sigma_m for s in wc},
            "worst_case_inside_support": {f"{s:g}gamma": wc[s][0].inside_support for s in wc},
            "random_n_seeds": int(rnd[1.0].size),
            "random_max_peak_over_sigma": {f"{s:g}gamma": float(rnd[s].max()) for s in rnd},
            "random_fraction_exceeding_sigma": {f"{s:g}gamma": float(np.mean(rnd[s] > 1.0)) for s in rnd},
            "tables": {dist: [{"controller": t.label, "K": t.K.tolist(), "com_error_inf_m": t.com_error_inf_m,
                               "com_error_l2_m": t.com_error_l2_m, "zmp_error_inf_m": t.zmp_error_inf_m,
                               "inside_support": t.inside_support, "min_margin_m": t.min_margin_m,
                               "gamma_certified": t.gamma_certified} for t in rep.tables[(axis, dist)]]
                       for dist in DISTURBANCES},
        }
    for o, h in rep.hinf.items():
        paper_K = PAPER_GAINS[f"K_inf,{o} (paper)"]
        out["hinf"][str(o)] = {"K": h.K.tolist(), "hinf_norm": h.hinf_norm, "hinf_norm_certified": h.hinf_norm_certified,
                               "paper_K": paper_K, "paper_K_hinf_norm": hinf_norm(paper_K, rep.lipm, o),
                               "energy_to_peak_gain": energy_to_peak_gain(h.K, rep.lipm)}
    return out


def write_outputs(rep: Reproduction, out_dir: Path) -> list[Path]:
    """Write the tables (Markdown + CSV), summary.json and the figures (PNG) into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for axis, name in (("x", "table2_x"), ("y", "table3_y")):
        roman = "II" if axis == "x" else "III"
        parts = [f"# Table {roman} analog ({axis}-axis), robot {rep.params.name}, sigma_{axis} = "
                 f"{rep.robust[axis].sigma_m} m\n"]
        csv_rows = []
        for dist in DISTURBANCES:
            rows = _table_rows(rep.tables[(axis, dist)])
            parts.append(f"\n## Disturbance `{dist}` (reproduce.table_disturbances; ||w||_2 = "
                         f"{TABLE_ENERGY_FRACTION} gamma_{axis} = {np.linalg.norm(rep.table_w[(axis, dist)]):.1f})\n\n"
                         + _markdown(TABLE_HEADER, rows))
            csv_rows += [[dist] + row for row in rows]
        md = out_dir / f"{name}.md"
        md.write_text("".join(parts))
        with (out_dir / f"{name}.csv").open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(["disturbance"] + TABLE_HEADER)
            writer.writerows(csv_rows)
        written += [md, out_dir / f"{name}.csv"]
    summary = summary_dict(rep)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    written.append(out_dir / "summary.json")
    from .figures import draw_figures  # matplotlib, loaded late

    written += draw_figures(rep, out_dir)
    return written
