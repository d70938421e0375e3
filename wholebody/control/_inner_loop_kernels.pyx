# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=False
"""Compiled float arithmetic of :class:`wholebody.control.inner_loop.ZmpInnerLoop` (issue 11,
speed): the momentum observer's update, the commanded CoM's integration, and both with the test
that u lies in the shrunk support polygon for the common step (u not clamped, no guard, no delay
alignment); the same float operations in the same order as the Python code they replace
(:func:`wholebody.control.inner_loop._observe_floats`, :func:`~wholebody.control.inner_loop._integrate_floats`,
:func:`~wholebody.control.inner_loop._unclamped_step_floats`; built with ``-ffp-contract=off`` so
that nothing is fused). Built by setup.py; when missing or stale (:data:`KERNEL_VERSION`) the
Python code runs (the same numbers: ``tests/test_hot_path.py``).
"""

from libc.math cimport isfinite, isnan

KERNEL_VERSION = 2
"""Bumped with every change of what the functions here compute or take."""


cdef inline void _observe(double p0, double p1, double c0, double c1, double v0, double v1, double q0,
                          double q1, double* h0, double* h1, double* s0, double* s1, int o0, int o1,
                          double a0, double a1, double w2, double m, double dt) except *:
    cdef double r0 = m * (w2 * (p0 - c0) + (v0 - q0) / dt)
    cdef double r1 = m * (w2 * (p1 - c1) + (v1 - q1) / dt)
    if o0 == 2:
        s0[0] = s0[0] + a0 * (r0 - s0[0])
        r0 = s0[0]
    if o1 == 2:
        s1[0] = s1[0] + a1 * (r1 - s1[0])
        r1 = s1[0]
    h0[0] = h0[0] + a0 * (r0 - h0[0])
    h1[0] = h1[0] + a1 * (r1 - h1[0])


cdef inline void _integrate(double* c0, double* c1, double* v0, double* v1, double u0, double u1,
                            double f0, double f1, double w2, double dt, double mass, bint servo,
                            double e0, double e1, double kp0, double kp1, double kd0, double kd1) except *:
    cdef double acc0 = w2 * (c0[0] - u0) + f0 / mass
    cdef double acc1 = w2 * (c1[0] - u1) + f1 / mass
    cdef double d0 = 0.0, d1 = 0.0
    if servo:
        acc0 = acc0 + kp0 * w2 * e0
        acc1 = acc1 + kp1 * w2 * e1
        d0 = kd0 * e0
        d1 = kd1 * e1
    v0[0] = v0[0] + dt * acc0
    v1[0] = v1[0] + dt * acc1
    c0[0] = c0[0] + dt * (v0[0] + d0)
    c1[0] = c1[0] + dt * (v1[0] + d1)


def observe(double p0, double p1, double c0, double c1, double v0, double v1, double q0, double q1,
            double h0, double h1, double s0, double s1, int o0, int o1, double a0, double a1,
            double w2, double m, double dt):
    """One update of the momentum observer per axis: f_raw = m (w0^2 (p - c) + (v - v_prev) / T),
    through the first stage (order 2) s += a (f_raw - s), then f_hat += a (f_raw - f_hat).
    Returns (f_hat x, f_hat y, stage x, stage y)."""
    _observe(p0, p1, c0, c1, v0, v1, q0, q1, &h0, &h1, &s0, &s1, o0, o1, a0, a1, w2, m, dt)
    return h0, h1, s0, s1


def integrate(double c0, double c1, double v0, double v1, double u0, double u1, double f0, double f1,
              double w2, double dt, double mass, bint servo, double e0, double e1,
              double kp0, double kp1, double kd0, double kd1):
    """One period of the commanded CoM: cdd = w0^2 (c - u) + f / m [+ k_zmp w0^2 e], cd += T cdd,
    c += T (cd [+ k_z e]) (the bracketed terms with ``servo``: the measured ZMP is finite).
    Returns (cd x, cd y, c x, c y)."""
    _integrate(&c0, &c1, &v0, &v1, u0, u1, f0, f1, w2, dt, mass, servo, e0, e1, kp0, kp1, kd0, kd1)
    return v0, v1, c0, c1


def unclamped_step(double u0, double u1, list edges, double p0, double p1, double c0, double c1,
                   double v0, double v1, bint have_prev, double q0, double q1, double h0, double h1,
                   double s0, double s1, int o0, int o1, double a0, double a1, double cc0, double cc1,
                   double cv0, double cv1, bint yield_to_force, double kp0, double kp1, double kd0,
                   double kd1, double w2, double m, double dt):
    """One inner-loop period when u lies inside the shrunk support polygon (its ``edges``
    (ax, ay, ex, ey, length), as :func:`wholebody.gait.support_region._edges_of` gives them: 3 or
    more, u not NaN, on no edge's outer side) and the ZMP error is not delayed: the observer (with
    a previous CoM velocity, ``have_prev``, and a finite measured ZMP), then the integration with
    e = p - u (the servo terms with a finite ZMP). None when u is not inside (the caller clamps).
    Returns (f_hat x, f_hat y, stage x, stage y, cd_cmd x, cd_cmd y, c_cmd x, c_cmd y)."""
    cdef double ax, ay, ex, ey, length
    cdef bint finite
    if len(edges) < 3 or isnan(u0) or isnan(u1):
        return None
    for edge in edges:
        ax, ay, ex, ey, length = edge
        if (ex * (u1 - ay) - ey * (u0 - ax)) / length < 0:
            return None
    finite = isfinite(p0) and isfinite(p1)
    if have_prev and finite:
        _observe(p0, p1, c0, c1, v0, v1, q0, q1, &h0, &h1, &s0, &s1, o0, o1, a0, a1, w2, m, dt)
    if finite:
        _integrate(&cc0, &cc1, &cv0, &cv1, u0, u1, h0 if yield_to_force else 0.0, h1 if yield_to_force else 0.0,
                   w2, dt, m, True, p0 - u0, p1 - u1, kp0, kp1, kd0, kd1)
    else:
        _integrate(&cc0, &cc1, &cv0, &cv1, u0, u1, h0 if yield_to_force else 0.0, h1 if yield_to_force else 0.0,
                   w2, dt, m, False, 0.0, 0.0, kp0, kp1, kd0, kd1)
    return h0, h1, s0, s1, cv0, cv1, cc0, cc1
