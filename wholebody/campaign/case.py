"""Expansion of a campaign into concrete, validated scenarios with stable case ids.

A case id is the first 16 hex digits of the SHA-256 of the case's *canonical content*: the
validated scenario dumped to JSON (:func:`wholebody.scenario.schema.scenario_to_dict`: defaults
filled in, unset optional keys left out),
serialized with sorted keys and no whitespace. It depends on nothing else (no run time, no
process, no position in the grid), so it is the same across runs, processes and machines, and
two spellings of the same scenario (``1`` vs ``1.0``, a default written out or not) get the same id.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..control.registry import CONTROLLERS_WITHOUT_OPTIONS
from ..exceptions import ScenarioError
from .spec import DIRECTION_KEYS, CampaignSpec, GridAxis

CASE_ID_HEX_DIGITS = 16


@dataclass(frozen=True)
class Case:
    """One concrete scenario of a campaign.

    Attributes:
        case_id: stable content hash (see module docstring).
        index: position in the expansion (informative; not part of the id).
        grid_values: ``(path, value)`` per grid entry, in grid order (the values as written in
            the campaign or drawn, before the direction helper maps them into ``force_n``).
        scenario: the canonical scenario mapping (validated, JSON types, defaults filled in).
    """

    case_id: str
    index: int
    grid_values: tuple[tuple[str, Any], ...]
    scenario: dict[str, Any]

    @property
    def grid_dict(self) -> dict[str, Any]:
        return dict(self.grid_values)

    def model(self) -> Any:
        """The scenario as the schema's pydantic object (validated again)."""
        return validate_scenario(self.scenario)


def validate_scenario(data: dict[str, Any]) -> Any:
    """Validate a scenario mapping with the scenario schema; raises ScenarioError(field, msg)."""
    from ..scenario.schema import validate_scenario as _validate

    return _validate(data)


def canonical_scenario(data: dict[str, Any]) -> dict[str, Any]:
    """The validated scenario as plain JSON types, unset optional keys left out
    (:func:`wholebody.scenario.schema.scenario_to_dict`): a valid scenario file itself."""
    from ..scenario.schema import scenario_to_dict

    model = validate_scenario(data)
    return json.loads(json.dumps(scenario_to_dict(model), allow_nan=False))


def case_id(scenario: dict[str, Any]) -> str:
    """Stable id of a canonical scenario mapping (see module docstring)."""
    text = json.dumps(scenario, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:CASE_ID_HEX_DIGITS]


def draw_samples(spec: CampaignSpec) -> list[tuple[Any, ...]]:
    """The ``spec.samples`` draws of the sampled entries (one tuple per draw, entry order).

    Draws come from ``numpy.random.default_rng(spec.seed)``, one value per sampled entry per draw
    in entry order, so draw ``i`` does not depend on the enumerated grid.
    """
    sampled = spec.sampled
    if not sampled:
        return [()]
    rng = np.random.default_rng(spec.seed)
    draws = []
    for _ in range(spec.samples or 0):
        draws.append(tuple(_draw(rng, axis) for axis in sampled))
    return draws


def _draw(rng: np.random.Generator, axis: GridAxis) -> Any:
    if axis.choices is not None:
        return axis.choices[int(rng.integers(len(axis.choices)))]
    if axis.integer:
        return int(rng.integers(int(axis.low), int(axis.high) + 1))
    return float(rng.uniform(axis.low, axis.high))


def expand(spec: CampaignSpec) -> list[Case]:
    """Every case of the campaign, validated, in grid order, duplicates (same id) removed.

    Raises ScenarioError naming the grid entry when a combination is not a valid scenario.
    """
    enumerated = spec.enumerated
    sampled = spec.sampled
    cases: list[Case] = []
    seen: set[str] = set()
    draws = draw_samples(spec)
    index = 0
    for combo in itertools.product(*(axis.values for axis in enumerated)):
        for draw in draws:
            values = dict(zip((a.path for a in enumerated), combo))
            values.update(zip((a.path for a in sampled), draw))
            ordered = tuple((axis.path, values[axis.path]) for axis in spec.grid)
            scenario = build_scenario(spec.base, ordered)
            cid = case_id(scenario)
            if cid not in seen:
                seen.add(cid)
                cases.append(Case(case_id=cid, index=index, grid_values=ordered, scenario=scenario))
            index += 1
    return cases


