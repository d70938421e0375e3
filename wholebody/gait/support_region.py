"""Convex support regions (polygons): hull, signed margin, shrink by a margin, clamp a point.

The controller needs the support region of Lemma 1 (8) to keep its commanded ZMP u
strictly inside (u is clamped to the polygon shrunk by a safety margin). Vertices are
2-D points in the world frame [m], counter-clockwise, possibly NaN-padded (the
``support_polygon_m`` channel convention). Pure numpy; no simulator import.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ParameterError


def clean_vertices(vertices_in_world_m: np.ndarray) -> np.ndarray:
    """Drop NaN padding and return the convex hull, counter-clockwise, shape (n, 2)."""
    v = np.asarray(vertices_in_world_m, dtype=float).reshape(-1, 2)
    v = v[np.all(np.isfinite(v), axis=1)]
    if len(v) < 3:
        raise ParameterError("support_polygon_m", f"needs at least 3 finite vertices, got {len(v)}")
    return convex_hull(v)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Andrew's monotone chain: counter-clockwise hull of 2-D points, shape (n, 2)."""
    pts = sorted(set(map(tuple, np.round(np.asarray(points, dtype=float), 12))))
    if len(pts) < 3:
        return np.array(pts, dtype=float)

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


def signed_margin(point_m: np.ndarray, hull_ccw_m: np.ndarray) -> float:
    """Signed distance of ``point_m`` to the boundary of a convex CCW polygon (>0 inside) [m]."""
    p = np.asarray(point_m, dtype=float)
    a = hull_ccw_m
    b = np.roll(hull_ccw_m, -1, axis=0)
    edge = b - a
    length = np.linalg.norm(edge, axis=1)
    inward = np.stack([-edge[:, 1], edge[:, 0]], axis=1) / length[:, None]
    dist = np.einsum("ij,ij->i", p[None, :] - a, inward)
    inside = float(np.min(dist))
    if inside >= 0.0:
        return inside
    # outside: Euclidean distance to the polygon, negative
    t = np.clip(np.einsum("ij,ij->i", p[None, :] - a, edge) / length**2, 0.0, 1.0)
    nearest = a + t[:, None] * edge
    return -float(np.min(np.linalg.norm(nearest - p[None, :], axis=1)))


def shrink(hull_ccw_m: np.ndarray, margin_m: float) -> np.ndarray:
    """Offset every edge of a convex CCW polygon inward by ``margin_m``; returns the vertices.

    Raises ParameterError if the polygon is too small for the margin.
    """
    a = hull_ccw_m
    b = np.roll(a, -1, axis=0)
    edge = b - a
    length = np.linalg.norm(edge, axis=1)
    keep = length > 1e-9
    a, edge, length = a[keep], edge[keep], length[keep]
    normal = np.stack([-edge[:, 1], edge[:, 0]], axis=1) / length[:, None]  # inward for CCW
    offset_a = a + margin_m * normal
    n = len(a)
    out = []
    for i in range(n):
        j = (i + 1) % n
        # intersection of line i (offset_a[i] + s edge[i]) and line j
        M = np.array([edge[i], -edge[j]]).T
        det = np.linalg.det(M)
        if abs(det) < 1e-12:
            out.append(offset_a[j])
            continue
        s = np.linalg.solve(M, offset_a[j] - offset_a[i])[0]
        out.append(offset_a[i] + s * edge[i])
    res = np.array(out)
    hull = convex_hull(res)
    too_small = len(hull) < 3 or _area(hull) < 1e-10 or _area(hull) > _area(hull_ccw_m)
    if not too_small:  # an over-shrunk polygon turns inside out: its vertices leave the margin band
        too_small = min(signed_margin(v, hull_ccw_m) for v in hull) < margin_m * (1.0 - 1e-9)
    if too_small:
        raise ParameterError("margin_m", f"support polygon too small to shrink by {margin_m} m")
    return hull


def _area(hull: np.ndarray) -> float:
    x, y = hull[:, 0], hull[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def clamp(point_m: np.ndarray, hull_ccw_m: np.ndarray) -> tuple[np.ndarray, bool]:
    """Nearest point of the convex polygon to ``point_m``; returns (point, was_clamped)."""
    p = np.asarray(point_m, dtype=float)
    if signed_margin(p, hull_ccw_m) >= 0.0:
        return p.copy(), False
    a = hull_ccw_m
    edge = np.roll(a, -1, axis=0) - a
    t = np.clip(np.einsum("ij,ij->i", p[None, :] - a, edge) / np.einsum("ij,ij->i", edge, edge), 0.0, 1.0)
    nearest = a + t[:, None] * edge
    k = int(np.argmin(np.linalg.norm(nearest - p[None, :], axis=1)))
    return nearest[k], True
