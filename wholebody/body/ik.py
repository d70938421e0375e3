"""Whole-body inverse kinematics with PlaCo's KinematicsSolver.

Targets: whole-body CoM position (soft, weight 100), both sole poses (hard constraints), trunk orientation (soft, 1)
and a weak posture regularisation towards the reference posture; the joint position limits as
inequalities. Each :meth:`WholeBodyIK.solve` call runs ``update_kinematics()`` then
``solve(True)`` (one QP step of differential IK, applied to PlaCo's state); call it once per
control step at 1 kHz for slowly varying targets, or with ``iterations > 1`` to converge on a
static target (the half-sitting posture).

The joint limits are not built into every QP (issue 11, speed; docs/engines.md): a step that
starts with every joint more than :data:`LIMIT_MARGIN_RAD` inside its limits is first solved
without them, and kept when its joint step keeps every limit inequality as PlaCo writes it
(``upper - q - dq``, ``dq + (q - lower)``) at least that far from zero. Then no inequality is
violated, so PlaCo's dual active-set solver (eiquadprog) stops at the same equality-constrained
solution without adding any: the step is bit-identical to the one with the limits. Otherwise (or
on a ``QPError``) the state is restored and the step solved again with the limits, and a step that
starts with a joint at a limit is solved with them at once: exactly as before.

PlaCo orders joints like pinocchio here, but configurations are still exchanged with
:class:`~wholebody.body.model.RobotModel` by joint NAME (:attr:`WholeBodyIK._placo_q_index`).
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING, Any

import numpy as np

from ..compiled import load_kernel
from ..exceptions import DependencyError, RobotModelError
from .assets import placo_urdf_path

if TYPE_CHECKING:
    from .model import RobotModel


LIMIT_MARGIN_RAD = 1e-12
"""A step is solved with the joint limits in the QP when a joint starts this close to a limit
(the grippers rest at their upper limit, 0 rad, and the CoM task presses them on it in long
stretches, docs/engines.md), or when the step solved without them ends this close: then every
inequality is strictly inactive (a margin far above any rounding of PlaCo's ``b``)."""

KERNEL_VERSION = 1
"""The version of :mod:`wholebody.body._joint_limits` this code was written for."""


def _joints_clear_numpy(q: np.ndarray, upper: np.ndarray, lower: np.ndarray, margin: float) -> bool:
    """Every joint of ``q`` (``q[7:]``) more than ``margin`` inside its limits (False on NaN)."""
    qj = q[7:]
    return bool(((upper - qj) > margin).all() and ((qj - lower) > margin).all())


def _step_clear_numpy(q: np.ndarray, dq: np.ndarray, upper: np.ndarray, lower: np.ndarray, margin: float) -> bool:
    """The joint step ``dq[6:]`` from ``q[7:]`` keeps PlaCo's limit inequalities
    (``upper - q - dq``, ``dq + (q - lower)``) at least ``margin`` from active (False on NaN)."""
    qj, d = q[7:], dq[6:]
    return bool((((upper - qj) - d) >= margin).all() and ((d + (qj - lower)) >= margin).all())


def _limit_tests() -> tuple[Any, Any] | None:
    """The compiled limit tests (setup.py builds them), or None when they are missing or stale:
    then every step is solved with the limits (the two numpy tests cost more than the solve they
    save, docs/engines.md; they stay the reference of what the compiled ones compute)."""
    compiled = load_kernel(__package__, "_joint_limits", KERNEL_VERSION)
    if compiled is not None:
        return compiled.joints_clear, compiled.step_clear
    return None


def _placo() -> Any:
    try:
        import placo
    except ImportError as exc:  # pragma: no cover
        raise DependencyError("PlaCo is required for the whole-body IK: pip install placo==0.10.2") from exc
    return placo


_FREE_WRAPPERS: dict[str, list[Any]] = {}
"""PlaCo robot wrappers no live :class:`WholeBodyIK` owns, by URDF path. Loading the URDF is
what building an IK costs (~0.6 s); a process running many scenarios reuses the wrappers."""


def _acquire_wrapper(urdf_path: str) -> Any:
    free = _FREE_WRAPPERS.get(urdf_path)
    if free:
        return free.pop()
    placo = _placo()
    return placo.RobotWrapper(urdf_path, placo.Flags.ignore_collisions)


def _release_wrapper(urdf_path: str, robot: Any) -> None:
    _FREE_WRAPPERS.setdefault(urdf_path, []).append(robot)


class WholeBodyIK:
    """PlaCo KinematicsSolver with CoM, sole and trunk-orientation tasks.

    Args:
        model: the robot description.
        q_init: initial pinocchio configuration (default: the SRDF reference posture).
        com_weight, trunk_weight, posture_weight: soft-task weights.
    """

    def __init__(self, model: "RobotModel", q_init: np.ndarray | None = None, *,
                 com_weight: float = 100.0, trunk_weight: float = 1.0, posture_weight: float = 1e-3) -> None:
        placo = _placo()
        self.model = model
        urdf_path = str(placo_urdf_path(model.assets))
        # Exclusive use of a wrapper while this IK lives; its whole state is reset below
        # (q by set_configuration, velocities and accelerations here), so a reused wrapper
        # gives the same numbers as a fresh one.
        self.robot = _acquire_wrapper(urdf_path)
        weakref.finalize(self, _release_wrapper, urdf_path, self.robot)
        self.robot.state.qd = np.zeros_like(np.asarray(self.robot.state.qd, dtype=float))
        self.robot.state.qdd = np.zeros_like(np.asarray(self.robot.state.qdd, dtype=float))
        placo_names = list(self.robot.joint_names())
        if sorted(placo_names) != sorted(model.joint_names):
            raise RobotModelError("PlaCo and pinocchio see different joints")
        self._placo_q_index = np.array([self.robot.get_joint_offset(n) for n in model.joint_names])
        self._pin_q_index = np.array([model.q_index[n] for n in model.joint_names])
        # PlaCo orders the joints like pinocchio here: the exchange is then a plain copy
        self._same_order = bool(np.array_equal(self._placo_q_index, self._pin_q_index))
        self._nq = model.nq
        # True while PlaCo's kinematics are those of its current state (set_configuration and
        # solve end with update_kinematics): solve then skips its first, identical, update
        self._kinematics_current = False
        self.solver = placo.KinematicsSolver(self.robot)
        self.solver.mask_fbase(False)
        # the limits are checked after an unconstrained solve, and solved with only when violated
        self.solver.enable_joint_limits(False)
        self.solver.enable_velocity_limits(False)
        self._q_upper = np.array(self.robot.model.upperPositionLimit, dtype=float)[7:].copy()
        self._q_lower = np.array(self.robot.model.lowerPositionLimit, dtype=float)[7:].copy()
        self._limit_tests = _limit_tests()
        self.limit_solves = 0
        """Steps solved with the joint limits in the QP (a joint at a limit, or a resolve)."""
        self.limit_resolves = 0
        """Of those, steps solved first without the limits, which one then violated."""
        q0 = model.q_reference if q_init is None else np.asarray(q_init, dtype=float)
        self.set_configuration(q0)
        eye = np.eye(4)
        self.left_task = self.solver.add_frame_task(model.sole_frames["left"], model.sole_pose(q0, "left"))
        self.left_task.configure("left_sole", "hard", 1.0, 1.0)
        self.right_task = self.solver.add_frame_task(model.sole_frames["right"], model.sole_pose(q0, "right"))
        self.right_task.configure("right_sole", "hard", 1.0, 1.0)
        self.com_task = self.solver.add_com_task(model.com(q0))
        self.com_task.configure("com", "soft", com_weight)
        self.trunk_task = self.solver.add_orientation_task(model.trunk_frame, eye[:3, :3])
        self.trunk_task.configure("trunk", "soft", trunk_weight)
        self.posture_task = self.solver.add_joints_task()
        self.posture_task.set_joints(model.joints_to_dict(q0))  # regularise toward the initial posture
        self.posture_task.configure("posture", "soft", posture_weight)

    def _solve_step(self) -> None:
        """One ``solve(True)`` with the joint limits, bit for bit; the limits enter the QP only
        when a joint starts within :data:`LIMIT_MARGIN_RAD` of one or the step without them comes
        that close (module docstring). PlaCo's kinematics stay those of the state before the step
        (``solve`` does not update them), as the second solve needs."""
        robot, solver, tests = self.robot, self.solver, self._limit_tests
        q_before = None if tests is None else np.array(robot.state.q, dtype=float)
        if tests is not None and tests[0](q_before, self._q_upper, self._q_lower, LIMIT_MARGIN_RAD):
            try:
                dq = solver.solve(True)
            except RuntimeError as exc:
                if "QPError" not in str(exc):
                    raise
            else:
                if tests[1](q_before, np.asarray(dq, dtype=float), self._q_upper, self._q_lower, LIMIT_MARGIN_RAD):
                    return
                self.limit_resolves += 1
            robot.state.q = q_before
        self.limit_solves += 1
        solver.enable_joint_limits(True)
        try:
            solver.solve(True)
        finally:
            solver.enable_joint_limits(False)

    def set_configuration(self, q_pin: np.ndarray) -> None:
        """Set PlaCo's state from a pinocchio configuration (mapped by joint name)."""
        q = np.array(self.robot.state.q, dtype=float)
        q[:7] = q_pin[:7]
        q[self._placo_q_index] = q_pin[self._pin_q_index]
        self.robot.state.q = q
        self.robot.update_kinematics()
        self._kinematics_current = True

    def configuration(self) -> np.ndarray:
        """PlaCo's current state as a pinocchio configuration."""
        qp = np.array(self.robot.state.q, dtype=float)  # a copy: state.q is a view of PlaCo's state
        if self._same_order and len(qp) == self._nq:
            return qp
        out = np.empty(self.model.nq)
        out[:7] = qp[:7]
        out[self._pin_q_index] = qp[self._placo_q_index]
        return out

    def set_targets(self, *, com_in_world_m: np.ndarray | None = None,
                    left_sole_in_world: np.ndarray | None = None,
                    right_sole_in_world: np.ndarray | None = None,
                    trunk_rotation_in_world: np.ndarray | None = None) -> None:
        """Update any subset of the task targets (4x4 poses, 3x3 rotation)."""
        if com_in_world_m is not None:
            self.com_task.target_world = np.asarray(com_in_world_m, dtype=float)
        if left_sole_in_world is not None:
            self.left_task.T_world_frame = np.asarray(left_sole_in_world, dtype=float)
        if right_sole_in_world is not None:
            self.right_task.T_world_frame = np.asarray(right_sole_in_world, dtype=float)
        if trunk_rotation_in_world is not None:
            self.trunk_task.R_world_frame = np.asarray(trunk_rotation_in_world, dtype=float)

    def solve(self, iterations: int = 1) -> np.ndarray:
        """Run ``iterations`` IK steps (``update_kinematics()`` before each ``solve``, skipped
        when the kinematics are already those of the state); return the joint configuration in
        pinocchio order."""
        for i in range(iterations):
            if i > 0 or not self._kinematics_current:
                self.robot.update_kinematics()
            self._kinematics_current = False
            try:
                self._solve_step()
            except RuntimeError as exc:  # unreachable targets (e.g. a CoM target far outside
                if "QPError" not in str(exc):  # the feet under hard joint limits): keep the
                    raise                      # last configuration; a fall is a result, not a crash
                self.qp_failures = getattr(self, "qp_failures", 0) + 1
                break
        self.robot.update_kinematics()
        self._kinematics_current = True
        return self.configuration()


def half_sitting_configuration(model: "RobotModel", iterations: int = 200) -> np.ndarray:
    """SRDF half-sitting refined so the CoM is above the middle of the feet.

    Soles are held flat, symmetric about the base's sagittal plane at their SRDF spacing, on
    the ground; CoM height kept from the SRDF posture; trunk upright. Returns a pinocchio
    configuration with the feet resting on z = 0.
    """
    q0 = model.q_reference
    ik = WholeBodyIK(model, q0)
    soles = {}
    for side in ("left", "right"):
        T = model.sole_pose(q0, side)
        target = np.eye(4)
        target[:3, 3] = [0.0, T[1, 3], model.feet[side].sole_height_above_ground_m]
        soles[side] = target
    y_mid = 0.5 * (soles["left"][1, 3] + soles["right"][1, 3])
    for side in soles:
        soles[side][1, 3] -= y_mid
    # centre of the support: middle of the foot rectangles
    center = 0.5 * sum(
        soles[s][:3, :3] @ model.feet[s].center_in_sole_m + soles[s][:3, 3] for s in soles
    )
    com0 = model.com(q0)
    q_shift = np.array(q0)
    q_shift[0] -= model.support_center(q0)[0]
    q_shift[1] -= model.support_center(q0)[1]
    ik.set_configuration(q_shift)
    ik.set_targets(com_in_world_m=np.array([center[0], center[1], com0[2]]),
                   left_sole_in_world=soles["left"], right_sole_in_world=soles["right"],
                   trunk_rotation_in_world=np.eye(3))
    q = ik.solve(iterations)
    q[3:7] /= np.linalg.norm(q[3:7])
    return model.place_on_ground(q)
