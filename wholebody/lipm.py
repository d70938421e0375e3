"""Linear inverted pendulum model (LIPM) of the seed paper, eqs. (1)-(7).

* Continuous model (2)-(3): ``x = [c, c_dot]``, ``x_dot = A x + B_w w + B_u u`` with
  ``A = [[0, 1], [omega0^2, 0]]``, ``B_w = [0, 1/m]``, ``B_u = [0, -omega0^2]``,
  ``u`` the ZMP and ``w`` the external force along one axis.
* Exact zero-order-hold discretization (4): ``A_d = exp(A T)`` and
  ``[B_wd B_ud] = int_0^T exp(A s) ds [B_w B_u]``, computed from the matrix exponential
  of the augmented matrix ``[[A, B], [0, 0]] T`` (Van Loan), not by Euler.
* Closed-loop tracking (6)-(7): ``u = -K (phi - x) + mu``, error ``e = phi - x`` obeys
  ``e[k+1] = (A_d + B_ud K) e[k] - B_wd w[k]`` and the ZMP error is ``z = mu - u = K e`` (14).

The model is the same on both axes (Remark 1); only sigma differs, so nothing here
depends on the axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .exceptions import ParameterError
from .params import RobotParams


@dataclass(frozen=True)
class DiscreteLipm:
    """Continuous (3) and ZOH-discretized (4) LIPM of one axis.

    Attributes:
        A, B_w, B_u: continuous matrices of (3), shapes (2, 2), (2, 1), (2, 1).
        A_d, B_wd, B_ud: discrete matrices of (4), same shapes.
        dt_s: sampling period T [s].
        omega0: sqrt(g / h) [1/s].
        mass_kg: robot mass m [kg].
    """

    A: np.ndarray
    B_w: np.ndarray
    B_u: np.ndarray
    A_d: np.ndarray
    B_wd: np.ndarray
    B_ud: np.ndarray
    dt_s: float
    omega0: float
    mass_kg: float

    def closed_loop(self, K: np.ndarray) -> np.ndarray:
        """A_2d = A_d + B_ud K of (7)."""
        return self.A_d + self.B_ud @ as_gain(K).reshape(1, 2)


def as_gain(K: object) -> np.ndarray:
    """A tracking gain K of (6) as a float array of shape (2,); raises ParameterError."""
    arr = np.asarray(K, dtype=float).reshape(-1)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ParameterError("K", f"must be 2 finite numbers [k_position, k_velocity], got {K!r}")
    return arr


def continuous_matrices(omega0: float, mass_kg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B_w, B_u of (3)."""
    A = np.array([[0.0, 1.0], [omega0**2, 0.0]])
    B_w = np.array([[0.0], [1.0 / mass_kg]])
    B_u = np.array([[0.0], [-(omega0**2)]])
    return A, B_w, B_u


