# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False
"""Compiled hot path of the MuJoCo readout (issue 11, speed): the per-foot contact sums of
:meth:`wholebody.sim.mujoco_backend.MuJoCoBackend.foot_contact_wrenches` and the ankle F/T floor
wrench of :meth:`~wholebody.sim.mujoco_backend.MuJoCoBackend.ankle_floor_wrench`.

The same float operations in the same order as the Python code it replaces (IEEE double, built
with ``-ffp-contract=off`` so no multiply-add is fused): ``tests/test_hot_path.py`` checks the
results with ``==``. Built by ``pip install -e .`` (setup.py); when this extension is missing
or stale (:data:`KERNEL_VERSION`), the backend runs the Python code.
"""

KERNEL_VERSION = 2
"""Bumped with every change of what the functions here compute or take."""


def foot_contact_sums(const int[:, :] geom, const double[:, :] frame, const double[:, :] pos,
                      const int[:] dim, const int[:] efc_address, const double[:] efc_force,
                      const int[:] side_of_geom, int floor):
    """Per foot (side 0 = left, 1 = right) the sums over its floor contacts of the normal force,
    normal force times contact x and y, and the force on the foot in the world (x, y, z):
    ``(lz, lsx, lsy, lfx, lfy, lfz, rz, rsx, rsy, rfx, rfy, rfz)``.

    Arrays: MuJoCo's ``contact.geom``, ``contact.frame``, ``contact.pos``, ``contact.dim``,
    ``contact.efc_address`` (one row per contact) and ``efc_force``; ``side_of_geom``: per geom
    -1 (not a foot), 0 or 1. The contact force is ``efc_force[efc_address : +3]`` (elliptic cones:
    what ``mj_contactForce`` copies), the force geom1 exerts on geom2 in the contact frame (rows
    of ``frame``), negated when the foot is geom1. Returns None, for the caller's other path, unless
    the smallest ``dim`` is 3 and every ``efc_address`` >= 0 (the Python code's condition)."""
    cdef Py_ssize_t n = geom.shape[0], i
    cdef int g, g1, g2, side, a, min_dim = 3, min_adr = 0
    cdef double sign, fn, t1, t2, x, y, fx, fy, fz
    cdef double lz = 0.0, lsx = 0.0, lsy = 0.0, lfx = 0.0, lfy = 0.0, lfz = 0.0
    cdef double rz = 0.0, rsx = 0.0, rsy = 0.0, rfx = 0.0, rfy = 0.0, rfz = 0.0
    if n == 0:
        return (lz, lsx, lsy, lfx, lfy, lfz, rz, rsx, rsy, rfx, rfy, rfz)
    min_dim, min_adr = dim[0], efc_address[0]
    for i in range(1, n):
        if dim[i] < min_dim:
            min_dim = dim[i]
        if efc_address[i] < min_adr:
            min_adr = efc_address[i]
    if min_dim != 3 or min_adr < 0:
        return None
    for i in range(n):
        g1 = geom[i, 0]
        g2 = geom[i, 1]
        if g1 == floor:
            g = g2
            sign = 1.0
        elif g2 == floor:
            g = g1
            sign = -1.0
        else:
            continue
        if g < 0 or g >= side_of_geom.shape[0]:
            continue
        side = side_of_geom[g]
        if side < 0:
            continue
        a = efc_address[i]
        fn = efc_force[a]
        t1 = efc_force[a + 1]
        t2 = efc_force[a + 2]
        fx = sign * ((fn * frame[i, 0] + t1 * frame[i, 3]) + t2 * frame[i, 6])
        fy = sign * ((fn * frame[i, 1] + t1 * frame[i, 4]) + t2 * frame[i, 7])
        fz = sign * ((fn * frame[i, 2] + t1 * frame[i, 5]) + t2 * frame[i, 8])
        x = pos[i, 0]
        y = pos[i, 1]
        if side == 0:
            lz += fn
            lsx += fn * x
            lsy += fn * y
            lfx += fx
            lfy += fy
            lfz += fz
        else:
            rz += fn
            rsx += fn * x
            rsy += fn * y
            rfx += fx
            rfy += fy
            rfz += fz
    return (lz, lsx, lsy, lfx, lfy, lfz, rz, rsx, rsy, rfx, rfy, rfz)


