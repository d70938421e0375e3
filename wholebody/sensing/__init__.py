"""Sensing stage (issue 12): what a real robot's controller would receive instead of the
simulator's exact state.

simulated state (q, v, foot wrenches) -> :mod:`.sensors` (IMU, joint encoders, ankle F/T with
noise and bias, all draws from the scenario seed) -> :mod:`.estimator` (stance-foot kinematics
fused with the IMU, CoM by pinocchio, ZMP from the F/T) -> :mod:`.belief` (the controller's
model error) -> :mod:`.delay` (``delay_ms`` samples) -> the controller's
:class:`~wholebody.control.interface.MeasuredState`. Engine-neutral: nothing here calls a
physics engine; it reads q, v and the per-foot floor wrenches the runner already measures.
"""

from .belief import believed_context, believed_params, biased_state, true_com_target
from .delay import DelayLine
from .estimator import StateEstimator, EstimatorGains
from .pipeline import SensingPipeline
from .sensors import NOMINAL_NOISE, NoiseFigures, SensorReadings, SensorSuite, noise_figures

__all__ = ["DelayLine", "EstimatorGains", "NOMINAL_NOISE", "NoiseFigures", "SensingPipeline", "SensorReadings",
           "SensorSuite", "StateEstimator", "believed_context", "believed_params", "biased_state", "noise_figures",
           "true_com_target"]
