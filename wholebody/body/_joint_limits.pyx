# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False
"""Compiled joint-limit tests of :class:`wholebody.body.ik.WholeBodyIK` (issue 11, speed): the same
comparisons as its numpy code (:func:`wholebody.body.ik._joints_clear_numpy`,
:func:`~wholebody.body.ik._step_clear_numpy`), on the joints of a configuration (``q[7:]``, after
the free flyer) and of a velocity step (``dq[6:]``). Built by setup.py; when missing or stale
(:data:`KERNEL_VERSION`) the numpy code runs (the same answers: ``tests/test_hot_path.py``).
"""

KERNEL_VERSION = 1
"""Bumped with every change of what the functions here compute or take."""


def joints_clear(const double[:] q, const double[:] upper, const double[:] lower, double margin):
    """True when every joint is more than ``margin`` inside its limits: ``upper - q > margin`` and
    ``q - lower > margin`` (False on NaN)."""
    cdef Py_ssize_t i, n = upper.shape[0]
    if q.shape[0] != n + 7 or lower.shape[0] != n:
        raise ValueError("joints_clear: q must hold 7 free-flyer coordinates and one per limit")
    for i in range(n):
        if not (upper[i] - q[7 + i] > margin and q[7 + i] - lower[i] > margin):
            return False
    return True


def step_clear(const double[:] q, const double[:] dq, const double[:] upper, const double[:] lower,
               double margin):
    """True when the joint step ``dq`` keeps every limit inequality as PlaCo writes it at least
    ``margin`` away from active: ``(upper - q) - dq >= margin`` and ``dq + (q - lower) >= margin``
    (False on NaN)."""
    cdef Py_ssize_t i, n = upper.shape[0]
    if q.shape[0] != n + 7 or dq.shape[0] != n + 6 or lower.shape[0] != n:
        raise ValueError("step_clear: q (7 + n), dq (6 + n) and the n limits do not match")
    for i in range(n):
        if not ((upper[i] - q[7 + i]) - dq[6 + i] >= margin and dq[6 + i] + (q[7 + i] - lower[i]) >= margin):
            return False
    return True
