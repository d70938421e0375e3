"""The paper's trajectory tracking controller (6), per axis, on the measured CoM state.

    u[k] = mu[k] - K (phi[k] - x_hat[k])                                           (6)

with ``x_hat = [c, c_dot]`` the measured CoM position and velocity along the axis (from
pinocchio on the simulated state), ``phi`` the reference state of (5) and ``mu`` the
reference ZMP. The ZMP error of (14) is ``z = mu - u = K e`` with ``e = phi - x_hat``.
The gain K is any stabilizing gain of (7): the Theorem 1 optimum (``robust``), an
H-infinity design (``hinf1``..``hinf4``) or the DCM gain (``dcm``); one law for all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError
from ..lipm import as_gain

AXES = ("x", "y")


@dataclass(frozen=True)
class TrackingLaw:
    """Controller (6) on both axes.

    Attributes:
        K_x: gain [k_position, k_velocity] on x ([1], [s]).
        K_y: gain on y.
        name: the controller's registry name (``robust``, ``hinf3``, ``dcm`` ...).
    """

    K_x: tuple[float, float]
    K_y: tuple[float, float]
    name: str = "tracking"

    def __post_init__(self) -> None:
        object.__setattr__(self, "K_x", tuple(float(v) for v in as_gain(self.K_x)))
        object.__setattr__(self, "K_y", tuple(float(v) for v in as_gain(self.K_y)))
        object.__setattr__(self, "_gain_arrays", (np.array(self.K_x), np.array(self.K_y)))  # per step: no new arrays

    def gain(self, axis: str) -> np.ndarray:
        """K of ``axis`` as an array of shape (2,)."""
        if axis == "x":
            return np.array(self.K_x)
        if axis == "y":
            return np.array(self.K_y)
        raise ParameterError("axis", f"must be 'x' or 'y', got {axis!r}")

    def zmp_command(
        self,
        zmp_ref_in_world_m: np.ndarray,
        com_ref_state: np.ndarray,
        com_state_meas: np.ndarray,
    ) -> np.ndarray:
        """u of (6) on both axes [m].

        Args:
            zmp_ref_in_world_m: mu, shape (2,) (x, y) [m].
            com_ref_state: phi, shape (2, 2): rows x, y; columns position [m], velocity [m/s].
            com_state_meas: x_hat, same layout as ``com_ref_state``.
        """
        mu = np.asarray(zmp_ref_in_world_m, dtype=float).reshape(2)
        phi = np.asarray(com_ref_state, dtype=float).reshape(2, 2)
        x_hat = np.asarray(com_state_meas, dtype=float).reshape(2, 2)
        e = phi - x_hat
        g = self._gain_arrays
        return np.array([mu[0] - g[0] @ e[0], mu[1] - g[1] @ e[1]])

    def zmp_command_of_errors(self, mu_x: float, mu_y: float, e_x: tuple[float, float],
                              e_y: tuple[float, float]) -> np.ndarray:
        """:meth:`zmp_command` with mu per axis and the errors e = phi - x_hat (position,
        velocity) per axis given as floats: the same dot products K e (numpy's, which may fuse
        them) and subtractions, without the (2, 2) arrays (the controller's per-step path)."""
        g = self._gain_arrays
        return np.array([mu_x - g[0] @ np.array(e_x), mu_y - g[1] @ np.array(e_y)])

