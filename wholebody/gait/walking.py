"""Reference motion of the full body: footsteps -> mu -> phi (5) -> soles and trunk.

For ``stand``: mu is the initial CoM ground projection, phi = [c0, 0] (trivially (5)), soles
and trunk at their initial poses.

For ``walk``: the footstep plan of :func:`wholebody.gait.footsteps.plan_footsteps` (the feet at
the robot's initial sole positions, foot rectangle from the model) gives the reference ZMP mu
(:func:`wholebody.gait.zmp_reference.zmp_reference`): at the stance-foot centre in single
support, linear between the foot centres in double support (during the initial stand it is
shifted by a constant of a few millimetres so that phi starts at the measured rest state). Its margin to the edge of the
support region is therefore at least half the foot width (0.065 m on Talos) in single support,
and never below that in double support either (the segment between the two foot centres lies
inside the hull of the two feet); :attr:`WalkingReference.zmp_margin_m` reports the measured
minimum. phi is the exact discrete solution of (5) for the robot's own LIPM (m, h from the
model, T = 1 ms) (:func:`wholebody.gait.com_reference.com_reference`), residual ~1e-15 m.
Swing feet follow :mod:`.swing_foot`; the trunk keeps its initial orientation (straight walk,
no turning).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..lipm import DiscreteLipm
from .com_reference import com_reference
from .footsteps import FootstepPlan, plan_footsteps
from .swing_foot import swing_positions
from .zmp_reference import zmp_reference

_EYE4 = np.eye(4)


@dataclass(frozen=True)
class WalkingReference:
    """Sampled reference motion (N samples at T).

    Attributes:
        zmp_m: mu (N, 2) [m].
        com_m, com_vel_mps: phi (N + 1, 2) position [m] and velocity [m/s], (5) with mu.
        com_height_m: constant CoM height target [m].
        sole_position_m: per side (N, 3) sole-frame origin targets [m].
        sole_rotation: per side (3, 3) constant sole orientation.
        in_contact: per side (N,) bool, foot on the ground in the plan.
        trunk_rotation_in_world: (3, 3) constant.
        foot_corners_in_sole_m: per side (4, 3) sole-rectangle corners.
        is_walking: False for ``stand``.
        plan: the footstep plan (None for ``stand``).
    """

    zmp_m: np.ndarray
    com_m: np.ndarray
    com_vel_mps: np.ndarray
    com_height_m: float
    sole_position_m: dict
    sole_rotation: dict
    in_contact: dict
    trunk_rotation_in_world: np.ndarray
    foot_corners_in_sole_m: dict
    is_walking: bool
    plan: FootstepPlan | None = None

    @cached_property
    def n(self) -> int:
        """Number of samples N (read many times per step: computed once per reference)."""
        return int(self.zmp_m.shape[0])

    def sole_pose(self, side: str, k: int) -> np.ndarray:
        """4x4 target pose of the ``side`` sole at sample k."""
        T = _EYE4.copy()  # np.eye(4) costs ~1.5 us; a copy of one 0.4 us
        T[:3, :3] = self.sole_rotation[side]
        T[:3, 3] = self.sole_position_m[side][min(k, self.n - 1)]
        return T

    def sole_pose_shifted(self, side: str, k: int, dx_m: float, dy_m: float, dz_m: float) -> np.ndarray:
        """:meth:`sole_pose` with its translation shifted by (dx, dy, dz) [m], the additions of
        ``T[:2, 3] += (dx, dy); T[2, 3] += dz`` on floats (the controller's per-step sole targets)."""
        T = self._sole_frames[side].copy()  # the constant rotation and last row (as sole_pose sets them)
        x, y, z = self.sole_position_m[side][min(k, self.n - 1)].tolist()
        T[:3, 3] = (x + dx_m, y + dy_m, z + dz_m)
        return T

    @cached_property
    def _sole_frames(self) -> dict:
        frames = {}
        for side, rotation in self.sole_rotation.items():
            T = _EYE4.copy()
            T[:3, :3] = rotation
            frames[side] = T
        return frames

    def trunk_rotation(self, k: int) -> np.ndarray:
        return self.trunk_rotation_in_world

    def support_polygon(self, k: int) -> np.ndarray:
        """Planned support polygon at sample k: corners of the feet in contact (V, 2)."""
        pts = []
        for side in ("left", "right"):
            if self.in_contact[side][min(k, self.n - 1)]:
                T = self.sole_pose(side, k)
                c = self.foot_corners_in_sole_m[side]
                pts.append((c @ T[:3, :3].T + T[:3, 3])[:, :2])
        return np.vstack(pts)

    def zmp_margin_m(self) -> np.ndarray:
        """Signed distance of mu[k] to the edge of the planned support polygon (N,) [m]."""
        from .support_region import clean_vertices, signed_margin

        out = np.empty(self.n)
        cache: dict = {}
        for k in range(self.n):
            key = (bool(self.in_contact["left"][k]), bool(self.in_contact["right"][k]),
                   tuple(np.round(self.sole_position_m["left"][k], 9)), tuple(np.round(self.sole_position_m["right"][k], 9)))
            if key not in cache:
                cache[key] = clean_vertices(self.support_polygon(k))
            out[k] = signed_margin(self.zmp_m[k], cache[key])
        return out


def _context_values(context: Any) -> tuple[np.ndarray, dict, dict, dict, np.ndarray]:
    com0 = np.asarray(context.com_init_in_world_m, dtype=float)
    soles = {"left": np.asarray(context.left_sole_init_in_world, dtype=float),
             "right": np.asarray(context.right_sole_init_in_world, dtype=float)}
    corners = {s: np.asarray(context.foot_corners_in_sole_m[s], dtype=float) for s in ("left", "right")}
    return com0, soles, corners, {s: soles[s][:3, :3].copy() for s in soles}, \
        np.asarray(context.trunk_rotation_init_in_world, dtype=float)


def standing_reference(context: Any, lipm: DiscreteLipm) -> WalkingReference:
    """Stand still: mu = CoM ground projection, phi = [c0, 0] (a fixed point of (5))."""
    com0, soles, corners, rot, trunk = _context_values(context)
    n = max(1, int(round(context.duration_s / context.dt_s)))
    mu = np.tile(com0[:2], (n, 1))
    return WalkingReference(
        zmp_m=mu, com_m=np.tile(com0[:2], (n + 1, 1)), com_vel_mps=np.zeros((n + 1, 2)),
        com_height_m=float(com0[2]),
        sole_position_m={s: np.tile(soles[s][:3, 3], (n, 1)) for s in soles}, sole_rotation=rot,
        in_contact={s: np.ones(n, dtype=bool) for s in soles}, trunk_rotation_in_world=trunk,
        foot_corners_in_sole_m=corners, is_walking=False,
    )


def walking_reference(context: Any, lipm: DiscreteLipm, *, n_steps: int, step_length_m: float = 0.1,
                      step_duration_s: float = 0.8, double_support_s: float = 0.2,
                      step_width_m: float | None = None, step_height_m: float = 0.05,
                      start_s: float = 0.5, zmp_transfer_s: float | None = None) -> WalkingReference:
    """Straight walk of ``n_steps`` steps from the robot's initial stance (module docstring)."""
    com0, soles, corners, rot, trunk = _context_values(context)
    dt = float(context.dt_s)
    n = max(1, int(round(context.duration_s / dt)))
    left0, right0 = soles["left"][:3, 3], soles["right"][:3, 3]
    if step_width_m is None:
        step_width_m = float(left0[1] - right0[1])
    length = float(np.ptp(corners["left"][:, 0]))
    width = float(np.ptp(corners["left"][:, 1]))
    walk_s = n_steps * step_duration_s + double_support_s
    final_stand = max(context.duration_s - start_s - walk_s, 0.0) + 1.0
    plan = plan_footsteps(n_steps=n_steps, step_length_m=step_length_m, step_width_m=step_width_m,
                          step_duration_s=step_duration_s, double_support_s=double_support_s,
                          initial_stand_s=start_s, final_stand_s=final_stand,
                          foot_length_m=length, foot_width_m=width, zmp_transfer_s=zmp_transfer_s)
    origin = np.array([0.5 * (left0[0] + right0[0]), 0.5 * (left0[1] + right0[1])])
    zr = zmp_reference(plan, dt)
    if zr.zmp_m.shape[0] < n:
        raise ParameterError("gait", "internal: plan shorter than the scenario")  # pragma: no cover
    mu = zr.zmp_m[:n] + origin
    # phi[0] must be the measured rest state [c0, 0]: the bounded solution of (5) anticipates the
    # first step (the DCM moves ~1/omega0 ahead of mu), so with a short initial stand phi[0] would
    # differ from the standing CoM by millimetres. mu is shifted by a constant delta during the
    # initial stand, delta solved exactly (phi[0] is linear in mu) so that phi[0] = [c0, 0].
    k_start = max(1, min(n, int(round(start_s / dt))))
    window = np.zeros(n)
    window[:k_start] = 1.0
    phi_cols = []
    for i in range(2):
        base = com_reference(mu[:, i], lipm)
        sens = com_reference(window, lipm)[0, 0] - com_reference(np.zeros(n), lipm)[0, 0]
        delta = (com0[i] - base[0, 0]) / sens
        mu[:k_start, i] += delta
        phi_cols.append(com_reference(mu[:, i], lipm))
    phi = np.stack(phi_cols, axis=1)  # (n+1, axis, [position, velocity])
    ground_z = {s: float(soles[s][2, 3]) for s in soles}
    pos = {s: np.empty((n, 3)) for s in soles}
    contact = {s: np.ones(n, dtype=bool) for s in soles}
    t = np.arange(n) * dt
    current = {"left": left0.copy(), "right": right0.copy()}
    k0 = 0
    for phase in plan.phases:
        k1 = min(n, int(round(phase.end_s / dt)))
        if k1 <= k0:
            continue
        for s in soles:
            pos[s][k0:k1] = current[s]
        if phase.swing is not None and phase.swing_target is not None:
            side = phase.swing.side
            target = np.array([phase.swing_target.position_m[0] + origin[0],
                               phase.swing_target.position_m[1] + origin[1], ground_z[side]])
            tau = (t[k0:k1] - phase.start_s) / (phase.end_s - phase.start_s)
            pos[side][k0:k1] = swing_positions(current[side], target, step_height_m, tau)
            contact[side][k0:k1] = False
            current[side] = target
        k0 = k1
        if k0 >= n:
            break
    for s in soles:
        if k0 < n:
            pos[s][k0:] = current[s]
    return WalkingReference(
        zmp_m=mu, com_m=phi[:, :, 0], com_vel_mps=phi[:, :, 1], com_height_m=float(com0[2]),
        sole_position_m=pos, sole_rotation=rot, in_contact=contact, trunk_rotation_in_world=trunk,
        foot_corners_in_sole_m=corners, is_walking=True, plan=plan,
    )
