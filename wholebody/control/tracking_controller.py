"""The closed-loop balance controller: reference (5) -> tracking law (6) -> inner ZMP loop -> body targets.

Per 1 ms step (:meth:`TrackingController.step`):

1. reference at sample k: mu[k], phi[k] (CoM position and velocity satisfying (5) for this
   robot's LIPM), sole poses and trunk orientation (:mod:`wholebody.gait.walking` for a walk,
   a constant posture for ``stand``);
2. the tracking law (6) on the MEASURED CoM state, per axis: u = mu - K (phi - x_hat);
3. the inner ZMP loop (:mod:`.inner_loop`) realises u on the position-controlled body: u is
   clamped to the support polygon shrunk by the margin, a momentum observer estimates the
   external force, and the commanded CoM follows the LIPM under u and that force;
4. the contact stage (:mod:`.contact_stage`, issue 10) turns the planned soles into sole targets
   (stance anchor, internal-force admittance, wrench distribution, force difference, CoP
   admittance, release); it also filters the measured ZMP the inner loop sees and may shrink its
   polygon. On a walk without sensing delay the distribution, the force difference control and the
   release are on unless given (``walk_unloading``, :func:`walk_unloading_config`);
5. the commanded CoM (at the reference height), the sole and trunk targets go to the IK.

Standing, once the measured DCM reaches the front or back edge of the support polygon (past the
LIPM ankle ceiling), a capture step is inserted into the reference
(:mod:`wholebody.gait.capture_step`): the less loaded foot steps along the push, and at
touch-down the reference settles at the measured DCM.

The same class serves ``robust``, ``hinf1``..``hinf4`` and ``dcm``: only K differs
(:mod:`.robust`). Pure numpy: no simulator import.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from ..exceptions import ParameterError
from ..gait import support_region
from ..lipm import discretize
from .delay_schedule import delay_gains, standing_push_settings
from .inner_loop import InnerLoopGains, ZmpInnerLoop
from .interface import BodyTargets, ControllerContext, MeasuredState
from .contact_stage import PART_CONFIGS, ContactStage, ContactStageConfig
from .options import pop_config
from .reference_cache import ReferenceCache
from .com_bias import ComBiasConfig, ComBiasEstimator
from .robust import design_gains
from .tracking import TrackingLaw
from .walk_feedforward import WalkFeedforward, WalkFeedforwardConfig
from .force_difference import ForceDifferenceConfig
from .wrench_distribution import WALK_UNLOADING, WrenchDistributionConfig

_DIST_FIELDS = frozenset(f.name for f in fields(WrenchDistributionConfig))
_FD_FIELDS = frozenset(f.name for f in fields(ForceDifferenceConfig))

@dataclass(frozen=True)
class CaptureStepOptions:
    """When and how the controller steps (standing only; :mod:`wholebody.gait.capture_step`).

    Once the measured DCM is within ``capture_step_trigger_m`` of the front or back edge of the
    support polygon (= the inner loop's capture margin: the ankles cannot hold it any more), the
    less loaded foot steps in ``capture_step_duration_s`` to where the LIPM predicts the DCM at
    touch-down (ZMP on the stance edge, the observed force held constant), 0.1 m to
    ``capture_step_length_m`` beyond the foremost foot along the push; up to ``capture_step_max``
    steps, one after the other's touch-down. The field names are the scenario's
    ``controller_options`` keys.
    """

    capture_step: bool = True
    capture_step_length_m: float = 0.3
    capture_step_duration_s: float = 0.35
    capture_step_height_m: float = 0.04
    capture_step_trigger_m: float = 0.003
    capture_step_max: int = 4

    def __post_init__(self) -> None:
        if not isinstance(self.capture_step, bool):
            raise ParameterError("controller_options.capture_step", "must be true or false")
        n_max = self.capture_step_max
        if isinstance(n_max, bool) or not isinstance(n_max, int) or n_max < 1:
            raise ParameterError("controller_options.capture_step_max", f"must be an integer >= 1, got {n_max!r}")
        for name in ("capture_step_length_m", "capture_step_duration_s", "capture_step_height_m"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
                raise ParameterError(f"controller_options.{name}", f"must be a finite positive number, got {v!r}")


STEP_OPTION_NAMES = tuple(f.name for f in fields(CaptureStepOptions))
OPTION_NAMES = ("observer_cutoff_hz", "k_z_per_s", "k_zmp", "capture_margin_m", "support_margin_m", "guard",
                "guard_trigger", "guard_margin_m", "guard_return_rate_per_s", "guard_hold_s", "guard_force_n",
                "actuator_lead_s", "align_zmp_error", "force_lead_x_s2", "force_lead_y_s2",
                "force_lead_crossover_hz", "observer_order", "delay_schedule", "push_schedule", "design_delay_ms",
                "schedule_gain_scale", "polygon") + STEP_OPTION_NAMES
OPTION_NAMES = OPTION_NAMES + tuple(f.name for cls in PART_CONFIGS + (ComBiasConfig, WalkFeedforwardConfig)
                                    for f in fields(cls))


def _type_name(annotation: Any) -> str:
    """``"float | None"`` for the annotation (a string under postponed evaluation, else a type)."""
    return annotation if isinstance(annotation, str) else getattr(annotation, "__name__", str(annotation))


_OPTION_TYPES = {f.name: _type_name(f.type) for cls in (InnerLoopGains, CaptureStepOptions, ComBiasConfig,
                                                      WalkFeedforwardConfig) + PART_CONFIGS
                 for f in fields(cls)}
_OPTION_TYPES["polygon"] = "str"
_OPTION_TYPES["delay_schedule"] = "bool"
_OPTION_TYPES["push_schedule"] = "bool"
_OPTION_TYPES["design_delay_ms"] = "int | None"
_OPTION_TYPES["schedule_gain_scale"] = "float"
_TYPE_WORDS = {"float": "a number", "float | None": "a number or null", "int": "an integer",
               "int | None": "an integer or null",
               "bool": "true or false", "str": "a string"}


def canonical_option_values(options: dict[str, Any]) -> dict[str, Any]:
    """The options with integers given for real-valued options as floats (``k_zmp: 8`` and
    ``k_zmp: 8.0`` are the same scenario and get the same campaign case id)."""
    out = dict(options)
    for key, value in out.items():
        if (_OPTION_TYPES.get(key, "").startswith("float") and isinstance(value, int)
                and not isinstance(value, bool)):
            out[key] = float(value)
    return out


def check_option_types(name: str, options: dict[str, Any]) -> None:
    """Reject unknown option names and values of the wrong type (``controller_options.KEY: ...``);
    the ranges are checked by :class:`InnerLoopGains` and :class:`CaptureStepOptions`."""
    for key, value in options.items():
        if key not in OPTION_NAMES:
            raise ParameterError(f"controller_options.{key}", f"unknown option for {name} "
                                                             f"(allowed: {', '.join(OPTION_NAMES)})")
        kind = _OPTION_TYPES[key]
        is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
        ok = {"float": is_number, "float | None": value is None or is_number,
              "int": isinstance(value, int) and not isinstance(value, bool),
              "int | None": value is None or (isinstance(value, int) and not isinstance(value, bool) and value >= 0),
              "bool": isinstance(value, bool), "str": isinstance(value, str)}.get(kind, True)  # else: the class checks
        if ok and is_number and not np.isfinite(value):
            raise ParameterError(f"controller_options.{key}", f"must be a finite number, got {value!r}")
        if not ok:
            raise ParameterError(f"controller_options.{key}", f"must be {_TYPE_WORDS[kind]}, got {value!r}")


def _contact_part(name: str, doc: str | None = None) -> property:
    """A read-only attribute of the controller forwarding to its contact stage's ``name`` (None
    before :meth:`TrackingController.reset` builds the stage)."""
    return property(lambda self: None if self.contact is None else getattr(self.contact, name),
                    doc=doc or f"The contact stage's ``{name}`` (None before reset).")


class TrackingController:
    """Controller (6) with gain ``name`` on the full body (see module docstring).

    Options (scenario ``controller_options`` / keyword arguments): the fields of
    :class:`~wholebody.control.inner_loop.InnerLoopGains`, of :class:`CaptureStepOptions`, of the
    contact stage's six part configs (:data:`~wholebody.control.contact_stage.PART_CONFIGS`:
    stance anchor, ZMP low-pass, foot admittance, force difference, wrench distribution, CoP
    admittance), the delay schedule's ``delay_schedule``, ``push_schedule`` (its standing push settings), ``design_delay_ms``,
    ``schedule_gain_scale``, the walking-with-delay part's
    (:class:`~wholebody.control.walk_feedforward.WalkFeedforwardConfig`), and ``polygon``: ``"planned"``
    (default: clamp u into the gait's support region, the feet flat where the plan puts them)
    or ``"measured"`` (the measured contact polygon; the plan when that one is degenerate).
    """

    def __init__(self, name: str, context: ControllerContext | None = None, **options: Any) -> None:
        check_option_types(name, options)
        self.name = name
        self._polygon_mode = options.pop("polygon", None)
        if self._polygon_mode not in (None, "measured", "planned"):
            raise ParameterError("controller_options.polygon", "must be 'measured' or 'planned'")
        # the delay schedule (:mod:`.delay_schedule`): on/off, the delay it is designed for
        # (default: the known one; another value measures the delay margin), a factor on its gains
        self._delay_schedule = options.pop("delay_schedule", True)
        self._design_delay_ms = options.pop("design_delay_ms", None)
        self._schedule_gain_scale = float(options.pop("schedule_gain_scale", 1.0))
        # its per-engine standing push settings (each backend's ``standing_push_settings``, :mod:`.delay_schedule`)
        self._push_schedule = options.pop("push_schedule", True)
        if not self._schedule_gain_scale >= 0.0:
            raise ParameterError("controller_options.schedule_gain_scale", "must be >= 0")
        self._explicit = frozenset(options)
        self._step = pop_config(CaptureStepOptions, options)
        self._com_bias_config = pop_config(ComBiasConfig, options)
        self._walk_config = pop_config(WalkFeedforwardConfig, options)
        self.capture_steps: list = []
        self.contact_config = ContactStageConfig.pop_from(options)
        self.contact: ContactStage | None = None
        try:
            self._gains = InnerLoopGains(**options)
        except ParameterError as exc:
            raise ParameterError(f"controller_options.{exc.field}", exc.message) from None
        self._reference: Any = None
        self._inner: ZmpInnerLoop | None = None
        self.design = None

    # ------------------------------------------------------------------ run
    def reset(self, context: ControllerContext, state: MeasuredState) -> BodyTargets:
        params = context.params
        self.design = design_gains(self.name, params)
        self.law = self.design.law
        self.dt_s = float(context.dt_s)
        self._omega0 = float(params.omega0)
        self._mass_kg = float(params.mass_kg)
        self.com_bias = ComBiasEstimator(self._com_bias_config, params.mass_kg, self._omega0, self.dt_s)
        if self.com_bias.enabled:  # the CoM model bias estimate (:mod:`.com_bias`) corrects every CoM
            self.com_bias.reset(state.com_in_world_m, state.zmp_in_world_m)
            state = replace(state, com_in_world_m=self.com_bias.corrected(state.com_in_world_m))
            context = replace(context, com_init_in_world_m=self.com_bias.corrected(context.com_init_in_world_m))
        self._reference = build_reference(context, state)
        self._cache = ReferenceCache()
        self._last_planned: tuple | None = None  # (reference, sample, planned polygon, its changes)
        self._ref_rows: tuple | None = None  # (reference, its com_m, com_vel_mps, zmp_m rows as floats)
        if self._polygon_mode is None:
            self._polygon_mode = "planned"
        delay_samples = int(round(float(context.sensing_delay_s) / self.dt_s))
        design = delay_samples if self._design_delay_ms is None else int(round(self._design_delay_ms * 1e-3 / self.dt_s))
        # standing with delay: the per-engine push settings of the schedule (options given explicitly win)
        push = (standing_push_settings(context.standing_push_settings, design)
                if self._delay_schedule and self._push_schedule and not self._reference.is_walking else None)
        self.push_settings = push
        gains = self._gains
        if push is not None:
            chosen = {"force_lead_x_s2": push.force_lead_s2[0], "force_lead_y_s2": push.force_lead_s2[1]}
            gains = replace(gains, **{k: v for k, v in chosen.items() if k not in self._explicit})
        self._inner = ZmpInnerLoop(gains, params.mass_kg, params.omega0, self.dt_s, delay_samples)
        if push is not None and push.observer_order != (1, 1) and not (
                {"observer_order", "observer_cutoff_hz"} & self._explicit):
            self._inner.set_axis_observer(push.observer_order, push.observer_cutoff_hz)
        self.delay_gains = delay_gains(design, context.actuator_lag_s,
                                       self._gains.k_z_per_s) if self._delay_schedule else None
        if self.delay_gains is not None:  # options given explicitly win over the schedule
            g, a = self.delay_gains, self._schedule_gain_scale
            if "k_zmp" not in self._explicit:
                self._inner.k_zmp = a * np.array(g.k_zmp if push is None else push.k_zmp)
            if "k_z_per_s" not in self._explicit:
                self._inner.k_z = a * np.array(g.k_z_per_s)
            if "actuator_lead_s" not in self._explicit:
                self._inner.actuator_lead_s = g.actuator_lead_s
        if self._reference.is_walking:
            self._inner.drop_force_lead()  # the push-force lead's model is the standing body's
        self._inner.reset(state.com_in_world_m, state.com_vel_in_world_mps)
        # walking with delay (:mod:`.walk_feedforward`): plan lead, double-support gain
        self.walk_feedforward = WalkFeedforward(self._walk_config, delay_samples, self._reference.is_walking, self.dt_s)
        self._reference = self.walk_feedforward.landing_reference(self._reference)  # soft landings (with delay)
        self._inner.reference_com_m = self._reference.com_m[0].copy()
        config = self.contact_config
        if self._reference.is_walking and delay_samples == 0 and config.distribution.walk_unloading:
            config = walk_unloading_config(config, self._explicit)
        if self.delay_gains is not None and "internal_force_admittance_mps_per_n" not in self._explicit:
            # the internal-force admittance feeds back measured (so delayed) forces too: scheduled
            admittance = config.foot_admittance
            config = replace(config, foot_admittance=replace(admittance, internal_force_admittance_mps_per_n=(
                admittance.internal_force_admittance_mps_per_n * self.delay_gains.admittance_scale)))
        self.contact = ContactStage(config, params.mass_kg, self._omega0, self.dt_s)
        self.contact.reset(self._reference, state)
        return self._targets(0, self.com_bias.commanded(np.asarray(state.com_in_world_m, dtype=float)[:2]), None)

    def step(self, state: MeasuredState) -> BodyTargets:
        """One 1 ms step: reference at sample k (a capture step inserted or settled) -> law (6)
        -> inner ZMP loop -> contact stage (:mod:`.contact_stage`) -> body targets."""
        inner, contact = self._inner, self.contact
        if inner is None:
            raise ParameterError("controller", "reset() must be called before step()")
        ref, bias = self._reference, self.com_bias
        k = min(int(round(state.time_s / self.dt_s)), ref.n - 1)
        c = np.asarray(state.com_in_world_m, dtype=float)
        if bias.enabled:  # (corrected, commanded and update return their input / None when off)
            c = bias.corrected(c)
        cd = np.asarray(state.com_vel_in_world_mps, dtype=float)
        (c0, c1), (cd0, cd1) = c[:2].tolist(), cd[:2].tolist()
        planned = self._planned_support(ref, k)
        if self._step.capture_step and not ref.is_walking:
            last = self.capture_steps[-1] if self.capture_steps else None
            if last is not None and k == last.touchdown_sample:
                from ..gait.capture_step import settle_at

                ref = self._reference = settle_at(ref, k, c[:2] + cd[:2] / self._omega0, self._omega0, self.dt_s)
            elif (last is None or k > last.touchdown_sample) and len(self.capture_steps) < self._step.capture_step_max:
                stepped = self._maybe_step(k, c, cd, planned, (c0, c1, cd0, cd1))
                if stepped is not ref:
                    ref, planned = stepped, self._planned_support(stepped, k)
        rows = self._ref_rows
        if rows is None or rows[0] is not ref:  # the reference's rows as floats, once per reference
            rows = self._ref_rows = (ref, ref.com_m[:, :2].tolist(), ref.com_vel_mps[:, :2].tolist(),
                                     ref.zmp_m.tolist())
        (r0, r1), (rd0, rd1) = rows[1][k], rows[2][k]  # ref.com_m[k, :2].tolist(), ref.com_vel_mps[k, :2]...
        law = self.law
        if type(law) is TrackingLaw:  # (6) with e = phi - x_hat per axis on floats (zmp_command's operations)
            mu0, mu1 = rows[3][k]  # ref.zmp_m[k].tolist()
            u_des = law.zmp_command_of_errors(mu0, mu1, (r0 - c0, rd0 - cd0), (r1 - c1, rd1 - cd1))
        else:  # a law put in its place (scripts record or dither zmp_command): the generic call
            x_hat = np.array([[c0, cd0], [c1, cd1]])
            phi = np.array([[r0, rd0], [r1, rd1]])
            u_des = law.zmp_command(ref.zmp_m[k], phi, x_hat)
        polygon = planned if self._polygon_mode == "planned" else state.support_polygon_in_world_m
        polygon = contact.support_polygon(k, ref, polygon)
        inner.reference_com_m = ref.com_m[k]
        zmp = contact.filter_zmp(state.zmp_in_world_m)
        walk = self.walk_feedforward
        if walk.active:
            walk.set_gains(inner, ref, k)
        walk.update_roll(state, ref, k)
        try:
            out = inner.step(u_des, zmp, c, cd, polygon)
        except ParameterError:  # measured polygon degenerate (a foot tipping on an edge): use the plan
            out = inner.step(u_des, zmp, c, cd, planned)
        self.last = out
        com_target = out.com_cmd_in_world_m
        if bias.enabled:  # (commanded and update return their input / None when off)
            com_target = bias.commanded(com_target)
        lead = walk.com_lead(ref, k) if walk.active else None
        if lead is not None:
            com_target = com_target + lead
        if bias.enabled:
            inner.shift_frame(bias.update(out.force_hat_in_world_n, cd))
        contact.update(k, ref, state, out)
        return self._targets(k, com_target, out.zmp_cmd_in_world_m)

    # the contact parts, as attributes of the controller (tests and scripts read them)
    stance_anchor = _contact_part("stance_anchor")
    foot_admittance = _contact_part("foot_admittance")
    force_difference = _contact_part("force_difference")
    cop_admittance = _contact_part("cop_admittance")
    last_distribution = _contact_part("last_distribution",
                                      "The last step's wrench distribution (None with ``wrench_distribution`` off).")

    def _planned_support(self, ref: Any, k: int) -> np.ndarray:
        """``ref.support_polygon(k)``, the same array while the planned contacts and the
        positions of the feet in contact do not change (so the inner loop reuses its hulls)."""
        kk = min(k, ref.n - 1)
        last = self._last_planned
        if last is not None and last[0] is ref:
            # the next sample with the same planned contacts and (bitwise) positions of the feet
            # in contact: the same key, so the same cached polygon
            changes = last[3]
            if kk == last[1] or (kk == last[1] + 1 and not changes[kk]):
                self._last_planned = (ref, kk, last[2], changes)
                return last[2]
        else:
            changes = planned_support_changes(ref)
        key = ("polygon",)
        for side in ("left", "right"):
            c = bool(ref.in_contact[side][kk])
            key += (c, ref.sole_position_m[side][kk].tobytes() if c else None)
        cache = self._cache.of(ref)
        polygon = cache.get(key)
        if polygon is None:
            polygon = cache[key] = ref.support_polygon(k)
        self._last_planned = (ref, kk, polygon, changes)
        return polygon

    @property
    def planned_contact(self) -> dict | None:
        """Per side the plan's contact flags per sample (N,), capture steps included (the
        verdict does not count chatter at planned lift-offs and touch-downs)."""
        ref = self._reference
        return None if ref is None else {side: ref.in_contact[side] for side in ("left", "right")}

    def _maybe_step(self, k: int, c: np.ndarray, cd: np.ndarray, planned: np.ndarray,
                    floats: tuple[float, float, float, float]):
        """Insert a capture step once the measured DCM is within ``capture_step_trigger_m`` of the
        front or back edge of the planned support polygon (the ankles alone cannot capture it);
        returns the (possibly new) reference."""
        ref, opt, w = self._reference, self._step, self._omega0
        c0, c1, cd0, cd1 = floats  # c[0], c[1], cd[0], cd[1] as floats (step already has them)
        hull = self._inner.hull(planned)
        # xi = c + c_dot / omega0 on floats first (every standing step), as an array once it steps
        if support_region.signed_margin((c0 + cd0 / w, c1 + cd1 / w), hull) >= opt.capture_step_trigger_m:
            return ref
        xi = c[:2] + cd[:2] / self._omega0
        centre = hull.mean(axis=0)
        half = 0.5 * np.ptp(hull, axis=0)
        d = xi - centre
        if abs(d[0]) / half[0] < abs(d[1]) / half[1]:
            return ref  # leaving sideways: a lateral step would need the loaded foot (not done)
        from ..gait.capture_step import with_capture_step

        feet = {side: ref.sole_position_m[side][k][:2] for side in ("left", "right")}
        # the less loaded foot is the one farther from the DCM
        swing = max(feet, key=lambda side: float(np.linalg.norm(feet[side] - xi)))
        direction = np.sign(d[0])
        foremost = max(direction * feet["left"][0], direction * feet["right"][0]) * direction
        # DCM at touch-down on the LIPM: xi_dot = omega0 (xi - p) + f / (m omega0), p on the edge
        w, T = self._omega0, opt.capture_step_duration_s
        edge = float(np.max(direction * hull[:, 0])) * direction
        xi_eq = edge - float(self._inner.f_hat[0]) / (self._mass_kg * w**2)
        xi_touchdown = xi_eq + (xi[0] - xi_eq) * np.exp(w * T)
        length = float(np.clip(direction * (xi_touchdown - foremost), 0.1, opt.capture_step_length_m))
        landing = np.array([foremost + direction * length, feet[swing][1]])
        self._reference, step = with_capture_step(
            ref, k + 1, swing, landing, opt.capture_step_duration_s, opt.capture_step_height_m, self.dt_s)
        self.capture_steps.append(step)
        # the measured ZMP of a fresh stance chatters between the feet (contact flicker, 20-120 mm
        # from one ms to the next); the ZMP servo would feed that into the commanded CoM
        self._inner.k_zmp = 0.0
        self._inner.drop_force_lead()  # its model is the standing body's
        self.contact.on_capture_step()  # issue 10: and the flicker would make the loop chatter
        return self._reference

    def _targets(self, k: int, com_xy: np.ndarray, zmp_cmd: np.ndarray | None) -> BodyTargets:
        ref = self._reference
        soles = self.contact.sole_targets(k, ref)
        soles = self.walk_feedforward.correct_soles(soles)
        return BodyTargets(
            com_in_world_m=np.array([com_xy[0], com_xy[1], ref.com_height_m]),
            left_sole_in_world=soles["left"],
            right_sole_in_world=soles["right"],
            trunk_rotation_in_world=ref.trunk_rotation(k),
            zmp_ref_in_world_m=ref.zmp_m[k].copy(),
            com_ref_in_world_m=ref.com_m[k].copy(),
            zmp_cmd_in_world_m=None if zmp_cmd is None else np.array(zmp_cmd),
        )


def walk_unloading_config(config: ContactStageConfig, explicit: frozenset) -> ContactStageConfig:
    """``config`` with the walk's unloading defaults (:data:`.wrench_distribution.WALK_UNLOADING`)
    for every one of those options not given explicitly (``explicit``: the option names given)."""
    dist = {k: v for k, v in WALK_UNLOADING.items() if k not in explicit and k in _DIST_FIELDS}
    fd = {k: v for k, v in WALK_UNLOADING.items() if k not in explicit and k in _FD_FIELDS}
    return replace(config, distribution=replace(config.distribution, **dist),
                   force_difference=replace(config.force_difference, **fd))


def planned_support_changes(ref: Any) -> np.ndarray:
    """Per sample k of ``ref``: True where the key of :meth:`TrackingController._planned_support`
    (per side the planned contact and, in contact, the sole position's bytes) differs from
    sample k - 1's (True at 0)."""
    n = ref.n
    changes = np.zeros(n, dtype=bool)
    changes[0] = True
    for side in ("left", "right"):
        c = np.asarray(ref.in_contact[side][:n], dtype=bool)
        raw = np.ascontiguousarray(ref.sole_position_m[side][:n]).view(np.uint8).reshape(n, -1)
        changes[1:] |= (c[1:] != c[:-1]) | (c[1:] & c[:-1] & np.any(raw[1:] != raw[:-1], axis=1))
    return changes


def build_reference(context: ControllerContext, state: MeasuredState) -> Any:
    """The reference motion of the scenario's gait for this robot (stand or walk)."""
    from ..gait.walking import standing_reference, walking_reference

    gait = dict(context.gait)
    lipm = discretize(context.params)
    kind = gait.pop("type", "stand")
    if kind == "stand":
        return standing_reference(context, lipm)
    if kind == "walk":
        return walking_reference(context, lipm, **gait)
    raise ParameterError("gait.type", f"must be 'stand' or 'walk', got {kind!r}")


def factory(name: str):
    """Registry factory for controller ``name``: ``factory(context, **options)``."""
    def make(context: ControllerContext | None = None, **options: Any) -> TrackingController:
        return TrackingController(name, context, **options)
    make.__name__ = f"make_{name}"
    return make


make_robust = factory("robust")
make_hinf1 = factory("hinf1")
make_hinf2 = factory("hinf2")
make_hinf3 = factory("hinf3")
make_hinf4 = factory("hinf4")
make_dcm = factory("dcm")
