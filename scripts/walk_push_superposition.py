"""Is the walk's peak against the push timing the walk's own error plus the LIPM's push response?
(issue 10, docs/contact.md "The walk's peak against the push timing").

Hypothesis, per engine: for a push starting at t0,

    peak(t0) ~ max_t | e_walk(t) + e_push(t - t0) |

with e_walk the full body's measured-minus-reference ZMP y of the walk WITHOUT the push
(``walk_8_steps_lateral_push`` with ``pushes: []``, oracle sensing, default physics; one run per
engine) and e_push the LIPM's response to the push under law (6) with the certified K
(``scripts/walk_push_lipm_bound.py``'s :func:`lipm_walk_push`; measured - reference ZMP is
u - mu = -z on the LIPM). The error dynamics (7) are time-invariant, so e_push is one signal moved
to t0. The median prediction applies the 11 ms running median
(:func:`wholebody.analysis.zmp_jumps.running_median`) to the sum, as the scan applies it to the
pushed run's error. With ``--compare`` the predictions are set against the scan's measured raw and
median peaks read from the table of docs/contact.md (``scripts/walk_push_timing_scan.py``).

    nice -n 10 python scripts/walk_push_superposition.py --compare
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
DOCS = HERE.parent / "docs" / "contact.md"
SCAN_HEADER = "| push start [s] | PyBullet raw peak y / sigma_y"


def superposed_peak(e_walk_m: np.ndarray, push_response_m: np.ndarray, start_index: int,
                    median_width: int | None = None) -> tuple[float, int]:
    """max_k |e_walk[k] + r[k - start_index]| and its index k, r the push response from its onset
    (r[j] for j >= 0, zero before the onset and after its last sample; samples past the end of
    e_walk are dropped). NaN samples of e_walk (no contact) are skipped. With ``median_width`` the
    running median of that width is applied to the sum (NaN taken as 0, as the scan does) before
    the peak."""
    e = np.asarray(e_walk_m, dtype=float)
    r = np.asarray(push_response_m, dtype=float)
    if start_index < 0:
        raise ValueError(f"superposed_peak: start_index must be >= 0, got {start_index}")
    s = e.copy()
    stop = min(e.size, start_index + r.size)
    if stop > start_index:
        s[start_index:stop] += r[: stop - start_index]
    if median_width is not None:
        from wholebody.analysis.zmp_jumps import running_median

        s = running_median(np.where(np.isfinite(s), s, 0.0), median_width)
    k = int(np.nanargmax(np.abs(s)))
    return float(abs(s[k])), k


def _lipm_bound():
    spec = importlib.util.spec_from_file_location("walk_push_lipm_bound", HERE / "walk_push_lipm_bound.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def lipm_push_response() -> tuple[np.ndarray, float, float]:
    """The LIPM's measured-minus-reference ZMP y (= -z) from the push onset on [m], the scenario's
    push start [s] and sigma_y [m]."""
    r = _lipm_bound().lipm_walk_push()
    k0 = int(np.flatnonzero(r["force_n"] != 0.0)[0])
    return -np.asarray(r["z_walk_push_m"])[k0:], k0 * 1e-3, r["sigma_y_m"]


def walk_without_push(engine: str) -> tuple[np.ndarray, np.ndarray, float]:
    """The full body's walk without the push on ``engine``: time [s], measured - reference ZMP y
    [m] and the run's sigma_y [m]."""
    from engine_gaps.library import LIBRARY, WALKS
    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import scenario_to_dict, validate_scenario, with_engine

    data = scenario_to_dict(load_scenario(LIBRARY / f"{WALKS['0 ms']}.yaml"))
    data["pushes"] = []
    result = run_scenario(with_engine(validate_scenario(data), engine))
    ts = result.timeseries
    return ts["time_s"], ts["zmp_contacts_m"][:, 1] - ts["zmp_ref_m"][:, 1], result.summary["zmp"]["y"]["sigma_m"]


