"""External pushes as pure functions of time (world frame).

A push is a force profile f(t) [N] in the world frame and a point of application: by default
the whole-body CoM (the paper's model (1) applies f at the CoM; the point is re-placed every
step and the force acts on the base link there), optionally a named link (its centre of mass).

Sampling convention (paper (4), T = 1 ms zero-order hold): the force applied during physics
step k, i.e. on [k T, (k+1) T), is the profile at the step's midpoint (k + 1/2) T, so a
rectangle of duration D covers exactly round(D / T) steps.

Measures of a push (paper Section III): the impulse sum_k f[k] T [N s] and the energy in the
paper's sense ||f||_2 = (sum_k ||f[k]||^2)^(1/2), the l2 norm of the 1 ms force samples, the
quantity bounded by gamma in (13)-(16). The worst-case profile of eq. (16) comes from
the synthesis stage as 1 ms samples and enters through :class:`SampledProfile` (along an axis)
or :class:`DirectionalWorstCaseProfile` (along any horizontal direction theta, energy in units
of the direction's certified :func:`direction_gamma`).

A force at height z_p above the floor has the ankle-moment (ZMP) effect of a force
z_p / z_CoM times larger applied at the CoM (moment balance about the floor): its
LIPM-equivalent force, :func:`lipm_equivalent_scale`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from .exceptions import ParameterError

AXES = {"x": 0, "y": 1, "z": 2}


def _vector3(name: str, value) -> tuple[float, float, float]:
    v = tuple(float(x) for x in value)
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise ParameterError(name, f"must be 3 finite numbers [fx, fy, fz], got {value!r}")
    return v  # type: ignore[return-value]


def _check_times(start_s: float, duration_s: float) -> None:
    if not (math.isfinite(start_s) and start_s >= 0.0):
        raise ParameterError("start_s", f"must be a finite number >= 0, got {start_s!r}")
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ParameterError("duration_s", f"must be a finite number > 0, got {duration_s!r}")


@runtime_checkable
class PushProfile(Protocol):
    """f(t) in the world frame [N]; zero outside [start_s, end_s)."""

    start_s: float

    @property
    def end_s(self) -> float: ...

    def force_at(self, t_s: float) -> tuple[float, float, float]: ...


@dataclass(frozen=True)
class RectangleProfile:
    """Constant force ``force_in_world_n`` on [start_s, start_s + duration_s)."""

    start_s: float
    duration_s: float
    force_in_world_n: tuple[float, float, float]

    def __post_init__(self) -> None:
        _check_times(self.start_s, self.duration_s)
        object.__setattr__(self, "force_in_world_n", _vector3("force_n", self.force_in_world_n))

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def force_at(self, t_s: float) -> tuple[float, float, float]:
        if self.start_s <= t_s < self.end_s:
            return self.force_in_world_n
        return (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class HalfSineProfile:
    """f(t) = peak sin(pi (t - start) / duration) on [start, start + duration)."""

    start_s: float
    duration_s: float
    peak_force_in_world_n: tuple[float, float, float]

    def __post_init__(self) -> None:
        _check_times(self.start_s, self.duration_s)
        object.__setattr__(self, "peak_force_in_world_n", _vector3("force_n", self.peak_force_in_world_n))

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def force_at(self, t_s: float) -> tuple[float, float, float]:
        if self.start_s <= t_s < self.end_s:
            s = math.sin(math.pi * (t_s - self.start_s) / self.duration_s)
            return tuple(s * f for f in self.peak_force_in_world_n)  # type: ignore[return-value]
        return (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class SampledProfile:
    """Arbitrary profile given as zero-order-hold samples (K, 3) of period ``dt_s`` from
    ``start_s`` (e.g. the worst case of eq. (16) from the synthesis stage)."""

    start_s: float
    samples_in_world_n: np.ndarray
    dt_s: float = 0.001

    def __post_init__(self) -> None:
        samples = np.array(self.samples_in_world_n, dtype=float)
        if samples.ndim != 2 or samples.shape[1] != 3 or len(samples) == 0:
            raise ParameterError("samples", f"must have shape (K, 3) with K >= 1, got {samples.shape}")
        if not np.all(np.isfinite(samples)):
            raise ParameterError("samples", "must be finite")
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise ParameterError("dt_s", f"must be > 0, got {self.dt_s!r}")
        _check_times(self.start_s, len(samples) * self.dt_s)
        samples.setflags(write=False)
        object.__setattr__(self, "samples_in_world_n", samples)

    @classmethod
    def along_axis(cls, start_s: float, samples_n: np.ndarray, axis: str, dt_s: float = 0.001) -> "SampledProfile":
        """Scalar samples applied along world ``axis`` ("x", "y" or "z")."""
        if axis not in AXES:
            raise ParameterError("axis", f"must be one of x, y, z, got {axis!r}")
        s = np.asarray(samples_n, dtype=float).reshape(-1)
        full = np.zeros((len(s), 3))
        full[:, AXES[axis]] = s
        return cls(start_s, full, dt_s)

    @property
    def duration_s(self) -> float:
        return len(self.samples_in_world_n) * self.dt_s

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def force_at(self, t_s: float) -> tuple[float, float, float]:
        k = math.floor((t_s - self.start_s) / self.dt_s)
        if 0 <= k < len(self.samples_in_world_n):
            row = self.samples_in_world_n[k]
            return (float(row[0]), float(row[1]), float(row[2]))
        return (0.0, 0.0, 0.0)


def horizontal_unit(direction_deg: float) -> tuple[float, float, float]:
    """(cos theta, sin theta, 0) of ``direction_deg`` (0 = +x, 90 = +y), with exact zeros and
    ones at multiples of 90 deg (cos 90 deg is 6e-17 in floating point)."""
    if isinstance(direction_deg, bool) or not isinstance(direction_deg, (int, float)) or not math.isfinite(direction_deg):
        raise ParameterError("direction_deg", f"must be a finite number, got {direction_deg!r}")
    quarter = float(direction_deg) / 90.0
    if quarter == round(quarter):
        return ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0))[int(round(quarter)) % 4]
    rad = math.radians(direction_deg)
    return (math.cos(rad), math.sin(rad), 0.0)


@dataclass(frozen=True)
class DirectionalWorstCaseProfile:
    """The worst-case push (16) along the horizontal direction ``direction_deg``.

    f[k] = energy_l2 * u[k] * (cos theta, sin theta, 0) on the 1 ms samples k = 0..N-1 from
    ``start_s`` (zero-order hold), with u = ``unit_shape`` normalised to ||u||_2 = 1: u is the
    time-reversed impulse response h[N-1-i] / ||h|| of z = K e, eq. (16) with lambda chosen for
    ||f||_2 = energy_l2. The x and y LIPMs share A_2d, B_wd and K, so one scalar shape serves both
    components; why this is the worst case for the direction, and the energy unit gamma(theta),
    see :func:`direction_gamma`. At theta = 0 / 90 deg it is the
    axis profile ``SampledProfile.along_axis`` of the same samples.
    """

    start_s: float
    unit_shape: np.ndarray
    energy_l2: float
    direction_deg: float
    dt_s: float = 0.001

    def __post_init__(self) -> None:
        shape = np.array(self.unit_shape, dtype=float).reshape(-1)
        if len(shape) == 0 or not np.all(np.isfinite(shape)):
            raise ParameterError("unit_shape", "must be a non-empty finite sequence")
        norm = float(np.linalg.norm(shape))
        if norm == 0.0:
            raise ParameterError("unit_shape", "must not be identically zero")
        if not (math.isfinite(self.energy_l2) and self.energy_l2 >= 0.0):
            raise ParameterError("energy_l2", f"must be a finite number >= 0, got {self.energy_l2!r}")
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise ParameterError("dt_s", f"must be > 0, got {self.dt_s!r}")
        horizontal_unit(self.direction_deg)
        _check_times(self.start_s, len(shape) * self.dt_s)
        shape = shape / norm
        shape.setflags(write=False)
        object.__setattr__(self, "unit_shape", shape)

    @property
    def unit_vector(self) -> tuple[float, float, float]:
        return horizontal_unit(self.direction_deg)

    @property
    def duration_s(self) -> float:
        return len(self.unit_shape) * self.dt_s

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def force_at(self, t_s: float) -> tuple[float, float, float]:
        k = math.floor((t_s - self.start_s) / self.dt_s)
        if 0 <= k < len(self.unit_shape):
            a = self.energy_l2 * float(self.unit_shape[k])
            ux, uy, _ = self.unit_vector
            return (a * ux, a * uy, 0.0)
        return (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Push:
    """A force profile and its point of application (``link`` None = whole-body CoM)."""

    profile: PushProfile
    link: str | None = None
    label: str = field(default="")


def sample_profile(profile: PushProfile, dt_s: float, n_steps: int) -> np.ndarray:
    """Force applied during each of ``n_steps`` physics steps (midpoint rule, see module
    docstring) -> (n_steps, 3) [N]."""
    out = np.zeros((n_steps, 3))
    k0 = max(0, int(math.floor(profile.start_s / dt_s)) - 1)
    k1 = min(n_steps, int(math.ceil(profile.end_s / dt_s)) + 1)
    for k in range(k0, k1):
        out[k] = profile.force_at((k + 0.5) * dt_s)
    return out


def impulse_ns(samples_n: np.ndarray, dt_s: float) -> np.ndarray:
    """Impulse vector sum_k f[k] T [N s] (3,)."""
    return np.asarray(samples_n, dtype=float).sum(axis=0) * dt_s


def energy_l2(samples_n: np.ndarray) -> float:
    """The paper's push energy ||f||_2 = (sum_k ||f[k]||^2)^(1/2) over 1 ms samples [N]."""
    s = np.asarray(samples_n, dtype=float)
    return float(math.sqrt(float((s * s).sum())))


