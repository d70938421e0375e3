"""PyBullet backend: DIRECT mode, 1 kHz physics, plane floor, joint position control.

Settings that a trial found stable (:class:`SimSettings`): 50 solver iterations (fewer give
centimetre ZMP jitter), ``velocityGain`` 1.0, lateral friction 1.0 on feet and floor (the
scenario key ``ground.friction``), self-collision off (plain self-collision blows Talos up),
URDF effort limits as motor forces. Contact-consistency settings (issue 10, measured in
docs/contact.md): ``globalCFM`` 1e-5 (on; without it the two feet squeeze each other with up to
187 N standing still and stick-slip by 12 mm ZMP jumps); ``positionGain`` stays at PyBullet's
0.1 (0.05 cures the 500 Hz chatter after a capture step but the walk reaches 1.59 sigma_y; the
controller's ZMP low-pass cures it instead); ``frictionAnchor`` on the feet (on by default, opt
out with the scenario key ``sim: {friction_anchor: false}``) with ``frictionERP`` 0.005 and a
``contactBreakingThreshold`` of 0.005 (applied with the anchor only) meets the quiet-standing
targets (with CFM alone a standing foot creeps 12-22 um/s at zero tangential force and the rigid
posture's squeeze ratchets up to 117 N in 30 s). The threshold bounds how stale an anchor can be:
Bullet keeps a cached contact point unchanged while its impulse is inside the friction cone, also
a point that carries no load (a foot approaching the floor, or momentarily unloaded in a landing
bounce), so the foot moves away from its anchor and frictionERP pulls it back at the next load;
at PyBullet's 0.02 (x ~0.16 m for the foot box: ~3.2 mm of drift) capture-step landings bounced
more (52 vs 36 chatter samples over 12 capture steps), at 0.005 (~0.8 mm) they do not (37). At
PyBullet's frictionERP 0.2 the touch-downs bounce.

Floating-base conventions: PyBullet's base pose and velocity are those of the base link's
INERTIAL frame (offset and, with ``URDF_USE_INERTIA_FROM_FILE``, rotated); pinocchio wants
the URDF root frame with velocities in the root (local) frame. :meth:`PyBulletBackend.read`
converts; :meth:`PyBulletBackend.reset_configuration` does the inverse.

Joint order differs between PyBullet and pinocchio: everything is mapped by joint name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..body.assets import configure_pybullet_search_path
from ..exceptions import DependencyError, RobotModelError
from .zmp import floor_wrench_from_ankle_sensor, foot_contact_wrench

if TYPE_CHECKING:
    from ..body.model import RobotModel


def _pybullet() -> Any:
    try:
        import pybullet
    except ImportError as exc:  # pragma: no cover
        raise DependencyError("PyBullet is required for the simulation: pip install pybullet==3.2.7") from exc
    return pybullet


@dataclass(frozen=True)
class SimSettings:
    """Physics settings (defaults: the stable trial settings).

    Attributes:
        dt_s: physics time step [s].
        solver_iterations: PyBullet constraint solver iterations.
        position_gain: POSITION_CONTROL positionGain (PyBullet's default, 0.1: a 10 ms lag).
        velocity_gain: POSITION_CONTROL velocityGain.
        lateral_friction: friction coefficient between the feet and the floor (the floor's
            coefficient; the feet's is 1.0, and Bullet multiplies the two).
        gravity_mps2: gravity [m/s^2].
        self_collision: enable self-collision (off: it blows the robot up).
        global_cfm: constraint force mixing of every PyBullet constraint
            (``setPhysicsEngineParameter(globalCFM=...)``); None keeps PyBullet's default.
            A small CFM makes the contacts and motors slightly compliant, which turns the
            statically indeterminate leg-floor loop of double support into a determinate one
            (docs/contact.md).
        friction_anchor: PyBullet ``frictionAnchor`` on the feet (a contact point keeps its
            anchor while it sticks instead of letting the foot creep; on by default, the scenario
            key ``sim: {friction_anchor: false}`` opts out). Set once at load: Bullet
            keeps a sticking cached contact point as it is, so switching the anchor on at run time
            (``changeDynamics``) has no effect on a foot already on the floor, and rebuilding the
            foot's contact manifold to force it kicks the stance (measured, docs/contact.md).
        friction_erp: ``setPhysicsEngineParameter(frictionERP=...)``, the fraction of an anchored
            contact point's tangential drift corrected per step (it acts only with
            ``friction_anchor``; without it the runs are bit-identical); None keeps PyBullet's
            default (0.2). 0.005: the drift an anchor lets through is the creep rate times
            dt / frictionERP (~4 nm at 20 um/s), and an anchor displaced at an impact is pulled
            back over ~0.2 s instead of 5 ms (0.2 makes touch-downs bounce, 0.002 drags the walk's
            landed foot, 0.01-0.05 chatter more at capture-step landings).
        contact_breaking_threshold: ``setPhysicsEngineParameter(contactBreakingThreshold=...)``,
            applied only with ``friction_anchor`` (without it PyBullet's 0.02 is kept, so the
            opt-out runs as before); None keeps PyBullet's. Bullet scales it by the shape's
            angular motion disc (~0.16 m for the foot box): a cached contact point is dropped once
            the two bodies' points have drifted apart tangentially, or separated, by more than
            ~0.16 x this value. An anchor is kept unchanged while its impulse is inside the
            friction cone, including at zero load (a foot approaching the floor or unloaded for a
            few ms in a landing bounce), so the threshold bounds the anchor's stale offset that
            frictionERP pulls back at the next load: 0.005 (~0.8 mm) keeps capture-step landings
            as quiet as without anchors (37 vs 36 chatter samples over 12 capture steps; 52 at
            0.02) and the walk's touch-down internal force at 71 N (126 N at 0.02, 64 N without
            anchors); docs/contact.md "Standing slip".
    """

    dt_s: float = 0.001
    solver_iterations: int = 50
    position_gain: float = 0.1
    velocity_gain: float = 1.0
    lateral_friction: float = 1.0
    gravity_mps2: float = 9.81
    self_collision: bool = False
    global_cfm: float | None = 1e-5
    friction_anchor: bool = True
    friction_erp: float | None = 0.005
    contact_breaking_threshold: float | None = 0.005

    def __post_init__(self) -> None:
        from ..exceptions import ParameterError

        if not (self.lateral_friction > 0 and math.isfinite(self.lateral_friction)):
            raise ParameterError("ground.friction", f"must be a finite number > 0, got {self.lateral_friction!r}")
        if self.global_cfm is not None and not (0 <= self.global_cfm < 1e-2):
            raise ParameterError("sim.global_cfm", f"must be in [0, 0.01), got {self.global_cfm!r}")
        if self.friction_erp is not None and not (0 < self.friction_erp <= 1):
            raise ParameterError("sim.friction_erp", f"must be in (0, 1], got {self.friction_erp!r}")
        cbt = self.contact_breaking_threshold
        if cbt is not None and not (0 < cbt <= 1 and math.isfinite(cbt)):
            raise ParameterError("sim.contact_breaking_threshold", f"must be in (0, 1], got {cbt!r}")


def _quat_to_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Rotation matrix -> quaternion xyzw (w >= 0)."""
    import pinocchio as pin

    q = pin.Quaternion(R).coeffs()  # x y z w
    q = np.array(q, dtype=float)
    return q if q[3] >= 0 else -q


