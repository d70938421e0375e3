"""Scenario files (pydantic v2): what one headless run does.

```yaml
robot: talos                 # talos | paper (paper = LIPM-only run of the paper's robot)
engine: pybullet             # pybullet | mujoco (physics of a talos run; default pybullet)
controller: rigid            # rigid | robust | hinf1 | hinf2 | hinf3 | hinf4 | dcm
duration_s: 4.0
seed: 0
gait: {type: stand}          # or {type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8, ...}
ground: {friction: 1.0}      # Coulomb friction of the feet on the floor (default 1.0)
sim: {friction_anchor: true, friction_erp: 0.005}    # PyBullet friction anchors (on by default; engine pybullet only)
pushes:
  - {start_s: 1.0, duration_s: 0.1, force_n: [0, 110, 0], profile: rectangle}   # link: torso_2_link
  - {start_s: 1.0, axis: y, energy_gamma: 0.9, profile: worst_case}
  - {start_s: 1.0, direction_deg: 45, energy_gamma: 0.9, profile: worst_case}
sensing: {estimator: oracle, noise: none, delay_ms: 0}     # issue 12 (wholebody.sensing)
model_error: {mass_scale: 1.0, com_height_scale: 1.0, com_offset_m: [0.0, 0.0]}
payload: {mass_kg: 0.0, offset_m: [0.0, 0.0, 0.0]}
controller_options: {k_zmp: 8, capture_step: false}   # optional, robot talos only
```

``sensing``: ``estimator`` oracle (the simulator's exact state, today's behaviour) or estimated
(simulated IMU, encoders and ankle F/T fused by :mod:`wholebody.sensing.estimator`); ``noise``
none, nominal (docs/realism.md) or a mapping per sensor (:class:`SensorNoise`; sensors left out
take nominal x ``scale``); ``delay_ms`` the sensing-to-actuation latency in whole milliseconds.
``model_error``: what the controller believes (its LIPM mass and height, a bias of its CoM);
the simulated robot is unchanged. ``payload``: a point mass fixed to the simulated torso
(``offset_m`` from the torso link's origin, torso frame), unknown to the controller.

``controller_options`` are the chosen controller's options (robust, hinf1..4, dcm: the fields of
:class:`~wholebody.control.inner_loop.InnerLoopGains`, of
:class:`~wholebody.control.tracking_controller.CaptureStepOptions` and ``polygon``; rigid takes
none): an unknown option or a bad value is rejected as ``controller_options.KEY: ...``.

Every push gives exactly one of ``force_n`` (a 3-vector in the world frame [N]) or
``energy_gamma`` (an l2 energy in units of the robot's certified gamma on ``axis``, paper
(13)-(16)). Instead of ``axis``, an energy push may give ``direction_deg`` (horizontal, 0 = +x,
90 = +y): the force acts along (cos, sin) and ``energy_gamma`` is in units of the direction's
certified gamma(theta) = min(gamma_x / |cos|, gamma_y / |sin|)
(:func:`wholebody.disturbances.direction_gamma`); with ``worst_case`` the profile is (16) along
that direction. ``duration_s`` is required for rectangle / half_sine and not allowed for
worst_case (which lasts until its impulse response has decayed). Unknown keys, wrong types,
NaN/inf and out-of-range values are rejected; :func:`scenario_error` turns pydantic's error
into one :class:`~wholebody.exceptions.ScenarioError` naming the field and what is allowed.
"""

from __future__ import annotations

from typing import Any, Literal, Optional

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..exceptions import ScenarioError

ROBOTS = ("talos", "paper")
CONTROLLERS = ("rigid", "robust", "hinf1", "hinf2", "hinf3", "hinf4", "dcm")
FORCE_PROFILES = ("rectangle", "half_sine")
ENERGY_PROFILES = ("worst_case", "rectangle", "half_sine")
GAITS = ("stand", "walk")
ENGINES = ("pybullet", "mujoco")  # = wholebody.sim.engines.ENGINES (tests/test_mujoco.py checks)
DEFAULT_ENGINE = "pybullet"

_CONFIG = ConfigDict(extra="forbid", allow_inf_nan=False, strict=True, frozen=True)


