"""MuJoCo backend: the interface of :class:`~wholebody.sim.backend.PyBulletBackend` on a
MuJoCo model of the same URDF (:mod:`wholebody.sim.mujoco_model`).

Conventions (converted in :meth:`MuJoCoBackend.read` / :meth:`MuJoCoBackend.reset_configuration`):
MuJoCo's free joint sits at the root link's URDF frame (as pinocchio's), with ``qpos`` =
[position, quaternion wxyz] and ``qvel`` = [linear velocity in WORLD, angular velocity in the
BODY frame]; pinocchio wants xyzw and both velocities in the root (local) frame.

Actuators: MuJoCo position servos, tau = kp (q_target - q) - kv qd, clamped to the URDF
effort limit, integrated implicitly in qd (implicitfast), with kv large and kp = kv / tau:
the first-order lag tau of PyBullet's POSITION_CONTROL (a velocity-level constraint
qd = positionGain (q* - q) / dt, force up to the effort limit); an integral term on the
target (``servo_integral_time_s``) removes the static sag PyBullet's servo does not have;
docs/engines.md.

Each :meth:`step` is one ``mj_step`` (push forces in ``xfrc_applied``, cleared after). The
contacts, contact forces and ankle F/T readings it leaves are those that acted during the step
(computed at the state before the integration, with the step's servo targets), as PyBullet
reports them; the configuration read by :meth:`read` is the new one. Recomputing them with
``mj_forward`` at the new state (``MuJoCoSettings.forward_after_step``) gives forces for the
OLD targets, which then no longer act: the momentum balance of a push no longer closes.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Iterator, Sequence

import numpy as np

from ..compiled import load_kernel
from ..exceptions import RobotModelError
from .mujoco_model import SIDES, MuJoCoSettings, _mujoco, build_talos_spec

if TYPE_CHECKING:
    from ..body.model import RobotModel

KERNEL_VERSION = 2
"""The version of :mod:`wholebody.sim._mujoco_readout` this code was written for."""


def _compiled_readout() -> Any:
    """The compiled contact sums (setup.py builds them), or None: not built, or built from an
    older source (then the Python code runs; the numbers are the same)."""
    return load_kernel(__package__, "_mujoco_readout", KERNEL_VERSION)


class MuJoCoBackend:
    """One MuJoCo model + data holding the robot on a floor.

    Args:
        model: robot description (URDF, joint names, feet).
        q_init: initial pinocchio configuration; joints reset to it, servo targets set to it.
        settings: physics settings.
    """

    engine = "mujoco"

    def __init__(self, model: "RobotModel", q_init: np.ndarray, settings: MuJoCoSettings | None = None) -> None:
        mujoco = _mujoco()
        self.mujoco = mujoco
        self.model = model
        self.settings = settings or MuJoCoSettings()
        self.spec = build_talos_spec(model, self.settings)
        self._compile()
        self._pushed: set[int] = set()
        self._wrench = np.zeros(6)
        self._target = np.zeros(self.m.nu)
        self._integral = np.zeros(self.m.nu)
        s = self.settings
        self._integral_gain = s.dt_s / s.servo_integral_time_s if s.servo_integral_time_s > 0.0 else 0.0
        self.time_s = 0.0
        self.step_count = 0
        self.reset_configuration(q_init)
        self.set_joint_targets(q_init[self.pin_q_indices])

    def _compile(self) -> None:
        """Compile the spec into a model and fresh data; name -> index maps (body ids move
        when a body is added to the spec)."""
        mujoco, model = self.mujoco, self.model
        self.m = m = self.spec.compile()
        self.d = mujoco.MjData(m)
        if m.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE:
            raise RobotModelError("MuJoCo model has no free root joint")
        names = model.joint_names
        self.joint_names = names
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
        if min(jid) < 0 or m.nu != len(names) or m.nv != model.nv:
            raise RobotModelError("MuJoCo and pinocchio see different actuated joints")
        self.mj_q_indices = np.array([m.jnt_qposadr[j] for j in jid])
        self.mj_v_indices = np.array([m.jnt_dofadr[j] for j in jid])
        self.pin_q_indices = np.array([model.q_index[n] for n in names])
        self.pin_v_indices = np.array([model.v_index[n] for n in names])
        self.effort_limits_nm = np.array([m.actuator_forcerange[i, 1] for i in range(m.nu)])
        self.link_index: dict[str, int] = {m.body(b).name: b for b in range(1, m.nbody)}
        self.root_body = 1
        self.foot_body = {s: self.link_index_of(f.link) for s, f in model.feet.items()}
        self.floor_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        # geoms of each foot's subtree (the box; the sole link has none)
        self._foot_side_of_geom: dict[int, str] = {}
        for g in range(m.ngeom):
            b = int(m.geom_bodyid[g])
            for s, fb in self.foot_body.items():
                if b == fb or m.body_parentid[b] == fb:
                    self._foot_side_of_geom[g] = s
        self._site = {s: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{s}_ankle_ft") for s in SIDES}
        self._force_adr = {s: m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{s}_ankle_force")]
                           for s in SIDES}
        self._torque_adr = {s: m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{s}_ankle_torque")]
                            for s in SIDES}
        self._foot_mass = {s: float(m.body_subtreemass[self.foot_body[s]]) for s in SIDES}
        # per geom: -1 not a foot, 0 left, 1 right (the compiled contact sums' lookup)
        self._side_code = np.full(m.ngeom, -1, dtype=np.int32)
        for g, s in self._foot_side_of_geom.items():
            self._side_code[g] = SIDES.index(s)
        self._cache_views()

    def _cache_views(self) -> None:
        """Views of the data arrays the per-step code reads, made once per compiled model (each
        ``d.<array>`` access builds a new numpy wrapper, ~0.3-1 us; MjData never reallocates)."""
        m, d, mujoco = self.m, self.d, self.mujoco
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._xipos, self._xfrc = d.xipos, d.xfrc_applied
        # the base orientation of the NEW configuration (d.xmat is still the pre-integration one
        # after mj_step): R of qpos[3:7], refreshed by read() before it rotates the base velocity
        self._root_rot9 = np.zeros(9)
        self._root_rot = self._root_rot9.reshape(3, 3)
        self._quat2mat = mujoco.mju_quat2Mat
        contiguous = bool(np.all(np.diff(self.pin_q_indices) == 1) and np.all(np.diff(self.pin_v_indices) == 1))
        self._pin_q_slice = slice(int(self.pin_q_indices[0]), int(self.pin_q_indices[-1]) + 1) if contiguous else None
        self._pin_v_slice = slice(int(self.pin_v_indices[0]), int(self.pin_v_indices[-1]) + 1) if contiguous else None
        self._object_acceleration = mujoco.mj_objectAcceleration
        # pinocchio's whole q (base xyz, quaternion xyzw from MuJoCo's wxyz, joints) and v[3:]
        # (angular, joints) in one take each when pinocchio holds the joints in one block after the base
        whole = (self._pin_q_slice == slice(7, self.model.nq) and self._pin_v_slice == slice(6, self.model.nv))
        self._q_take = np.concatenate([[0, 1, 2, 4, 5, 6, 3], self.mj_q_indices]) if whole else None
        self._v_take = np.concatenate([[3, 4, 5], self.mj_v_indices]) if whole else None
        self._contact_force = mujoco.mj_contactForce
        self._compiled = _compiled_readout()
        con = d.contact  # the compiled code takes int32 contact indices and float64 data (mjtNum)
        if self._compiled is not None and not (
                con.geom.dtype == con.dim.dtype == con.efc_address.dtype == np.int32
                and con.frame.dtype == con.pos.dtype == d.efc_force.dtype == d.sensordata.dtype == np.float64):
            self._compiled = None
        self._obj_body = int(mujoco.mjtObj.mjOBJ_BODY)
        self._elliptic = int(m.opt.cone) == int(mujoco.mjtCone.mjCONE_ELLIPTIC)
        self._acc = np.zeros(6)  # mj_objectAcceleration's output (angular, linear)
        self._ft: dict[str, tuple] = {}
        for side in SIDES:
            site, body = self._site[side], self.foot_body[side]
            fa, ta = self._force_adr[side], self._torque_adr[side]
            self._ft[side] = (d.site_xmat[site].reshape(3, 3), d.sensordata[fa:fa + 3], d.sensordata[ta:ta + 3],
                              d.site_xpos[site], body, self._foot_mass[side], d.ximat[body].reshape(3, 3),
                              m.body_inertia[body][:, None].copy(), d.cvel[body][:3], d.xipos[body])
        self._inertia = {s: tuple(float(v) for v in m.body_inertia[self.foot_body[s]]) for s in SIDES}
        self._ft_sensor = {s: (d.sensordata[self._force_adr[s]:self._force_adr[s] + 6]
                               if self._torque_adr[s] == self._force_adr[s] + 3 else None) for s in SIDES}
        # the compiled ankle wrench holds the same views (and self._acc, filled before each call)
        self._ft_compiled = None
        if self._compiled is not None:
            st = self.settings
            self._ft_compiled = {s: self._compiled.AnkleWrench(
                R, force_s, torque_s, site_pos, Ri, self._inertia[s], w, com, self._acc, mass,
                st.gravity_mps2, st.ft_foot_inertia).wrench
                for s, (R, force_s, torque_s, site_pos, body, mass, Ri, _, w, com) in self._ft.items()}

    @property
    def actuator_lag_s(self) -> float:
        """Ramp-following lag of the servos tau = kp e - kv qd: e = (kv / kp) qd, i.e. the
        configured time constant (issue 12's actuator lead uses it); PyBullet's value by default."""
        return float(self.settings.servo_time_constant_s)

    @property
    def standing_push_settings(self) -> dict:
        """The delay schedule's standing push settings on this engine, per delay in samples
        (:class:`~wholebody.control.delay_schedule.StandingPushSettings`; docs/realism.md "The 3 ms
        rectangle by default"). 3 ms: the x momentum observer through two 50 Hz stages (less of the
        differenced velocity's noise; margins as without it); no push-force lead (the push reaches
        this engine's ZMP a sample late, the observer's inverse is unstable on its constants); no y
        setting (a y servo of 4 brings the y rectangle to 3.0-3.4 mm but costs the delay margin)."""
        from ..control.delay_schedule import StandingPushSettings

        return {3: StandingPushSettings(k_zmp=(4.0, 0.0), observer_order=(2, 1), observer_cutoff_hz=(50.0, None))}

    def add_payload(self, link: str, mass_kg: float, offset_in_link_m: Sequence[float]) -> None:
        """Fix a point mass ``mass_kg`` (the inertia of a 5 cm sphere, no collision, as on
        PyBullet) to ``link`` at ``offset_in_link_m`` from its URDF frame: a body added to the
        spec, the model recompiled, the state kept."""
        if link not in self.link_index or self.link_index[link] == self.root_body:
            raise RobotModelError("the payload needs a link other than the base")
        d = self.d
        qpos, qvel, ctrl = d.qpos.copy(), d.qvel.copy(), d.ctrl.copy()
        parent = next(b for b in self.spec.bodies if b.name == link)
        body = parent.add_body()
        body.name = "payload"
        body.pos = [float(x) for x in offset_in_link_m]
        body.mass = float(mass_kg)
        inertia = 0.4 * float(mass_kg) * 0.05 ** 2
        body.inertia = [inertia, inertia, inertia]
        body.ipos = [0.0, 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.explicitinertial = True
        self._compile()
        self.d.qpos[:], self.d.qvel[:], self.d.ctrl[:] = qpos, qvel, ctrl
        self.mujoco.mj_forward(self.m, self.d)

    # ------------------------------------------------------------------ state
    def reset_configuration(self, q_pin: np.ndarray, v_pin: np.ndarray | None = None) -> None:
        """Teleport the robot to a pinocchio configuration (zero velocity unless given)."""
        m, d = self.m, self.d
        if v_pin is None:
            v_pin = np.zeros(self.model.nv)
        d.qpos[:3] = q_pin[:3]
        d.qpos[3:7] = (q_pin[6], q_pin[3], q_pin[4], q_pin[5])
        d.qpos[self.mj_q_indices] = q_pin[self.pin_q_indices]
        R = _quat_xyzw_to_matrix(q_pin[3:7])
        d.qvel[:3] = R @ v_pin[:3]
        d.qvel[3:6] = v_pin[3:6]
        d.qvel[self.mj_v_indices] = v_pin[self.pin_v_indices]
        self.mujoco.mj_forward(m, d)

    def set_joint_targets(self, joint_positions: np.ndarray) -> None:
        """Position-servo targets of the actuated joints, in pinocchio joint order."""
        self._target[:] = joint_positions
        np.add(self._target, self._integral, out=self._ctrl)

    def apply_force(self, force_in_world_n: np.ndarray, point_in_world_m: np.ndarray, link: str | None = None) -> None:
        """Apply a world-frame force at a world point on ``link`` (base link if None) during
        the next step (accumulated, cleared after the step, like PyBullet)."""
        b = self.root_body if link is None else self.link_index_of(link)
        f0, f1, f2 = np.asarray(force_in_world_n, dtype=float).tolist()
        x0, x1, x2 = self._xipos[b].tolist()
        p0, p1, p2 = np.asarray(point_in_world_m, dtype=float).tolist()
        t0, t1, t2 = _cross(p0 - x0, p1 - x1, p2 - x2, f0, f1, f2)
        # xfrc[b] += (force, torque), the same float additions on the row's values
        row = self._xfrc[b]
        a0, a1, a2, a3, a4, a5 = row.tolist()
        row[:] = (a0 + f0, a1 + f1, a2 + f2, a3 + t0, a4 + t1, a5 + t2)
        self._pushed.add(b)

    def link_index_of(self, link: str) -> int:
        if link not in self.link_index:
            raise RobotModelError(f"robot has no link {link!r}")
        return self.link_index[link]

    def step(self) -> None:
        """Advance the physics by one time step (see module docstring)."""
        mujoco, m, d = self.mujoco, self.m, self.d
        if self._integral_gain > 0.0:
            self._integral += self._integral_gain * (self._target - self._qpos.take(self.mj_q_indices))
            np.add(self._target, self._integral, out=self._ctrl)
        mujoco.mj_step(m, d)
        if self.settings.forward_after_step:
            mujoco.mj_forward(m, d)
        if self._pushed:
            for b in self._pushed:
                self._xfrc[b] = 0.0
            self._pushed.clear()
        self.step_count += 1
        self.time_s = self.step_count * self.settings.dt_s

    def read(self, q_out: np.ndarray, v_out: np.ndarray) -> None:
        """Write the pinocchio configuration and velocity (root frame, local velocities)."""
        qpos, qvel = self._qpos, self._qvel
        if self._q_take is not None:  # the same values as below, two takes instead of five writes
            qpos.take(self._q_take, out=q_out, mode="clip")  # valid indices: clip = raise, unbuffered
            if q_out[6] < 0.0:
                np.negative(q_out[3:7], out=q_out[3:7])
            self._quat2mat(self._root_rot9, qpos[3:7])
            v_out[:3] = self._root_rot.T @ qvel[:3]
            qvel.take(self._v_take, out=v_out[3:], mode="clip")
            return
        p0, p1, p2, w, x, y, z = qpos[:7].tolist()
        if w < 0.0:
            w, x, y, z = -w, -x, -y, -z
        q_out[:7] = (p0, p1, p2, x, y, z, w)
        self._quat2mat(self._root_rot9, qpos[3:7])
        v_out[:3] = self._root_rot.T @ qvel[:3]
        v_out[3:6] = qvel[3:6]
        if self._pin_q_slice is not None:  # pinocchio's joints in one block: take into it, no temporary
            qpos.take(self.mj_q_indices, out=q_out[self._pin_q_slice])
            qvel.take(self.mj_v_indices, out=v_out[self._pin_v_slice])
        else:
            q_out[self.pin_q_indices] = qpos[self.mj_q_indices]
            v_out[self.pin_v_indices] = qvel[self.mj_v_indices]

    # ------------------------------------------------------------------ contacts
    def _floor_contacts(self) -> Iterator[tuple[int, Any, int, bool]]:
        """(contact index, contact, robot geom, robot geom is geom2) of every floor contact."""
        d, floor = self.d, self.floor_geom
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if g1 == floor:
                yield i, c, g2, True
            elif g2 == floor:
                yield i, c, g1, False

    def _foot_contact_rows(self) -> Iterator[tuple[str, float, float, float, float, float, float, float]]:
        """(side, x, y, z, normal_force_n, force on the foot in the world x, y, z) of every
        foot-floor contact, on floats.

        ``mj_contactForce`` gives the force geom1 exerts on geom2 in the contact frame
        (rows of ``contact.frame``: normal from geom1 to geom2, then two tangents); it is
        the force on the foot when the foot is geom2, its opposite when the foot is geom1.
        With elliptic cones it copies ``efc_force[efc_address : +dim]`` (same bits): the contact
        arrays are read once and the loop runs on floats (numpy per contact is slower for <= 8;
        one ``MjContact`` wrapper per contact costs ~4 us)."""
        d = self.d
        if d.ncon == 0:
            return
        floor, sides = self.floor_geom, self._foot_side_of_geom
        con = d.contact
        efc = None
        if self._elliptic:
            dims, adrs = con.dim.tolist(), con.efc_address.tolist()
            if min(dims) == 3 and min(adrs) >= 0:
                efc = d.efc_force.tolist()
        if efc is None:
            adrs = range(d.ncon)  # (the contact index for mj_contactForce)
        w, contact_force, m = self._wrench, self._contact_force, self.m
        for i, (g1, g2), a, (f00, f01, f02, f10, f11, f12, f20, f21, f22), (x, y, z) in zip(
                range(d.ncon), con.geom.tolist(), adrs, con.frame.tolist(), con.pos.tolist()):
            if g1 == floor:
                g, sign = g2, 1.0
            elif g2 == floor:
                g, sign = g1, -1.0
            else:
                continue
            side = sides.get(g)
            if side is None:
                continue
            if efc is not None:
                fn, t1, t2 = efc[a], efc[a + 1], efc[a + 2]
            else:
                contact_force(m, d, i, w)
                fn, t1, t2 = w[:3].tolist()
            yield (side, x, y, z, fn, sign * (fn * f00 + t1 * f10 + t2 * f20),
                   sign * (fn * f01 + t1 * f11 + t2 * f21), sign * (fn * f02 + t1 * f12 + t2 * f22))

    def foot_contacts(self) -> dict[str, list[tuple[float, float, float, float, tuple]]]:
        """Contact points between each foot and the floor: per side a list of
        (x, y, z, normal_force_n, force_on_foot_in_world_n (3-tuple)) (:meth:`_foot_contact_rows`)."""
        out: dict[str, list] = {"left": [], "right": []}
        for side, x, y, z, fn, fx, fy, fz in self._foot_contact_rows():
            out[side].append((x, y, z, fn, (fx, fy, fz)))
        return out

    def foot_contact_wrenches(self) -> dict[str, tuple[float, float, float, tuple[float, float, float]]]:
        """Per side :func:`~wholebody.sim.zmp.foot_contact_wrench` of :meth:`foot_contacts`
        (normal force, CoP x, y, total force on the foot in the world), in one pass over the
        contacts without building the point lists: the same float operations in the same order
        (``tests/test_hot_path.py`` checks ``==``); with elliptic cones, the compiled sums of
        :mod:`wholebody.sim._mujoco_readout` when they are built (the same operations: ``==``)."""
        if self._compiled is not None and self._elliptic:
            d = self.d
            con = d.contact
            sums = self._compiled.foot_contact_sums(con.geom, con.frame, con.pos, con.dim, con.efc_address,
                                                    d.efc_force, self._side_code, self.floor_geom)
            if sums is not None:
                return _wrenches_of_sums(*sums)
        lz = lsx = lsy = lfx = lfy = lfz = 0.0
        rz = rsx = rsy = rfx = rfy = rfz = 0.0
        for side, x, y, _, fn, fx, fy, fz in self._foot_contact_rows():
            if side == "left":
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
        nan = math.nan
        return {"left": (0.0, nan, nan, (lfx, lfy, lfz)) if lz <= 0.0 else (lz, lsx / lz, lsy / lz, (lfx, lfy, lfz)),
                "right": (0.0, nan, nan, (rfx, rfy, rfz)) if rz <= 0.0 else (rz, rsx / rz, rsy / rz, (rfx, rfy, rfz))}

    def other_contacts(self) -> list[int]:
        """Bodies other than the feet touching the floor (a fall indicator)."""
        return sorted({int(self.m.geom_bodyid[g]) for _, _, g, _ in self._floor_contacts()
                       if g not in self._foot_side_of_geom})

    def contact_penetration_m(self) -> float:
        """Deepest foot-floor penetration of the current contacts [m] (>= 0)."""
        depth = 0.0
        for _, c, g, _ in self._floor_contacts():
            if g in self._foot_side_of_geom:
                depth = max(depth, -float(c.dist))
        return depth

    def ankle_floor_wrench(self, side: str, sole_rows: list | None = None) -> tuple[tuple, tuple, tuple]:
        """Floor wrench on one foot from the force/torque sensors at its ankle site:
        ``(force_in_world_n, moment_in_world_nm about the site, site_in_world_m)``.

        MuJoCo's force/torque sensor gives, in the site frame, the wrench the parent exerts on
        the foot subtree across the ankle (the interaction wrench ``cfrc_int`` of the foot
        body, the torque about the site; standing, its z force is about minus half the weight
        plus the foot's); it includes the actuator torque along the joint axis. Newton-Euler
        of the foot (mass m_f, CoM c_f, inertia I_c; ``mj_objectAcceleration`` gives the
        specific force a_c - g and the angular acceleration alpha, as a foot IMU would):
        F_floor = -F_s + m_f (a_c - g),
        M_floor(r) = -M_s + (c_f - r) x m_f (a_c - g) + I_c alpha + omega x I_c omega.
        With :attr:`MuJoCoSettings.ft_foot_inertia` off, the foot is taken as static
        (a_c = alpha = omega = 0), as on PyBullet. ``sole_rows`` is unused."""
        # hot path (twice a step), on Python floats: the 3x3 products summed left to right (numpy's
        # BLAS products may fuse or reorder them: the results differ from the array code in the
        # last bits, <= 1e-12 N / N m, tests/test_hot_path.py); the F/T ZMP is recorded, never fed back.
        # Compiled (wholebody/sim/_mujoco_readout.pyx) when built: the same operations (==)
        if self._ft_compiled is not None:
            if self.settings.ft_foot_inertia:
                self._object_acceleration(self.m, self.d, self._obj_body, self._ft[side][4], self._acc, 0)
            return self._ft_compiled[side]()
        R, force_s, torque_s, site_pos, body, mass, Ri, inertia_col, w, com = self._ft[side]
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = R.tolist()
        wrench_s = self._ft_sensor[side]
        if wrench_s is not None:  # force then torque in one slice
            F0, F1, F2, T0, T1, T2 = wrench_s.tolist()
        else:
            F0, F1, F2 = force_s.tolist()
            T0, T1, T2 = torque_s.tolist()
        f0, f1, f2 = a00 * F0 + a01 * F1 + a02 * F2, a10 * F0 + a11 * F1 + a12 * F2, a20 * F0 + a21 * F1 + a22 * F2
        m0, m1, m2 = a00 * T0 + a01 * T1 + a02 * T2, a10 * T0 + a11 * T1 + a12 * T2, a20 * T0 + a21 * T1 + a22 * T2
        r0, r1, r2 = site_pos.tolist()
        if self.settings.ft_foot_inertia:
            acc = self._acc
            self._object_acceleration(self.m, self.d, self._obj_body, body, acc, 0)
            al0, al1, al2, s0, s1, s2 = acc.tolist()
            (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = Ri.tolist()
            I0, I1, I2 = self._inertia[side]
            w0, w1, w2 = w.tolist()
            # I_world v = Ri (I (Ri^T v)) for the angular acceleration and the angular velocity
            e0 = I0 * (b00 * al0 + b10 * al1 + b20 * al2)
            e1 = I1 * (b01 * al0 + b11 * al1 + b21 * al2)
            e2 = I2 * (b02 * al0 + b12 * al1 + b22 * al2)
            i0, i1, i2 = b00 * e0 + b01 * e1 + b02 * e2, b10 * e0 + b11 * e1 + b12 * e2, b20 * e0 + b21 * e1 + b22 * e2
            g0 = I0 * (b00 * w0 + b10 * w1 + b20 * w2)
            g1 = I1 * (b01 * w0 + b11 * w1 + b21 * w2)
            g2 = I2 * (b02 * w0 + b12 * w1 + b22 * w2)
            h0, h1, h2 = b00 * g0 + b01 * g1 + b02 * g2, b10 * g0 + b11 * g1 + b12 * g2, b20 * g0 + b21 * g1 + b22 * g2
            c0, c1, c2 = _cross(w0, w1, w2, h0, h1, h2)
            dH0, dH1, dH2 = i0 + c0, i1 + c1, i2 + c2
        else:
            s0, s1, s2 = 0.0, 0.0, self.settings.gravity_mps2
            dH0 = dH1 = dH2 = 0.0
        x0, x1, x2 = com.tolist()
        l0, l1, l2 = x0 - r0, x1 - r1, x2 - r2
        ms0, ms1, ms2 = mass * s0, mass * s1, mass * s2
        c0, c1, c2 = _cross(l0, l1, l2, ms0, ms1, ms2)
        return (-f0 + ms0, -f1 + ms1, -f2 + ms2), \
            (-m0 + c0 + dH0, -m1 + c1 + dH1, -m2 + c2 + dH2), (r0, r1, r2)

    # ------------------------------------------------------------------ links
    def link_pose(self, link: str) -> np.ndarray:
        """World pose (4x4) of a link's URDF frame."""
        b = self.link_index_of(link)
        T = np.eye(4)
        T[:3, :3] = self.d.xmat[b].reshape(3, 3)
        T[:3, 3] = self.d.xpos[b]
        return T

    def link_com_in_world_m(self, link: str) -> np.ndarray:
        """World position of a link's centre of mass."""
        return np.array(self.d.xipos[self.link_index_of(link)])

    def total_mass_kg(self) -> float:
        return float(self.m.body_subtreemass[self.root_body])

    def com_in_world_m(self) -> np.ndarray:
        """Whole-body CoM of the current state (after :meth:`reset_configuration` / :meth:`step`)."""
        return np.array(self.d.subtree_com[self.root_body])

    def close(self) -> None:
        """Nothing to release (kept for the backend interface)."""


def _wrenches_of_sums(lz: float, lsx: float, lsy: float, lfx: float, lfy: float, lfz: float,
                      rz: float, rsx: float, rsy: float, rfx: float, rfy: float, rfz: float) -> dict:
    """:meth:`MuJoCoBackend.foot_contact_wrenches`' result from the compiled per-foot sums."""
    nan = math.nan
    return {"left": (0.0, nan, nan, (lfx, lfy, lfz)) if lz <= 0.0 else (lz, lsx / lz, lsy / lz, (lfx, lfy, lfz)),
            "right": (0.0, nan, nan, (rfx, rfy, rfz)) if rz <= 0.0 else (rz, rsx / rz, rsy / rz, (rfx, rfy, rfz))}


def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> tuple[float, float, float]:
    """a x b on floats, with numpy.cross's operations (a1 b2 - a2 b1, ...), without its overhead."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def _quat_xyzw_to_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = (float(c) for c in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