class PyBulletBackend:
    """One PyBullet DIRECT client holding the robot and a plane.

    Args:
        model: robot description (URDF, joint names, feet).
        q_init: initial pinocchio configuration (root frame); joints are reset to it and the
            position-control targets set to it.
        settings: physics settings.
    """

    def __init__(self, model: "RobotModel", q_init: np.ndarray, settings: SimSettings | None = None) -> None:
        p = _pybullet()
        self.p = p
        self.model = model
        self.settings = settings or SimSettings()
        s = self.settings
        self.client = p.connect(p.DIRECT)
        cid = self.client
        configure_pybullet_search_path(model.assets, cid)
        p.resetSimulation(physicsClientId=cid)
        p.setPhysicsEngineParameter(fixedTimeStep=s.dt_s, numSolverIterations=s.solver_iterations,
                                    numSubSteps=0, deterministicOverlappingPairs=1,
                                    jointFeedbackMode=p.JOINT_FEEDBACK_IN_WORLD_SPACE,
                                    physicsClientId=cid)
        if s.global_cfm is not None:
            p.setPhysicsEngineParameter(globalCFM=s.global_cfm, physicsClientId=cid)
        if s.friction_erp is not None:
            p.setPhysicsEngineParameter(frictionERP=s.friction_erp, physicsClientId=cid)
        if s.friction_anchor and s.contact_breaking_threshold is not None:
            # before any contact manifold exists (a manifold keeps the threshold it was made with)
            p.setPhysicsEngineParameter(contactBreakingThreshold=s.contact_breaking_threshold, physicsClientId=cid)
        p.setGravity(0.0, 0.0, -s.gravity_mps2, physicsClientId=cid)
        plane_shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        self.plane = p.createMultiBody(0.0, plane_shape, physicsClientId=cid)
        flags = p.URDF_USE_INERTIA_FROM_FILE
        if s.self_collision:
            flags |= p.URDF_USE_SELF_COLLISION
        self.robot = p.loadURDF(str(model.assets.urdf_path), [0, 0, 1], flags=flags, physicsClientId=cid)
        self.link_index: dict[str, int] = {}
        joint_index: dict[str, int] = {}
        max_force: dict[str, float] = {}
        for i in range(p.getNumJoints(self.robot, physicsClientId=cid)):
            info = p.getJointInfo(self.robot, i, physicsClientId=cid)
            self.link_index[info[12].decode()] = i
            if info[2] != p.JOINT_FIXED:
                joint_index[info[1].decode()] = i
                max_force[info[1].decode()] = float(info[10])
        if sorted(joint_index) != sorted(model.joint_names):
            raise RobotModelError("PyBullet and pinocchio see different actuated joints")
        names = model.joint_names
        self.joint_names = names
        self.pb_joint_indices = [joint_index[n] for n in names]  # pinocchio order
        self.pin_q_indices = np.array([model.q_index[n] for n in names])
        self.pin_v_indices = np.array([model.v_index[n] for n in names])
        self.effort_limits_nm = np.array([max_force[n] for n in names])
        base_root_link = p.getBodyInfo(self.robot, physicsClientId=cid)[0].decode()
        self.link_index[base_root_link] = -1
        dyn = p.getDynamicsInfo(self.robot, -1, physicsClientId=cid)
        self.base_inertial_pos_in_root = np.array(dyn[3], dtype=float)
        self.R_root_inertial = _quat_to_matrix(*dyn[4])
        self.foot_link_index = {side: self.link_index[f.link] for side, f in model.feet.items()}
        self._foot_side_of_link = {v: k for k, v in self.foot_link_index.items()}
        for side, link in self.foot_link_index.items():
            # Bullet combines the two bodies' coefficients by their PRODUCT: the feet get 1.0 and the
            # floor the friction, so that a foot on the floor has exactly ``lateral_friction``
            # (0.7 on both would give 0.49)
            p.changeDynamics(self.robot, link, lateralFriction=1.0,
                             frictionAnchor=int(s.friction_anchor), physicsClientId=cid)
        p.changeDynamics(self.plane, -1, lateralFriction=s.lateral_friction, physicsClientId=cid)
        self.ankle_pb_index = {side: joint_index[f.ankle_joint] for side, f in model.feet.items()}
        for idx in self.ankle_pb_index.values():
            p.enableJointForceTorqueSensor(self.robot, idx, True, physicsClientId=cid)
        self._ankle_pos = [self.pb_joint_indices.index(self.ankle_pb_index[s]) for s in ("left", "right")]
        self._ankle_row = {"left": 0, "right": 1}
        self._foot_points_in_sole = self._ankle_sensor_points()
        self._foot_mass = {side: f.mass_kg for side, f in model.feet.items()}
        self._joint_states: tuple = ()
        qri = _matrix_to_quat(self.R_root_inertial)
        self._conj_q_root_inertial = (-float(qri[0]), -float(qri[1]), -float(qri[2]), float(qri[3]))
        self._c_in_root = tuple(float(c) for c in self.base_inertial_pos_in_root)
        self._velocity_gains = [s.velocity_gain] * len(names)
        self._position_gains = [s.position_gain] * len(names)
        self._forces = list(self.effort_limits_nm)
        self.time_s = 0.0
        self.step_count = 0
        self.reset_configuration(q_init)
        self.set_joint_targets(q_init[self.pin_q_indices])

    def _ankle_sensor_points(self) -> dict[str, tuple]:
        """Per foot, constant in the SOLE frame: (sensor point = PyBullet foot link inertial
        origin, foot CoM, ankle joint axis (a direction))."""
        import pinocchio as pin

        p, m = self.p, self.model
        pin.forwardKinematics(m.model, m.data, m.q_reference)
        out = {}
        self.ankle_sensor_in_link_m: dict[str, np.ndarray] = {}
        for side, foot in m.feet.items():
            fid = m.frame_id(m.sole_frames[side])
            jid = m.model.getJointId(foot.ankle_joint)
            if m.model.frames[fid].parentJoint != jid:
                raise RobotModelError("sole frame must hang from the ankle joint")
            dyn = p.getDynamicsInfo(self.robot, self.foot_link_index[side], physicsClientId=self.client)
            sensor_in_link = np.array(dyn[3], dtype=float)
            self.ankle_sensor_in_link_m[side] = sensor_in_link
            sole = m.model.frames[fid].placement       # sole in the ankle joint frame
            axis_in_joint = np.array(m.data.joints[jid].S).reshape(6, -1)[3:, 0]
            sensor_in_sole = sole.inverse().act(sensor_in_link)
            axis_in_sole = sole.rotation.T @ axis_in_joint
            out[side] = (tuple(sensor_in_sole.tolist()), tuple(foot.com_in_sole_m.tolist()),
                         tuple(axis_in_sole.tolist()))
        return out

    # ------------------------------------------------------------------ state
    def reset_configuration(self, q_pin: np.ndarray, v_pin: np.ndarray | None = None) -> None:
        """Teleport the robot to a pinocchio configuration (zero velocity unless given)."""
        p, cid = self.p, self.client
        R_root = _quat_to_matrix(*q_pin[3:7])
        pos_in = q_pin[:3] + R_root @ self.base_inertial_pos_in_root
        quat_in = _matrix_to_quat(R_root @ self.R_root_inertial)
        p.resetBasePositionAndOrientation(self.robot, pos_in.tolist(), quat_in.tolist(), physicsClientId=cid)
        if v_pin is None:
            v_pin = np.zeros(self.model.nv)
        v_root_world = R_root @ v_pin[:3]
        w_world = R_root @ v_pin[3:6]
        v_in_world = v_root_world + np.cross(w_world, pos_in - q_pin[:3])
        p.resetBaseVelocity(self.robot, v_in_world.tolist(), w_world.tolist(), physicsClientId=cid)
        for name, idx, iq, iv in zip(self.joint_names, self.pb_joint_indices, self.pin_q_indices, self.pin_v_indices):
            p.resetJointState(self.robot, idx, float(q_pin[iq]), float(v_pin[iv]), physicsClientId=cid)

    def set_joint_targets(self, joint_positions: np.ndarray) -> None:
        """Position-control targets for the actuated joints, in pinocchio joint order
        (``q_pin[7:]`` ordering), motor forces = URDF effort limits."""
        self.p.setJointMotorControlArray(
            self.robot, self.pb_joint_indices, self.p.POSITION_CONTROL,
            targetPositions=[float(x) for x in joint_positions],
            forces=self._forces, positionGains=self._position_gains, velocityGains=self._velocity_gains,
            physicsClientId=self.client,
        )

    def apply_force(self, force_in_world_n: np.ndarray, point_in_world_m: np.ndarray, link: str | None = None) -> None:
        """Apply a world-frame force at a world point on ``link`` (base link if None) for the
        next step (PyBullet clears external forces after each step)."""
        idx = -1 if link is None else self.link_index_of(link)
        self.p.applyExternalForce(self.robot, idx, [float(f) for f in force_in_world_n],
                                  [float(x) for x in point_in_world_m], self.p.WORLD_FRAME,
                                  physicsClientId=self.client)

    def link_index_of(self, link: str) -> int:
        if link not in self.link_index:
            raise RobotModelError(f"robot has no link {link!r}")
        return self.link_index[link]

    def step(self) -> None:
        """Advance the physics by one time step."""
        self.p.stepSimulation(physicsClientId=self.client)
        self.step_count += 1
        self.time_s = self.step_count * self.settings.dt_s

    def read(self, q_out: np.ndarray, v_out: np.ndarray) -> None:
        """Write the pinocchio configuration and velocity (root frame, local velocities) of
        the simulated robot into ``q_out`` (nq,) and ``v_out`` (nv,); keep the raw joint
        states (reaction wrenches for the ankle sensors) for :meth:`ankle_wrenches`."""
        p, cid, robot = self.p, self.client, self.robot
        pos, quat = p.getBasePositionAndOrientation(robot, physicsClientId=cid)
        lin, ang = p.getBaseVelocity(robot, physicsClientId=cid)
        # root orientation q_root = q_inertial * conj(q_root_inertial)   (Hamilton, xyzw)
        ax, ay, az, aw = quat
        bx, by, bz, bw = self._conj_q_root_inertial
        x = aw * bx + ax * bw + ay * bz - az * by
        y = aw * by - ax * bz + ay * bw + az * bx
        z = aw * bz + ax * by - ay * bx + az * bw
        w = aw * bw - ax * bx - ay * by - az * bz
        if w < 0.0:
            x, y, z, w = -x, -y, -z, -w
        r00 = 1 - 2 * (y * y + z * z); r01 = 2 * (x * y - z * w); r02 = 2 * (x * z + y * w)
        r10 = 2 * (x * y + z * w); r11 = 1 - 2 * (x * x + z * z); r12 = 2 * (y * z - x * w)
        r20 = 2 * (x * z - y * w); r21 = 2 * (y * z + x * w); r22 = 1 - 2 * (x * x + y * y)
        cx, cy, cz = self._c_in_root
        ox = r00 * cx + r01 * cy + r02 * cz
        oy = r10 * cx + r11 * cy + r12 * cz
        oz = r20 * cx + r21 * cy + r22 * cz
        wx, wy, wz = ang
        vx = lin[0] - (wy * oz - wz * oy)
        vy = lin[1] - (wz * ox - wx * oz)
        vz = lin[2] - (wx * oy - wy * ox)
        q_out[:7] = (pos[0] - ox, pos[1] - oy, pos[2] - oz, x, y, z, w)
        v_out[:6] = (r00 * vx + r10 * vy + r20 * vz, r01 * vx + r11 * vy + r21 * vz, r02 * vx + r12 * vy + r22 * vz,
                     r00 * wx + r10 * wy + r20 * wz, r01 * wx + r11 * wy + r21 * wz, r02 * wx + r12 * wy + r22 * wz)
        states = p.getJointStates(robot, self.pb_joint_indices, physicsClientId=cid)
        q_out[self.pin_q_indices] = [st[0] for st in states]
        v_out[self.pin_v_indices] = [st[1] for st in states]
        self._joint_states = states

    def ankle_wrenches(self) -> tuple[tuple, tuple]:
        """Raw ankle sensor readouts of the last :meth:`read` (call it first), ordered (left,
        right): reaction wrenches ``(Fx, Fy, Fz, Mx, My, Mz)`` in world space and applied
        motor torques about the joint axis."""
        states = self._joint_states
        left, right = states[self._ankle_pos[0]], states[self._ankle_pos[1]]
        return (left[2], right[2]), (left[3], right[3])

    def ankle_floor_wrench(self, side: str, sole_rows: list) -> tuple[tuple, tuple, tuple]:
        """Floor wrench on one foot from its ankle F/T sensor (joint reaction of the last
        :meth:`read`), engine-neutral: ``(force_in_world_n, moment_in_world_nm about the
        sensor point, sensor_point_in_world_m)``; ``sole_rows`` is the sole pose (4x4, as
        nested lists) that places the sensor point, foot CoM and joint axis. PyBullet's
        reaction convention is handled by :func:`~wholebody.sim.zmp.floor_wrench_from_ankle_sensor`."""
        (r00, r01, r02, tx), (r10, r11, r12, ty), (r20, r21, r22, tz), _ = sole_rows
        (sx, sy, sz), (fx, fy, fzc), (ax, ay, az) = self._foot_points_in_sole[side]
        sensor_point = (r00 * sx + r01 * sy + r02 * sz + tx, r10 * sx + r11 * sy + r12 * sz + ty,
                        r20 * sx + r21 * sy + r22 * sz + tz)
        foot_com = (r00 * fx + r01 * fy + r02 * fzc + tx, r10 * fx + r11 * fy + r12 * fzc + ty,
                    r20 * fx + r21 * fy + r22 * fzc + tz)
        axis = (r00 * ax + r01 * ay + r02 * az, r10 * ax + r11 * ay + r12 * az,
                r20 * ax + r21 * ay + r22 * az)
        state = self._joint_states[self._ankle_pos[self._ankle_row[side]]]
        Fg, Mg = floor_wrench_from_ankle_sensor(state[2], state[3], axis, self._foot_mass[side],
                                                foot_com, sensor_point, self.settings.gravity_mps2)
        return Fg, Mg, sensor_point

    def foot_contacts(self) -> dict[str, list[tuple[float, float, float, float, np.ndarray]]]:
        """Contact points between each foot and the floor: per side a list of
        (x, y, z, normal_force_n, force_on_foot_in_world_n (3-tuple))."""
        out: dict[str, list] = {"left": [], "right": []}
        for c in self.p.getContactPoints(self.robot, self.plane, physicsClientId=self.client):
            side = self._foot_side_of_link.get(c[3])
            if side is None:
                continue
            fn, n, f1, d1, f2, d2 = c[9], c[7], c[10], c[11], c[12], c[13]
            # force of the floor on the foot: normal on B points from B (plane) to A (robot)
            f = (fn * n[0] + f1 * d1[0] + f2 * d2[0],
                 fn * n[1] + f1 * d1[1] + f2 * d2[1],
                 fn * n[2] + f1 * d1[2] + f2 * d2[2])
            pos = c[6]
            out[side].append((pos[0], pos[1], pos[2], fn, f))
        return out

    def foot_contact_wrenches(self) -> dict[str, tuple[float, float, float, tuple[float, float, float]]]:
        """Per side :func:`~wholebody.sim.zmp.foot_contact_wrench` of :meth:`foot_contacts`
        (normal force, CoP x, y, total force on the foot in the world)."""
        return {side: foot_contact_wrench(points) for side, points in self.foot_contacts().items()}

    def other_contacts(self) -> list[int]:
        """Links other than the feet touching the floor (a fall indicator)."""
        return sorted({c[3] for c in self.p.getContactPoints(self.robot, self.plane, physicsClientId=self.client)
                       if c[3] not in self._foot_side_of_link})

    def link_com_in_world_m(self, link: str) -> np.ndarray:
        """World position of a link's centre of mass (the base: its inertial origin)."""
        p = self.p
        idx = self.link_index_of(link)
        if idx == -1:
            pos, _ = p.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
            return np.array(pos)
        return np.array(p.getLinkState(self.robot, idx, computeForwardKinematics=True,
                                       physicsClientId=self.client)[0])

    def link_pose(self, link: str) -> np.ndarray:
        """World pose (4x4) of a link's URDF frame as PyBullet sees it."""
        p = self.p
        idx = self.link_index_of(link)
        if idx == -1:
            pos, quat = p.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
            R_in = _quat_to_matrix(*quat)
            R = R_in @ self.R_root_inertial.T
            T = np.eye(4)
            T[:3, :3] = R
            T[:3, 3] = np.asarray(pos) - R @ self.base_inertial_pos_in_root
            return T
        st = p.getLinkState(self.robot, idx, computeForwardKinematics=True, physicsClientId=self.client)
        T = np.eye(4)
        T[:3, :3] = _quat_to_matrix(*st[5])
        T[:3, 3] = st[4]
        return T

    @property
    def actuator_lag_s(self) -> float:
        """Ramp-following lag of the POSITION_CONTROL motors: the motor constraint asks for the
        velocity positionGain (q_target - q) / dt, a first-order lag of dt / positionGain."""
        return self.settings.dt_s / self.settings.position_gain

    @property
    def standing_push_settings(self) -> dict:
        """The delay schedule's standing push settings on this engine, per delay in samples
        (:class:`~wholebody.control.delay_schedule.StandingPushSettings`; docs/realism.md "The 3 ms
        rectangle by default"). 3 ms: the x push-force lead, 3e-5 s^2 (the measured best; the delay and
        gain margins as without it). No y setting: every one found that brings the y rectangle toward
        3 mm (a y lead with a y servo) costs the delay and the gain margin."""
        from ..control.delay_schedule import StandingPushSettings

        return {3: StandingPushSettings(k_zmp=(4.0, 0.0), force_lead_s2=(3.0e-5, 0.0))}

    def add_payload(self, link: str, mass_kg: float, offset_in_link_m: Any) -> None:
        """Fix a point mass ``mass_kg`` (a 5 cm sphere, no collision) to ``link`` at
        ``offset_in_link_m`` from its URDF frame (issue 12's ``payload``: the body feels it, the
        controller's model does not). A rigid fixed constraint: PyBullet cannot move a link's
        inertial frame, so the mass is a second body welded to the link."""
        p, cid = self.p, self.client
        idx = self.link_index_of(link)
        if idx == -1:
            raise RobotModelError("the payload needs a link other than the base")
        st = p.getLinkState(self.robot, idx, computeForwardKinematics=True, physicsClientId=cid)
        com_pos, com_orn, frame_pos, frame_orn = np.array(st[0]), st[1], np.array(st[4]), st[5]
        point = frame_pos + _quat_to_matrix(*frame_orn) @ np.asarray(offset_in_link_m, dtype=float)
        in_inertial = _quat_to_matrix(*com_orn).T @ (point - com_pos)
        shape = p.createCollisionShape(p.GEOM_SPHERE, radius=0.05, physicsClientId=cid)
        body = p.createMultiBody(baseMass=float(mass_kg), baseCollisionShapeIndex=shape, basePosition=point.tolist(),
                                 baseOrientation=list(com_orn), physicsClientId=cid)
        p.setCollisionFilterGroupMask(body, -1, 0, 0, physicsClientId=cid)
        c = p.createConstraint(self.robot, idx, body, -1, p.JOINT_FIXED, [0, 0, 0], in_inertial.tolist(), [0, 0, 0],
                               physicsClientId=cid)
        p.changeConstraint(c, maxForce=1e6, physicsClientId=cid)
        self.payload_body = body

    def close(self) -> None:
        if self.client is not None and self.p.isConnected(self.client):
            self.p.disconnect(self.client)
        self.client = None

    def __del__(self) -> None:  # pragma: no cover - best effort
        try:
            self.close()
        except Exception:
            pass


def rotation_tilt_rad(R: np.ndarray) -> float:
    """Angle between a frame's z axis and the world vertical [rad]."""
    return float(math.acos(max(-1.0, min(1.0, float(R[2, 2])))))
