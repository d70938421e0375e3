"""Inner-loop gains scheduled on the known sensing delay (issue 12; docs/realism.md).

Why the undelayed loop cannot take any latency (issue 12's loop analysis, re-measured in
docs/realism.md): the measured ZMP answers a commanded CoM at once, with a flat gain
|P| ~ 300 (x) / 400 (y) m/m, because the joint servos' position error is ankle torque. The
ZMP damping k_z is then a discrete integrator with per-sample gain g = |P| k_z T, stable with
d samples of delay only while g < 2 sin(pi / (2 (2d + 1))) ~ pi / (2d + 1); the ZMP servo
k_zmp is a double integrator that needs k_z's phase lead. Both are fast loops on the measured
ZMP, and the delay enters exactly there.

With a delay of d >= 1 samples the inner loop therefore changes design:

* the ZMP servo, which mostly compensated the position servos' lag, is replaced by an
  actuator lead: the CoM target sent to the IK is c_cmd + tau_a c_dot_cmd with tau_a the
  servos' ramp-following lag (PyBullet: dt / positionGain; MuJoCo: servo_time_constant_s). It needs no measurement, so no
  delay reaches it; a residual servo gain k_zmp stays in x for d <= 3;
* k_z follows the integrator's stability limit: k_z(d) = min(k_z(0), c / (2d + 1)) per axis,
  c chosen for a measured gain margin of ~2;
* the measured ZMP is compared with the u commanded d samples earlier (the one it answers:
  :meth:`~wholebody.control.inner_loop.ZmpInnerLoop._u_at_measurement`).

At d = 0 nothing changes (today's gains, bit-identical numbers).

For standing (not walks) at the delays where it was measured, a per-engine push-response setting
(:class:`StandingPushSettings`, per engine: each simulation backend's ``standing_push_settings``,
handed over as ``ControllerContext.standing_push_settings`` like its servo lag) is added on top:
PyBullet gets the x push-force lead of :mod:`.zmp_force_observer`, MuJoCo a second-order x
momentum observer. Chosen on each engine's measured 100 N rectangles under the nominal profile
with 3 ms, kept only where the delay and gain margins stay as they were (docs/realism.md, "The
3 ms rectangle by default"): the engines answer a push differently (PyBullet's ZMP jumps at the
push's first sample, MuJoCo's rises over ~35 ms), so one setting does not serve both.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

K_Z_NUMERATOR_PER_S = (3.5, 3.5)
"""c of k_z(d) = c / (2d + 1) per axis (x, y) [1/s]."""

def ADMITTANCE_SCALE(d: int) -> float:  # noqa: N802 (a schedule, like the constants)
    """Factor on the sole-target admittance: 1 up to 3 ms (measured harmless), 3 / d beyond (at
    10 ms the full admittance sets up a 30 mm lateral oscillation standing, docs/realism.md)."""
    return 1.0 if d <= 3 else 3.0 / d


K_ZMP_SCHEDULE = {1: (8.0, 2.0), 2: (4.0, 0.0), 3: (4.0, 0.0)}
"""Residual ZMP servo gain per axis (x, y) by delay in samples; 0 beyond."""


@dataclass(frozen=True)
class StandingPushSettings:
    """The standing push-response part of the schedule for one engine and delay.

    Attributes:
        k_zmp: residual ZMP servo gain per axis (x, y), replacing :data:`K_ZMP_SCHEDULE`'s.
        force_lead_s2: tau_f^2 of the push-force lead per axis (x, y) [s^2] (0: off).
        observer_order: the momentum observer's low-pass order per axis (x, y), 1 or 2
            (:meth:`~wholebody.control.inner_loop.ZmpInnerLoop.set_axis_observer`).
        observer_cutoff_hz: its cut-off per stage per axis [Hz]; None: ``InnerLoopGains``' (40 Hz).
    """

    k_zmp: tuple[float, float]
    force_lead_s2: tuple[float, float] = (0.0, 0.0)
    observer_order: tuple[int, int] = (1, 1)
    observer_cutoff_hz: tuple[float | None, float | None] = (None, None)


def standing_push_settings(table: Mapping[int, StandingPushSettings] | None,
                           delay_samples: int) -> StandingPushSettings | None:
    """The engine's settings for ``delay_samples`` from its ``table`` (``ControllerContext.standing_push_settings``,
    given by the simulation backend as its servo lag is), or None (no table, or a delay it has no entry for)."""
    return None if table is None else table.get(int(delay_samples))


@dataclass(frozen=True)
class DelayGains:
    """The scheduled part of the inner loop's gains for one delay.

    Attributes:
        delay_samples: d [samples of T].
        k_zmp: ZMP servo gain per axis (x, y).
        k_z_per_s: ZMP damping gain per axis (x, y) [1/s].
        actuator_lead_s: lead on the commanded CoM [s].
        admittance_scale: factor on the internal-force admittance of the sole targets
            (:mod:`.foot_admittance`), which also feeds back measured forces.
    """

    delay_samples: int
    k_zmp: tuple[float, float]
    k_z_per_s: tuple[float, float]
    actuator_lead_s: float
    admittance_scale: float = 1.0


def delay_gains(delay_samples: int, actuator_lag_s: float | None, k_z0_per_s: float = 2.0) -> DelayGains | None:
    """The scheduled gains for ``delay_samples`` (None at 0: the undelayed design stands);
    ``actuator_lag_s`` is the lead (the engine's servo lag, ``ControllerContext.actuator_lag_s``;
    None: no lead)."""
    d = int(delay_samples)
    if d <= 0:
        return None
    k_z = tuple(min(k_z0_per_s, c / (2 * d + 1)) for c in K_Z_NUMERATOR_PER_S)
    k_zmp = K_ZMP_SCHEDULE.get(d, (0.0, 0.0))
    return DelayGains(delay_samples=d, k_zmp=k_zmp, k_z_per_s=k_z,
                      actuator_lead_s=0.0 if actuator_lag_s is None else float(actuator_lag_s),
                      admittance_scale=ADMITTANCE_SCALE(d))