class Gait(BaseModel):
    """``{type: stand}`` or ``{type: walk, n_steps, step_length_m, step_duration_s,
    double_support_s, step_width_m, step_height_m, start_s, zmp_transfer_s}``."""

    model_config = _CONFIG

    type: Literal["stand", "walk"] = "stand"
    n_steps: Optional[int] = Field(default=None, ge=1)
    step_length_m: Optional[float] = Field(default=None, ge=-0.4, le=0.4)
    step_duration_s: Optional[float] = Field(default=None, gt=0.0)
    double_support_s: Optional[float] = Field(default=None, ge=0.0)
    step_width_m: Optional[float] = Field(default=None, gt=0.0, le=0.6)
    step_height_m: Optional[float] = Field(default=None, ge=0.0, le=0.3)
    start_s: Optional[float] = Field(default=None, ge=0.0)
    zmp_transfer_s: Optional[float] = Field(default=None, gt=0.0)

    @model_validator(mode="after")
    def _check(self) -> "Gait":
        walk_fields = [n for n in type(self).model_fields if n != "type" and getattr(self, n) is not None]
        if self.type == "stand":
            if walk_fields:
                raise ValueError(f"{walk_fields[0]}: only allowed when type is walk")
            return self
        if self.n_steps is None:
            raise ValueError("n_steps: is required when type is walk (an integer >= 1)")
        if (self.double_support_s is not None and self.step_duration_s is not None
                and self.double_support_s >= self.step_duration_s):
            raise ValueError(f"double_support_s: must be below step_duration_s={self.step_duration_s}, "
                             f"got {self.double_support_s}")
        ds = 0.2 if self.double_support_s is None else self.double_support_s
        if self.zmp_transfer_s is not None and self.zmp_transfer_s > ds:
            raise ValueError(f"zmp_transfer_s: must be at most double_support_s={ds}, got {self.zmp_transfer_s}")
        return self

    def walk_parameters(self) -> dict[str, Any]:
        """The walking parameters with defaults filled in (step 0.1 m, 0.8 s, 0.2 s double
        support, step height 0.05 m, first step at 0.5 s; width None = the model's feet)."""
        return {
            "n_steps": self.n_steps,
            "step_length_m": 0.1 if self.step_length_m is None else self.step_length_m,
            "step_duration_s": 0.8 if self.step_duration_s is None else self.step_duration_s,
            "double_support_s": 0.2 if self.double_support_s is None else self.double_support_s,
            "step_width_m": self.step_width_m,
            "step_height_m": 0.05 if self.step_height_m is None else self.step_height_m,
            "start_s": 0.5 if self.start_s is None else self.start_s,
        }


class Ground(BaseModel):
    """``{friction: 0.7}``: the floor. ``friction``: Coulomb coefficient of the feet on the floor
    (default 1.0; rubber soles on a real floor: 0.6-0.8)."""

    model_config = _CONFIG

    friction: float = Field(default=1.0, gt=0.0, le=5.0)


class Sim(BaseModel):
    """``{friction_anchor: false}``: PyBullet contact settings (engine pybullet, robot talos).
    ``friction_anchor``: PyBullet ``frictionAnchor`` on the feet (default: the engine's, on for
    PyBullet since it stops the standing creep, docs/contact.md "Standing slip"; ``false`` opts
    out; MuJoCo has none); ``friction_erp``: the fraction of an anchored point's tangential drift
    corrected per step, in (0, 1] (default: the backend's, 0.005; it acts only with the anchor)."""

    model_config = _CONFIG

    friction_anchor: Optional[bool] = None
    friction_erp: Optional[float] = Field(default=None, gt=0.0, le=1.0)

    @field_validator("friction_erp", mode="before")
    @classmethod
    def _number(cls, value: Any) -> Any:
        return float(value) if isinstance(value, int) and not isinstance(value, bool) else value


