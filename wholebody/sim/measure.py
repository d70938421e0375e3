"""Per-step measurements of the simulated robot: state in pinocchio conventions, CoM, both
measured ZMPs (:mod:`wholebody.sim.zmp`), support polygon and margin, foot tilt/lift, trunk
tilt and base height (for :mod:`wholebody.sim.fall`).
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..control.fast_init import fast_init
from .support import signed_margin, support_polygon
from .zmp import combine_cops, cop_from_wrench

if TYPE_CHECKING:
    from ..body.model import RobotModel
    from .backend import PyBulletBackend

CONTACT_FORCE_THRESHOLD_N = 5.0
"""A foot is in contact when the floor pushes on it with more than this normal force."""

SIDES = ("left", "right")

POLYGON_REUSE_TOLERANCE_M = 1e-6
"""The support polygon is recomputed only when a foot corner moved more than this."""


@fast_init  # built every step: one dict update instead of a setattr per field
@dataclass
class Measurement:
    """What the sensors give at one instant (world frame unless stated)."""

    time_s: float
    q_pin: np.ndarray
    v_pin: np.ndarray
    com_in_world_m: np.ndarray
    com_vel_in_world_mps: np.ndarray
    sole_in_world: dict
    force_in_world_n: dict          # floor force on each foot (contact points), 3-tuples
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
    """Reads a physics backend (:class:`~wholebody.sim.backend.PyBulletBackend` or
    :class:`~wholebody.sim.mujoco_backend.MuJoCoBackend`) into :class:`Measurement`; the ankle
    F/T reading comes from the backend as a floor wrench (``ankle_floor_wrench``), so no
    engine convention lives here."""

    def __init__(self, model: "RobotModel", backend: "PyBulletBackend") -> None:
        import pinocchio as pin

        self._pin = pin
        self.model = model
        self.backend = backend
        self.q = np.zeros(model.nq)
        self.v = np.zeros(model.nv)
        self._sole_fid = {s: model.frame_id(model.sole_frames[s]) for s in SIDES}
        self._trunk_fid = model.frame_id(model.trunk_frame)
        self._corners = {s: model.feet[s].corners_in_sole_m for s in SIDES}
        self._rest_height = {s: model.feet[s].sole_height_above_ground_m for s in SIDES}
        self._foot_frames = tuple((s, self._sole_fid[s], self._rest_height[s]) for s in SIDES)
        self._polygon = None
        self._polygon_key = None
        self._polygon_soles: tuple = ()
        self._lines: list = []

    def read(self) -> Measurement:
        """Read all sensors after a physics step (hot path: pure-Python floats where the
        arrays are 3-vectors; the feet unrolled, every dict built once)."""
        pin, model, data = self._pin, self.model.model, self.model.data
        b = self.backend
        q, v = self.q, self.v
        b.read(q, v)
        com = np.array(pin.centerOfMass(model, data, q, v, False))  # runs forward kinematics (q, v)
        com_vel = np.array(data.vcom[0])
        wrenches = b.foot_contact_wrenches()  # per side foot_contact_wrench(foot_contacts()[side])
        update = pin.updateFramePlacement
        feet = []
        for s, fid, rest_height in self._foot_frames:
            H = update(model, data, fid).homogeneous
            rows = H.tolist()
            (r00, r01, r02, tx), (r10, r11, r12, ty), (r20, r21, r22, tz), _ = rows
            fz, cx, cy, force = wrenches[s]
            in_contact = fz > CONTACT_FORCE_THRESHOLD_N
            if in_contact:
                Fg, Mg, sensor_point = b.ankle_floor_wrench(s, rows)
                cop_ft, fz_ft = cop_from_wrench(Fg, Mg, sensor_point), Fg[2]
            else:
                cop_ft, fz_ft = (math.nan, math.nan), 0.0
            feet.append((H, (tx, ty, tz, r01, r02, r10, r12, r20, r21), fz, (cx, cy), force, in_contact,
                         math.acos(r22 if r22 < 1.0 else 1.0), tz - rest_height, cop_ft, fz_ft))
        (Hl, key_l, fz_l, cop_l, f_l, c_l, tilt_l, lift_l, cft_l, fzft_l), \
            (Hr, key_r, fz_r, cop_r, f_r, c_r, tilt_r, lift_r, cft_r, fzft_r) = feet
        zmp = combine_cops((fz_l, fz_r), (cop_l, cop_r))
        zmp_ft = combine_cops((fzft_l, fzft_r), (cft_l, cft_r))
        contact = {"left": c_l, "right": c_r}
        soles = {"left": Hl, "right": Hr}
        polygon = self._support(soles, contact, key_l + key_r)
        margin = self._margin(zmp, polygon)
        r22 = update(model, data, self._trunk_fid).rotation[2, 2]
        trunk_tilt = math.acos(r22 if r22 < 1.0 else 1.0)
        return Measurement(
            time_s=b.time_s, q_pin=q.copy(), v_pin=v.copy(), com_in_world_m=com, com_vel_in_world_mps=com_vel,
            sole_in_world=soles, force_in_world_n={"left": f_l, "right": f_r},
            normal_force_n={"left": fz_l, "right": fz_r}, cop_in_world_m={"left": cop_l, "right": cop_r},
            cop_ft_in_world_m={"left": cft_l, "right": cft_r}, zmp_contacts_in_world_m=zmp, zmp_ft_in_world_m=zmp_ft,
            contact=contact, support_polygon_m=polygon, support_margin_m=margin,
            foot_tilt_rad={"left": tilt_l, "right": tilt_r}, foot_lift_m={"left": lift_l, "right": lift_r},
            trunk_tilt_rad=trunk_tilt, base_height_m=float(q[2]),
        )

    def _support(self, soles: dict, contact: dict, keys: tuple) -> np.ndarray:
        """Support polygon, recomputed only when the contacts changed or a sole moved more
        than :data:`POLYGON_REUSE_TOLERANCE_M` (``keys``: per side, left then right, the sole
        translation and the rotation entries that move the corners)."""
        key = (contact["left"], contact["right"])
        if self._polygon is not None and key == self._polygon_key:
            # reuse unless some |a - b| >= tol (a NaN difference does not count, as in a loop of
            # `if abs(a - b) >= tol: break`), with the loop in C (map) instead of Python
            if not any(map(POLYGON_REUSE_TOLERANCE_M.__le__, map(abs, map(operator.sub, keys, self._polygon_soles)))):
                return self._polygon
        corners = {s: self._corners[s] @ soles[s][:3, :3].T + soles[s][:3, 3] for s in SIDES}
        polygon = support_polygon(corners, contact)
        self._polygon, self._polygon_key = polygon, key
        self._polygon_soles = keys
        # edge lines (a, b, c) with a x + b y - c = signed distance (> 0 inside, ccw)
        pts = polygon.tolist()
        n = len(pts)
        lines = []
        for i in range(n):
            ax, ay = pts[i]
            bx, by = pts[(i + 1) % n]
            ex, ey = bx - ax, by - ay
            length = math.hypot(ex, ey)
            lines.append((-ey / length, ex / length, (-ey * ax + ex * ay) / length))
        self._lines = lines
        return polygon

    def _margin(self, zmp: tuple, polygon: np.ndarray) -> float:
        px, py = zmp
        if len(polygon) < 3 or px != px or py != py:
            return math.nan
        d = min(a * px + b * py - c for a, b, c in self._lines)
        if d >= 0.0:
            return d
        return signed_margin(zmp, polygon)  # outside: distance to the boundary
