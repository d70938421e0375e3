"""Gains of (6) for a robot's own LIPM, by controller name.

* ``robust``: the Theorem 1 optimum (one SDP, certified) for this robot's sigma_x, sigma_y
  (:func:`wholebody.synthesis.synthesize_robust`);
* ``hinf1``..``hinf4``: the H-infinity designs of the paper's Section IV-B for the regulated
  outputs z_inf,1..4, synthesized for this robot (:func:`wholebody.synthesis.hinf.synthesize_hinf`);
* ``dcm``: the hand-tuned DCM feedback gain (:func:`wholebody.control.dcm.dcm_gain`).

Every gain comes with its certified energy-to-peak bound gamma_certified = sigma / sqrt(K X K^T)
(11)-(12) on each axis, so any design can be compared with the robust one in units of the bound.
Results are cached per (name, robot parameters): the SDPs run once per process.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..exceptions import ParameterError
from ..lipm import discretize
from ..params import RobotParams
from .dcm import dcm_gain
from .tracking import TrackingLaw

GAIN_NAMES = ("robust", "hinf1", "hinf2", "hinf3", "hinf4", "dcm")


@dataclass(frozen=True)
class DesignedGains:
    """A tracking law plus its certificates.

    Attributes:
        law: the controller (6) with K_x, K_y.
        gamma_certified: per axis, sigma / sqrt(K X K^T) (11)-(12) [N, l2 norm of 1 ms samples].
        spectral_radius: per axis, of A_2d = A_d + B_ud K.
    """

    law: TrackingLaw
    gamma_certified: dict
    spectral_radius: dict


def _gain(name: str, params: RobotParams, axis: str) -> np.ndarray:
    if name == "robust":
        from ..synthesis import synthesize_robust

        return np.asarray(synthesize_robust(params, axis).K, dtype=float)
    if name.startswith("hinf") and name[4:] in ("1", "2", "3", "4"):
        from ..synthesis.hinf import synthesize_hinf

        return np.asarray(synthesize_hinf(params, axis, int(name[4:])).K, dtype=float)
    if name == "dcm":
        return dcm_gain(params.omega0)
    raise ParameterError("controller", f"no gain design named {name!r} (allowed: {', '.join(GAIN_NAMES)})")


@lru_cache(maxsize=64)
def _design(name: str, params: RobotParams) -> DesignedGains:
    from ..synthesis import certify

    lipm = discretize(params)
    K = {axis: _gain(name, params, axis) for axis in ("x", "y")}
    gam, rho = {}, {}
    for axis in ("x", "y"):
        cert = certify(K[axis], lipm)
        rho[axis] = float(cert.spectral_radius)
        gam[axis] = float(cert.gamma(params.sigma(axis))) if cert.is_stable else 0.0
    law = TrackingLaw(tuple(K["x"]), tuple(K["y"]), name=name)
    return DesignedGains(law=law, gamma_certified=gam, spectral_radius=rho)


def design_gains(name: str, params: RobotParams) -> DesignedGains:
    """The gains of controller ``name`` for robot ``params`` (cached)."""
    if name not in GAIN_NAMES:
        raise ParameterError("controller", f"no gain design named {name!r} (allowed: {', '.join(GAIN_NAMES)})")
    return _design(name, params)
