"""A rectangle's response predicted from a measured step response by linear superposition, and the
RMS split into the onset and the rest."""

from __future__ import annotations

import numpy as np


def predict_rectangle(step_per_n: np.ndarray, force_n: float, samples: int, length: int | None = None) -> np.ndarray:
    """Linear superposition: the response to a rectangle of ``force_n`` lasting ``samples`` from a
    unit step response (index 0 = first pushed sample): force x (s(k) - s(k - samples)), over the
    pushed samples (``length`` None) or the first ``length`` samples (the falling edge included)."""
    s = np.asarray(step_per_n, dtype=float)
    n = samples if length is None else int(length)
    out = s[:n].copy()
    if n > samples:
        out[samples:] -= s[:n - samples]
    return force_n * out


def rms_split(e: np.ndarray, onset_samples: int = 10) -> tuple[float, float, float]:
    """RMS over all samples, the first ``onset_samples`` and the rest (m)."""
    e = np.asarray(e, dtype=float)
    r = lambda v: float(np.sqrt(np.mean(v ** 2)))  # noqa: E731
    return r(e), r(e[:onset_samples]), r(e[onset_samples:])
