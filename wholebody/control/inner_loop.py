"""Inner ZMP loop: realise the commanded ZMP u of (6) on a position-controlled humanoid.

A stiffly position-controlled robot does not behave like the LIPM (1): a push goes into the
ground reaction instead of accelerating the CoM. The inner loop makes it behave like one by
commanding the CoM that the LIPM would have under the ZMP u and the *physical* external
force, estimated from the measured momentum:

* force observer (momentum based)
      f_raw = m omega0^2 (p_meas - c_meas) + m cdd_meas,  cdd_meas by differencing the
      measured CoM velocity; f_hat = first-order low-pass of f_raw (``observer_cutoff_hz``).
  This is (1) solved for f with the measured ZMP and CoM. (An observer built from the
  *commanded* CoM and the model ZMP is unstable on the simulated robot: a lightly damped
  contact mode near 15 Hz sits between commanded CoM and measured ZMP.)
* commanded CoM: the LIPM (1) driven by u and f_hat, plus a ZMP servo on the commanded
  acceleration,
      cdd_cmd = omega0^2 (c_cmd - u) + f_hat / m + k_zmp omega0^2 (p_meas - u),
  integrated at T, plus a ZMP damping velocity
      c_cmd_dot = cd_cmd + k_z (p_meas - u)
  that moves the CoM toward the side where the measured ZMP is in excess (``k_z_per_s``).
  The servo term (``k_zmp``, dimensionless) corrects what the observer cannot see: the joint
  servos realise only part of the commanded CoM acceleration (PyBullet's position motors lag
  by dt / positionGain = 10 ms), and by (1) every 0.1 m/s^2 missing is 9 mm of ZMP error.
  If the body realised cdd_cmd exactly, p_meas - u would be the LIPM's residual divided by
  (1 + k_zmp).
* u is clamped to the support polygon shrunk by ``support_margin_m`` before use; once u is
  saturated and the measured DCM xi = c + c_dot / omega0 has left that shrunk polygon (the
  ankles can no longer capture within it), u may use the foot up to ``capture_margin_m`` from
  the edge: the rest of the foot is spent only when the alternative is a fall.

Per axis the loop is the same; everything here is vectorised over (x, y). Pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..compiled import load_kernel
from ..exceptions import ParameterError
from ..gait import support_region as polygon
from .fast_init import fast_init
from .zmp_force_observer import ZmpForceObserver


GUARDS = ("none", "stiffen", "freeze", "return")
"""Capture guards: what the inner loop does once the ankles cannot capture (see step)."""
GUARD_TRIGGERS = ("dcm", "saturation", "force")
"""What engages a guard: the DCM leaving the guard region, u saturated, |f_hat| > guard_force_n."""


@dataclass(frozen=True)
class InnerLoopGains:
    """Gains of the inner ZMP loop (documented in docs/closed_loop.md).

    Attributes:
        observer_cutoff_hz: cut-off of the first-order low-pass on the force observer [Hz].
        k_z_per_s: ZMP damping gain k_z [1/s].
        k_zmp: ZMP servo gain on the commanded CoM acceleration (dimensionless; 0 = off).
        support_margin_m: u is clamped to the support polygon shrunk by this [m].
        capture_margin_m: margin of the clamp once the measured DCM has left the shrunk
            polygon [m]; ``None`` keeps ``support_margin_m`` always.
        guard, guard_trigger, guard_margin_m, guard_return_rate_per_s, guard_hold_s: the
            optional capture guards (off by default, see docs/closed_loop.md "Falls").
        force_lead_x_s2, force_lead_y_s2: tau_f^2 of the push-force lead per axis [s^2]
            (:mod:`.zmp_force_observer`; 0 = off, the default): the CoM target gets
            + (tau_f^2 / m) f with f the ZMP-based push estimate; not while u is clamped, and
            dropped for walks and at a capture step (:meth:`ZmpInnerLoop.drop_force_lead`).
        force_lead_crossover_hz: crossover of that estimate's complementary filter [Hz].
        observer_order: 1 (default): f_hat is f_raw through one first-order low-pass at
            ``observer_cutoff_hz``; 2: through two in series (less of the differenced velocity's
            white noise in f_hat; per axis: :meth:`ZmpInnerLoop.set_axis_observer`, the delay
            schedule's MuJoCo x setting, :mod:`.delay_schedule`).
    """

    observer_cutoff_hz: float = 40.0
    k_z_per_s: float = 2.0
    k_zmp: float = 32.0
    support_margin_m: float = 0.01
    capture_margin_m: float | None = 0.003
    guard: str = "none"
    guard_trigger: str = "dcm"
    guard_margin_m: float = 0.05
    guard_return_rate_per_s: float = 2.0
    guard_hold_s: float = 0.3
    guard_force_n: float = 250.0
    actuator_lead_s: float = 0.0
    align_zmp_error: bool = True
    force_lead_x_s2: float = 0.0
    force_lead_y_s2: float = 0.0
    force_lead_crossover_hz: float = 3.0
    observer_order: int = 1

    def __post_init__(self) -> None:
        for name in ("observer_cutoff_hz", "support_margin_m", "guard_force_n"):
            v = getattr(self, name)
            if not math.isfinite(v) or v <= 0:
                raise ParameterError(name, f"must be a finite positive number, got {v!r}")
        if self.observer_order not in (1, 2):
            raise ParameterError("observer_order", f"must be 1 or 2, got {self.observer_order!r}")
        if self.guard_trigger not in GUARD_TRIGGERS:
            raise ParameterError("guard_trigger", f"must be one of {', '.join(GUARD_TRIGGERS)}, "
                                                  f"got {self.guard_trigger!r}")
        if self.guard not in GUARDS:
            raise ParameterError("guard", f"must be one of {', '.join(GUARDS)}, got {self.guard!r}")
        for name in ("k_z_per_s", "k_zmp", "actuator_lead_s", "force_lead_x_s2", "force_lead_y_s2"):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise ParameterError(name, f"must be finite and >= 0, got {v!r}")
        if self.capture_margin_m is not None and not (0.0 <= self.capture_margin_m <= self.support_margin_m):
            raise ParameterError("capture_margin_m", f"must lie in [0, support_margin_m = {self.support_margin_m}], "
                                                     f"got {self.capture_margin_m!r}")


@fast_init  # built every step: one dict update instead of a setattr per field
@dataclass(frozen=True)
class InnerLoopOutput:
    """One step of the inner loop.

    Attributes:
        com_cmd_in_world_m: commanded horizontal CoM c_cmd (x, y) [m].
        com_vel_cmd_in_world_mps: commanded CoM velocity [m/s].
        zmp_cmd_in_world_m: the ZMP u actually commanded, after clamping (x, y) [m].
        force_hat_in_world_n: observed horizontal external force f_hat [N].
        saturated: True if u had to be clamped into the shrunk support polygon.
        guard_active: True while the capture guard has stopped yielding.
        capturing: True while u uses the capture margin (DCM outside the shrunk polygon).
    """

    com_cmd_in_world_m: np.ndarray
    com_vel_cmd_in_world_mps: np.ndarray
    zmp_cmd_in_world_m: np.ndarray
    force_hat_in_world_n: np.ndarray
    saturated: bool
    guard_active: bool = False
    capturing: bool = False


class ZmpInnerLoop:
    """Stateful inner loop (see module docstring). Call :meth:`reset` then :meth:`step` every T."""

    def __init__(self, gains: InnerLoopGains, mass_kg: float, omega0: float, dt_s: float,
                 delay_samples: int = 0) -> None:
        if mass_kg <= 0 or omega0 <= 0 or dt_s <= 0:
            raise ParameterError("inner_loop", "mass_kg, omega0 and dt_s must be positive")
        self.gains = gains
        self.mass_kg = float(mass_kg)
        self.omega0 = float(omega0)
        self.dt_s = float(dt_s)
        self._alpha = 1.0 - math.exp(-2.0 * math.pi * gains.observer_cutoff_hz * dt_s)
        self._axis_observer: tuple | None = None  # per-axis (order, alpha), set_axis_observer
        self.c_cmd = np.zeros(2)
        self.cd_cmd = np.zeros(2)
        self.f_hat = np.zeros(2)
        self._f_stage = np.zeros(2)
        self._cd_prev: np.ndarray | None = None
        self._guard_until_s = -math.inf
        self._time_s = 0.0
        self.reference_com_m: np.ndarray | None = None
        self._hulls: dict[tuple[bytes, float | None], np.ndarray] = {}
        self._last_hull: dict[float | None, tuple] = {}  # per margin: (polygon object, key, hull)
        # the gains in use, per axis (x, y): the controller may drop the servo or schedule both
        # on the known delay (:mod:`.delay_schedule`)
        self.k_zmp = np.full(2, float(gains.k_zmp))
        self.k_z = np.full(2, float(gains.k_z_per_s))
        self.actuator_lead_s = float(gains.actuator_lead_s)
        # the known sensing delay: the measured ZMP is compared with the u commanded as long ago
        self.delay_samples = int(delay_samples)
        self._u_sent: list[np.ndarray] = []
        # the push-force lead (:mod:`.zmp_force_observer`), off unless a tau_f^2 is set
        self.force_lead_s2 = np.array((gains.force_lead_x_s2, gains.force_lead_y_s2), dtype=float)
        self.force_observer = (ZmpForceObserver(self.delay_samples, gains.force_lead_crossover_hz, self.dt_s)
                               if self.force_lead_s2.any() else None)

    def reset(self, com_in_world_m: np.ndarray, com_vel_in_world_mps: np.ndarray) -> None:
        """Start from the measured CoM state, zero force estimate."""
        self.c_cmd = np.asarray(com_in_world_m, dtype=float)[:2].copy()
        self.cd_cmd = np.asarray(com_vel_in_world_mps, dtype=float)[:2].copy()
        self.f_hat = np.zeros(2)
        self._f_stage = np.zeros(2)
        self._cd_prev = None
        self._guard_until_s = -math.inf
        self._time_s = 0.0
        if self.force_observer is not None:
            self.force_observer.reset()

    def set_axis_observer(self, orders: tuple[int, int], cutoffs_hz: tuple[float | None, float | None]) -> None:
        """The momentum observer per axis (x, y): low-pass order 1 or 2 and cut-off per stage [Hz] (None:
        ``observer_cutoff_hz``), instead of the gains' common ``observer_order`` (the delay schedule's
        standing push settings, :mod:`.delay_schedule`). Call before :meth:`reset`."""
        if any(o not in (1, 2) for o in orders):
            raise ParameterError("observer_order", f"must be 1 or 2 per axis, got {orders!r}")
        hz = [self.gains.observer_cutoff_hz if c is None else float(c) for c in cutoffs_hz]
        if not all(math.isfinite(c) and c > 0 for c in hz):
            raise ParameterError("observer_cutoff_hz", f"must be finite positive numbers, got {cutoffs_hz!r}")
        self._axis_observer = tuple((int(o), 1.0 - math.exp(-2.0 * math.pi * c * self.dt_s)) for o, c in zip(orders, hz))

    def drop_force_lead(self) -> None:
        """Stop the push-force lead (:mod:`.zmp_force_observer`) for the rest of the run: its model is
        the standing body's, measured in double support (the controller drops it for walks and at a
        capture step; with it a walk fell at 1.7 s, docs/realism.md). Its CoM-target offset ends at once."""
        self.force_lead_s2 = np.zeros(2)
        self.force_observer = None

    def shift_frame(self, delta_m: np.ndarray | None) -> None:
        """The controller's CoM frame moved by ``delta_m`` (x, y) [m] (a new CoM bias estimate,
        :mod:`.com_bias`): the commanded CoM, a position of that frame, moves by -delta_m, so that
        the physical CoM target stays where it was. None: nothing."""
        if delta_m is not None:
            self.c_cmd = self.c_cmd - np.asarray(delta_m, dtype=float)[:2]
            if self.force_observer is not None:
                self.force_observer.shift_frame(delta_m)

    def hull(self, support_polygon_m: np.ndarray, margin_m: float | None = None) -> np.ndarray:
        """The convex hull of a support polygon, shrunk by ``margin_m`` if given (cached while
        the polygon is unchanged)."""
        last = self._last_hull.get(margin_m)
        if last is not None and last[0] is support_polygon_m and self._hulls.get(last[1]) is last[2]:
            return last[2]  # the same polygon object as last time (the planned one while standing)
        v = np.asarray(support_polygon_m, dtype=float)
        key = (np.round(v[np.isfinite(v).all(axis=-1)], 6).tobytes(), margin_m)
        hull = self._hulls.get(key)
        if hull is None:
            if len(self._hulls) > 64:  # a walk visits a handful of polygons; bound the cache anyway
                self._hulls.clear()
            hull = polygon.clean_vertices(v)
            if margin_m is not None:
                hull = polygon.shrink(hull, margin_m)
            hull.setflags(write=False)  # shared by the cache (and signed_margin caches its edges)
            self._hulls[key] = hull
        self._last_hull[margin_m] = (support_polygon_m, key, hull)
        return hull

    def shrunk_support(self, support_polygon_m: np.ndarray) -> np.ndarray:
        """The support polygon shrunk by ``support_margin_m``: where u is clamped."""
        return self.hull(support_polygon_m, self.gains.support_margin_m)

    def guard_region(self, support_polygon_m: np.ndarray) -> np.ndarray:
        """The support polygon shrunk by ``guard_margin_m``."""
        return self.hull(support_polygon_m, self.gains.guard_margin_m)

    def observe(self, zmp_meas_m: np.ndarray, com_meas_m: np.ndarray, com_vel_meas_mps: np.ndarray) -> np.ndarray:
        """Update and return f_hat from the measured ZMP and CoM state (momentum observer)."""
        return self._observe(np.asarray(zmp_meas_m, dtype=float)[:2], com_meas_m, com_vel_meas_mps)

    def _observe(self, p: np.ndarray, com_meas_m: np.ndarray, com_vel_meas_mps: np.ndarray) -> np.ndarray:
        """:meth:`observe` with the measured ZMP already as a float 2-vector ``p`` (step has it)."""
        cd = np.asarray(com_vel_meas_mps, dtype=float)[:2]
        p0, p1 = p.tolist()
        if self._cd_prev is not None and math.isfinite(p0) and math.isfinite(p1):  # np.all(np.isfinite(p)), on floats
            # per axis on floats, the operations of the 2-vector expressions
            #   cdd = (cd - cd_prev) / T, f_raw = m (w2 (p - c) + cdd), f_hat += alpha (f_raw - f_hat)
            (v0, v1), (q0, q1) = cd.tolist(), self._cd_prev.tolist()
            c0, c1 = np.asarray(com_meas_m, dtype=float)[:2].tolist()
            h0, h1 = self.f_hat.tolist()
            if self._axis_observer is not None:  # per axis (order, alpha): set_axis_observer
                (o0, a0), (o1, a1) = self._axis_observer
            else:  # order 2: a first stage before the low-pass into f_hat
                o0 = o1 = self.gains.observer_order
                a0 = a1 = self._alpha
            s0, s1 = self._f_stage.tolist() if 2 in (o0, o1) else (0.0, 0.0)
            h0, h1, s0, s1 = _OBSERVE(p0, p1, c0, c1, v0, v1, q0, q1, h0, h1, s0, s1, o0, o1, a0, a1,
                                      self.omega0**2, self.mass_kg, self.dt_s)
            if 2 in (o0, o1):
                self._f_stage = np.array((s0, s1))
            self.f_hat = np.array((h0, h1))
        self._cd_prev = cd.copy()
        return self.f_hat.copy()

    def _u_at_measurement(self, u: np.ndarray) -> np.ndarray:
        """The commanded ZMP of ``delay_samples`` steps ago (the one the delayed measured ZMP
        answers); u itself without delay."""
        d = self.delay_samples if self.gains.align_zmp_error else 0
        if d == 0:
            return u
        self._u_sent.append(u.copy())
        if len(self._u_sent) > d + 1:
            self._u_sent.pop(0)
        return self._u_sent[0]

    def _unclamped_step(self, u_des: np.ndarray, zmp_meas_m: np.ndarray, com_meas_m: np.ndarray,
                        com_vel_meas_mps: np.ndarray, hull: np.ndarray, yield_to_force: bool) -> InnerLoopOutput | None:
        """:meth:`step` where u needs no clamp, without a guard, push-force lead or delayed u (the
        common step), on floats (:func:`_unclamped_step_floats` or its compiled twin): the same
        numbers and state as the general path; None (nothing changed) when u must be clamped."""
        edges = polygon._edges_of(hull)  # hull: read-only (cached)
        if edges is None:
            return None
        u0, u1 = u_des.tolist()
        p0, p1 = np.asarray(zmp_meas_m, dtype=float)[:2].tolist()
        c0, c1 = np.asarray(com_meas_m, dtype=float)[:2].tolist()
        cd = np.asarray(com_vel_meas_mps, dtype=float)[:2]
        v0, v1 = cd.tolist()
        prev = self._cd_prev
        q0, q1 = (0.0, 0.0) if prev is None else prev.tolist()
        h0, h1 = self.f_hat.tolist()
        if self._axis_observer is not None:
            (o0, a0), (o1, a1) = self._axis_observer
        else:
            o0 = o1 = self.gains.observer_order
            a0 = a1 = self._alpha
        s0, s1 = self._f_stage.tolist()
        cc0, cc1 = self.c_cmd.tolist()
        cv0, cv1 = self.cd_cmd.tolist()
        kp0, kp1 = _pair(self.k_zmp)
        kd0, kd1 = _pair(self.k_z)
        r = _UNCLAMPED_STEP(u0, u1, edges, p0, p1, c0, c1, v0, v1, prev is not None, q0, q1, h0, h1, s0, s1,
                            o0, o1, a0, a1, cc0, cc1, cv0, cv1, yield_to_force, kp0, kp1, kd0, kd1,
                            self.omega0**2, self.mass_kg, self.dt_s)
        if r is None:
            return None
        h0, h1, s0, s1, cv0, cv1, cc0, cc1 = r
        if 2 in (o0, o1):
            self._f_stage = np.array((s0, s1))
        self.f_hat = np.array((h0, h1))
        self._cd_prev = cd.copy()
        self._time_s += self.dt_s
        self.cd_cmd = np.array((cv0, cv1))
        self.c_cmd = np.array((cc0, cc1))
        com_target = self.c_cmd.copy()
        if self.actuator_lead_s > 0.0:
            com_target = com_target + self.actuator_lead_s * self.cd_cmd
        return InnerLoopOutput(
            com_cmd_in_world_m=com_target,
            com_vel_cmd_in_world_mps=self.cd_cmd.copy(),
            zmp_cmd_in_world_m=u_des.copy(),
            force_hat_in_world_n=self.f_hat.copy(),
            saturated=False,
        )

    def step(
        self,
        zmp_des_m: np.ndarray,
        zmp_meas_m: np.ndarray,
        com_meas_m: np.ndarray,
        com_vel_meas_mps: np.ndarray,
        support_polygon_m: np.ndarray,
        *,
        yield_to_force: bool = True,
    ) -> InnerLoopOutput:
        """One period T: clamp u, observe f, integrate the commanded CoM.

        ``yield_to_force=False`` drops f_hat from the commanded CoM dynamics (the robot then
        resists the push through the ground reaction, like the rigid posture).
        """
        hull = self.hull(support_polygon_m, self.gains.support_margin_m)  # shrunk_support
        u_des = np.asarray(zmp_des_m, dtype=float)[:2]
        if (self.gains.guard == "none" and self.force_observer is None and self._guard_until_s == -math.inf
                and (self.delay_samples == 0 or not self.gains.align_zmp_error)):
            out = self._unclamped_step(u_des, zmp_meas_m, com_meas_m, com_vel_meas_mps, hull, yield_to_force)
            if out is not None:
                return out
        u, saturated = polygon.clamp(u_des, hull)
        # the measured DCM xi = c + c_dot/omega0: the point the ZMP must reach to stop the CoM
        # if the force ended now (computed only where it is used)
        need_xi = (saturated and self.gains.capture_margin_m is not None) or (
            self.gains.guard != "none" and self.gains.guard_trigger not in ("saturation", "force"))
        xi = (np.asarray(com_meas_m, dtype=float)[:2] + np.asarray(com_vel_meas_mps, dtype=float)[:2] / self.omega0
              if need_xi else None)
        capturing = (saturated and self.gains.capture_margin_m is not None
                     and polygon.signed_margin(xi, hull) < 0.0)
        if capturing:
            u, _ = polygon.clamp(u_des, self.hull(support_polygon_m, self.gains.capture_margin_m))
        p = np.asarray(zmp_meas_m, dtype=float)[:2]
        f_hat = self._observe(p, com_meas_m, com_vel_meas_mps)
        f_push = None if self.force_observer is None else self.force_observer.update(p, f_hat)
        self._time_s += self.dt_s
        # capture guard: once xi leaves the support polygon shrunk by guard_margin_m, yielding
        # (spending capture margin) stops for guard_hold_s
        if self.gains.guard != "none":
            if self.gains.guard_trigger == "saturation":
                trigger = saturated
            elif self.gains.guard_trigger == "force":
                trigger = float(np.hypot(*f_hat)) > self.gains.guard_force_n
            else:
                trigger = polygon.signed_margin(xi, self.guard_region(support_polygon_m)) < 0.0
            if trigger:
                self._guard_until_s = self._time_s + self.gains.guard_hold_s
        guard = self._time_s <= self._guard_until_s
        if guard and self.gains.guard == "stiffen":
            # the LIPM without the force: u is realised only where the push is absent, the rest
            # of the push goes into the ground reaction (as for the rigid posture)
            cdd_cmd = self.omega0**2 * (self.c_cmd - u)
            self.cd_cmd = self.cd_cmd + self.dt_s * cdd_cmd
            self.c_cmd = self.c_cmd + self.dt_s * self.cd_cmd
        elif guard:
            if self.gains.guard == "freeze":
                self.cd_cmd = np.zeros(2)
            else:  # "return": relax the commanded CoM toward the reference
                ref = self.reference_com_m if self.reference_com_m is not None else u
                self.cd_cmd = -self.gains.guard_return_rate_per_s * (self.c_cmd - ref)
            self.c_cmd = self.c_cmd + self.dt_s * self.cd_cmd
        else:
            # per axis on floats: the operations of the 2-vector expressions
            #   cdd = w0^2 (c_cmd - u) + f / m [+ k_zmp w0^2 e_p], cd += T cdd, c += T (cd + k_z e_p)
            # in the same order (numpy's elementwise float64 arithmetic is IEEE, as Python's)
            f0, f1 = f_hat.tolist() if yield_to_force else (0.0, 0.0)
            c0, c1 = self.c_cmd.tolist()
            v0, v1 = self.cd_cmd.tolist()
            u0, u1 = u.tolist()
            p0, p1 = p.tolist()
            servo = math.isfinite(p0) and math.isfinite(p1)  # no contact (both feet off the floor): LIPM alone
            if servo:
                um0, um1 = self._u_at_measurement(u).tolist()
                e0, e1 = p0 - um0, p1 - um1
                kp0, kp1 = _pair(self.k_zmp)
                kd0, kd1 = _pair(self.k_z)
            else:
                e0 = e1 = kp0 = kp1 = kd0 = kd1 = 0.0
            v0, v1, c0, c1 = _INTEGRATE(c0, c1, v0, v1, u0, u1, f0, f1, self.omega0**2, self.dt_s, self.mass_kg,
                                        servo, e0, e1, kp0, kp1, kd0, kd1)
            self.cd_cmd = np.array((v0, v1))
            self.c_cmd = np.array((c0, c1))
        com_target = self.c_cmd.copy()
        if self.actuator_lead_s > 0.0:
            com_target = com_target + self.actuator_lead_s * self.cd_cmd
        if f_push is not None:
            # not while u is clamped: there the tracking error is the ankles' last resistance (with the
            # lead through saturation a 300 N rectangle stepped and fell, docs/realism.md)
            if yield_to_force and not guard and not saturated:
                com_target = com_target + (self.force_lead_s2 / self.mass_kg) * f_push
            self.force_observer.record(com_target)
        return InnerLoopOutput(
            com_cmd_in_world_m=com_target,
            com_vel_cmd_in_world_mps=self.cd_cmd.copy(),
            zmp_cmd_in_world_m=u,
            force_hat_in_world_n=f_hat,
            saturated=bool(saturated),
            guard_active=bool(guard),
            capturing=bool(capturing),
        )


def _observe_floats(p0: float, p1: float, c0: float, c1: float, v0: float, v1: float, q0: float, q1: float,
                    h0: float, h1: float, s0: float, s1: float, o0: int, o1: int, a0: float, a1: float,
                    w2: float, m: float, dt: float) -> tuple[float, float, float, float]:
    """One update of the momentum observer per axis (the module docstring's f_hat): f_raw =
    m (w2 (p - c) + (v - v_prev) / T) with w2 = omega0^2; order 2 (``o``) passes it through the
    first stage s += a (f_raw - s) first; then f_hat += a (f_raw - f_hat). Returns (f_hat x,
    f_hat y, stage x, stage y). The reference of the compiled ``observe``
    (``_inner_loop_kernels.pyx``): the same operations in the same order."""
    r0 = m * (w2 * (p0 - c0) + (v0 - q0) / dt)
    r1 = m * (w2 * (p1 - c1) + (v1 - q1) / dt)
    if o0 == 2:
        r0 = s0 = s0 + a0 * (r0 - s0)
    if o1 == 2:
        r1 = s1 = s1 + a1 * (r1 - s1)
    return h0 + a0 * (r0 - h0), h1 + a1 * (r1 - h1), s0, s1


def _integrate_floats(c0: float, c1: float, v0: float, v1: float, u0: float, u1: float, f0: float, f1: float,
                      w2: float, dt: float, mass: float, servo: bool, e0: float, e1: float,
                      kp0: float, kp1: float, kd0: float, kd1: float) -> tuple[float, float, float, float]:
    """One period T of the commanded CoM (module docstring): cdd = w2 (c - u) + f / m
    [+ k_zmp w2 e], cd += T cdd, c += T (cd [+ k_z e]); the bracketed terms only with ``servo``
    (a finite measured ZMP, e = p_meas - u). Returns (cd x, cd y, c x, c y). The reference of the
    compiled ``integrate`` (``_inner_loop_kernels.pyx``): the same operations in the same order."""
    a0, a1 = w2 * (c0 - u0) + f0 / mass, w2 * (c1 - u1) + f1 / mass
    if servo:
        a0, a1 = a0 + kp0 * w2 * e0, a1 + kp1 * w2 * e1
        d0, d1 = kd0 * e0, kd1 * e1
    else:
        d0 = d1 = 0.0
    v0, v1 = v0 + dt * a0, v1 + dt * a1
    return v0, v1, c0 + dt * (v0 + d0), c1 + dt * (v1 + d1)


def _unclamped_step_floats(u0: float, u1: float, edges: list, p0: float, p1: float, c0: float, c1: float,
                           v0: float, v1: float, have_prev: bool, q0: float, q1: float, h0: float, h1: float,
                           s0: float, s1: float, o0: int, o1: int, a0: float, a1: float, cc0: float, cc1: float,
                           cv0: float, cv1: float, yield_to_force: bool, kp0: float, kp1: float, kd0: float,
                           kd1: float, w2: float, m: float, dt: float) -> tuple | None:
    """One period of :meth:`ZmpInnerLoop.step` on floats where u = (u0, u1) needs no clamp: the
    shrunk polygon's ``edges`` (:func:`~wholebody.gait.support_region._edges_of`: 3 or more) have
    u on no edge's outer side (the inside test of ``signed_margin``, so clamp keeps u) and u is not
    NaN; then :func:`_observe_floats` (with a previous CoM velocity ``q``, ``have_prev``, and a finite
    measured ZMP p) and :func:`_integrate_floats` with e = p - u (no delayed u). None when u is
    not inside (the caller clamps). Returns (f_hat x, f_hat y, stage x, stage y, cd_cmd x,
    cd_cmd y, c_cmd x, c_cmd y). The reference of the compiled ``unclamped_step``."""
    if len(edges) < 3 or math.isnan(u0) or math.isnan(u1):
        return None
    for ax, ay, ex, ey, length in edges:
        if (ex * (u1 - ay) - ey * (u0 - ax)) / length < 0:
            return None
    finite = math.isfinite(p0) and math.isfinite(p1)
    if have_prev and finite:
        h0, h1, s0, s1 = _observe_floats(p0, p1, c0, c1, v0, v1, q0, q1, h0, h1, s0, s1, o0, o1, a0, a1, w2, m, dt)
    f0, f1 = (h0, h1) if yield_to_force else (0.0, 0.0)
    e0, e1 = (p0 - u0, p1 - u1) if finite else (0.0, 0.0)
    cv0, cv1, cc0, cc1 = _integrate_floats(cc0, cc1, cv0, cv1, u0, u1, f0, f1, w2, dt, m, finite, e0, e1,
                                           kp0, kp1, kd0, kd1)
    return h0, h1, s0, s1, cv0, cv1, cc0, cc1


KERNEL_VERSION = 2
"""The version of :mod:`wholebody.control._inner_loop_kernels` this code was written for."""


def _kernels() -> tuple[Any, Any, Any]:
    """(observe, integrate, unclamped_step): the compiled ones (setup.py builds them), or the Python functions
    above when they are missing or stale (the same numbers)."""
    compiled = load_kernel(__package__, "_inner_loop_kernels", KERNEL_VERSION)
    if compiled is not None:
        return compiled.observe, compiled.integrate, compiled.unclamped_step
    return _observe_floats, _integrate_floats, _unclamped_step_floats


_OBSERVE, _INTEGRATE, _UNCLAMPED_STEP = _kernels()


def _pair(gain: Any) -> tuple[float, float]:
    """A per-axis gain (a number or a 2-vector, as the controller sets it) as two floats."""
    if isinstance(gain, (int, float)):
        g = float(gain)
        return g, g
    if isinstance(gain, np.ndarray) and gain.shape == (2,) and gain.dtype == np.float64:
        g0, g1 = gain.tolist()
        return g0, g1
    g0, g1 = np.broadcast_to(np.asarray(gain, dtype=float), (2,)).tolist()
    return g0, g1
