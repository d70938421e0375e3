"""Contact events and support phases from a run's recorded contact flags (``contact_left``,
``contact_right``): touchdowns, lift-offs, uninterrupted stretches, single / double support masks."""

from __future__ import annotations

import numpy as np


def rising_edges(flag: np.ndarray) -> np.ndarray:
    """Sample indices where a boolean series turns True (a touchdown in a contact flag)."""
    f = np.asarray(flag, dtype=bool)
    return np.flatnonzero(f[1:] & ~f[:-1]) + 1


def touchdowns(ts: dict) -> np.ndarray:
    """Sorted sample indices where either foot's recorded contact flag turns on."""
    return np.sort(np.concatenate([rising_edges(ts["contact_left"]), rising_edges(ts["contact_right"])]))


def falling_edges(flag: np.ndarray) -> np.ndarray:
    """Sample indices where a boolean series turns False (a lift-off in a contact flag)."""
    f = np.asarray(flag, dtype=bool)
    return np.flatnonzero(f[:-1] & ~f[1:]) + 1


def true_runs(flag: np.ndarray) -> list[tuple[int, int]]:
    """The stretches where a boolean series is True without interruption, as (first, end) sample
    index pairs (end exclusive; a series True at its start or end gives a stretch from 0 or to N)."""
    e = np.flatnonzero(np.diff(np.concatenate([[0], np.asarray(flag, dtype=bool).astype(int), [0]])))
    return list(zip(e[::2], e[1::2]))


def support_phase_masks(ts: dict, start_s: float) -> dict:
    """Masks (and segment labels) of the samples after ``start_s``: 'single' (one foot in
    contact), 'double' (both), 'all'; each contiguous stretch of a phase is one segment."""
    t = ts["time_s"]
    cl, cr = ts["contact_left"].astype(bool), ts["contact_right"].astype(bool)
    late = t >= start_s
    out = {}
    for name, m in (("single", late & (cl ^ cr)), ("double", late & cl & cr), ("all", late)):
        seg = np.cumsum(np.concatenate(([0], (m[1:] != m[:-1]).astype(int))))
        out[name] = (m, seg)
    return out
