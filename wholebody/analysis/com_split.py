"""The CoM's displacement between two configurations split into the feet's motion on the floor and
the joints' (the body moving in the feet's frames)."""

from __future__ import annotations

import numpy as np


def com_split(model, q_m: np.ndarray, k_ref: int, k: int) -> dict:
    """The CoM's displacement between samples ``k_ref`` and ``k`` of the configurations ``q_m``
    split per foot into what the foot's own motion on the floor carries (the body frozen in the
    foot's frame: T_f(k) c_f(k_ref) - c(k_ref), the contact's share) and the rest (the CoM moving
    in the foot's frame: c(k) - T_f(k) c_f(k_ref), the joints' share), averaged over both feet (m, (3,) each)."""
    c0, c1 = model.com(q_m[k_ref]), model.com(q_m[k])
    contact, joints = np.zeros(3), np.zeros(3)
    for side in ("left", "right"):
        t0, t1 = model.sole_pose(q_m[k_ref], side), model.sole_pose(q_m[k], side)
        c_in_foot = t0[:3, :3].T @ (c0 - t0[:3, 3])
        carried = t1[:3, :3] @ c_in_foot + t1[:3, 3]
        contact += 0.5 * (carried - c0)
        joints += 0.5 * (c1 - carried)
    return {"total": c1 - c0, "contact": contact, "joints": joints}