class PushSpec(BaseModel):
    """One push (see module docstring)."""

    model_config = _CONFIG

    start_s: float = Field(ge=0.0)
    duration_s: Optional[float] = Field(default=None, gt=0.0)
    profile: Literal["rectangle", "half_sine", "worst_case"] = "rectangle"
    force_n: Optional[tuple[float, float, float]] = None
    axis: Optional[Literal["x", "y"]] = None
    energy_gamma: Optional[float] = Field(default=None, gt=0.0)
    link: Optional[str] = Field(default=None, min_length=1)
    direction_deg: Optional[float] = Field(default=None, ge=-360.0, le=360.0)

    @field_validator("force_n", mode="before")
    @classmethod
    def _force_length(cls, value: Any) -> Any:
        if isinstance(value, (list, tuple)) and len(value) != 3:
            raise ValueError(f"must have exactly 3 components [fx, fy, fz], got {len(value)}")
        if isinstance(value, list):
            return tuple(value)
        return value

    @model_validator(mode="after")
    def _check(self) -> "PushSpec":
        if self.force_n is not None and self.energy_gamma is not None:
            raise ValueError("force_n: give either force_n or energy_gamma, not both")
        if self.force_n is None and self.energy_gamma is None:
            raise ValueError("force_n: one of force_n [fx, fy, fz] or energy_gamma (with axis) is required")
        if self.force_n is not None:
            if self.profile not in FORCE_PROFILES:
                raise ValueError(f"profile: {self.profile!r} needs energy_gamma; with force_n allowed: "
                                 f"{', '.join(FORCE_PROFILES)}")
            if self.axis is not None:
                raise ValueError("axis: only allowed with energy_gamma (force_n gives the direction)")
            if self.direction_deg is not None:
                raise ValueError("direction_deg: only allowed with energy_gamma (force_n gives the direction)")
            if self.duration_s is None:
                raise ValueError("duration_s: is required with force_n (a number > 0)")
        else:
            if self.axis is not None and self.direction_deg is not None:
                raise ValueError("direction_deg: give either axis or direction_deg, not both")
            if self.axis is None and self.direction_deg is None:
                raise ValueError("axis: is required with energy_gamma (allowed: x, y), or direction_deg instead")
            if self.profile == "worst_case" and self.duration_s is not None:
                raise ValueError("duration_s: not allowed for profile worst_case (it lasts until the "
                                 "impulse response has decayed)")
            if self.profile != "worst_case" and self.duration_s is None:
                raise ValueError(f"duration_s: is required for profile {self.profile} (a number > 0)")
        return self

    @property
    def is_energy(self) -> bool:
        return self.energy_gamma is not None


class SensorNoise(BaseModel):
    """Per-sensor noise figures (1-sigma white noise, constant bias drawn once per run). A
    field left out takes its nominal value (:data:`wholebody.sensing.sensors.NOMINAL_NOISE`)
    times ``scale``; ``{scale: 0}`` is noiseless, ``{scale: 4}`` four times nominal."""

    model_config = _CONFIG

    scale: float = Field(default=1.0, ge=0.0, le=100.0)
    imu_orientation_noise_rad: Optional[float] = Field(default=None, ge=0.0)
    imu_orientation_bias_rad: Optional[float] = Field(default=None, ge=0.0)
    imu_gyro_noise_radps: Optional[float] = Field(default=None, ge=0.0)
    imu_gyro_bias_radps: Optional[float] = Field(default=None, ge=0.0)
    imu_accel_noise_mps2: Optional[float] = Field(default=None, ge=0.0)
    imu_accel_bias_mps2: Optional[float] = Field(default=None, ge=0.0)
    encoder_resolution_rad: Optional[float] = Field(default=None, ge=0.0)
    encoder_noise_rad: Optional[float] = Field(default=None, ge=0.0)
    ft_force_noise_n: Optional[float] = Field(default=None, ge=0.0)
    ft_force_bias_n: Optional[float] = Field(default=None, ge=0.0)
    ft_torque_noise_nm: Optional[float] = Field(default=None, ge=0.0)
    ft_torque_bias_nm: Optional[float] = Field(default=None, ge=0.0)

    @field_validator("scale", mode="before")
    @classmethod
    def _scale_number(cls, value: Any) -> Any:
        return float(value) if isinstance(value, int) and not isinstance(value, bool) else value


class Sensing(BaseModel):
    """``{estimator: oracle|estimated, noise: none|nominal|{per-sensor mapping}, delay_ms: int}``."""

    model_config = _CONFIG

    estimator: Literal["oracle", "estimated"] = "oracle"
    noise: Any = "none"
    delay_ms: int = Field(default=0, ge=0, le=200)

    @field_validator("noise", mode="before")
    @classmethod
    def _noise(cls, value: Any) -> Any:
        if isinstance(value, str):
            if value not in ("none", "nominal"):
                raise ValueError(f"unknown value {value!r} (allowed: none, nominal, or a mapping of "
                                 f"{', '.join(SensorNoise.model_fields)})")
            return value
        if isinstance(value, SensorNoise):
            return value
        if isinstance(value, dict):
            try:
                return SensorNoise.model_validate(value)
            except ValidationError as exc:
                inner = scenario_error(exc, SensorNoise)
                raise ValueError(f"{inner.field}: {inner.message}") from None
        raise ValueError(f"must be none, nominal or a mapping of {', '.join(SensorNoise.model_fields)}, "
                         f"got {value!r}")

    @model_validator(mode="after")
    def _check(self) -> "Sensing":
        if self.estimator == "oracle" and self.noise != "none":
            raise ValueError("noise: needs estimator estimated (the oracle reads no sensors), got "
                             f"{self.noise if isinstance(self.noise, str) else 'a mapping'}")
        return self


