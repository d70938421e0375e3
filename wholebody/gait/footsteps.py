"""Footstep plan of a straight walk: footsteps and the support phases between them.

The plan is the input of the ZMP reference (:mod:`.zmp_reference`), the reference ZMP mu of
(5)-(6) that must stay in the support region at every step (Section II-B). Frames: world, x
forward, y left, feet axis-aligned (no turning); positions are sole centres on the ground [m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..exceptions import ParameterError


@dataclass(frozen=True)
class Footstep:
    """One foot placement. side: "left" or "right"; position_m: sole centre (x, y) [m]."""

    index: int
    side: str
    position_m: tuple[float, float]


@dataclass(frozen=True)
class SupportPhase:
    """A time interval with a fixed set of feet on the ground.

    Attributes:
        start_s, end_s: interval [s].
        feet: the feet in contact (1 = single support, 2 = double support).
        zmp_start_m, zmp_end_m: reference ZMP at the start and end (linear in between) [m].
        swing: the foot in the air during a single support (None in double support).
        swing_target: where the swing foot lands at end_s (None in double support).
        zmp_transfer_s: the ZMP moves from ``zmp_start_m`` to ``zmp_end_m`` over the first
            ``zmp_transfer_s`` of the phase and then stays at ``zmp_end_m`` (None: over the whole
            phase).
    """

    start_s: float
    end_s: float
    feet: tuple[Footstep, ...]
    zmp_start_m: tuple[float, float]
    zmp_end_m: tuple[float, float]
    swing: Footstep | None = None
    swing_target: Footstep | None = None
    zmp_transfer_s: float | None = None

    @property
    def is_double_support(self) -> bool:
        return len(self.feet) == 2


@dataclass(frozen=True)
class FootstepPlan:
    """Footsteps in order of landing (the two initial feet first) and the support phases.

    Attributes:
        footsteps: every placement, initial left and right first.
        phases: contiguous support phases covering [0, duration_s].
        foot_length_m, foot_width_m: sole rectangle (x, y sizes) [m].
    """

    footsteps: tuple[Footstep, ...]
    phases: tuple[SupportPhase, ...]
    foot_length_m: float
    foot_width_m: float

    @property
    def duration_s(self) -> float:
        return self.phases[-1].end_s

    def phase_at(self, t_s: float) -> SupportPhase:
        """The phase containing time t_s (the last one for t_s >= duration)."""
        for phase in self.phases:
            if t_s < phase.end_s:
                return phase
        return self.phases[-1]


def _positive(name: str, value: float, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value < 0 or (value == 0 and not allow_zero):
        kind = "non-negative" if allow_zero else "positive"
        raise ParameterError(name, f"must be a finite {kind} number, got {value!r}")
    return float(value)


def _mid(a: Footstep, b: Footstep) -> tuple[float, float]:
    return (0.5 * (a.position_m[0] + b.position_m[0]), 0.5 * (a.position_m[1] + b.position_m[1]))


def plan_footsteps(
    n_steps: int = 6,
    step_length_m: float = 0.2,
    step_width_m: float = 0.18,
    step_duration_s: float = 0.8,
    double_support_s: float = 0.2,
    initial_stand_s: float = 1.0,
    final_stand_s: float = 1.5,
    foot_length_m: float = 0.23,
    foot_width_m: float = 0.14,
    first_swing: str = "left",
    zmp_transfer_s: float | None = None,
) -> FootstepPlan:
    """A straight walk of ``n_steps`` steps starting and ending feet side by side.

    Each step is a double support of ``double_support_s`` (ZMP moves linearly to the next stance
    foot centre) followed by a single support of ``step_duration_s - double_support_s`` (ZMP at the
    stance foot centre). Steps advance by ``step_length_m`` except the last, which closes the feet
    side by side. Initial and final stands keep the ZMP midway between the feet.

    Args:
        step_width_m: lateral distance between the foot centres [m].
        zmp_transfer_s: None (the ZMP moves over the whole double support), or the time over
            which it moves to the next stance foot at the start of each step's double support;
            it then stays there until the lift-off (issue 10: the unloading foot is lifted with
            ~120 N when the ZMP reference reaches the stance foot only at the lift-off).
    """
    if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
        raise ParameterError("n_steps", f"must be an integer >= 1, got {n_steps!r}")
    if first_swing not in ("left", "right"):
        raise ParameterError("first_swing", f"must be 'left' or 'right', got {first_swing!r}")
    step_length_m = _positive("step_length_m", step_length_m, allow_zero=True)
    step_width_m = _positive("step_width_m", step_width_m)
    step_duration_s = _positive("step_duration_s", step_duration_s)
    double_support_s = _positive("double_support_s", double_support_s)
    initial_stand_s = _positive("initial_stand_s", initial_stand_s, allow_zero=True)
    final_stand_s = _positive("final_stand_s", final_stand_s, allow_zero=True)
    foot_length_m = _positive("foot_length_m", foot_length_m)
    foot_width_m = _positive("foot_width_m", foot_width_m)
    if double_support_s >= step_duration_s:
        raise ParameterError("double_support_s", f"must be shorter than step_duration_s={step_duration_s}, "
                                                 f"got {double_support_s}")
    if zmp_transfer_s is not None:
        zmp_transfer_s = _positive("zmp_transfer_s", zmp_transfer_s)
        if zmp_transfer_s > double_support_s:
            raise ParameterError("zmp_transfer_s", f"must be at most double_support_s={double_support_s}, "
                                                   f"got {zmp_transfer_s}")
    if foot_width_m >= step_width_m:
        raise ParameterError("step_width_m", f"must exceed foot_width_m={foot_width_m} (feet would overlap), "
                                             f"got {step_width_m}")

    half = 0.5 * step_width_m
    feet = {"left": Footstep(0, "left", (0.0, half)), "right": Footstep(1, "right", (0.0, -half))}
    footsteps = [feet["left"], feet["right"]]
    phases: list[SupportPhase] = []
    t = 0.0
    zmp = _mid(feet["left"], feet["right"])
    if initial_stand_s > 0:
        phases.append(SupportPhase(t, t + initial_stand_s, (feet["left"], feet["right"]), zmp, zmp))
        t += initial_stand_s
    swing_side = first_swing
    for i in range(n_steps):
        stance_side = "right" if swing_side == "left" else "left"
        stance, swing = feet[stance_side], feet[swing_side]
        target_x = stance.position_m[0] if i == n_steps - 1 else stance.position_m[0] + step_length_m
        target = Footstep(len(footsteps), swing_side, (target_x, swing.position_m[1]))
        stance_zmp = stance.position_m
        phases.append(SupportPhase(t, t + double_support_s, (feet["left"], feet["right"]), zmp, stance_zmp,
                                   zmp_transfer_s=zmp_transfer_s))
        t += double_support_s
        ss = step_duration_s - double_support_s
        phases.append(SupportPhase(t, t + ss, (stance,), stance_zmp, stance_zmp, swing=swing, swing_target=target))
        t += ss
        feet[swing_side] = target
        footsteps.append(target)
        zmp = stance_zmp
        swing_side = stance_side
    centre = _mid(feet["left"], feet["right"])
    phases.append(SupportPhase(t, t + double_support_s, (feet["left"], feet["right"]), zmp, centre))
    t += double_support_s
    if final_stand_s > 0:
        phases.append(SupportPhase(t, t + final_stand_s, (feet["left"], feet["right"]), centre, centre))
    return FootstepPlan(tuple(footsteps), tuple(phases), foot_length_m, foot_width_m)