def build_scenario(base: dict[str, Any], grid_values: tuple[tuple[str, Any], ...]) -> dict[str, Any]:
    """Apply grid values to a copy of ``base``, map the direction helper, validate, canonicalize."""
    data = copy.deepcopy(base)
    for path, value in grid_values:
        set_path(data, path, copy.deepcopy(value))
    apply_direction_helper(data)
    if data.get("controller") in CONTROLLERS_WITHOUT_OPTIONS:
        data.pop("controller_options", None)  # rigid runs without: its cases of every option are one case
    try:
        return canonical_scenario(data)
    except ScenarioError as exc:
        paths = [p for p, _ in grid_values]
        culprit = next((p for p in paths if exc.field == p or exc.field.startswith(p + ".")), None)
        if culprit is None:  # a grid value broke a field elsewhere (e.g. duration vs profile)
            culprit = next((p for p in paths if p.startswith(exc.field + ".")), None)
        shown = ", ".join(f"{p}={v!r}" for p, v in grid_values)
        if culprit is not None:
            raise ScenarioError(f"grid.{culprit}", f"{exc.message} (case {shown})") from None
        raise ScenarioError(f"base.{exc.field}", f"{exc.message} (case {shown})") from None


def set_path(data: Any, path: str, value: Any) -> None:
    """Set a dotted path (``pushes.0.energy_gamma``) in nested mappings/lists, in place;
    missing (or null) mappings on the path are created."""
    parts = path.split(".")
    node = data
    for part in parts[:-1]:
        if isinstance(node, list):
            node = node[int(part)]
        else:
            if node.get(part) is None:
                node[part] = {}
            node = node[part]
    last = parts[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def apply_direction_helper(data: dict[str, Any]) -> None:
    """Map ``direction_deg`` / ``magnitude_n`` of each push into its ``force_n`` (see :mod:`.spec`)."""
    for k, push in enumerate(data.get("pushes") or []):
        if not isinstance(push, dict) or not any(key in push for key in DIRECTION_KEYS):
            continue
        if "magnitude_n" not in push and push.get("energy_gamma") is not None:
            push.pop("axis", None)  # an energy push along direction_deg (scenario field, gamma(theta) units)
            continue
        old = push.get("force_n") or [0.0, 0.0, 0.0]
        if not isinstance(old, list) or len(old) != 3:
            raise ScenarioError(f"pushes.{k}.force_n", f"must be [fx, fy, fz] to combine with the direction helper, got {old!r}")
        direction = push.pop("direction_deg", None)
        magnitude = push.pop("magnitude_n", None)
        for key, value in (("direction_deg", direction), ("magnitude_n", magnitude)):
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                      or not math.isfinite(value)):
                raise ScenarioError(f"pushes.{k}.{key}", f"must be a finite number, got {value!r}")
        if direction is None:
            direction = math.degrees(math.atan2(old[1], old[0]))
        if magnitude is None:
            magnitude = math.hypot(old[0], old[1])
        if magnitude < 0:
            raise ScenarioError(f"pushes.{k}.magnitude_n", f"must be >= 0, got {magnitude!r}")
        rad = math.radians(direction)
        push["force_n"] = [_clean(magnitude * math.cos(rad)), _clean(magnitude * math.sin(rad)), float(old[2])]
        push.pop("axis", None)
        push.pop("energy_gamma", None)


def push_direction_deg(push: dict[str, Any]) -> float | None:
    """Horizontal direction of a canonical push in degrees [0, 360): from ``force_n``, an energy
    push's ``direction_deg``, or 0/90 for ``axis: x|y`` pushes (180/270 when ``energy_gamma`` is negative)."""
    force = push.get("force_n")
    if push.get("direction_deg") is not None and not force:
        return float(push["direction_deg"]) % 360.0
    if force:
        if abs(force[0]) < 1e-12 and abs(force[1]) < 1e-12:
            return None
        return math.degrees(math.atan2(force[1], force[0])) % 360.0
    axis = push.get("axis")
    if axis in ("x", "y"):
        sign = -1.0 if (push.get("energy_gamma") or 0.0) < 0 else 1.0
        return (0.0 if axis == "x" else 90.0) + (180.0 if sign < 0 else 0.0)
    return None


def _clean(value: float) -> float:
    """Round away floating noise (cos 90 deg = 6e-17) so equal pushes hash equal."""
    value = round(float(value), 9)
    return 0.0 if value == 0 else value
