"""A conventional hand-tuned DCM (capture-point) feedback, written as a gain of (6).

The divergent component of motion of the LIPM (1) is ``xi = c + c_dot / omega0``; it obeys
``xi_dot = omega0 (xi - p) + f / (m omega0)``. The classical DCM tracking law
(Englsberger et al. 2015; Morisawa et al. 2012)

    p = mu + (1 + k_xi / omega0) (xi - xi_ref)

makes the DCM error decay at the rate ``k_xi`` [1/s] (without force). Since
``xi - xi_ref = [1, 1/omega0] (x_hat - phi)`` it is the tracking controller (6) with

    K_dcm = (1 + k_xi / omega0) [1, 1/omega0].

Hand-tuned gain (documented): ``k_xi = 2 omega0`` (DCM error time constant 1/(2 omega0),
about 0.15 s on Talos), i.e. K = 3 [1, 1/omega0], a DCM feedback gain of 3 as commonly used
in DCM stabilizers. Note: ``k_xi = omega0`` (K = 2 [1, 1/omega0]) is, to 0.2 %, the Theorem 1
optimum itself on this LIPM (the energy-to-peak optimum mirrors the unstable pole omega0 to
-omega0), so that choice would not be a distinct baseline; see docs/closed_loop.md.
The CoM-relative component ``c - xi`` converges at omega0 on its own.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ParameterError

DEFAULT_K_XI_OVER_OMEGA0 = 2.0
"""Hand-tuned DCM gain k_xi / omega0 (k_xi = 2 omega0)."""


def dcm_gain(omega0: float, k_xi_per_s: float | None = None) -> np.ndarray:
    """K of (6) equivalent to DCM feedback with DCM error rate ``k_xi_per_s`` [1/s].

    Default ``k_xi = 2 omega0``. Returns shape (2,): [1 + k/omega0, (1 + k/omega0)/omega0].
    """
    if not np.isfinite(omega0) or omega0 <= 0:
        raise ParameterError("omega0", f"must be positive, got {omega0!r}")
    k = DEFAULT_K_XI_OVER_OMEGA0 * omega0 if k_xi_per_s is None else float(k_xi_per_s)
    if not np.isfinite(k) or k <= 0:
        raise ParameterError("k_xi_per_s", f"must be positive, got {k_xi_per_s!r}")
    g = 1.0 + k / omega0
    return np.array([g, g / omega0])


def dcm(com_in_world_m: np.ndarray, com_vel_in_world_mps: np.ndarray, omega0: float) -> np.ndarray:
    """Divergent component of motion xi = c + c_dot / omega0 (the instantaneous capture point) [m]."""
    return np.asarray(com_in_world_m, dtype=float) + np.asarray(com_vel_in_world_mps, dtype=float) / omega0
