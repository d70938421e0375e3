"""The physics engines a run can use, behind one backend interface.

``engine: pybullet`` (:class:`~wholebody.sim.backend.PyBulletBackend`, LCP contacts,
velocity-level joint servos) or ``engine: mujoco``
(:class:`~wholebody.sim.mujoco_backend.MuJoCoBackend`, soft convex contacts, position servos);
both serve ``read``, ``set_joint_targets``, ``apply_force``, ``step``, ``foot_contacts``, ``foot_contact_wrenches``,
``ankle_floor_wrench``, ``other_contacts``, ``link_pose``, ``link_com_in_world_m``, ``close``,
``settings``, ``link_index``, ``time_s`` and ``step_count``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

    from ..body.model import RobotModel

ENGINES = ("pybullet", "mujoco")
"""Accepted values of the scenario key ``engine`` (the first is the default)."""

DEFAULT_ENGINE = ENGINES[0]


def default_settings(engine: str, dt_s: float) -> Any:
    """The default physics settings of ``engine`` at time step ``dt_s``."""
    if engine == "pybullet":
        from .backend import SimSettings

        return SimSettings(dt_s=dt_s)
    if engine == "mujoco":
        from .mujoco_model import MuJoCoSettings

        return MuJoCoSettings(dt_s=dt_s)
    raise ValueError(f"unknown engine {engine!r}; expected one of {', '.join(ENGINES)}")


def make_backend(engine: str, model: "RobotModel", q_init: "np.ndarray", settings: Any = None) -> Any:
    """A backend of ``engine`` holding ``model`` at ``q_init``."""
    if engine == "pybullet":
        from .backend import PyBulletBackend

        return PyBulletBackend(model, q_init, settings)
    if engine == "mujoco":
        from .mujoco_backend import MuJoCoBackend

        return MuJoCoBackend(model, q_init, settings)
    raise ValueError(f"unknown engine {engine!r}; expected one of {', '.join(ENGINES)}")
