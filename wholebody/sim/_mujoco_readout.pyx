# cython: language_level=3, boundscheck=False, wraparound=False, initializedcheck=False
"""Compiled hot path of the MuJoCo readout (issue 11, speed): the per-foot contact sums of
:meth:`wholebody.sim.mujoco_backend.MuJoCoBackend.foot_contact_wrenches`.

The same float operations in the same order as the Python code it replaces (IEEE double, built
with ``-ffp-contract=off`` so no multiply-add is fused): ``tests/test_hot_path.py`` checks the
results with ``==``. Built by ``pip install -e .`` (setup.py); when this extension is missing
or stale (:data:`KERNEL_VERSION`), the backend runs the Python code.
"""

KERNEL_VERSION = 1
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
