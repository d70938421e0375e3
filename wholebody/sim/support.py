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

EDGE_TOLERANCE_M = 1e-4
"""A measured ZMP closer than this to the support boundary (or outside) has reached the edge."""

TILT_THRESHOLD_RAD = math.radians(1.0)
LIFT_THRESHOLD_M = 0.002
MAX_VERTICES = 8


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (Andrew's monotone chain) of 2-D points, counter-clockwise, no repeats."""
    pts = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(pts) <= 2:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def signed_margin(point: tuple[float, float], polygon: np.ndarray) -> float:
    """Signed distance of ``point`` to a convex counter-clockwise polygon (>0 inside) [m].

    NaN if the point is NaN or the polygon has fewer than 3 vertices.
    """
    px, py = float(point[0]), float(point[1])
    n = len(polygon)
    if n < 3 or math.isnan(px) or math.isnan(py):
        return math.nan
    inside = True
    best_in = math.inf
    best_out = math.inf
    for i in range(n):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        length = math.hypot(ex, ey)
        d = (ex * (py - ay) - ey * (px - ax)) / length  # >0 left of edge = inside (ccw)
        if d < 0:
            inside = False
        best_in = min(best_in, d)
        t = ((px - ax) * ex + (py - ay) * ey) / (length * length)
        t = min(1.0, max(0.0, t))
        best_out = min(best_out, math.hypot(px - ax - t * ex, py - ay - t * ey))
    return best_in if inside else -best_out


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
