"""A push-force estimate from the measured ZMP, and the CoM-target lead it drives (issue 12).

Why: with d samples of sensing delay nothing can react to a push for d + 1 ms, and after that the
delay-limited inner loop (:mod:`.delay_schedule`) removes the ZMP error slowly (docs/realism.md,
"The 3 ms rectangle"). The measured ZMP answers a step of the commanded CoM at once with
P0 ~ -300 m/m (the joint servos' position error is ankle torque), so once the push is known a CoM
target step of (ZMP error) / P0 ~ 50 um cancels it in one sample. What is missing is a clean,
early push estimate: the momentum observer of :mod:`.inner_loop`, f = m (omega0^2 (p - c) + c_dd),
takes c_dd from a differenced CoM velocity, 83 N RMS of noise per sample under the nominal
profile (13 N behind its 40 Hz low-pass), while the measured ZMP carries 0.1-0.16 mm.

The observer: the measured ZMP minus the modelled effect of our own CoM targets is the push's
effect D; a push step f moves D by g0 f at once and by g1 f more every sample after (measured,
PyBullet, 100 N at the CoM, docs/realism.md), so

    own[k] = P0 dc[k] + w[k],  w[k] = rho w[k-1] + P1 dc[k-1],  dc[k] = c_t[k] - c_t[k-1]
             (step response of p to c_t: P0, then P1 rho^(n-1))
    dD[k]  = (p_meas[k] - p_meas[k-1]) - (own[k-d] - own[k-d-1])
    f_z[k] = dD[k] / g0 + (1 - g1 / g0) f_z[k-1]              (inverse of D = (g0 + (g1 - g0) z^-1) / (1 - z^-1) f)
    f[k]   = f_z[k] + s[k],  s[k] = s[k-1] + a (f_hat[k] - f_z[k] - s[k-1])

a complementary filter: the push's onset from the ZMP (noise ~4 N), the low frequencies (where
the two-parameter model drifts) from the momentum observer's f_hat, crossover ``crossover_hz``.
The lead: the CoM target sent to the IK gets + (tau_f^2 / m) f per axis (``force_lead_s2``),
a feedforward through the body's response: it needs no loop gain on the delayed ZMP beyond the
own-model error (the loop closes only through P - P0). The inner loop applies it only while u is
inside the shrunk support polygon (the tracking error is the ankles' last resistance once u is
clamped) and drops it for walks and at a capture step (the model is the standing body's).

The constants are PyBullet's (1 kHz, the contact settings of docs/contact.md), identified by a
+-2 um dither on the commanded CoM (P0, P1, rho) and the 100 N rectangle's onset (g0, g1), undelayed
oracle; on another plant they are a model error (measured on MuJoCo in docs/realism.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError


@dataclass(frozen=True)
class ZmpForceModel:
    """The measured responses the observer inverts, per axis (x, y).

    Attributes:
        own_gain_m_per_m: P0, the measured ZMP's answer to a commanded-CoM step in its first sample [m/m].
        own_next_m_per_m: P1, the answer one sample later [m/m].
        own_decay_per_sample: rho, its per-sample decay after that (step response P0, P1 rho^(n-1)).
        force_jump_m_per_n: g0, the ZMP's jump in the sample a push force step starts [m/N].
        force_slope_m_per_n: g1, its growth every sample after, the commanded CoM held [m/N].
    """

    own_gain_m_per_m: tuple[float, float] = (-299.0, -329.0)
    own_next_m_per_m: tuple[float, float] = (-277.0, -334.0)
    own_decay_per_sample: tuple[float, float] = (0.953, 0.944)
    force_jump_m_per_n: tuple[float, float] = (41.2e-6, 30.9e-6)
    force_slope_m_per_n: tuple[float, float] = (28.6e-6, 36.0e-6)


class ZmpForceObserver:
    """The observer of the module docstring; :meth:`update` each step, then :meth:`record`."""

    def __init__(self, delay_samples: int, crossover_hz: float, dt_s: float,
                 model: ZmpForceModel = ZmpForceModel()) -> None:
        if not (math.isfinite(crossover_hz) and crossover_hz > 0):
            raise ParameterError("controller_options.force_lead_crossover_hz",
                                 f"must be a finite positive number, got {crossover_hz!r}")
        self.delay_samples = int(delay_samples)
        self._p0 = np.array(model.own_gain_m_per_m, dtype=float)
        self._p1 = np.array(model.own_next_m_per_m, dtype=float)
        self._rho = np.array(model.own_decay_per_sample, dtype=float)
        self._g0 = np.array(model.force_jump_m_per_n, dtype=float)
        self._pole = 1.0 - np.array(model.force_slope_m_per_n, dtype=float) / self._g0
        self._a = 1.0 - math.exp(-2.0 * math.pi * crossover_hz * dt_s)
        self.reset()

    def reset(self) -> None:
        """Zero force, no history."""
        self._own = [np.zeros(2)] * (self.delay_samples + 2)  # own[k-d-1] .. own[k], newest last
        self._w = np.zeros(2)
        self._dc_prev = np.zeros(2)
        self._ct_prev: np.ndarray | None = None
        self._p_prev: np.ndarray | None = None
        self.f_z = np.zeros(2)
        self._s = np.zeros(2)
        self.force_n = np.zeros(2)

    def update(self, zmp_meas_m: np.ndarray, f_hat_n: np.ndarray) -> np.ndarray:
        """The push estimate f (x, y) [N] from this step's (delayed) measured ZMP and the
        momentum observer's ``f_hat_n``. A NaN ZMP (no contact) leaves f_z unchanged."""
        p = np.asarray(zmp_meas_m, dtype=float)[:2]
        finite = bool(np.isfinite(p).all())
        if finite and self._p_prev is not None:
            d = self.delay_samples
            d_own = self._own[-(d + 1)] - self._own[-(d + 2)]
            self.f_z = ((p - self._p_prev) - d_own) / self._g0 + self._pole * self.f_z
        self._p_prev = p.copy() if finite else None
        self._s = self._s + self._a * (np.asarray(f_hat_n, dtype=float)[:2] - self.f_z - self._s)
        self.force_n = self.f_z + self._s
        return self.force_n.copy()

    def shift_frame(self, delta_m: np.ndarray) -> None:
        """The controller's CoM frame moved by ``delta_m`` (x, y) [m] (:meth:`.ZmpInnerLoop.shift_frame`): the
        CoM targets move by -delta_m in numbers but not physically, so the last recorded one moves with
        them (else the next increment would read the frame shift as a commanded step of the body)."""
        if self._ct_prev is not None:
            self._ct_prev = self._ct_prev - np.asarray(delta_m, dtype=float)[:2]

    def record(self, com_target_m: np.ndarray) -> None:
        """The CoM target (x, y) [m] sent for the next sample: its modelled effect on the ZMP."""
        ct = np.asarray(com_target_m, dtype=float)[:2]
        dc = np.zeros(2) if self._ct_prev is None else ct - self._ct_prev
        self._ct_prev = ct.copy()
        self._w = self._rho * self._w + self._p1 * self._dc_prev
        self._dc_prev = dc
        self._own.append(self._p0 * dc + self._w)
        self._own.pop(0)