class ModelError(BaseModel):
    """What the controller believes differs from the simulated robot."""

    model_config = _CONFIG

    mass_scale: float = Field(default=1.0, gt=0.0, le=10.0)
    com_height_scale: float = Field(default=1.0, gt=0.0, le=10.0)
    com_offset_m: tuple[float, float] = (0.0, 0.0)

    @field_validator("mass_scale", "com_height_scale", mode="before")
    @classmethod
    def _number(cls, value: Any) -> Any:
        return float(value) if isinstance(value, int) and not isinstance(value, bool) else value

    @field_validator("com_offset_m", mode="before")
    @classmethod
    def _offset(cls, value: Any) -> Any:
        return _vector(value, 2, "[dx, dy]")


class Payload(BaseModel):
    """A point mass fixed to the simulated torso, unknown to the controller."""

    model_config = _CONFIG

    mass_kg: float = Field(default=0.0, ge=0.0, le=100.0)
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @field_validator("mass_kg", mode="before")
    @classmethod
    def _number(cls, value: Any) -> Any:
        return float(value) if isinstance(value, int) and not isinstance(value, bool) else value

    @field_validator("offset_m", mode="before")
    @classmethod
    def _offset(cls, value: Any) -> Any:
        return _vector(value, 3, "[x, y, z]")


def _vector(value: Any, n: int, names: str) -> Any:
    if isinstance(value, (list, tuple)):
        if len(value) != n:
            raise ValueError(f"must have exactly {n} components {names}, got {len(value)}")
        out = []
        for x in value:
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise ValueError(f"must be {n} numbers {names}, got {x!r}")
            if x != x or x in (float("inf"), float("-inf")):
                raise ValueError(f"must be finite numbers, got {x!r}")
            out.append(float(x))
        return tuple(out)
    return value


class Scenario(BaseModel):
    """A scenario file."""

    model_config = _CONFIG

    robot: Literal["talos", "paper"]
    controller: Literal["rigid", "robust", "hinf1", "hinf2", "hinf3", "hinf4", "dcm"]
    duration_s: float = Field(gt=0.0, le=3600.0)
    seed: int = Field(default=0, ge=0)
    gait: Gait = Field(default_factory=Gait)
    pushes: tuple[PushSpec, ...] = ()
    controller_options: Optional[dict[str, Any]] = None
    sensing: Sensing = Field(default_factory=Sensing)
    model_error: ModelError = Field(default_factory=ModelError)
    payload: Payload = Field(default_factory=Payload)
    engine: Literal["pybullet", "mujoco"] = DEFAULT_ENGINE
    ground: Ground = Field(default_factory=Ground)
    sim: Sim = Field(default_factory=Sim)

    @field_validator("controller_options", mode="before")
    @classmethod
    def _no_empty_options(cls, value: Any) -> Any:
        if value == {}:
            return None  # {} and no key: the same scenario (and case id)
        if isinstance(value, dict):
            from ..control.tracking_controller import canonical_option_values

            return canonical_option_values(value)
        return value

    @field_validator("pushes", mode="before")
    @classmethod
    def _pushes_list(cls, value: Any) -> Any:
        return tuple(value) if isinstance(value, list) else value

    @model_validator(mode="after")
    def _check(self) -> "Scenario":
        for i, push in enumerate(self.pushes):
            if push.start_s >= self.duration_s:
                raise ValueError(f"pushes.{i}.start_s: must be before the end of the run "
                                 f"(duration_s={self.duration_s}), got {push.start_s}")
        if self.controller_options is not None:
            if self.robot == "paper":
                raise ValueError("controller_options: robot paper is the LIPM alone (no inner loop, no "
                                 "capture step); controller options apply to robot talos")
            from ..control.registry import check_controller_options

            check_controller_options(self.controller, self.controller_options)
        if self.sim != Sim():
            if self.robot == "paper":
                raise ValueError("sim: robot paper is the LIPM alone (no physics); sim applies to robot talos")
            if self.engine != "pybullet" and (self.sim.friction_anchor or self.sim.friction_erp is not None):
                # friction_anchor: false is what an engine without anchors does: accepted
                key = "friction_anchor" if self.sim.friction_anchor else "friction_erp"
                raise ValueError(f"sim.{key}: is PyBullet's (friction anchors); engine {self.engine} has "
                                 f"none (use engine pybullet or remove sim)")
        return self


# ---------------------------------------------------------------------- errors
_TYPE_WORDS = {
    "float_type": "a number", "float_parsing": "a number", "int_type": "an integer",
    "int_parsing": "an integer", "int_from_float": "an integer", "string_type": "a string",
    "dict_type": "a mapping", "model_type": "a mapping", "tuple_type": "a list",
    "list_type": "a list", "bool_type": "true or false", "model_attributes_type": "a mapping",
}


