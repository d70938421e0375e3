"""Controller synthesis: Theorem 1 (energy-to-peak, LMIs (19)-(21)), certificate (11)-(12),
H-infinity baselines (Section IV-B) and the worst-case disturbance (16)."""

from .certificate import Certificate, certify, energy_to_peak_gain, gamma_certified
from .energy_to_peak import bisect_max_gamma, feasible_gain, max_gamma, synthesize_robust
from .hinf import HinfResult, hinf_norm, synthesize_hinf
from .result import FeasibilityResult, RobustResult
from .worst_case import impulse_response, worst_case_disturbance, worst_case_peak

__all__ = [
    "Certificate", "certify", "energy_to_peak_gain", "gamma_certified",
    "bisect_max_gamma", "feasible_gain", "max_gamma", "synthesize_robust",
    "FeasibilityResult", "RobustResult", "HinfResult", "hinf_norm", "synthesize_hinf",
    "impulse_response", "worst_case_disturbance", "worst_case_peak",
]
