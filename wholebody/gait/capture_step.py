"""A reactive capture step inserted into a reference motion (push recovery by stepping).

The ankle strategy can capture a push only while the DCM xi = c + c_dot / omega0 stays within the
support polygon (the LIPM ankle ceiling, docs/closed_loop.md "Falls"). Past it, the polygon has to
grow: one foot is lifted, swung forward along the push and put down, and the reference stands
again over the new double support. :func:`with_capture_step` rewrites a
:class:`~wholebody.gait.walking.WalkingReference` from sample ``k0`` on:

* the swing foot leaves contact during ``swing_duration_s`` and follows :mod:`.swing_foot`
  (quintic horizontal blend, ``64 t^3 (1 - t)^3`` height bump) to ``landing_xy_m``;
* mu and phi are unchanged until touch-down (the tracking law (6) with u clamped into the
  stance foot does the braking); at touch-down the controller calls :func:`settle_at` with the
  measured DCM: phi starts at that point (clamped into the new double-support polygon shrunk by
  ``margin_m``), at rest, with mu = phi, and returns to the middle of the stance in
  ``recentre_s`` along a quintic blend with mu = phi - phi_ddot / omega0^2. With
  u = mu - K (phi - x_hat) the ZMP then starts at the capture point, where the DCM stops
  (xi_dot = omega0 (xi - u) = 0), instead of braking toward a reference centre it cannot reach
  without tipping the front foot.

Pure geometry on the reference arrays: no controller, no simulator.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..exceptions import ParameterError
from .swing_foot import quintic_blend_rates, swing_positions
from .walking import WalkingReference


@dataclass(frozen=True)
class CaptureStep:
    """One planned capture step.

    Attributes:
        swing_side: "left" or "right".
        start_sample: sample at which the foot leaves the ground.
        touchdown_sample: first sample with the foot back on the ground.
        landing_xy_m: horizontal landing position of the swing sole origin (x, y) [m].
    """

    swing_side: str
    start_sample: int
    touchdown_sample: int
    landing_xy_m: tuple[float, float]


def with_capture_step(ref: WalkingReference, k0: int, swing_side: str, landing_xy_m: np.ndarray,
                      swing_duration_s: float, step_height_m: float, dt_s: float) -> tuple[WalkingReference, CaptureStep]:
    """The reference with a capture step of ``swing_side`` starting at sample ``k0`` (module docstring)."""
    if swing_side not in ("left", "right"):
        raise ParameterError("swing_side", f"must be 'left' or 'right', got {swing_side!r}")
    if not np.isfinite(swing_duration_s) or swing_duration_s <= 0:
        raise ParameterError("capture_step_duration_s", f"must be a finite positive number, got {swing_duration_s!r}")
    n = ref.n
    k0 = int(min(max(k0, 0), n - 1))
    k1 = int(min(n, k0 + max(1, round(swing_duration_s / dt_s))))
    pos = {s: ref.sole_position_m[s].copy() for s in ref.sole_position_m}
    contact = {s: ref.in_contact[s].copy() for s in ref.in_contact}
    start = pos[swing_side][k0].copy()
    target = np.array([float(landing_xy_m[0]), float(landing_xy_m[1]), start[2]])
    tau = (np.arange(k0, k1) - k0 + 1) / float(k1 - k0)
    pos[swing_side][k0:k1] = swing_positions(start, target, step_height_m, tau)
    pos[swing_side][k1:] = target
    contact[swing_side][k0:k1] = False
    new = replace(ref, sole_position_m=pos, in_contact=contact)
    return new, CaptureStep(swing_side, k0, k1, (float(target[0]), float(target[1])))


def settle_at(ref: WalkingReference, k: int, point_xy_m: np.ndarray, omega0: float, dt_s: float,
              margin_m: float = 0.03, recentre_s: float = 1.5) -> WalkingReference:
    """The reference standing at ``point_xy_m`` from sample ``k`` on, then back to the middle of
    the stance.

    phi starts at the point clamped into the support polygon of sample k shrunk by ``margin_m``,
    at rest, and moves to the midpoint of the two sole centres along a quintic blend over
    ``recentre_s``; mu = phi - phi_ddot / omega0^2 ((1) without force), so the pair is the LIPM's.
    """
    from .support_region import clamp, clean_vertices, shrink

    if not np.isfinite(recentre_s) or recentre_s <= 0:
        raise ParameterError("recentre_s", f"must be a finite positive number, got {recentre_s!r}")
    hull = shrink(clean_vertices(ref.support_polygon(k)), margin_m)
    start, _ = clamp(np.asarray(point_xy_m, dtype=float)[:2], hull)
    goal = 0.5 * (ref.sole_position_m["left"][k, :2] + ref.sole_position_m["right"][k, :2])
    mu, com, com_vel = ref.zmp_m.copy(), ref.com_m.copy(), ref.com_vel_mps.copy()
    n_total = com.shape[0]
    t = (np.arange(k, n_total) - k) * dt_s / recentre_s
    s, s_dot, s_ddot = (a[:, None] for a in quintic_blend_rates(t, recentre_s))
    delta = goal - start
    com[k:] = start + s * delta
    com_vel[k:] = s_dot * delta
    n_mu = mu.shape[0] - k
    mu[k:] = com[k:k + n_mu] - (s_ddot[:n_mu] * delta) / omega0**2
    return replace(ref, zmp_m=mu, com_m=com, com_vel_mps=com_vel)