def _field_name(loc: tuple) -> str:
    return ".".join(str(part) for part in loc) if loc else "scenario"


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the model at ``loc`` (for unknown-key messages)."""
    current: Any = model
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        info = current.model_fields.get(part) if hasattr(current, "model_fields") else None
        if info is None:
            return []
        ann = info.annotation
        nested = next((a for a in getattr(ann, "__args__", ()) if isinstance(a, type) and issubclass(a, BaseModel)), None)
        current = nested or ann
    return list(getattr(current, "model_fields", {}))


def scenario_error(exc: ValidationError, model: type[BaseModel] = None) -> ScenarioError:  # type: ignore[assignment]
    """The first validation error as a one-line :class:`ScenarioError` (field, what is allowed)."""
    model = model or Scenario
    err = exc.errors(include_url=False)[0]
    loc = tuple(err.get("loc", ()))
    kind = err.get("type", "")
    value = err.get("input")
    ctx = err.get("ctx") or {}
    field = _field_name(loc)
    if kind == "extra_forbidden":
        allowed = _allowed_keys(model, loc)
        return ScenarioError(field, f"unknown key (allowed: {', '.join(allowed)})")
    if kind == "missing":
        return ScenarioError(field, "is required")
    if kind == "literal_error":
        allowed = str(ctx.get("expected", "")).replace("'", "")
        return ScenarioError(field, f"unknown value {value!r} (allowed: {allowed})")
    if kind == "finite_number":
        return ScenarioError(field, f"must be a finite number, got {value!r}")
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}[kind]
        bound = next(iter(ctx.values()), "")
        return ScenarioError(field, f"must be {op} {bound}, got {value!r}")
    if kind in ("too_short", "too_long") and loc and loc[-1] == "force_n":
        return ScenarioError(field, f"must have exactly 3 components [fx, fy, fz], got {ctx.get('actual_length')}")
    if kind == "string_too_short":
        return ScenarioError(field, "must not be empty")
    if kind in _TYPE_WORDS:
        return ScenarioError(field, f"must be {_TYPE_WORDS[kind]}, got {value!r}")
    if kind == "value_error":
        msg = str(ctx.get("error", err.get("msg", "")))
        if ": " in msg and " " not in msg.split(": ", 1)[0]:
            sub, msg = msg.split(": ", 1)
            field = f"{field}.{sub}" if loc else sub
        return ScenarioError(field, msg)
    return ScenarioError(field, str(err.get("msg", "invalid value")))


def validate_scenario(data: Any) -> Scenario:
    """Validate a parsed mapping; raise :class:`ScenarioError` (one line) if invalid."""
    if not isinstance(data, dict):
        raise ScenarioError("scenario", f"must be a mapping of keys (robot, controller, duration_s, ...), "
                                        f"got {type(data).__name__}")
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise scenario_error(exc) from None


def with_engine(scenario: Scenario, engine: str | None) -> Scenario:
    """``scenario`` with its ``engine`` replaced (the ``--engine`` override; None keeps it);
    a bad value raises the one-line :class:`ScenarioError` naming ``engine``."""
    if engine is None or engine == scenario.engine:
        return scenario
    if engine not in ENGINES:
        raise ScenarioError("engine", f"unknown value {engine!r} (allowed: {' or '.join(ENGINES)})")
    data = scenario.model_dump(mode="json", exclude_none=True)
    data["engine"] = engine
    return validate_scenario(data)


def scenario_to_dict(scenario: Scenario) -> dict[str, Any]:
    """Plain (JSON-friendly) mapping of a scenario, without unset optional keys. The realism
    sections (``sensing``, ``model_error``, ``payload``) are left out while they hold their
    defaults, so that the case ids of scenarios written before they existed do not change; so is
    ``engine`` while it is the default (pybullet)."""
    data = scenario.model_dump(mode="json", exclude_none=True)
    for name in REALISM_SECTIONS:
        if getattr(scenario, name) == type(getattr(scenario, name))():
            data.pop(name, None)
    if data.get("engine") == DEFAULT_ENGINE:
        data.pop("engine")
    if scenario.ground == Ground():
        data.pop("ground", None)  # likewise (issue 10)
    sim = data.get("sim")
    if sim is not None:  # likewise (PyBullet friction anchors): the engine's own default is left out
        if sim.get("friction_anchor") == (scenario.engine == "pybullet"):
            sim.pop("friction_anchor")
        if not sim:
            data.pop("sim")
    return data


REALISM_SECTIONS = ("sensing", "model_error", "payload")

