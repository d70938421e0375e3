"""Per-step measurements of the simulated robot: state in pinocchio conventions, CoM, both
measured ZMPs (:mod:`wholebody.sim.zmp`), support polygon and margin, foot tilt/lift, trunk
tilt and base height (for :mod:`wholebody.sim.fall`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .support import foot_tilt_rad, signed_margin, support_polygon
from .zmp import combine_cops, cop_from_contact_points, cop_from_wrench, floor_wrench_from_ankle_sensor

if TYPE_CHECKING:
    from ..body.model import RobotModel
    from .backend import PyBulletBackend

CONTACT_FORCE_THRESHOLD_N = 5.0
"""A foot is in contact when the floor pushes on it with more than this normal force."""

SIDES = ("left", "right")

POLYGON_REUSE_TOLERANCE_M = 1e-6
"""The support polygon is recomputed only when a foot corner moved more than this."""


@dataclass
class Measurement:
    """What the sensors give at one instant (world frame unless stated)."""

    time_s: float
    q_pin: np.ndarray
    v_pin: np.ndarray
    com_in_world_m: np.ndarray
    com_vel_in_world_mps: np.ndarray
    sole_in_world: dict
    force_in_world_n: dict          # floor force on each foot (contact points)
    normal_force_n: dict
    cop_in_world_m: dict            # per-foot CoP from contact points (x, y)
    cop_ft_in_world_m: dict         # per-foot CoP from the ankle F/T sensor
    zmp_contacts_in_world_m: tuple
    zmp_ft_in_world_m: tuple
    contact: dict
    support_polygon_m: np.ndarray
    support_margin_m: float
    foot_tilt_rad: dict
    foot_lift_m: dict
    trunk_tilt_rad: float
    base_height_m: float


class Sensors:
    """Reads a :class:`~wholebody.sim.backend.PyBulletBackend` into :class:`Measurement`."""

    def __init__(self, model: "RobotModel", backend: "PyBulletBackend") -> None:
        import pinocchio as pin

        self._pin = pin
        self.model = model
        self.backend = backend
        self.q = np.zeros(model.nq)
        self.v = np.zeros(model.nv)
        self._sole_fid = {s: model.frame_id(model.sole_frames[s]) for s in SIDES}
        self._trunk_fid = model.frame_id(model.trunk_frame)
        self._ankle_jid = {s: model.model.getJointId(model.feet[s].ankle_joint) for s in SIDES}
        p = backend.p
        self._sensor_in_link = {}
        for s in SIDES:
            dyn = p.getDynamicsInfo(backend.robot, backend.foot_link_index[s], physicsClientId=backend.client)
            self._sensor_in_link[s] = np.array(dyn[3], dtype=float)
        self._corners = {s: model.feet[s].corners_in_sole_m for s in SIDES}
        self._com_in_sole = {s: model.feet[s].com_in_sole_m for s in SIDES}
        self._foot_mass = {s: model.feet[s].mass_kg for s in SIDES}
        self._g = backend.settings.gravity_mps2
        self._rest_height = {s: model.feet[s].sole_height_above_ground_m for s in SIDES}
        self._polygon = None
        self._polygon_key = None
        self._polygon_corners: dict = {}

    def read(self) -> Measurement:
        pin, model, data = self._pin, self.model.model, self.model.data
        b = self.backend
        q, v = self.q, self.v
        b.read(q, v)
        pin.forwardKinematics(model, data, q, v)
        com = pin.centerOfMass(model, data, q, v, False)
        com = np.array(com)
        com_vel = np.array(data.vcom[0])
        contacts = b.foot_contacts()
        wrenches, motor = b.ankle_wrenches()
        soles, forces, fzs, cops, cops_ft, contact, tilt, lift, corners = {}, {}, {}, {}, {}, {}, {}, {}, {}
        for i, s in enumerate(SIDES):
            T = pin.updateFramePlacement(model, data, self._sole_fid[s])
            R, t = T.rotation, T.translation
            soles[s] = T.homogeneous
            corners[s] = self._corners[s] @ R.T + t
            pts = contacts[s]
            fz, cx, cy = cop_from_contact_points(pts)
            fzs[s] = fz
            cops[s] = (cx, cy)
            forces[s] = np.array([sum(pt[4][j] for pt in pts) for j in range(3)]) if pts else np.zeros(3)
            contact[s] = fz > CONTACT_FORCE_THRESHOLD_N
            tilt[s] = foot_tilt_rad(R)
            lift[s] = float(t[2]) - self._rest_height[s]
            oMi = data.oMi[self._ankle_jid[s]]
            Ri, ti = oMi.rotation, oMi.translation
            sensor_point = Ri @ self._sensor_in_link[s] + ti
            foot_com = R @ self._com_in_sole[s] + t
            Fg, Mg = floor_wrench_from_ankle_sensor(wrenches[i], float(motor[i]), Ri[:, 0],
                                                    self._foot_mass[s], foot_com, sensor_point, self._g)
            cops_ft[s] = cop_from_wrench(Fg, Mg, sensor_point) if contact[s] else (math.nan, math.nan)
            fzs_ft = Fg[2]
            cops_ft[s + "_fz"] = fzs_ft
        zmp = combine_cops([fzs[s] for s in SIDES], [cops[s] for s in SIDES])
        zmp_ft = combine_cops([cops_ft[s + "_fz"] if contact[s] else 0.0 for s in SIDES],
                              [cops_ft[s] for s in SIDES])
        cops_ft = {s: cops_ft[s] for s in SIDES}
        key = (contact["left"], contact["right"])
        if (self._polygon is not None and key == self._polygon_key
                and all(np.abs(corners[s] - self._polygon_corners[s]).max() < POLYGON_REUSE_TOLERANCE_M for s in SIDES)):
            polygon = self._polygon
        else:
            polygon = support_polygon(corners, contact)
            self._polygon, self._polygon_key, self._polygon_corners = polygon, key, corners
        margin = signed_margin(zmp, polygon)
        T_trunk = pin.updateFramePlacement(model, data, self._trunk_fid)
        trunk_tilt = foot_tilt_rad(T_trunk.rotation)
        return Measurement(
            time_s=b.time_s, q_pin=q.copy(), v_pin=v.copy(), com_in_world_m=com, com_vel_in_world_mps=com_vel,
            sole_in_world=soles, force_in_world_n=forces, normal_force_n=fzs, cop_in_world_m=cops,
            cop_ft_in_world_m=cops_ft, zmp_contacts_in_world_m=zmp, zmp_ft_in_world_m=zmp_ft, contact=contact,
            support_polygon_m=polygon, support_margin_m=margin, foot_tilt_rad=tilt, foot_lift_m=lift,
            trunk_tilt_rad=trunk_tilt, base_height_m=float(q[2]),
        )
