"""Gait references: footstep plan -> reference ZMP mu in the support region -> reference CoM phi (5)."""

from .com_reference import com_reference, reference_residual
from .footsteps import Footstep, FootstepPlan, SupportPhase, plan_footsteps
from .zmp_reference import ZmpReference, zmp_reference

__all__ = [
    "com_reference", "reference_residual", "Footstep", "FootstepPlan", "SupportPhase",
    "plan_footsteps", "ZmpReference", "zmp_reference",
]
