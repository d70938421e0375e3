"""MuJoCo's soft-friction creep of a resting body inside the friction cone: a Talos-sized sole as a
free box on the MuJoCo backend's contact settings, pushed horizontally."""

from __future__ import annotations



BOX_XML = """<mujoco><option timestep="0.001" integrator="implicitfast" cone="elliptic" impratio="{impratio}" noslip_iterations="{noslip}"/>
<worldbody><geom name="floor" type="plane" size="0 0 0.05" friction="1 0.005 0.0001"/>
<body pos="0 0 0.05"><freejoint/><geom type="box" size="0.1 0.065 0.01" mass="{mass}" friction="1 0.005 0.0001" condim="3"
 solref="0.005 1" solimp="0.9 0.95 0.001 0.5 2"/></body></worldbody></mujoco>"""
"""A Talos-sized sole (0.2 x 0.13 m) as a free box on MuJoCo's floor with the backend's contact settings."""


def box_creep(ratio: float, noslip: int = 0, impratio: float = 10.0, mass_kg: float = 45.0, hold_s: float = 0.5,
              normal_n: float | None = None) -> float:
    """The free box of :data:`BOX_XML` (``mass_kg``; pressed down by an extra force so that the
    floor carries ``normal_n``, default its weight) settled 0.5 s, then pushed horizontally by
    ``ratio`` times that normal load for ``hold_s``: how far it creeps (m), i.e. MuJoCo's
    soft-friction creep of a resting body inside the cone (a ratio above 1 slides)."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(BOX_XML.format(impratio=impratio, noslip=noslip, mass=mass_kg))
    d = mujoco.MjData(m)
    normal = mass_kg * 9.81 if normal_n is None else float(normal_n)
    down = normal - mass_kg * 9.81
    for _ in range(500):
        d.xfrc_applied[1, :3] = (0.0, 0.0, -down)
        mujoco.mj_step(m, d)
    x0 = float(d.qpos[0])
    for _ in range(int(round(hold_s / m.opt.timestep))):
        d.xfrc_applied[1, :3] = (ratio * normal, 0.0, -down)
        mujoco.mj_step(m, d)
    return float(d.qpos[0]) - x0
