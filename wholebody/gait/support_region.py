"""Convex support regions (polygons): hull, signed margin, shrink by a margin, clamp a point.

The controller needs the support region of Lemma 1 (8) to keep its commanded ZMP u
strictly inside (u is clamped to the polygon shrunk by a safety margin). Vertices are
2-D points in the world frame [m], counter-clockwise, possibly NaN-padded (the
``support_polygon_m`` channel convention). Pure numpy; no simulator import.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..compiled import load_kernel
from ..exceptions import ParameterError


def clean_vertices(vertices_in_world_m: np.ndarray) -> np.ndarray:
    """Drop NaN padding and return the convex hull, counter-clockwise, shape (n, 2)."""
    v = np.asarray(vertices_in_world_m, dtype=float).reshape(-1, 2)
    v = v[np.all(np.isfinite(v), axis=1)]
    if len(v) < 3:
        raise ParameterError("support_polygon_m", f"needs at least 3 finite vertices, got {len(v)}")
    return convex_hull(v)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (Andrew's monotone chain) of 2-D points, counter-clockwise, no repeats, shape (n, 2)."""
    # the rows as tuples of Python floats (tolist: the values float(p[0]), float(p[1]) give, at once)
    pts = sorted(set(map(tuple, np.asarray(points, dtype=float)[:, :2].tolist())))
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

    Pure Python on purpose: the simulator calls it every 1 ms step.

    NaN if the point is NaN or the polygon has fewer than 3 vertices.
    """
    px, py = float(point[0]), float(point[1])
    if isinstance(polygon, np.ndarray):
        if not polygon.flags.writeable:  # a read-only polygon (the controller's hulls): its edges once
            edges = _edges_of(polygon)
            if edges is not None:
                if _INSIDE_MARGIN is not None:  # compiled: the inside case (the common one) in C
                    margin = _INSIDE_MARGIN(px, py, edges)
                    if margin is not None:
                        return margin
                return _signed_margin_edges(px, py, edges)
        try:  # on Python floats: the same values and operations, without numpy's per-scalar cost
            return _signed_margin(px, py, polygon.tolist())
        except ZeroDivisionError:  # a repeated vertex: numpy's inf / nan for it, as always
            pass
    return _signed_margin(px, py, polygon)


KERNEL_VERSION = 1
"""The version of :mod:`wholebody.gait._support_margin` this code was written for."""


def _inside_margin_kernel() -> Any:
    """The compiled inside test (setup.py builds it), or None when missing or stale: then
    :func:`_signed_margin_edges` alone answers (the same numbers)."""
    compiled = load_kernel(__package__, "_support_margin", KERNEL_VERSION)
    return None if compiled is None else compiled.inside_margin


_INSIDE_MARGIN = _inside_margin_kernel()

_EDGE_CACHE: dict[int, tuple] = {}
"""id -> (read-only polygon, its edges (ax, ay, ex, ey, length)); the polygon is kept so its id
stays its own while cached."""


def _edges_of(polygon: np.ndarray) -> list | None:
    """The edges of a read-only polygon (cached), None for a repeated vertex (zero-length edge)."""
    entry = _EDGE_CACHE.get(id(polygon))
    if entry is not None and entry[0] is polygon:
        return entry[1]
    pts = polygon.tolist()
    n = len(pts)
    edges = []
    for i in range(n):
        ax, ay = pts[i]
        bx, by = pts[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        length = math.hypot(ex, ey)
        if length == 0.0:
            return None
        edges.append((ax, ay, ex, ey, length))
    if len(_EDGE_CACHE) > 256:
        _EDGE_CACHE.clear()
    _EDGE_CACHE[id(polygon)] = (polygon, edges)
    return edges


def _signed_margin_edges(px: float, py: float, edges: list) -> float:
    """:func:`_signed_margin` on precomputed edges (the same operations in the same order)."""
    if len(edges) < 3 or math.isnan(px) or math.isnan(py):
        return math.nan
    inside = True
    best_in = math.inf
    for ax, ay, ex, ey, length in edges:
        d = (ex * (py - ay) - ey * (px - ax)) / length
        if d < 0:
            inside = False
        best_in = min(best_in, d)
    if inside:
        return best_in
    best_out = math.inf
    for ax, ay, ex, ey, length in edges:
        t = ((px - ax) * ex + (py - ay) * ey) / (length * length)
        t = min(1.0, max(0.0, t))
        best_out = min(best_out, math.hypot(px - ax - t * ex, py - ay - t * ey))
    return -best_out


def _signed_margin(px: float, py: float, polygon) -> float:
    n = len(polygon)
    if n < 3 or math.isnan(px) or math.isnan(py):
        return math.nan
    inside = True
    best_in = math.inf
    for i in range(n):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        d = (ex * (py - ay) - ey * (px - ax)) / math.hypot(ex, ey)  # >0 left of edge = inside (ccw)
        if d < 0:
            inside = False
        best_in = min(best_in, d)
    if inside:
        return best_in
    best_out = math.inf  # outside: distance to the nearest edge segment
    for i in range(n):
        ax, ay = polygon[i]
        bx, by = polygon[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        length = math.hypot(ex, ey)
        t = ((px - ax) * ex + (py - ay) * ey) / (length * length)
        t = min(1.0, max(0.0, t))
        best_out = min(best_out, math.hypot(px - ax - t * ex, py - ay - t * ey))
    return -best_out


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
