"""CoM model bias estimation (issue 12; docs/realism.md "CoM model bias").

A controller whose CoM model is off by b (a mis-identified mass distribution: every measured CoM
is c + b, and a CoM target c sent to the IK, which uses the same model, puts the true CoM at
c - b) settles with the true ZMP 2|b| away from the reference: the inner loop's momentum
observer (:mod:`.inner_loop`) reads the bias as an external force f_hat = -m omega0^2 b and the
commanded CoM yields to it, while the law (6) drives the biased CoM to the reference. Nothing in
the undelayed design removes it.

At rest the LIPM (1) with the observed force says where the CoM is: with the corrected CoM
c_hat = c_meas - b_hat handed to the law (6) and to the observer,

    f_hat / (m omega0^2) = (p - c_hat) + c_hat_dd / omega0^2  (low-passed; observer of .inner_loop)
                         = f / (m omega0^2) - (b - b_hat)        (true force f, true CoM c = c_meas - b)

The correction is applied at both ends of the controller: c_hat = c_meas - b_hat in, and
c_cmd + b_hat out to the IK (:meth:`ComBiasEstimator.commanded`), so that the controller works in
the true frame once b_hat = b (correcting the measurement alone leaves a |b| ZMP offset, and with
the start from c - p it made the biased runs fall: docs/realism.md). When b_hat moves by db the inner loop's commanded CoM (a state of the corrected
frame) moves by -db, so the physical CoM target stays continuous: the measured ZMP answers a
commanded-CoM step at once (|P| ~ 300-400 m/m, docs/realism.md), and shifting the frame under the
command made the 100 N rectangle's cmd-vs-measured ZMP 12 mm RMS (measured). The estimator integrates the observed force into the bias estimate,

    b_hat[k+1] = clip(b_hat[k] - (T / tau_b) f_hat[k] / (m omega0^2), -b_max, b_max)   per axis,

started at the controller's reset from the static equilibrium itself (the robot standing still:
b_hat[0] = c_meas - p_meas, ``com_bias_initialise``; the reference then starts from the corrected
CoM), then a first-order lag b_hat -> b with time constant tau_b = ``com_bias_time_constant_s`` when no
force acts (the static-equilibrium condition: the true CoM is over the measured ZMP). It is the
integral action on the observed force, i.e. on the steady ZMP-vs-CoM discrepancy.

The trade: a slow external force is indistinguishable from a bias (both are a constant
f_hat), so for a force held for a time comparable with tau_b the estimator attributes
-f / (m omega0^2) of it to the model and the controller stops yielding to that part (it leans
into the push: the ZMP returns toward the reference, the CoM moves by f / (m omega0^2)).
``com_bias_rest_force_n`` (optional) freezes the estimate while |f_hat| exceeds it, so that
pushes larger than any plausible bias (m omega0^2 b_max) do not feed it, and
``com_bias_rest_speed_mps`` freezes it while the measured CoM moves faster than that (a push
sets the CoM moving, a bias does not): the estimate is then taken at rest only. Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError
from .options import check_flags, check_lower_bounds


@dataclass(frozen=True)
class ComBiasConfig:
    """Scenario ``controller_options`` keys (module docstring).

    Attributes:
        com_bias_time_constant_s: tau_b [s]; 0 = off (no estimate, today's behaviour).
        com_bias_max_m: cap b_max on |b_hat| per axis [m].
        com_bias_rest_force_n: freeze the estimate while |f_hat| > this [N]; null = never.
        com_bias_initialise: at the controller's reset (the robot standing still) start from
            b_hat = c_meas - p_meas, the static equilibrium (true CoM over the measured ZMP).
        com_bias_rest_speed_mps: freeze the estimate while the measured horizontal CoM speed
            exceeds this [m/s] (not at rest); null = never.
    """

    com_bias_time_constant_s: float = 0.0
    com_bias_max_m: float = 0.05
    com_bias_rest_force_n: float | None = None
    com_bias_rest_speed_mps: float | None = None
    com_bias_initialise: bool = True

    def __post_init__(self) -> None:
        check_lower_bounds(self, (("com_bias_time_constant_s", 0.0), ("com_bias_max_m", 0.0)))
        tau = self.com_bias_time_constant_s
        if 0.0 < tau < 0.05:
            raise ParameterError("controller_options.com_bias_time_constant_s",
                                 f"must be 0 (off) or >= 0.05 s (slower than the force observer), got {tau!r}")
        check_flags(self, ("com_bias_initialise",))
        for name in ("com_bias_rest_force_n", "com_bias_rest_speed_mps"):
            if getattr(self, name) is not None:
                check_lower_bounds(self, ((name, 0.0),))


class ComBiasEstimator:
    """b_hat of the module docstring; :meth:`corrected` on every measured CoM, :meth:`update`
    with the observer's force after each inner-loop step."""

    def __init__(self, config: ComBiasConfig, mass_kg: float, omega0: float, dt_s: float) -> None:
        if mass_kg <= 0 or omega0 <= 0 or dt_s <= 0:
            raise ParameterError("com_bias", "mass_kg, omega0 and dt_s must be positive")
        self.config = config
        self.enabled = config.com_bias_time_constant_s > 0.0
        self._gain_m_per_n = (0.0 if not self.enabled
                              else dt_s / (config.com_bias_time_constant_s * mass_kg * omega0**2))
        self.bias_m = np.zeros(2)

    def reset(self, com_in_world_m: np.ndarray, zmp_in_world_m: np.ndarray) -> None:
        """Zero estimate, or (``com_bias_initialise``) the static-equilibrium one at rest:
        b_hat = clip(c_meas - p_meas) (x, y); zero if the ZMP is not measured."""
        self.bias_m = np.zeros(2)
        if not (self.enabled and self.config.com_bias_initialise):
            return
        d = np.asarray(com_in_world_m, dtype=float)[:2] - np.asarray(zmp_in_world_m, dtype=float)[:2]
        if np.all(np.isfinite(d)):
            b_max = self.config.com_bias_max_m
            self.bias_m = np.clip(d, -b_max, b_max)

    def corrected(self, com_in_world_m: np.ndarray) -> np.ndarray:
        """The measured CoM minus the estimated bias (x, y; z unchanged); the input itself when off."""
        if not self.enabled:
            return com_in_world_m
        c = np.array(com_in_world_m, dtype=float)
        c[:2] -= self.bias_m
        return c

    def commanded(self, com_xy_m: np.ndarray) -> np.ndarray:
        """A CoM target of the corrected frame in the controller's model frame (+ b_hat): the
        IK places the CoM by the same biased model that measures it; the input itself when off."""
        if not self.enabled:
            return com_xy_m
        return np.asarray(com_xy_m, dtype=float)[:2] + self.bias_m

    def update(self, force_hat_in_world_n: np.ndarray, com_vel_in_world_mps: np.ndarray) -> np.ndarray | None:
        """One step of the integrator on the observed horizontal force f_hat [N] (frozen while
        the measured CoM velocity [m/s] or f_hat exceed the rest gates). Returns the change of
        b_hat (x, y) [m], None if unchanged: the controller's CoM states move with the frame
        (:meth:`~wholebody.control.inner_loop.ZmpInnerLoop.shift_frame`)."""
        if not self.enabled:
            return None
        speed_gate = self.config.com_bias_rest_speed_mps
        if speed_gate is not None:
            v = np.asarray(com_vel_in_world_mps, dtype=float)
            if not float(np.hypot(v[0], v[1])) <= speed_gate:
                return None
        f = np.asarray(force_hat_in_world_n, dtype=float)[:2]
        if not np.all(np.isfinite(f)):
            return None
        gate = self.config.com_bias_rest_force_n
        if gate is not None and float(np.hypot(f[0], f[1])) > gate:
            return None
        b_max = self.config.com_bias_max_m
        new = np.clip(self.bias_m - self._gain_m_per_n * f, -b_max, b_max)
        delta, self.bias_m = new - self.bias_m, new
        return delta
