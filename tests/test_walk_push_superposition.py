"""scripts/walk_push_superposition.py's core (docs/contact.md "The walk's peak against the push
timing"): the peak of the walk's own error plus the push response moved to the push start, on
synthetic signals whose answer is known by hand."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture(scope="module")
def superposed_peak(load_script):
    return load_script("walk_push_superposition").superposed_peak


def test_peaks_add_when_aligned_and_not_when_apart(superposed_peak):
    """Walk error: +3 at k = 50, -1 at k = 80 (NaN at k = 0, no contact); push response: a
    triangle peaking +2 10 samples after the onset. Onset at 40: 3 + 2 = 5 at k = 50. Onset at
    60: the push peak (+2 at k = 70) stays below the walk's 3 at k = 50. The response times -1.25
    with its onset at 70: -1 - 2.5 = -3.5 at k = 80, above the walk's 3."""
    e = np.zeros(120)
    e[0] = np.nan
    e[50], e[80] = 3.0, -1.0
    r = np.concatenate([np.linspace(0.0, 2.0, 11), np.linspace(1.8, 0.0, 10)])
    assert superposed_peak(e, r, 40) == (pytest.approx(5.0, abs=1e-12), 50)
    assert superposed_peak(e, r, 60) == (pytest.approx(3.0, abs=1e-12), 50)
    assert superposed_peak(e, -1.25 * r, 70) == (pytest.approx(3.5, abs=1e-12), 80)


def test_response_past_the_end_is_dropped(superposed_peak):
    """Onset at 115 of 120 samples: only r[0..4] (0, 0.2, ..., 0.8) is added."""
    e = np.zeros(120)
    r = np.linspace(0.0, 2.0, 11)
    assert superposed_peak(e, r, 115) == (pytest.approx(0.8, abs=1e-12), 119)


def test_median_removes_a_one_sample_spike(superposed_peak):
    """A one-sample +10 spike in the walk error is gone after the 11-sample running median; a
    constant 1.5 push response over 30 samples stays at 1.5."""
    e = np.zeros(200)
    e[100] = 10.0
    r = np.full(30, 1.5)
    assert superposed_peak(e, r, 20)[0] == pytest.approx(10.0)
    peak, k = superposed_peak(e, r, 20, median_width=11)
    assert peak == pytest.approx(1.5, abs=1e-12)
    assert 20 <= k < 50
    with pytest.raises(ValueError, match="start_index"):
        superposed_peak(e, r, -1)
