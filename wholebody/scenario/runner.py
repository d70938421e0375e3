"""Run one scenario headless: ``run_scenario(scenario) -> RunResult``.

Talos (``robot: talos``): the robot description (:mod:`wholebody.body.model`) is loaded
once per process, the half-sitting posture is placed on the floor, PyBullet steps at 1 kHz
(:mod:`wholebody.sim.backend`), and every step:

1. the pushes of the scenario are applied (world frame, at the whole-body CoM measured at
   the previous step, on the base link; or at a named link's centre of mass);
2. physics steps; the sensors are read (:mod:`wholebody.sim.measure`): state, CoM, ZMP from
   contact points and from the ankle F/T sensors, support polygon and margin;
3. the fall detector is updated (a fall is a result: the run continues
   ``stop_after_fall_s`` then stops and the time series are truncated there);
4. the controller maps a :class:`~wholebody.control.interface.MeasuredState` to
   :class:`~wholebody.control.interface.BodyTargets`; joint targets come from the targets
   directly (rigid) or from the PlaCo IK (CoM, soles, trunk), and go to position control.

``robot: paper`` is the LIPM-only run of the paper's robot: branch point
:func:`run_paper_scenario` (filled by the closed-loop stage).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..control.interface import BodyTargets, ControllerContext, MeasuredState
from ..control.registry import make_controller
from ..disturbances import (DirectionalWorstCaseProfile, HalfSineProfile, Push, RectangleProfile, SampledProfile,
                            direction_gamma, horizontal_unit, lipm_equivalent_scale, sample_profile,
                            unit_shape_energy)
from ..exceptions import ScenarioError
from ..sensing.belief import true_com_target
from ..params import RobotParams
from ..sim.support import MAX_VERTICES, padded
from .schema import PushSpec, Scenario, scenario_to_dict
from .summary import build_summary

SETTLE_S = 0.6
"""Physics time simulated before t = 0 (not recorded), joints held at the initial posture, so
that t = 0 is a rest state of the simulator: with 0.05 s the contacts were still settling
(a 12.8 mm ZMP jump at 0.033 s); with the compliant contact settings (global CFM) the body
rings for ~0.3 s (0.23 mm peak ZMP error after a 0.3 s settle, 0.005 mm after 0.6 s,
rigid posture; docs/contact.md)."""

STOP_AFTER_FALL_S = 0.5
"""Seconds simulated after a detected fall before the run stops."""

AXIS_INDEX = {"x": 0, "y": 1}

PAYLOAD_LINK = "torso_2_link"
"""Where the scenario's ``payload`` is fixed (its ``offset_m`` is in this link's frame)."""


@dataclass(frozen=True)
class RunResult:
    """Outcome of one run.

    Attributes:
        summary: the ``wholebody run --json`` object (plain JSON types).
        timeseries: channels of N samples at dt = 1 ms (names in docs/INTERFACES / below).
        metadata: joint names (pinocchio order), URDF path, dt_s, foot sizes, robot params...
        fell: whether a fall was detected.
    """

    summary: dict
    timeseries: dict
    metadata: dict
    fell: bool


@dataclass(frozen=True)
class ResolvedPush:
    """A scenario push turned into a force profile, its 1 ms samples and its description."""

    index: int
    spec: PushSpec
    push: Push
    samples_n: np.ndarray        # (N, 3) force applied during each step
    energy_target_l2: float | None  # for energy pushes: E * gamma_certified (LIPM-equivalent)
    gamma_certified: float | None


def run_scenario(scenario: Scenario, *, progress: bool = False, **options: Any) -> RunResult:
    """Run ``scenario`` headless and measure it (see module docstring)."""
    if scenario.robot == "paper":
        return run_paper_scenario(scenario, progress=progress, **options)
    if scenario.robot == "talos":
        return run_talos_scenario(scenario, progress=progress, **options)
    raise ScenarioError("robot", f"unknown robot {scenario.robot!r}")  # pragma: no cover (schema)


def run_paper_scenario(scenario: Scenario, *, progress: bool = False, **options: Any) -> RunResult:
    """LIPM-only run of the paper's robot (:mod:`wholebody.scenario.lipm_runner`)."""
    from .lipm_runner import run_paper_scenario as _run_lipm

    result = _run_lipm(scenario, progress=progress, **options)
    result.summary.setdefault("controller_options", {})  # the schema allows none for robot paper
    return result


