# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=False
"""Compiled inside test of :func:`wholebody.gait.support_region.signed_margin` on a read-only
polygon's cached edges (issue 11, speed): the same float operations in the same order as
:func:`~wholebody.gait.support_region._signed_margin_edges`' first loop (built with
``-ffp-contract=off``: nothing fused). A point outside goes back to the Python code (its distance
uses ``math.hypot``). Built by setup.py; when missing or stale (:data:`KERNEL_VERSION`) the Python
code runs (the same numbers: ``tests/test_hot_path.py``).
"""

KERNEL_VERSION = 1
"""Bumped with every change of what the functions here compute or take."""


def inside_margin(double px, double py, list edges):
    """The smallest signed edge distance (ex (py - ay) - ey (px - ax)) / length over ``edges``
    ((ax, ay, ex, ey, length) each, NaN distances skipped as ``min`` skips them) when the point is
    on no edge's outer side, else None (also for fewer than 3 edges or a NaN point: the caller's
    code answers those)."""
    cdef double ax, ay, ex, ey, length, d
    cdef double best = float("inf")
    if len(edges) < 3 or px != px or py != py:
        return None
    for edge in edges:
        ax, ay, ex, ey, length = edge
        d = (ex * (py - ay) - ey * (px - ax)) / length
        if d < 0:
            return None
        if d < best:  # min(best, d): d replaces best only when smaller (NaN never)
            best = d
    return best
