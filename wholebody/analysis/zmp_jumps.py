"""CoP jumps in a measured ZMP series (a contact-set switch moves the CoP in one sample), the running
median that removes them, and the 500 Hz alternation of a commanded ZMP."""

from __future__ import annotations

import numpy as np


JUMP_M = 0.01
"""A one-sample change of the measured ZMP above this is a contact-set switch (a CoP jump)."""

MEDIAN_SAMPLES = 11
"""Running-median width (samples, 11 ms) that removes CoP jumps lasting a few samples."""


def one_sample_jumps(zmp_m: np.ndarray, threshold_m: float = JUMP_M) -> np.ndarray:
    """Indices k where abs(zmp[k] - zmp[k-1]) > ``threshold_m``."""
    z = np.asarray(zmp_m, dtype=float)
    return np.flatnonzero(np.abs(np.diff(z)) > threshold_m) + 1


def planar_jumps(zmp_m: np.ndarray, threshold_m: float = JUMP_M) -> np.ndarray:
    """Sorted indices k where either horizontal axis of ``zmp_m`` (N, >= 2) jumps by more than
    ``threshold_m`` in one sample (:func:`one_sample_jumps` on x and on y, united)."""
    z = np.asarray(zmp_m, dtype=float)
    return np.union1d(one_sample_jumps(z[:, 0], threshold_m), one_sample_jumps(z[:, 1], threshold_m))


def running_median(x: np.ndarray, width: int = MEDIAN_SAMPLES) -> np.ndarray:
    """Centered running median (edges: the nearest full window's values repeated by scipy)."""
    from scipy.ndimage import median_filter

    return median_filter(np.asarray(x, dtype=float), size=width, mode="nearest")


def command_cycle(u_m: np.ndarray, jump_m: float = JUMP_M) -> float:
    """Fraction of samples where the command reverses by more than ``jump_m`` both into and out of
    the sample (a period-2, i.e. 500 Hz at 1 ms, alternation)."""
    du = np.diff(np.asarray(u_m, dtype=float))
    rev = (du[:-1] * du[1:] < 0.0) & (np.abs(du[:-1]) > jump_m) & (np.abs(du[1:]) > jump_m)
    return float(np.mean(rev)) if rev.size else 0.0
