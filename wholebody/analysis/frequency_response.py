"""Closed-loop frequency-response estimate from a multisine excitation (docs/engines.md, the measured
plant; scripts/plant_response.py --dither): least-squares phasors at the excitation's frequencies and
the indirect estimate P = Y / U."""

from __future__ import annotations

import numpy as np


def fit_sinusoids(y: np.ndarray, t_s: np.ndarray, freqs_hz: np.ndarray, mask: np.ndarray | None = None,
                  segments: np.ndarray | None = None) -> np.ndarray:
    """Least-squares phasors of ``y`` at ``freqs_hz`` over the samples in ``mask``: y ~ sum_k
    Re(Y_k exp(i 2 pi f_k t)) + a constant and a linear trend per segment (``segments``: an integer
    label per sample, e.g. one per support phase, so windows that are not contiguous can be fitted
    together). Returns the complex amplitudes Y_k (same units as y)."""
    y = np.asarray(y, dtype=float)
    t = np.asarray(t_s, dtype=float)
    m = np.ones(len(y), dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    seg = np.zeros(len(y), dtype=int) if segments is None else np.asarray(segments, dtype=int)
    cols = []
    for f in freqs_hz:
        w = 2.0 * np.pi * f * t
        cols += [np.cos(w), -np.sin(w)]
    for s in np.unique(seg[m]):
        ind = (seg == s).astype(float)
        tc = t - np.mean(t[m & (seg == s)])
        cols += [ind, ind * tc]
    A = np.stack(cols, axis=1)[m]
    coef, *_ = np.linalg.lstsq(A, y[m], rcond=None)
    n = len(freqs_hz)
    return coef[0:2 * n:2] + 1j * coef[1:2 * n:2]


def frequency_response(r: np.ndarray, u: np.ndarray, y: np.ndarray, t_s: np.ndarray, freqs_hz: np.ndarray,
                       mask: np.ndarray | None = None, segments: np.ndarray | None = None) -> dict:
    """Indirect closed-loop estimate of the plant u -> y at ``freqs_hz``: both u (the input actually
    applied: excitation ``r`` plus the loop's reaction) and y are fitted against the excitation's
    frequencies and P = Y / U. Returns P, and U / R (how much of the excitation reached u)."""
    R = fit_sinusoids(r, t_s, freqs_hz, mask, segments)
    U = fit_sinusoids(u, t_s, freqs_hz, mask, segments)
    Y = fit_sinusoids(y, t_s, freqs_hz, mask, segments)
    return {"P": Y / U, "U_over_R": U / R, "R": R, "U": U, "Y": Y}
