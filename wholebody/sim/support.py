"""Support polygon and balance margin.

The support polygon is the convex hull of the bottom rectangles of the feet in contact
(ground projection). The signed margin of a point is its distance to the polygon boundary,
positive inside, negative outside. The paper's balance criterion (Lemma 1) is "ZMP strictly
inside the support region"; a ZMP measured from contact points sits ON the edge as soon as a
foot starts to tilt, so :data:`EDGE_TOLERANCE_M` decides "reached the edge".

Foot tilt / lift: a foot is tilted when its sole z axis leans more than ``tilt_threshold_rad``
from vertical, lifted when its sole frame rose more than ``lift_threshold_m`` above rest.
"""

from __future__ import annotations

import math

import numpy as np

from ..gait.support_region import convex_hull, signed_margin  # noqa: F401 (signed_margin re-exported)

EDGE_TOLERANCE_M = 1e-4
"""A measured ZMP closer than this to the support boundary (or outside) has reached the edge."""

TILT_THRESHOLD_RAD = math.radians(1.0)
LIFT_THRESHOLD_M = 0.002
MAX_VERTICES = 8


def support_polygon(corners_by_foot: dict[str, np.ndarray], in_contact: dict[str, bool]) -> np.ndarray:
    """Convex hull of the ground projections of the corners of the feet in contact."""
    pts = [c[:, :2] for side, c in corners_by_foot.items() if in_contact.get(side, False)]
    if not pts:
        return np.zeros((0, 2))
    return convex_hull(np.vstack(pts))


def padded(polygon: np.ndarray, size: int = MAX_VERTICES) -> np.ndarray:
    """Polygon vertices NaN-padded to ``size`` rows (for fixed-shape time series)."""
    out = np.full((size, 2), np.nan)
    n = min(size, len(polygon))
    out[:n] = polygon[:n]
    return out


def foot_tilt_rad(sole_rotation: np.ndarray) -> float:
    """Angle between the sole's z axis and the vertical [rad]."""
    return math.acos(max(-1.0, min(1.0, float(sole_rotation[2, 2]))))
