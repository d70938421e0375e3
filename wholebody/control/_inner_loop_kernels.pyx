# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=False
"""Compiled float arithmetic of :class:`wholebody.control.inner_loop.ZmpInnerLoop` (issue 11,
speed): the momentum observer's update and the commanded CoM's integration, the same float
operations in the same order as the Python code they replace
(:func:`wholebody.control.inner_loop._observe_floats`, :func:`~wholebody.control.inner_loop._integrate_floats`;
built with ``-ffp-contract=off`` so that nothing is fused). Built by setup.py; when missing or
stale (:data:`KERNEL_VERSION`) the Python code runs (the same numbers: ``tests/test_hot_path.py``).
"""

KERNEL_VERSION = 1
"""Bumped with every change of what the functions here compute or take."""


def observe(double p0, double p1, double c0, double c1, double v0, double v1, double q0, double q1,
            double h0, double h1, double s0, double s1, int o0, int o1, double a0, double a1,
            double w2, double m, double dt):
    """One update of the momentum observer per axis: f_raw = m (w0^2 (p - c) + (v - v_prev) / T),
    through the first stage (order 2) s += a (f_raw - s), then f_hat += a (f_raw - f_hat).
    Returns (f_hat x, f_hat y, stage x, stage y)."""
    cdef double r0 = m * (w2 * (p0 - c0) + (v0 - q0) / dt)
    cdef double r1 = m * (w2 * (p1 - c1) + (v1 - q1) / dt)
    if o0 == 2:
        s0 = s0 + a0 * (r0 - s0)
        r0 = s0
    if o1 == 2:
        s1 = s1 + a1 * (r1 - s1)
        r1 = s1
    return h0 + a0 * (r0 - h0), h1 + a1 * (r1 - h1), s0, s1


def integrate(double c0, double c1, double v0, double v1, double u0, double u1, double f0, double f1,
              double w2, double dt, double mass, bint servo, double e0, double e1,
              double kp0, double kp1, double kd0, double kd1):
    """One period of the commanded CoM: cdd = w0^2 (c - u) + f / m [+ k_zmp w0^2 e], cd += T cdd,
    c += T (cd [+ k_z e]) (the bracketed terms with ``servo``: the measured ZMP is finite).
    Returns (cd x, cd y, c x, c y)."""
    cdef double acc0 = w2 * (c0 - u0) + f0 / mass
    cdef double acc1 = w2 * (c1 - u1) + f1 / mass
    cdef double d0 = 0.0, d1 = 0.0
    if servo:
        acc0 = acc0 + kp0 * w2 * e0
        acc1 = acc1 + kp1 * w2 * e1
        d0 = kd0 * e0
        d1 = kd1 * e1
    v0 = v0 + dt * acc0
    v1 = v1 + dt * acc1
    return v0, v1, c0 + dt * (v0 + d0), c1 + dt * (v1 + d1)
