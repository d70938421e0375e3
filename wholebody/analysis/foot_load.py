"""What a foot's recorded load says: its loaded intervals (slip, landing slide, creep, friction ratio;
:mod:`wholebody.sim.contact_metrics`' definitions) and an error split by that load."""

from __future__ import annotations

import numpy as np

from wholebody.analysis.contact_phases import true_runs


def loaded_intervals(ts: dict, weight_n: float, planned: dict | None = None, creep_n: float = 200.0) -> list[dict]:
    """Per loaded interval of each foot (normal force above 5 % of ``weight_n`` without
    interruption, :mod:`wholebody.sim.contact_metrics`' definition): start / end (s), the slip (the
    sole's largest horizontal distance from where it was at the start, mm; the summary's
    ``max_slip_m`` is the largest of these) and its time (ms after the start), the part of it
    reached while the foot carried less than ``creep_n`` (the displacement at the last sample
    before the load first exceeds ``creep_n``, mm: the landing's slide) and the creep after it
    (largest distance from the sole's position there over the samples above ``creep_n``, mm),
    the largest friction ratio abs(F_t) / F_n (the summary's ``peak_friction_ratio`` is the
    largest), its time (ms after the start and before the end), the normal force there (N), the
    largest ratio over the samples above ``creep_n`` and its time (s), and,
    with ``planned`` (per side the plan's contact flags), the ms from the nearest planned
    touchdown or lift-off of that foot to the peak ratio (negative: before it)."""
    t = ts["time_s"]
    n = len(t)
    dt = float(t[1] - t[0]) if n > 1 else 1e-3
    out = []
    for side in ("left", "right"):
        f = np.asarray(ts[f"force_{side}_n"], dtype=float)
        p = np.asarray(ts[f"sole_{side}_m"], dtype=float)[:, :2]
        loaded = f[:, 2] > 0.05 * weight_n
        events = np.array([], dtype=int)
        if planned is not None:
            c = np.asarray(planned[side][:n], dtype=bool)
            events = np.flatnonzero(c[1:] != c[:-1]) + 1
        for a, b in true_runs(loaded):
            d = np.hypot(*(p[a:b] - p[a]).T)
            ratio = np.hypot(f[a:b, 0], f[a:b, 1]) / f[a:b, 2]
            kd, kr = int(np.argmax(d)), int(np.argmax(ratio))
            heavy = np.flatnonzero(f[a:b, 2] > creep_n)
            heavy_ratio = float(ratio[heavy].max()) if heavy.size else float("nan")
            heavy_ratio_s = float(t[a + heavy[int(np.argmax(ratio[heavy]))]]) if heavy.size else float("nan")
            if heavy.size:
                landing = float(d[max(heavy[0] - 1, 0)])
                creep = float(np.max(np.hypot(*(p[a + heavy] - p[a + heavy[0]]).T)))
            else:
                landing, creep = float(d.max()), 0.0
            row = {"side": side, "start_s": float(t[a]), "end_s": float(t[b - 1]), "slip_mm": 1e3 * float(d[kd]),
                   "slip_ms": int(round(kd * dt * 1e3)), "landing_mm": 1e3 * landing, "creep_mm": 1e3 * creep,
                   "ratio": float(ratio[kr]), "ratio_after_start_ms": int(round(kr * dt * 1e3)),
                   "ratio_before_end_ms": int(round((b - 1 - (a + kr)) * dt * 1e3)), "ratio_force_n": float(f[a + kr, 2]),
                   "ratio_from_event_ms": None, "heavy_ratio": heavy_ratio, "heavy_ratio_s": heavy_ratio_s}
            if events.size:
                e = events[np.argmin(np.abs(events - (a + kr)))]
                row["ratio_from_event_ms"] = int(round((a + kr - e) * dt * 1e3))
                row["event"] = "lift-off" if planned[side][e - 1] and not planned[side][e] else "touchdown"
            out.append(row)
    return sorted(out, key=lambda r: r["start_s"])


def rms_by_load(err_m: np.ndarray, load_n: np.ndarray, mask: np.ndarray, threshold_n: float = 200.0) -> dict:
    """The RMS of ``err_m`` over the samples of ``mask`` split by ``load_n`` below / at or above
    ``threshold_n``: (sample count, RMS [m]) each, NaN RMS for an empty part."""
    e, f, m = np.asarray(err_m, dtype=float), np.asarray(load_n, dtype=float), np.asarray(mask, dtype=bool)
    out = {}
    for name, part in (("below", m & (f < threshold_n)), ("above", m & (f >= threshold_n))):
        out[name] = (int(part.sum()), float(np.sqrt(np.mean(e[part] ** 2))) if part.any() else float("nan"))
    return out
