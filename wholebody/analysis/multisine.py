"""The dither of scripts/plant_response.py --dither: a multisine (one component per frequency,
Schroeder phases) with its frequencies."""

from __future__ import annotations

import numpy as np


FREQS_HZ = np.array([1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 22.0, 33.0, 47.0, 68.0, 100.0, 150.0, 220.0, 330.0, 470.0])
"""Dither frequencies (one multisine component each)."""


def dither_signal(t_s: np.ndarray, freqs_hz: np.ndarray, amplitude_m: float, low_amplitude_m: float,
                  start_s: float) -> np.ndarray:
    """The multisine: amplitude ``low_amplitude_m`` below 20 Hz, ``amplitude_m`` from 20 Hz, phases
    spread (Schroeder) so that the components do not add up at one instant; 0 before ``start_s``,
    a 0.1 s ramp after it."""
    t = np.asarray(t_s, dtype=float)
    out = np.zeros_like(t)
    n = len(freqs_hz)
    for i, f in enumerate(freqs_hz):
        a = low_amplitude_m if f < 20.0 else amplitude_m
        out += a * np.cos(2.0 * np.pi * f * (t - start_s) - np.pi * i * (i + 1) / n)
    return out * np.clip((t - start_s) / 0.1, 0.0, 1.0)
