"""Fall detection: a typed outcome, not an exception (a fall is a result of a sweep).

A fall is declared at the first instant the trunk leans more than ``max_trunk_tilt_rad``
from vertical (default 30 deg; a rigid Talos posture tips past recovery at ~7 deg in x and
~10 deg in y, so a tilt of 30 deg is unrecoverable without stepping) or the base (root
frame) drops below ``min_base_height_ratio`` x its initial height (default 0.6: a collapse).
A transient foot lift that the robot recovers from is NOT a fall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FallCriteria:
    """Thresholds of the fall detector (documented in the module docstring)."""

    max_trunk_tilt_rad: float = math.radians(30.0)
    min_base_height_ratio: float = 0.6


@dataclass(frozen=True)
class FallOutcome:
    """Result of fall detection.

    Attributes:
        fell: True if a threshold was crossed.
        time_s: first instant it was crossed (None if no fall) [s].
        reason: ``"trunk_tilt"`` or ``"base_height"`` (None if no fall).
        max_trunk_tilt_rad: largest trunk tilt seen [rad].
        min_base_height_m: lowest base height seen [m].
    """

    fell: bool
    time_s: float | None
    reason: str | None
    max_trunk_tilt_rad: float
    min_base_height_m: float


class FallDetector:
    """Feed it every step; :meth:`outcome` gives the :class:`FallOutcome`."""

    def __init__(self, initial_base_height_m: float, criteria: FallCriteria | None = None) -> None:
        self.criteria = criteria or FallCriteria()
        self.min_base_height_m = self.criteria.min_base_height_ratio * initial_base_height_m
        self.time_s: float | None = None
        self.reason: str | None = None
        self.max_tilt = 0.0
        self.min_height = math.inf

    def update(self, time_s: float, base_height_m: float, trunk_tilt_rad: float) -> bool:
        """Record one sample; return True if the robot has fallen (now or before)."""
        self.max_tilt = max(self.max_tilt, trunk_tilt_rad)
        self.min_height = min(self.min_height, base_height_m)
        if self.time_s is None:
            if trunk_tilt_rad > self.criteria.max_trunk_tilt_rad:
                self.time_s, self.reason = time_s, "trunk_tilt"
            elif base_height_m < self.min_base_height_m:
                self.time_s, self.reason = time_s, "base_height"
        return self.time_s is not None

    def outcome(self) -> FallOutcome:
        return FallOutcome(self.time_s is not None, self.time_s, self.reason, self.max_tilt, self.min_height)