def scan_table(path: Path = DOCS) -> dict[tuple[str, float], tuple[float, float, float]]:
    """The scan's measured (raw peak / sigma_y, median peak / sigma_y, raw peak time [s]) per
    (engine, push start) from the table of docs/contact.md."""
    lines = path.read_text().splitlines()
    i = next(j for j, line in enumerate(lines) if line.startswith(SCAN_HEADER))
    out = {}
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        c = [x.strip() for x in line.strip("|").split("|")]
        num = [float(re.sub(r"[*]|\(.*", "", x)) for x in (c[0], c[1], c[2], c[6], c[7])]
        at = [float(re.search(r"\(([0-9.]+)\)", x).group(1)) for x in (c[1], c[6])]
        out[("pybullet", num[0])] = (num[1], num[2], at[0])
        out[("mujoco", num[0])] = (num[3], num[4], at[1])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--compare", action="store_true", help="against the scan table of docs/contact.md")
    ap.add_argument("--detail", default="3.50,3.52,3.54", help="push starts [s] to split at the peak")
    args = ap.parse_args()
    from wholebody.analysis.zmp_jumps import running_median

    resp, t_push, sigma_lipm = lipm_push_response()
    kr = int(np.argmax(np.abs(resp)))
    print(f"LIPM push response: peak {resp[kr] * 1e3:+.2f} mm = {abs(resp[kr]) / sigma_lipm:.4f} sigma_y, "
          f"{kr} ms after the onset (scenario's push at {t_push:.3f} s)")
    table = scan_table() if args.compare else {}
    starts = sorted({t for (_, t) in table}) or [round(3.50 + 0.01 * i, 3) for i in range(81)]
    detail = [float(x) for x in args.detail.split(",") if x]
    for engine in [e.strip() for e in args.engines.split(",")]:
        t, e_walk, sigma = walk_without_push(engine)
        med_walk = running_median(np.where(np.isfinite(e_walk), e_walk, 0.0))
        kq, km = int(np.nanargmax(np.abs(e_walk))), int(np.argmax(np.abs(med_walk)))
        print(f"\n{engine}: walk without the push: raw peak {abs(e_walk[kq]) / sigma:.3f} sigma_y at {t[kq]:.3f} s, "
              f"11 ms median peak {abs(med_walk[km]) / sigma:.3f} at {t[km]:.3f} s (sigma_y {sigma * 1e3:.1f} mm)")
        print("| push start [s] | predicted raw (at [s]) | measured raw | predicted median (at [s]) | measured median | "
              "median: predicted - measured |")
        print("|---|---|---|---|---|---|")
        d_raw, d_med = [], []
        for t0 in starts:
            k0 = int(round(t0 / 1e-3))
            pr, kr_ = superposed_peak(e_walk, resp, k0)
            pm, km_ = superposed_peak(e_walk, resp, k0, median_width=11)
            meas = table.get((engine, t0))
            if meas:
                d_raw.append(pr / sigma - meas[0])
                d_med.append(pm / sigma - meas[1])
            m_raw = f"{meas[0]:.3f}" if meas else "-"
            m_med = f"{meas[1]:.3f}" if meas else "-"
            dm = f"{d_med[-1]:+.3f}" if meas else "-"
            print(f"| {t0:.3f} | {pr / sigma:.3f} ({t[kr_]:.3f}) | {m_raw} | {pm / sigma:.3f} ({t[km_]:.3f}) | "
                  f"{m_med} | {dm} |")
        if d_med:
            dr, dmv = np.array(d_raw), np.array(d_med)
            print(f"{engine}, {dmv.size} timings: median peak predicted - measured: max |.| {np.max(np.abs(dmv)):.3f}, "
                  f"RMS {np.sqrt(np.mean(dmv ** 2)):.3f}, mean {np.mean(dmv):+.3f} sigma_y; raw: max |.| "
                  f"{np.max(np.abs(dr)):.3f}, RMS {np.sqrt(np.mean(dr ** 2)):.3f}, mean {np.mean(dr):+.3f}")
            alphas = np.round(np.arange(0.80, 1.101, 0.01), 2)
            rms = [np.sqrt(np.mean([(superposed_peak(e_walk, a * resp, int(round(t0 / 1e-3)), 11)[0] / sigma
                                     - table[(engine, t0)][1]) ** 2 for t0 in starts])) for a in alphas]
            ib = int(np.argmin(rms))
            best = {t0: superposed_peak(e_walk, alphas[ib] * resp, int(round(t0 / 1e-3)), 11)[0] / sigma
                    - table[(engine, t0)][1] for t0 in starts}
            off = ", ".join(f"{t0:.2f} s {d:+.3f}" for t0, d in best.items() if abs(d) > 0.05) or "none"
            print(f"{engine}: the LIPM response scaled by {alphas[ib]:.2f} (grid 0.80-1.10) fits the median peaks best: "
                  f"RMS {rms[ib]:.3f}, max |.| {max(abs(d) for d in best.values()):.3f} sigma_y "
                  f"(scale 1.00: RMS {rms[int(np.flatnonzero(alphas == 1.0)[0])]:.3f}); off by > 0.05 there: {off}")
        for t0 in detail:
            k0 = int(round(t0 / 1e-3))
            pr, k = superposed_peak(e_walk, resp, k0)
            marks = [("predicted", k)]
            if (engine, t0) in table:
                marks.append(("measured", int(round(table[(engine, t0)][2] / 1e-3))))
            for name, kk in marks:
                j = kk - k0
                push = resp[j] if 0 <= j < resp.size else 0.0
                print(f"  {engine} push at {t0:.3f} s, {name} raw peak time {t[kk]:.3f} s: walk {e_walk[kk] * 1e3:+.2f} mm "
                      f"({e_walk[kk] / sigma:+.3f} sigma_y; its 11 ms median {med_walk[kk] / sigma:+.3f}) + LIPM push "
                      f"{push * 1e3:+.2f} mm ({push / sigma:+.3f}, {j} ms after the onset) = "
                      f"{(e_walk[kk] + push) / sigma:+.3f} sigma_y")


if __name__ == "__main__":
    main()
