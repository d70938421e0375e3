"""Balance controllers: the runner/controller interface, the rigid baseline, the registry
and (closed-loop stage) the LIPM tracking law (6), inner ZMP loop, DCM and H-infinity."""

from .interface import BalanceController, BodyTargets, ControllerContext, MeasuredState
from .registry import available_controllers, make_controller, register_controller

__all__ = [
    "BalanceController", "BodyTargets", "ControllerContext", "MeasuredState",
    "available_controllers", "make_controller", "register_controller",
]
