"""Project exceptions: one base class, subclasses that carry their data."""

from __future__ import annotations

from typing import Any


class WholebodyError(Exception):
    """Base class of every error raised on purpose by wholebody."""


class ParameterError(WholebodyError, ValueError):
    """An input value is invalid.

    Attributes:
        field: dotted name of the offending field (``"mass_kg"``, ``"pushes.0.start_s"``).
        message: what is wrong and what is allowed.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


class ScenarioError(ParameterError):
    """A scenario or campaign file is invalid (bad YAML, unknown key, wrong type...)."""


class SynthesisError(WholebodyError):
    """An LMI synthesis did not produce a usable controller."""


class InfeasibleError(SynthesisError):
    """The LMIs are infeasible for the requested performance level.

    Attributes:
        gamma: the requested energy bound.
        gamma_max: the largest feasible bound (from the one-SDP optimum).
    """

    def __init__(self, gamma: float, gamma_max: float, axis: str = "") -> None:
        self.gamma = gamma
        self.gamma_max = gamma_max
        self.axis = axis
        where = f" on axis {axis}" if axis else ""
        super().__init__(
            f"LMIs (19)-(20) infeasible for gamma={gamma:.6g}{where}: "
            f"the largest feasible gamma is {gamma_max:.6g}"
        )


class CertificateError(SynthesisError):
    """A gain failed its solver-independent certificate (not Schur stable, or LMI and
    Lyapunov values disagree).

    Attributes:
        K: the offending gain.
        reason: what failed.
        result: the raw solver result or status, when there is one.
    """

    def __init__(self, K: Any, reason: str, result: Any = None) -> None:
        self.K = K
        self.reason = reason
        self.result = result
        super().__init__(f"certificate failed for K={K}: {reason}")


class SolverError(SynthesisError):
    """The SDP solver failed (status not optimal); wraps cvxpy's own exceptions.

    Attributes:
        problem: a short name of the problem.
        status: the solver status string.
    """

    def __init__(self, problem: str, status: str) -> None:
        self.problem = problem
        self.status = status
        super().__init__(f"{problem}: solver returned status {status!r}")


class DependencyError(WholebodyError, ImportError):
    """An optional heavy dependency is missing; the message says what to install."""


class RobotModelError(WholebodyError):
    """The robot description (URDF, frames, joints) is not what wholebody expects."""