# ---------------------------------------------------------------------- pushes
def _robust_gain(params: RobotParams, axis: str, cache: dict) -> Any:
    if axis not in cache:
        from ..synthesis import synthesize_robust

        cache[axis] = synthesize_robust(params, axis)
    return cache[axis]


def _same_gain_on_both_axes(params: RobotParams, cache: dict, field: str) -> Any:
    """The robust synthesis of x (checked equal to y's K): a push along a direction uses one
    worst-case shape for both axes (:func:`wholebody.disturbances.direction_gamma`)."""
    rx, ry = _robust_gain(params, "x", cache), _robust_gain(params, "y", cache)
    kx, ky = np.asarray(rx.K, dtype=float).reshape(-1), np.asarray(ry.K, dtype=float).reshape(-1)
    if not np.allclose(kx, ky, rtol=1e-9, atol=0.0):
        raise ScenarioError(field, f"needs the same robust K on x and y (got {kx.tolist()} and {ky.tolist()}); "
                                   "use axis: x or y")
    return rx


def resolve_pushes(scenario: Scenario, params: RobotParams, n_steps: int, dt_s: float,
                   point_height_m: dict[str | None, float]) -> list[ResolvedPush]:
    """Turn the scenario's push entries into sampled profiles.

    ``energy_gamma`` pushes: the l2 energy E x gamma_certified of the robot's robust
    controller (Theorem 1 optimum) on ``axis``; for a push at a link the energy refers to
    the LIPM-equivalent force (the physical force is divided by z_point / z_CoM). With
    ``direction_deg`` instead of ``axis`` the unit is the direction's gamma(theta)
    (:func:`wholebody.disturbances.direction_gamma`) and a worst case is
    :class:`~wholebody.disturbances.DirectionalWorstCaseProfile`.
    """
    synth: dict = {}
    out = []
    for i, spec in enumerate(scenario.pushes):
        field = f"pushes.{i}"
        gamma = None
        target = None
        if spec.force_n is not None:
            if spec.profile == "rectangle":
                profile = RectangleProfile(spec.start_s, spec.duration_s, spec.force_n)
            else:
                profile = HalfSineProfile(spec.start_s, spec.duration_s, spec.force_n)
        elif spec.direction_deg is not None:
            result = _same_gain_on_both_axes(params, synth, f"{field}.direction_deg")
            gamma = direction_gamma(float(synth["x"].gamma_certified), float(synth["y"].gamma_certified),
                                    spec.direction_deg)
            target = spec.energy_gamma * gamma
            scale = lipm_equivalent_scale(point_height_m[spec.link], params.com_height_m)
            physical = target / scale
            if spec.profile == "worst_case":
                from ..lipm import discretize
                from ..synthesis import worst_case_disturbance

                shape = worst_case_disturbance(result.K, discretize(params), 1.0)
                profile = DirectionalWorstCaseProfile(spec.start_s, shape, physical, spec.direction_deg, dt_s)
            else:
                amplitude = physical / unit_shape_energy(spec.profile, spec.duration_s, dt_s)
                cls = RectangleProfile if spec.profile == "rectangle" else HalfSineProfile
                profile = cls(spec.start_s, spec.duration_s,
                              tuple(amplitude * np.asarray(horizontal_unit(spec.direction_deg))))
        else:
            result = _robust_gain(params, spec.axis, synth)
            gamma = float(result.gamma_certified)
            target = spec.energy_gamma * gamma
            scale = lipm_equivalent_scale(point_height_m[spec.link], params.com_height_m)
            physical = target / scale
            direction = np.zeros(3)
            direction[AXIS_INDEX[spec.axis]] = 1.0
            if spec.profile == "worst_case":
                try:
                    from ..lipm import discretize
                    from ..synthesis import worst_case_disturbance
                except ImportError:
                    raise ScenarioError(f"{field}.profile", "worst_case needs "
                                        "wholebody.synthesis.worst_case_disturbance (not available)") from None
                w = np.asarray(worst_case_disturbance(result.K, discretize(params), physical), dtype=float)
                profile = SampledProfile(spec.start_s, np.outer(w, direction), dt_s)
            else:
                amplitude = physical / unit_shape_energy(spec.profile, spec.duration_s, dt_s)
                cls = RectangleProfile if spec.profile == "rectangle" else HalfSineProfile
                profile = cls(spec.start_s, spec.duration_s, tuple(amplitude * direction))
        samples = sample_profile(profile, dt_s, n_steps)
        out.append(ResolvedPush(i, spec, Push(profile, spec.link, field), samples, target, gamma))
    return out


