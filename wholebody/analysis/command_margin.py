"""The commanded ZMP's signed margin in the support polygon a run recorded at the same sample (what
the inner loop's clamp sees: the commanded ZMP u of (6) against the measured support)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from wholebody.gait.support_region import signed_margin


def command_margin_m(ts: Mapping[str, np.ndarray], k: int) -> float:
    """Signed distance [m] (> 0 inside) of the commanded ZMP ``zmp_cmd_m[k]`` to the recorded
    ``support_polygon_m[k]`` (its NaN padding rows dropped); NaN where either is missing."""
    poly = ts["support_polygon_m"][k]
    poly = poly[np.isfinite(poly[:, 0])]
    u = ts["zmp_cmd_m"][k]
    return float(signed_margin((float(u[0]), float(u[1])), poly))