cdef class AnkleWrench:
    """The floor wrench on one foot from its ankle force/torque sensors, as
    :meth:`wholebody.sim.mujoco_backend.MuJoCoBackend.ankle_floor_wrench` computes it on floats
    (the same operations in the same order): F_floor = -F_s + m_f (a_c - g),
    M_floor(r) = -M_s + (c_f - r) x m_f (a_c - g) + I_c alpha + omega x I_c omega, F_s and M_s
    rotated from the site frame to the world.

    Holds views of the MuJoCo data it reads (they stay valid: MjData does not reallocate):
    the site's rotation (3x3) and position, the force and torque sensor values, the foot's
    inertia rotation (3x3), angular velocity (``cvel[:3]``), CoM, and ``acc`` (angular then
    linear, what ``mj_objectAcceleration`` writes; the caller fills it before :meth:`wrench`)."""

    cdef const double[:, :] R
    cdef const double[:] force_s, torque_s, site_pos, w, com, acc
    cdef const double[:, :] Ri
    cdef double I0, I1, I2, mass, gravity
    cdef bint foot_inertia

    def __init__(self, R, force_s, torque_s, site_pos, Ri, inertia, w, com, acc, double mass,
                 double gravity, bint foot_inertia):
        self.R, self.force_s, self.torque_s, self.site_pos = R, force_s, torque_s, site_pos
        self.Ri, self.w, self.com, self.acc = Ri, w, com, acc
        self.I0, self.I1, self.I2 = inertia
        self.mass, self.gravity, self.foot_inertia = mass, gravity, foot_inertia

    def wrench(self):
        """``(force_in_world_n, moment_in_world_nm about the site, site_in_world_m)``, 3-tuples."""
        cdef const double[:, :] R = self.R
        cdef const double[:, :] B = self.Ri
        cdef double F0 = self.force_s[0], F1 = self.force_s[1], F2 = self.force_s[2]
        cdef double T0 = self.torque_s[0], T1 = self.torque_s[1], T2 = self.torque_s[2]
        cdef double f0, f1, f2, m0, m1, m2, r0, r1, r2, s0, s1, s2, dH0, dH1, dH2
        cdef double al0, al1, al2, w0, w1, w2, e0, e1, e2, i0, i1, i2, g0, g1, g2, h0, h1, h2
        cdef double c0, c1, c2, l0, l1, l2, ms0, ms1, ms2
        f0 = (R[0, 0] * F0 + R[0, 1] * F1) + R[0, 2] * F2
        f1 = (R[1, 0] * F0 + R[1, 1] * F1) + R[1, 2] * F2
        f2 = (R[2, 0] * F0 + R[2, 1] * F1) + R[2, 2] * F2
        m0 = (R[0, 0] * T0 + R[0, 1] * T1) + R[0, 2] * T2
        m1 = (R[1, 0] * T0 + R[1, 1] * T1) + R[1, 2] * T2
        m2 = (R[2, 0] * T0 + R[2, 1] * T1) + R[2, 2] * T2
        r0, r1, r2 = self.site_pos[0], self.site_pos[1], self.site_pos[2]
        if self.foot_inertia:
            al0, al1, al2 = self.acc[0], self.acc[1], self.acc[2]
            s0, s1, s2 = self.acc[3], self.acc[4], self.acc[5]
            w0, w1, w2 = self.w[0], self.w[1], self.w[2]
            # I_world v = Ri (I (Ri^T v)) for the angular acceleration and the angular velocity
            e0 = self.I0 * ((B[0, 0] * al0 + B[1, 0] * al1) + B[2, 0] * al2)
            e1 = self.I1 * ((B[0, 1] * al0 + B[1, 1] * al1) + B[2, 1] * al2)
            e2 = self.I2 * ((B[0, 2] * al0 + B[1, 2] * al1) + B[2, 2] * al2)
            i0 = (B[0, 0] * e0 + B[0, 1] * e1) + B[0, 2] * e2
            i1 = (B[1, 0] * e0 + B[1, 1] * e1) + B[1, 2] * e2
            i2 = (B[2, 0] * e0 + B[2, 1] * e1) + B[2, 2] * e2
            g0 = self.I0 * ((B[0, 0] * w0 + B[1, 0] * w1) + B[2, 0] * w2)
            g1 = self.I1 * ((B[0, 1] * w0 + B[1, 1] * w1) + B[2, 1] * w2)
            g2 = self.I2 * ((B[0, 2] * w0 + B[1, 2] * w1) + B[2, 2] * w2)
            h0 = (B[0, 0] * g0 + B[0, 1] * g1) + B[0, 2] * g2
            h1 = (B[1, 0] * g0 + B[1, 1] * g1) + B[1, 2] * g2
            h2 = (B[2, 0] * g0 + B[2, 1] * g1) + B[2, 2] * g2
            c0 = w1 * h2 - w2 * h1
            c1 = w2 * h0 - w0 * h2
            c2 = w0 * h1 - w1 * h0
            dH0, dH1, dH2 = i0 + c0, i1 + c1, i2 + c2
        else:
            s0, s1, s2 = 0.0, 0.0, self.gravity
            dH0 = dH1 = dH2 = 0.0
        l0, l1, l2 = self.com[0] - r0, self.com[1] - r1, self.com[2] - r2
        ms0, ms1, ms2 = self.mass * s0, self.mass * s1, self.mass * s2
        c0 = l1 * ms2 - l2 * ms1
        c1 = l2 * ms0 - l0 * ms2
        c2 = l0 * ms1 - l1 * ms0
        return ((-f0 + ms0, -f1 + ms1, -f2 + ms2),
                ((-m0 + c0) + dH0, (-m1 + c1) + dH1, (-m2 + c2) + dH2), (r0, r1, r2))