def lipm_equivalent_scale(point_height_m: float, com_height_m: float) -> float:
    """Factor z_point / z_CoM turning a horizontal force at height z_point into the CoM force
    with the same ankle moment (same ZMP effect in the LIPM (1))."""
    if not (com_height_m > 0):
        raise ParameterError("com_height_m", f"must be > 0, got {com_height_m!r}")
    return float(point_height_m / com_height_m)


def unit_shape_energy(profile_name: str, duration_s: float, dt_s: float = 0.001) -> float:
    """l2 energy of a unit-amplitude ``rectangle`` or ``half_sine`` of ``duration_s``,
    sampled like :func:`sample_profile`; amplitude for energy E is E / this."""
    if profile_name == "rectangle":
        shape = RectangleProfile(0.0, duration_s, (1.0, 0.0, 0.0))
    elif profile_name == "half_sine":
        shape = HalfSineProfile(0.0, duration_s, (1.0, 0.0, 0.0))
    else:
        raise ParameterError("profile", f"must be rectangle or half_sine, got {profile_name!r}")
    n = int(math.ceil(duration_s / dt_s)) + 2
    return energy_l2(sample_profile(shape, dt_s, n))


def direction_gamma(gamma_x: float, gamma_y: float, direction_deg: float) -> float:
    """Certified push energy gamma(theta) [N] for a push along the horizontal direction theta.

    Derivation (paper (10), (13)-(17), for a robot whose x and y LIPMs share A_2d, B_wd and K,
    as Talos' and the paper robot's do: same mass, CoM height and T, and Theorem 1's optimum K
    does not depend on sigma): a push f[i] = w[i] (cos theta, sin theta) with scalar w makes the
    two ZMP errors z_x[k] = cos(theta) zeta[k] and z_y[k] = sin(theta) zeta[k], where
    zeta[k] = K e[k] is the scalar error (13)-(14) of w. The support requirement (10) on both
    axes, |z_x| <= sigma_x and |z_y| <= sigma_y, reads
    rho[k] = |zeta[k]| max(|cos|/sigma_x, |sin|/sigma_y) <= 1. Maximising rho[k] over
    ||w||_2 <= E is maximising |zeta[k]|: by (15)-(16) the maximiser is the axis worst case (16)
    (one shape for both components), and by (17)
    sup rho = E sqrt(K X K^T) max(|cos|/sigma_x, |sin|/sigma_y). Theorem 1 certifies
    gamma_a sqrt(K X K^T) <= sigma_a on each axis a, so every push along theta with
    ||f||_2 <= min(gamma_x / |cos|, gamma_y / |sin|) keeps the ZMP inside (a term with a zero
    component is left out), with equality for the worst case when gamma_a = sigma_a / sqrt(KXK^T).
    At theta = 0 / 90 deg this is gamma_x / gamma_y. (A force whose direction varies in time
    cannot do worse than the axis of the smaller gamma: the two suprema are separate.)
    """
    for name, g in (("gamma_x", gamma_x), ("gamma_y", gamma_y)):
        if isinstance(g, bool) or not isinstance(g, (int, float)) or not math.isfinite(g) or g <= 0:
            raise ParameterError(name, f"must be a finite number > 0, got {g!r}")
    ux, uy, _ = horizontal_unit(direction_deg)
    return float(min(g / abs(u) for g, u in ((gamma_x, ux), (gamma_y, uy)) if u != 0.0))