def zoh(A: np.ndarray, B: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact ZOH discretization (4): expm([[A, B], [0, 0]] T) = [[A_d, B_d], [0, I]]."""
    n, m = A.shape[0], B.shape[1]
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A
    M[:n, n:] = B
    E = expm(M * dt_s)
    return E[:n, :n], E[:n, n:]


def discretize(params: RobotParams) -> DiscreteLipm:
    """Continuous model (2)-(3) of ``params`` and its exact ZOH discretization (4)."""
    omega0 = params.omega0
    A, B_w, B_u = continuous_matrices(omega0, params.mass_kg)
    A_d, B_d = zoh(A, np.hstack([B_w, B_u]), params.dt_s)
    return DiscreteLipm(
        A=A, B_w=B_w, B_u=B_u,
        A_d=A_d, B_wd=B_d[:, :1].copy(), B_ud=B_d[:, 1:].copy(),
        dt_s=float(params.dt_s), omega0=float(omega0), mass_kg=float(params.mass_kg),
    )


def closed_form(omega0: float, mass_kg: float, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form A_d, B_wd, B_ud of (4) with cosh/sinh of omega0*T (for tests)."""
    ch, sh = math.cosh(omega0 * dt_s), math.sinh(omega0 * dt_s)
    A_d = np.array([[ch, sh / omega0], [omega0 * sh, ch]])
    B_ud = np.array([[1.0 - ch], [-omega0 * sh]])
    B_wd = np.array([[(ch - 1.0) / omega0**2], [sh / omega0]]) / mass_kg
    return A_d, B_wd, B_ud


def is_schur(M: np.ndarray, margin: float = 0.0) -> bool:
    """True when every eigenvalue of M has modulus < 1 - margin."""
    return bool(np.max(np.abs(np.linalg.eigvals(M))) < 1.0 - margin)


def spectral_radius(M: np.ndarray) -> float:
    """max |eig(M)|."""
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def dcm(x: np.ndarray, omega0: float) -> np.ndarray:
    """Divergent component of motion xi = c + c_dot / omega0 of a state (or states [..., 2]) [m]."""
    x = np.asarray(x, dtype=float)
    return x[..., 0] + x[..., 1] / omega0


@dataclass(frozen=True)
class TrackingRun:
    """A closed-loop run of (4) with (6).

    Attributes:
        x: states [N+1, 2] (CoM position [m], velocity [m/s]).
        u: applied ZMP [N] [m].
        e: tracking error phi - x [N+1, 2] (7).
        z: ZMP error mu - u = K e [N] (14) [m].
        w: the disturbance force [N] [N].
    """

    x: np.ndarray
    u: np.ndarray
    e: np.ndarray
    z: np.ndarray
    w: np.ndarray


def simulate_tracking(
    lipm: DiscreteLipm,
    K: object,
    phi: np.ndarray,
    mu: np.ndarray,
    w: np.ndarray | None = None,
    x0: np.ndarray | None = None,
) -> TrackingRun:
    """Simulate the plant (4) under the tracking law (6) for N steps.

    Args:
        lipm: discretized model.
        K: gain of (6), shape (2,).
        phi: reference states [N+1, 2] or [N, 2] (the last one is only used for e[N]).
        mu: reference ZMP [N] [m].
        w: external force samples [N] [N] (zeros when None).
        x0: initial state (phi[0] when None, i.e. e[0] = 0).
    """
    Kv = as_gain(K)
    mu = np.asarray(mu, dtype=float).reshape(-1)
    n = mu.shape[0]
    phi = np.asarray(phi, dtype=float)
    if phi.ndim != 2 or phi.shape[1] != 2 or phi.shape[0] not in (n, n + 1):
        raise ParameterError("phi", f"must have shape [{n}+1, 2] or [{n}, 2], got {phi.shape}")
    w = np.zeros(n) if w is None else np.asarray(w, dtype=float).reshape(-1)
    if w.shape[0] != n:
        raise ParameterError("w", f"must have {n} samples like mu, got {w.shape[0]}")
    x = np.empty((n + 1, 2))
    x[0] = phi[0] if x0 is None else np.asarray(x0, dtype=float).reshape(2)
    u = np.empty(n)
    Ad, bw, bu = lipm.A_d, lipm.B_wd[:, 0], lipm.B_ud[:, 0]
    for k in range(n):
        u[k] = -Kv @ (phi[k] - x[k]) + mu[k]
        x[k + 1] = Ad @ x[k] + bw * w[k] + bu * u[k]
    e = np.full((n + 1, 2), np.nan)
    e[: phi.shape[0]] = phi - x[: phi.shape[0]]
    z = mu - u
    return TrackingRun(x=x, u=u, e=e, z=z, w=w)


def simulate_error(lipm: DiscreteLipm, K: object, w: np.ndarray, e0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Error dynamics (7) alone: e[k+1] = A_2d e[k] - B_wd w[k]; returns (e [N+1, 2], z [N+1]).

    z[k] = K e[k] (14). Fast path for disturbance studies (no reference needed).
    """
    Kv = as_gain(K)
    w = np.asarray(w, dtype=float).reshape(-1)
    A2 = lipm.closed_loop(Kv)
    bw = lipm.B_wd[:, 0]
    e = np.empty((w.shape[0] + 1, 2))
    e[0] = 0.0 if e0 is None else np.asarray(e0, dtype=float).reshape(2)
    for k in range(w.shape[0]):
        e[k + 1] = A2 @ e[k] - bw * w[k]
    return e, e @ Kv


def zmp_error_response(lipm: DiscreteLipm, K: object, w: np.ndarray) -> np.ndarray:
    """z[0..N] = K e[k] of (7), (14) from e[0] = 0 for forces w[0..N-1], as a linear filter
    (scipy.signal.lfilter of the transfer function K (zI - A_2d)^-1 (-B_wd)); same numbers as
    :func:`simulate_error` (to ~1e-12 relative) but vectorised, for many-seed studies."""
    from scipy.signal import lfilter, ss2tf

    Kv = as_gain(K)
    w = np.asarray(w, dtype=float).reshape(-1)
    num, den = ss2tf(lipm.closed_loop(Kv), -lipm.B_wd, Kv.reshape(1, 2), np.zeros((1, 1)))
    z = np.zeros(w.size + 1)
    z[1:] = lfilter(num[0][1:], den, w)  # strictly proper: drop the zero leading coefficient
    return z
