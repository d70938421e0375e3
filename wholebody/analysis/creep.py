"""A loaded foot's creep on the floor from the recorded soles and floor forces: per stance, and the
viscous creep law v_sole = c F_t fitted and integrated."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from wholebody.analysis.contact_phases import falling_edges, rising_edges, true_runs


def stance_creep(ts: dict, loaded_n: float = 200.0) -> list[dict]:
    """Per stance (a foot's contact stretch) while its normal force exceeds ``loaded_n``: the sole's
    largest horizontal displacement from its first such sample (mm) and the largest friction ratio
    abs(F_t) / F_n there; the touchdown time (s)."""
    out = []
    t = ts["time_s"]
    for side in ("left", "right"):
        c = np.asarray(ts[f"contact_{side}"], dtype=bool)
        sole, f = ts[f"sole_{side}_m"][:, :2], ts[f"force_{side}_n"]
        ons = rising_edges(c)
        offs = falling_edges(c)
        for a in ons:
            later = offs[offs > a]
            b = int(later[0]) if later.size else len(c)
            k = np.flatnonzero(f[a:b, 2] > loaded_n) + a
            if k.size < 2:
                continue
            d = np.linalg.norm(sole[k] - sole[k[0]], axis=1)
            ratio = np.hypot(f[k, 0], f[k, 1]) / f[k, 2]
            out.append({"side": side, "touchdown_s": float(t[a]), "creep_mm": 1e3 * float(d.max()),
                        "max_ratio": float(ratio.max())})
    return sorted(out, key=lambda r: r["touchdown_s"])


def heavy_stretches(ts: dict, creep_n: float = 200.0, skip_s: float = 0.02, min_s: float = 0.1) -> Iterator[tuple[str, int, int]]:
    """(side, first, end) sample ranges where a foot carries more than ``creep_n`` without
    interruption for at least ``min_s``, their first ``skip_s`` (the landing's slide) left out."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    for side in ("left", "right"):
        heavy = np.asarray(ts[f"force_{side}_n"], dtype=float)[:, 2] > creep_n
        for a, b in true_runs(heavy):
            if (b - a) * dt >= min_s:
                yield side, a + int(round(skip_s / dt)), b


def creep_law_fit(ts: dict, creep_n: float = 200.0, settle_s: float = 0.3) -> float:
    """The viscous creep law v_sole = c F_t (sole velocity [m/s] against the floor's horizontal
    force on that foot [N], both axes, one scalar c [m/s/N]) fitted by least squares over the
    samples of :func:`heavy_stretches` after ``settle_s``."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    vs, fs = [], []
    for side, a, b in heavy_stretches(ts, creep_n):
        a = max(a, int(round(settle_s / dt)) + 1)
        if b - a < 2:
            continue
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[a - 1:b, :2]
        vs.append(np.diff(p, axis=0) / dt)
        fs.append(np.asarray(ts[f"force_{side}_n"], dtype=float)[a:b, :2])
    v, f = np.vstack(vs), np.vstack(fs)
    return float(np.sum(v * f) / np.sum(f * f))


def creep_law_predict(ts: dict, c_m_per_s_n: float, creep_n: float = 200.0) -> list[dict]:
    """Per stretch of :func:`heavy_stretches`: the sole's measured largest horizontal distance
    from its first sample and the same for the displacement the law integrates (sum of c F_t dt),
    and both end displacements (mm)."""
    t = ts["time_s"]
    dt = float(t[1] - t[0])
    out = []
    for side, a, b in heavy_stretches(ts, creep_n):
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[a:b, :2]
        meas = p - p[0]
        pred = np.concatenate([[np.zeros(2)], np.cumsum(c_m_per_s_n * np.asarray(ts[f"force_{side}_n"], dtype=float)[a + 1:b, :2] * dt, axis=0)])
        out.append({"side": side, "start_s": float(t[a]), "end_s": float(t[b - 1]),
                    "measured_mm": 1e3 * float(np.hypot(*meas.T).max()), "predicted_mm": 1e3 * float(np.hypot(*pred.T).max()),
                    "measured_end_mm": 1e3 * meas[-1], "predicted_end_mm": 1e3 * pred[-1]})
    return out
