"""One robot description shared by pinocchio, PlaCo and PyBullet.

:class:`RobotModel` loads the URDF once with pinocchio (free-flyer root) and holds every
fact the rest of the stack needs about the robot:

- the actuated joint names in pinocchio order and the name -> q/v index maps (PyBullet and
  PlaCo order joints differently: everything is mapped by NAME);
- the sole frames ``left_sole_link`` / ``right_sole_link`` and the foot rectangles read
  from the collision geometry (box feet of ``talos_reduced_box.urdf``);
- the total mass, the half-sitting posture (SRDF ``half_sitting`` refined by PlaCo IK so the
  CoM is above the middle of the feet, soles flat on the ground z = 0);
- the LIPM parameters of (1)-(4): m, CoM height h, sigma_x, sigma_y (Lemma 1 (8)) derived
  from the foot geometry and the safety margin of ``robots/talos.yaml``:
  sigma_x = foot_length / 2 - margin, sigma_y = foot_width / 2 - margin.

Configurations are pinocchio vectors ``q = [base xyz, base quaternion xyzw, joints]`` of the
URDF root frame (``base_link``); velocities are ``v = [v_local, w_local, qd]`` (root frame).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Any, Mapping

import numpy as np

from ..exceptions import RobotModelError
from ..params import RobotParams
from .assets import RobotAssets, robot_assets

SIDES = ("left", "right")


def _pin() -> Any:
    try:
        import pinocchio
    except ImportError as exc:  # pragma: no cover - the stack pins it
        from ..exceptions import DependencyError

        raise DependencyError("pinocchio is required for the full-body model: pip install pin==3.8.0") from exc
    return pinocchio


@dataclass(frozen=True)
class FootGeometry:
    """A rectangular foot read from the collision box of the ankle link.

    Attributes:
        side: ``"left"`` or ``"right"``.
        sole_frame: name of the sole frame (``left_sole_link``).
        link: the link carrying the box (``leg_left_6_link``).
        ankle_joint: the joint above the foot (F/T sensor location).
        length_m: box size along the sole x axis [m].
        width_m: box size along the sole y axis [m].
        center_in_sole_m: centre of the box's bottom face in the sole frame [m] (3,).
        corners_in_sole_m: the 4 bottom-face corners in the sole frame, counter-clockwise (4, 3).
        mass_kg: mass below the ankle joint (the body the F/T sensor carries) [kg].
        com_in_sole_m: CoM of that body in the sole frame [m] (3,).
        ankle_in_sole_m: ankle joint origin in the sole frame [m] (3,).
    """

    side: str
    sole_frame: str
    link: str
    ankle_joint: str
    length_m: float
    width_m: float
    center_in_sole_m: np.ndarray
    corners_in_sole_m: np.ndarray
    mass_kg: float
    com_in_sole_m: np.ndarray
    ankle_in_sole_m: np.ndarray

    @property
    def sole_height_above_ground_m(self) -> float:
        """Height of the sole frame above the ground when the box rests flat on it [m]."""
        return float(-self.center_in_sole_m[2])


class RobotModel:
    """The robot description (see module docstring). Build with :func:`load_robot_model`."""

    def __init__(self, assets: RobotAssets) -> None:
        pin = _pin()
        self.assets = assets
        self.config: dict[str, Any] = assets.config
        self.name: str = assets.name
        urdf = str(assets.urdf_path)
        self.model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self.collision_model = pin.buildGeomFromUrdf(
            self.model, urdf, pin.GeometryType.COLLISION, package_dirs=assets.package_dirs
        )
        names = list(self.model.names)
        if names[1] != "root_joint":
            raise RobotModelError(f"expected a free-flyer root joint, got {names[1]!r}")
        self.joint_names: tuple[str, ...] = tuple(names[2:])
        for jid in range(2, self.model.njoints):
            if self.model.joints[jid].nq != 1:
                raise RobotModelError(f"joint {names[jid]!r} is not a 1-dof joint")
        self.q_index: dict[str, int] = {
            n: int(self.model.joints[self.model.getJointId(n)].idx_q) for n in self.joint_names
        }
        self.v_index: dict[str, int] = {
            n: int(self.model.joints[self.model.getJointId(n)].idx_v) for n in self.joint_names
        }
        self.sole_frames: dict[str, str] = dict(self.config["sole_frames"])
        self.trunk_frame: str = self.config["trunk_frame"]
        for frame in [*self.sole_frames.values(), self.trunk_frame]:
            self.frame_id(frame)
        self.mass_kg: float = float(pin.computeTotalMass(self.model))
        self.feet: dict[str, FootGeometry] = {side: self._foot(side) for side in SIDES}
        self.q_reference = self._srdf_configuration(self.config["reference_posture"])

    # ---------------------------------------------------------------- names and indices
    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def frame_id(self, name: str) -> int:
        """Pinocchio frame id of ``name`` (raises :class:`RobotModelError` if absent)."""
        if not self.model.existFrame(name):
            raise RobotModelError(f"robot {self.name!r} has no frame {name!r}")
        return int(self.model.getFrameId(name))

    def joints_to_dict(self, q: np.ndarray) -> dict[str, float]:
        """Joint positions of a pinocchio configuration, by name."""
        return {n: float(q[i]) for n, i in self.q_index.items()}

    def joints_from_dict(self, values: Mapping[str, float], q: np.ndarray | None = None) -> np.ndarray:
        """A pinocchio configuration with the named joints set (others from ``q`` or neutral)."""
        out = self.neutral() if q is None else np.array(q, dtype=float)
        for name, value in values.items():
            if name not in self.q_index:
                raise RobotModelError(f"robot {self.name!r} has no joint {name!r}")
            out[self.q_index[name]] = float(value)
        return out

    def neutral(self) -> np.ndarray:
        return np.array(_pin().neutral(self.model), dtype=float)

    # ---------------------------------------------------------------- kinematics
    def forward(self, q: np.ndarray) -> None:
        """Forward kinematics + frame placements + CoM into :attr:`data`."""
        pin = _pin()
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        pin.centerOfMass(self.model, self.data, q, False)

    def com(self, q: np.ndarray) -> np.ndarray:
        """Whole-body CoM in the world frame [m] (3,)."""
        return np.array(_pin().centerOfMass(self.model, self.data, q), dtype=float)

    def frame_pose(self, q: np.ndarray, frame: str) -> np.ndarray:
        """Homogeneous 4x4 pose of ``frame`` in the world for configuration ``q``."""
        pin = _pin()
        pin.forwardKinematics(self.model, self.data, q)
        return np.array(pin.updateFramePlacement(self.model, self.data, self.frame_id(frame)).homogeneous)

    def sole_pose(self, q: np.ndarray, side: str) -> np.ndarray:
        return self.frame_pose(q, self.sole_frames[side])

    # ---------------------------------------------------------------- feet
    def _foot(self, side: str) -> FootGeometry:
        pin = _pin()
        link = self.config["foot_links"][side]
        ankle = self.config["ankle_joints"][side]
        sole_name = self.sole_frames[side]
        sole = self.model.frames[self.frame_id(sole_name)]
        jid = self.model.getJointId(ankle)
        if sole.parentJoint != jid:
            raise RobotModelError(f"{sole_name} is not attached to {ankle}")
        boxes = [
            g for g in self.collision_model.geometryObjects
            if g.parentJoint == jid and hasattr(g.geometry, "halfSide")
        ]
        if len(boxes) != 1:
            raise RobotModelError(f"expected one collision box under {ankle}, found {len(boxes)}")
        box = boxes[0]
        half = np.array(box.geometry.halfSide, dtype=float)
        box_in_sole = sole.placement.inverse() * box.placement
        if not np.allclose(box_in_sole.rotation, np.eye(3), atol=1e-9):
            raise RobotModelError(f"collision box of {link} is not aligned with {sole_name}")
        center = np.array(box_in_sole.translation, dtype=float) - np.array([0.0, 0.0, half[2]])
        lx, ly = half[0], half[1]
        corners = center + np.array([[-lx, -ly, 0.0], [lx, -ly, 0.0], [lx, ly, 0.0], [-lx, ly, 0.0]])
        inertia = self.model.inertias[jid]  # body of the ankle joint: leg_6 link + sole link
        com_in_sole = sole.placement.inverse() * pin.SE3(np.eye(3), np.array(inertia.lever))
        ankle_in_sole = sole.placement.inverse().translation
        return FootGeometry(
            side=side, sole_frame=sole_name, link=link, ankle_joint=ankle,
            length_m=float(2 * lx), width_m=float(2 * ly), center_in_sole_m=center,
            corners_in_sole_m=corners, mass_kg=float(inertia.mass),
            com_in_sole_m=np.array(com_in_sole.translation, dtype=float),
            ankle_in_sole_m=np.array(ankle_in_sole, dtype=float),
        )

    def foot_corners_in_world(self, q: np.ndarray, side: str) -> np.ndarray:
        """The 4 bottom corners of a foot in the world for configuration ``q`` (4, 3)."""
        T = self.sole_pose(q, side)
        c = self.feet[side].corners_in_sole_m
        return c @ T[:3, :3].T + T[:3, 3]

    # ---------------------------------------------------------------- postures
    def _srdf_configuration(self, state: str) -> np.ndarray:
        pin = _pin()
        path = self.assets.srdf_path
        if not path.is_file():
            raise RobotModelError(f"no SRDF at {path}")
        pin.loadReferenceConfigurations(self.model, str(path), False)
        if state not in self.model.referenceConfigurations:
            raise RobotModelError(f"SRDF {path.name} has no state {state!r}")
        q = np.array(self.model.referenceConfigurations[state], dtype=float)
        return self.place_on_ground(q)

    def place_on_ground(self, q: np.ndarray) -> np.ndarray:
        """Shift the base vertically so the lower foot's box rests on z = 0."""
        q = np.array(q, dtype=float)
        lowest = min(float(self.foot_corners_in_world(q, s)[:, 2].min()) for s in SIDES)
        q[2] -= lowest
        return q

    @cached_property
    def half_sitting(self) -> np.ndarray:
        """Half-sitting posture: SRDF ``half_sitting`` refined by PlaCo IK (CoM above the
        middle of the two feet, soles flat on z = 0, trunk upright)."""
        from .ik import half_sitting_configuration

        return half_sitting_configuration(self)

    def support_center(self, q: np.ndarray) -> np.ndarray:
        """Middle of the two foot rectangles' centres in the world [m] (3,)."""
        centers = []
        for side in SIDES:
            T = self.sole_pose(q, side)
            centers.append(T[:3, :3] @ self.feet[side].center_in_sole_m + T[:3, 3])
        return 0.5 * (centers[0] + centers[1])

    # ---------------------------------------------------------------- LIPM
    @property
    def sigma_safety_margin_m(self) -> float:
        return float(self.config["sigma_safety_margin_m"])

    @property
    def sigma_x_m(self) -> float:
        """sigma_x of (8): half the foot length minus the safety margin [m]."""
        return min(f.length_m for f in self.feet.values()) / 2 - self.sigma_safety_margin_m

    @property
    def sigma_y_m(self) -> float:
        """sigma_y of (8): half the foot width minus the safety margin [m]."""
        return min(f.width_m for f in self.feet.values()) / 2 - self.sigma_safety_margin_m

    @cached_property
    def com_height_m(self) -> float:
        """CoM height h of (1) above the ground in the half-sitting posture [m]."""
        return float(self.com(self.half_sitting)[2])

    def robot_params(self) -> RobotParams:
        """Everything the LIPM needs, derived from this model (dt 1 ms)."""
        foot = self.feet["left"]
        return RobotParams(
            name=self.name,
            mass_kg=self.mass_kg,
            com_height_m=self.com_height_m,
            sigma_x_m=self.sigma_x_m,
            sigma_y_m=self.sigma_y_m,
            dt_s=float(self.config.get("dt_s", 0.001)),
            foot_length_m=foot.length_m,
            foot_width_m=foot.width_m,
        )


@lru_cache(maxsize=None)
def load_robot_model(name: str = "talos") -> RobotModel:
    """The (process-wide, cached) model of robot ``name``; treat it as read-only except
    for its scratch :attr:`RobotModel.data`."""
    return RobotModel(robot_assets(name))