# ---------------------------------------------------------------------- talos
PACKED_CHANNELS = (
    ("time_s", 0), ("q_pin", -1), ("com_ref_m", 2), ("com_cmd_m", 3), ("com_meas_m", 3), ("com_vel_meas_mps", 3),
    ("zmp_ref_m", 2), ("zmp_cmd_m", 2), ("zmp_contacts_m", 2), ("zmp_ft_m", 2), ("force_left_n", 3),
    ("force_right_n", 3), ("sole_left_m", 3), ("sole_right_m", 3), ("cop_left_m", 2), ("cop_right_m", 2),
    ("support_margin_m", 0), ("foot_tilt_left_rad", 0), ("foot_tilt_right_rad", 0), ("foot_lift_left_m", 0),
    ("foot_lift_right_m", 0), ("trunk_tilt_rad", 0),
)
"""The float channels written every step, in the order of one row of the packed recording
(width 0: one value per sample; -1: the configuration, nq values). :meth:`TalosRun._record`
writes them as one row (one numpy call instead of 22); the channels are views of it."""


def _channels(n: int, nq: int) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The recorded channels (N samples each) and the packed float matrix the per-step float
    channels are column views of (:data:`PACKED_CHANNELS`)."""
    nan = np.nan
    width = sum(nq if w < 0 else max(w, 1) for _, w in PACKED_CHANNELS)
    packed = np.zeros((n, width))
    channels: dict[str, np.ndarray] = {}
    col = 0
    for name, w in PACKED_CHANNELS:
        size = nq if w < 0 else max(w, 1)
        channels[name] = packed[:, col] if w == 0 else packed[:, col:col + size]
        col += size
    for name in ("com_ref_m", "com_cmd_m", "zmp_ref_m", "zmp_cmd_m"):  # NaN until written
        channels[name][:] = nan
    channels.update({
        "contact_left": np.zeros(n, dtype=bool),
        "contact_right": np.zeros(n, dtype=bool),
        "push_force_n": np.zeros((n, 3)),
        "push_point_m": np.full((n, 3), nan),
        "support_polygon_m": np.full((n, MAX_VERTICES, 2), nan),
    })
    return channels, packed


def _measured_state(m: Any) -> MeasuredState:
    return MeasuredState(
        time_s=m.time_s, q_pin=m.q_pin, v_pin=m.v_pin, com_in_world_m=m.com_in_world_m,
        com_vel_in_world_mps=m.com_vel_in_world_mps, zmp_in_world_m=np.array(m.zmp_contacts_in_world_m),
        zmp_ft_in_world_m=np.array(m.zmp_ft_in_world_m), contact_left=m.contact["left"],
        contact_right=m.contact["right"], force_left_n=np.array(m.force_in_world_n["left"]),
        force_right_n=np.array(m.force_in_world_n["right"]), left_sole_in_world=m.sole_in_world["left"],
        right_sole_in_world=m.sole_in_world["right"], support_polygon_in_world_m=m.support_polygon_m,
        support_margin_m=m.support_margin_m,
        cop_left_in_world_m=m.cop_in_world_m["left"], cop_right_in_world_m=m.cop_in_world_m["right"],
    )


def run_talos_scenario(scenario: Scenario, *, progress: bool = False, sim_settings: Any = None,
                       stop_after_fall_s: float = STOP_AFTER_FALL_S, controller_options: dict | None = None,
                       ) -> RunResult:
    """Full-body run of Talos in PyBullet (see module docstring).

    The controller gets the scenario's ``controller_options`` merged with the keyword
    ``controller_options`` (the keyword wins per key); the merged options are validated like the
    scenario's and reported in the summary's ``controller_options``."""
    run = TalosRun(scenario, sim_settings=sim_settings, stop_after_fall_s=stop_after_fall_s,
                   controller_options=controller_options)
    return run.run_to_end(progress=progress)


class TalosRun:
    """One Talos run, stepped from outside (:meth:`step`), so that benchmarks can time the
    loop exactly as :func:`run_talos_scenario` runs it."""

    def __init__(self, scenario: Scenario, *, sim_settings: Any = None,
                 stop_after_fall_s: float = STOP_AFTER_FALL_S, controller_options: dict | None = None,
                 controller: Any = None) -> None:
        from ..body.model import load_robot_model
        from ..sim.engines import default_settings, make_backend
        from ..sim.fall import FallDetector
        from ..sim.measure import Sensors

        self.scenario = scenario
        self.model = model = load_robot_model("talos")
        self.params = params = model.robot_params()
        self.engine = scenario.engine
        # the scenario's ground.friction is the floor's friction, also with explicit settings
        settings = replace(sim_settings or default_settings(scenario.engine, params.dt_s),
                           lateral_friction=scenario.ground.friction)
        # the scenario's sim keys (PyBullet only, the schema checks) override the settings where set
        if scenario.engine == "pybullet" and scenario.sim.friction_anchor is not None:
            settings = replace(settings, friction_anchor=scenario.sim.friction_anchor)
        if scenario.sim.friction_erp is not None:
            settings = replace(settings, friction_erp=scenario.sim.friction_erp)
        self.settings = settings
        self.dt = dt = settings.dt_s
        self.n_steps = n_steps = int(round(scenario.duration_s / dt))
        self.q0 = q0 = model.half_sitting
        self.stop_after_fall_s = stop_after_fall_s
        self.backend = backend = make_backend(scenario.engine, model, q0, settings)
        if scenario.payload.mass_kg > 0.0:
            backend.add_payload(PAYLOAD_LINK, scenario.payload.mass_kg, scenario.payload.offset_m)
        self.sensors = Sensors(model, backend)
        for _ in range(int(round(SETTLE_S / dt))):
            backend.step()
        backend.step_count = 0
        backend.time_s = 0.0
        m0 = self.sensors.read()
        # The motors hold the joints a little off their targets under load (static deflection,
        # ~1e-4 rad with CFM): the controller plans the measured body, and the joint targets it
        # sends are the IK's joints plus this deflection, so the first command is the one the
        # settle held (no release, no start-up spike).
        self.joint_deflection_rad = q0[7:] - m0.q_pin[7:]
        self.q_settled = m0.q_pin.copy()
        heights: dict[str | None, float] = {None: float(m0.com_in_world_m[2])}
        for i, spec in enumerate(scenario.pushes):
            if spec.link is not None and spec.link not in heights:
                if spec.link not in backend.link_index:
                    raise ScenarioError(f"pushes.{i}.link", f"robot talos has no link {spec.link!r}")
                heights[spec.link] = float(backend.link_com_in_world_m(spec.link)[2])
        self.pushes = resolve_pushes(scenario, params, n_steps, dt, heights)
        self.context = ControllerContext(
            params=params, dt_s=dt, duration_s=scenario.duration_s, joint_names=model.joint_names,
            q_init=q0.copy(), com_init_in_world_m=m0.com_in_world_m.copy(),
            left_sole_init_in_world=m0.sole_in_world["left"].copy(),
            right_sole_init_in_world=m0.sole_in_world["right"].copy(),
            trunk_rotation_init_in_world=model.frame_pose(m0.q_pin, model.trunk_frame)[:3, :3],
            foot_corners_in_sole_m={s: f.corners_in_sole_m.copy() for s, f in model.feet.items()},
            gait=scenario.gait.model_dump(exclude_none=True), seed=scenario.seed,
            actuator_lag_s=backend.actuator_lag_s, standing_push_settings=backend.standing_push_settings,
        )
        self.controller_options = {**(scenario.controller_options or {}), **(controller_options or {})}
        from ..sensing import SensingPipeline, believed_context

        # issue 12: what the controller measures (sensing) and believes (model_error)
        self.sensing = SensingPipeline(scenario.sensing, scenario.model_error, model, dt, scenario.seed)
        self.controller_context = believed_context(self.context, scenario.model_error,
                                                   self.sensing.delay_samples * dt)
        self.controller = controller or make_controller(scenario.controller, self.controller_context,
                                                        **self.controller_options)
        self.targets = self.controller.reset(self.controller_context, self.sensing.reset(m0, _measured_state))
        self.ts, self._packed = _channels(n_steps, model.nq)
        self.fall = FallDetector(float(q0[2]))
        self.ik = None
        self._sent_joints = None
        self.push_total = np.zeros((n_steps, 3))
        for rp in self.pushes:
            self.push_total += rp.samples_n
        self._active = np.any(self.push_total != 0.0, axis=1)
        # per step as Python lists (a list index is ~4x cheaper than a numpy one): the steps with
        # a push, and per push the steps where its force is not (0, 0, 0)
        self._active_list = self._active.tolist()
        self._push_nonzero = [(rp, np.any(rp.samples_n != 0.0, axis=1).tolist()) for rp in self.pushes]
        # the rows the loop wrote at each step with a push (zeros elsewhere, as push_total there)
        self.ts["push_force_n"][:] = self.push_total
        self.onset_points: dict[int, np.ndarray] = {}
        self._com_prev = m0.com_in_world_m
        self.k_end = n_steps
        self._stop_at: float | None = None
        self._last_polygon = None
        self._last_padded = None
        self._com_offset_m = scenario.model_error.com_offset_m

    def step(self, k: int) -> bool:
        """Run loop iteration ``k``; False when the run should stop (after a fall)."""
        backend, ts, targets = self.backend, self.ts, self.targets
        # 1. pushes for this step
        # (push_force_n holds push_total from the start: the per-step write stored the same rows)
        if self._active_list[k]:
            for rp, nonzero in self._push_nonzero:
                if not nonzero[k]:  # f[0] == f[1] == f[2] == 0.0
                    continue
                point = self._com_prev if rp.push.link is None else backend.link_com_in_world_m(rp.push.link)
                backend.apply_force(rp.samples_n[k], point, rp.push.link)
                ts["push_point_m"][k] = point
                if rp.index not in self.onset_points:
                    self.onset_points[rp.index] = np.array(point)
        # 2. joint targets
        joints = targets.joint_positions
        if joints is None:
            if self.ik is None:
                from ..body.ik import WholeBodyIK

                self.ik = WholeBodyIK(self.model, self.q_settled)
            self.ik.set_targets(com_in_world_m=true_com_target(targets.com_in_world_m, self._com_offset_m),
                                left_sole_in_world=targets.left_sole_in_world,
                                right_sole_in_world=targets.right_sole_in_world,
                                trunk_rotation_in_world=targets.trunk_rotation_in_world)
            joints = self.ik.solve(1)[7:] + self.joint_deflection_rad
        if joints is not self._sent_joints:
            backend.set_joint_targets(joints)
            self._sent_joints = joints
        # 3. physics + sensors
        backend.step()
        m = self.sensors.read()
        self._com_prev = m.com_in_world_m
        self._record(k, m, targets)
        if self.fall.update(m.time_s, m.base_height_m, m.trunk_tilt_rad) and self._stop_at is None:
            self._stop_at = self.fall.time_s + self.stop_after_fall_s
        if self._stop_at is not None and m.time_s >= self._stop_at - 1e-12:
            self.k_end = k + 1
            return False
        # 4. controller
        self.targets = self.controller.step(self.sensing.step(m, _measured_state))
        return True

    def run_to_end(self, *, progress: bool = False) -> RunResult:
        """Step from sample 0 until the run ends (the duration, or a fall and its
        ``stop_after_fall_s``), close the simulator and return the result with the loop's wall
        time: :func:`run_talos_scenario`'s loop, for callers that change the run before it starts
        (a recording or dithered law, a push hook on the backend)."""
        try:
            bar = _progress_bar(progress and self.scenario.duration_s > 2.0, self.n_steps)
            t_wall = time.perf_counter()
            for k in range(self.n_steps):
                if not self.step(k):
                    break
                if bar is not None and k % 100 == 99:
                    bar.update(100)
            wall_s = time.perf_counter() - t_wall
            if bar is not None:
                bar.close()
            return self.result(wall_s)
        finally:
            self.close()

    def result(self, wall_s: float) -> RunResult:
        # the packed channels are strided views: the result holds contiguous copies (same values)
        ts = {name: np.ascontiguousarray(arr[:self.k_end]) for name, arr in self.ts.items()}
        metadata = _metadata(self.model, self.params, self.settings, self.scenario, self.q0)
        summary = build_summary(
            scenario=self.scenario, params=self.params, timeseries=ts, pushes=self.pushes,
            fall=self.fall.outcome(), wall_s=wall_s, dt_s=self.dt, onset_points=self.onset_points,
            com_height_m=self.params.com_height_m,
            controller_has_zmp_cmd=bool(np.any(np.isfinite(ts["zmp_cmd_m"][:, 0]))),
        )
        _closed_loop_fields(summary, ts, self)
        summary["contact"] = _contact_fields(ts, self, summary)
        summary["sim"] = _sim_fields(self.settings)
        summary["controller_options"] = dict(self.controller_options)
        summary["estimation"] = self.sensing.summary()
        return RunResult(summary=summary, timeseries=ts, metadata=metadata, fell=bool(summary["fell"]))

    def close(self) -> None:
        self.backend.close()

    def _record(self, k: int, m: Any, targets: BodyTargets) -> None:
        ts = self.ts
        zmp_cmd = targets.zmp_cmd_in_world_m
        sl, sr = m.sole_in_world["left"], m.sole_in_world["right"]
        tilt, lift = m.foot_tilt_rad, m.foot_lift_m
        # one row in the order of PACKED_CHANNELS (the values the per-channel writes stored): the
        # time, the configuration (a numpy copy), then the rest as one list
        packed, q_end = self._packed, 1 + len(m.q_pin)
        packed[k, 0] = m.time_s
        packed[k, 1:q_end] = m.q_pin
        row = [*np.asarray(targets.com_ref_in_world_m)[:2].tolist(),
               *np.asarray(targets.com_in_world_m).tolist(), *m.com_in_world_m.tolist(),
               *m.com_vel_in_world_mps.tolist(), *np.asarray(targets.zmp_ref_in_world_m).tolist(),
               *((math.nan, math.nan) if zmp_cmd is None else np.asarray(zmp_cmd).tolist()),
               *m.zmp_contacts_in_world_m, *m.zmp_ft_in_world_m, *m.force_in_world_n["left"],
               *m.force_in_world_n["right"], sl[0, 3], sl[1, 3], sl[2, 3], sr[0, 3], sr[1, 3], sr[2, 3],
               *m.cop_in_world_m["left"], *m.cop_in_world_m["right"], m.support_margin_m,
               tilt["left"], tilt["right"], lift["left"], lift["right"], m.trunk_tilt_rad]
        packed[k, q_end:] = row
        ts["contact_left"][k] = m.contact["left"]
        ts["contact_right"][k] = m.contact["right"]
        poly = m.support_polygon_m
        if poly is not self._last_polygon:
            self._last_padded = padded(poly)
            self._last_polygon = poly
        ts["support_polygon_m"][k] = self._last_padded


def _closed_loop_fields(summary: dict, ts: dict, run: "TalosRun") -> None:
    """Issue-4 summary fields (closed-loop stage), per axis in ``zmp``:
    ``lipm_peak_error_m``: peak |z| of the same controller on the LIPM (7) under the same push
    (LIPM-equivalent force: physical force x z_point / z_CoM at onset), None without a gain K;
    ``commanded_vs_measured_rms_pushes_m``: RMS of measured minus commanded ZMP while a push
    acts (None without pushes or without a ZMP command); top level ``capture_steps``: the
    capture steps the controller took (swing side, lift-off and touch-down times [s], landing
    position of the sole origin [m]), an empty list for controllers that do not step."""
    from ..control.lipm_prediction import lipm_peak_errors
    from ..lipm import discretize

    law = getattr(run.controller, "law", None)
    n = len(ts["time_s"])
    lipm_force = np.zeros((n, 3))
    for rp in run.pushes:
        point = run.onset_points.get(rp.index)
        scale = 1.0 if point is None else float(point[2] / run.params.com_height_m)
        if rp.push.link is None:
            scale = 1.0
        lipm_force += rp.samples_n[:n] * scale
    peaks = lipm_peak_errors(law, discretize(run.params), lipm_force) if law is not None else None
    pushing = np.any(ts["push_force_n"] != 0.0, axis=1)
    for i, axis in enumerate(("x", "y")):
        entry = summary["zmp"][axis]
        entry["lipm_peak_error_m"] = None if peaks is None else float(peaks[axis])
        d = ts["zmp_contacts_m"][pushing, i] - ts["zmp_cmd_m"][pushing, i]
        d = d[np.isfinite(d)]
        entry["commanded_vs_measured_rms_pushes_m"] = float(np.sqrt(np.mean(d * d))) if d.size else None
    dt = run.dt
    summary["capture_steps"] = [
        {"swing_side": st.swing_side, "lift_off_s": st.start_sample * dt, "touchdown_s": st.touchdown_sample * dt,
         "landing_xy_m": list(st.landing_xy_m)}
        for st in getattr(run.controller, "capture_steps", [])
        if st.start_sample < n  # a run cut short by a fall may end before a planned step
    ]


def _contact_fields(ts: dict, run: "TalosRun", summary: dict) -> dict:
    """Issue-10 summary entry ``contact`` (:mod:`wholebody.sim.contact_metrics`) over the samples
    before any fall, with the floor friction it holds for; chatter at the plan's lift-offs and
    touch-downs (capture steps included) is not counted."""
    from ..sim.contact_metrics import contact_metrics

    n = len(ts["time_s"])
    if summary["fell"] and summary["fall_time_s"] is not None:
        n = int(np.searchsorted(ts["time_s"], summary["fall_time_s"], side="right"))
    planned = getattr(run.controller, "planned_contact", None)
    planned = {s: np.asarray(planned[s][:n]) for s in ("left", "right")} if planned is not None else None
    weight_n = float(run.params.mass_kg * run.settings.gravity_mps2)
    metrics = contact_metrics({name: ts[name][:n] for name in ("force_left_n", "force_right_n", "sole_left_m",
                                                                 "sole_right_m")}, weight_n, run.dt, planned)
    return {**metrics.as_dict(), "friction": float(run.scenario.ground.friction)}


def _sim_fields(settings: Any) -> dict | None:
    """Summary entry ``sim``: the PyBullet friction-anchor settings the run used (scenario key
    ``sim``, or explicit ``SimSettings``); None for engines without them (MuJoCo). The contact
    breaking threshold is the one applied (the backend sets it only with the anchors)."""
    if not hasattr(settings, "friction_anchor"):
        return None
    erp = settings.friction_erp
    cbt = settings.contact_breaking_threshold if settings.friction_anchor else None
    return {"friction_anchor": bool(settings.friction_anchor), "friction_erp": None if erp is None else float(erp),
            "contact_breaking_threshold": None if cbt is None else float(cbt)}


def _progress_bar(enabled: bool, total: int) -> Any:
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, unit="step", unit_scale=True, leave=False, desc="simulating")


def _metadata(model: Any, params: RobotParams, settings: Any, scenario: Scenario, q0: np.ndarray) -> dict:
    from dataclasses import asdict

    return {
        "robot": model.name,
        "joint_names": list(model.joint_names),
        "urdf_path": str(model.assets.urdf_path),
        "package_dirs": model.assets.package_dirs,
        "dt_s": settings.dt_s,
        "engine": scenario.engine,
        "sim_settings": asdict(settings),
        "robot_params": asdict(params),
        "sigma_safety_margin_m": model.sigma_safety_margin_m,
        "feet": {s: {"sole_frame": f.sole_frame, "length_m": f.length_m, "width_m": f.width_m,
                     "corners_in_sole_m": f.corners_in_sole_m.tolist()} for s, f in model.feet.items()},
        "q_init": q0.tolist(),
        "scenario": scenario_to_dict(scenario),
        "channels_note": "zmp_cmd_m is NaN for controllers without a ZMP command (rigid); "
                         "time series stop 0.5 s after a detected fall",
    }
