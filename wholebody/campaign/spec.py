"""The campaign file: a base scenario and a grid of dotted paths into it.

```yaml
name: rect_push_directions        # optional, informative
base:                             # a scenario, same schema as `wholebody run` (or a path to one,
  robot: paper                    #   relative to the campaign file)
  controller: robust
  duration_s: 3.0
  pushes: [{start_s: 1.0, duration_s: 0.1, profile: rectangle, force_n: [0, 0, 0]}]
grid:                             # enumerated entries: a list of values -> cartesian product
  controller: [robust, rigid]
  pushes.0.direction_deg: [0, 90, 180, 270]     # direction helper, see below
  pushes.0.magnitude_n: [50, 100, 150]
  pushes.0.start_s: {low: 1.0, high: 1.4}      # sampled entry (needs `samples:`)
samples: 4                        # optional: draws of the sampled entries per grid point
seed: 0                           # optional: seed of the draws (numpy default_rng)
```

* A grid key is a dotted path into the scenario: mapping keys and list indices
  (``pushes.0.energy_gamma``, ``controller_options.k_zmp``, ``sensing.delay_ms``, ``engine``).
  Any scenario key, top-level or nested, can be an axis. Mappings on the path that the base
  lacks (or sets to null) are created (``controller_options.k_zmp`` on a base without
  ``controller_options``); list indices must exist in the base. The schema validates every
  case, so a path the scenario does not know is rejected naming the grid entry.
* ``controller_options.KEY`` axes: a case whose controller takes no options (``rigid``) runs
  without them, so its cases of every option value are one case (same id, run once).
* An entry that is a list is *enumerated*; the cases are the cartesian product of the
  enumerated entries, in file order (the last entry varies fastest).
* An entry that is a mapping is *sampled*: ``{low, high}`` (uniform float),
  ``{low, high, integer: true}`` (uniform integer, both ends included) or
  ``{choices: [...]}``. With sampled entries, ``samples: N`` draws are made with
  ``numpy.random.default_rng(seed)`` (sample ``i`` is the same whatever the enumerated grid);
  the cases are (enumerated product) x (N draws).
* Direction helper (campaign level, not part of the scenario schema): ``pushes.K.direction_deg``
  and ``pushes.K.magnitude_n`` set the horizontal world-frame force of push K,
  ``force_n = [magnitude cos(direction), magnitude sin(direction), fz]`` (0 deg = +x, 90 deg = +y,
  fz kept from the base push, 0 if none). A missing one of the two is taken from the base push's
  ``force_n``. Setting either turns an ``axis``/``energy_gamma`` push into a ``force_n`` push,
  except ``direction_deg`` alone on an ``energy_gamma`` push: that stays the scenario's
  ``direction_deg`` (energy in units of gamma(theta), e.g. the worst case (16) along theta) and
  replaces the push's ``axis``.

Errors are :class:`~wholebody.exceptions.ScenarioError` naming the field
(``grid.pushes.3.energy_gamma: base has no pushes[3] (it has 1)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..exceptions import ScenarioError
from ..yaml_numbers import load_yaml

DIRECTION_KEYS = ("direction_deg", "magnitude_n")
"""Virtual push keys of the direction helper (mapped into ``force_n`` by :mod:`.case`)."""

TOP_LEVEL_KEYS = ("name", "description", "base", "grid", "samples", "seed")


@dataclass(frozen=True)
class GridAxis:
    """One grid entry.

    Attributes:
        path: dotted path into the scenario (``pushes.0.energy_gamma``).
        values: the enumerated values (a tuple), or None for a sampled entry.
        low, high: bounds of a sampled range (None otherwise).
        integer: the sampled range draws integers (both ends included).
        choices: the sampled choices (None otherwise).
    """

    path: str
    values: tuple[Any, ...] | None = None
    low: float | None = None
    high: float | None = None
    integer: bool = False
    choices: tuple[Any, ...] | None = None

    @property
    def sampled(self) -> bool:
        return self.values is None

    @property
    def parts(self) -> tuple[str | int, ...]:
        return split_path(self.path)

    def column_values(self) -> tuple[Any, ...]:
        """Every value this entry can take that is known in advance (for column typing)."""
        if self.values is not None:
            return self.values
        if self.choices is not None:
            return self.choices
        return (int(self.low), int(self.high)) if self.integer else (float(self.low), float(self.high))


@dataclass(frozen=True)
class CampaignSpec:
    """A parsed, validated campaign file.

    Attributes:
        base: the base scenario as a plain mapping (validated; never mutated -- expansion copies it).
        grid: the grid entries in file order.
        samples: number of draws of the sampled entries (None without sampled entries).
        seed: seed of the draws.
        name: campaign name (file stem if not given).
        source: the campaign file, if it was loaded from one.
    """

    base: dict[str, Any]
    grid: tuple[GridAxis, ...]
    samples: int | None = None
    seed: int = 0
    name: str = "campaign"
    source: Path | None = None

    @property
    def enumerated(self) -> tuple[GridAxis, ...]:
        return tuple(a for a in self.grid if not a.sampled)

    @property
    def sampled(self) -> tuple[GridAxis, ...]:
        return tuple(a for a in self.grid if a.sampled)

    @property
    def n_cases(self) -> int:
        """Number of cases before duplicate removal."""
        n = 1
        for axis in self.enumerated:
            n *= len(axis.values or ())
        return n * (self.samples or 1)


def split_path(path: str) -> tuple[str | int, ...]:
    """``"pushes.0.energy_gamma"`` -> ``("pushes", 0, "energy_gamma")``."""
    return tuple(int(p) if p.isdigit() else p for p in path.split("."))


def load_campaign(path: str | Path) -> CampaignSpec:
    """Read and validate a campaign YAML file; raises ScenarioError naming the field."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError("campaign", f"cannot read {path}: {exc.strerror or exc}") from None
    try:
        data = load_yaml(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise ScenarioError("campaign", f"{path} is not valid YAML{where}") from None
    return parse_campaign(data, source=path)


def parse_campaign(data: Any, *, source: Path | None = None) -> CampaignSpec:
    """Validate a campaign mapping (as read from YAML) into a :class:`CampaignSpec`."""
    if not isinstance(data, dict):
        raise ScenarioError("campaign", f"must be a mapping with base: and grid:, got {type(data).__name__}")
    unknown = [k for k in data if k not in TOP_LEVEL_KEYS]
    if unknown:
        raise ScenarioError(str(unknown[0]), f"unknown campaign key; allowed: {', '.join(TOP_LEVEL_KEYS)}")
    base = _parse_base(data.get("base"), source)
    grid = _parse_grid(data.get("grid"), base)
    samples = data.get("samples")
    sampled = [a.path for a in grid if a.sampled]
    if samples is not None:
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            raise ScenarioError("samples", f"must be an integer >= 1, got {samples!r}")
        if not sampled:
            raise ScenarioError("samples", "given but no grid entry is a range ({low, high} or {choices})")
    elif sampled:
        raise ScenarioError(f"grid.{sampled[0]}", "is a sampled range; give samples: N")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ScenarioError("seed", f"must be an integer >= 0, got {seed!r}")
    name = data.get("name", source.stem if source is not None else "campaign")
    if not isinstance(name, str) or not name:
        raise ScenarioError("name", f"must be a non-empty string, got {name!r}")
    spec = CampaignSpec(base=base, grid=grid, samples=samples, seed=seed, name=name, source=source)
    return spec


def _parse_base(base: Any, source: Path | None) -> dict[str, Any]:
    if base is None:
        raise ScenarioError("base", "missing: give a scenario mapping or a path to a scenario file")
    if isinstance(base, str):
        path = Path(base)
        if not path.is_absolute() and source is not None:
            path = source.parent / path
        try:
            base = load_yaml(path.read_text())
        except OSError as exc:
            raise ScenarioError("base", f"cannot read scenario {path}: {exc.strerror or exc}") from None
        except yaml.YAMLError:
            raise ScenarioError("base", f"scenario {path} is not valid YAML") from None
    if not isinstance(base, dict):
        raise ScenarioError("base", f"must be a scenario mapping, got {type(base).__name__}")
    import copy

    from .case import CONTROLLERS_WITHOUT_OPTIONS, apply_direction_helper, validate_scenario  # late

    try:
        probe = copy.deepcopy(base)
        apply_direction_helper(probe)  # the base may use direction_deg / magnitude_n too
        if probe.get("controller") in CONTROLLERS_WITHOUT_OPTIONS:
            probe.pop("controller_options", None)  # as in build_scenario
        validate_scenario(probe)
    except ScenarioError as exc:
        raise ScenarioError(f"base.{exc.field}", exc.message) from None
    return base


def _parse_grid(grid: Any, base: dict[str, Any]) -> tuple[GridAxis, ...]:
    if grid is None:
        return ()
    if not isinstance(grid, dict):
        raise ScenarioError("grid", f"must be a mapping of dotted paths to value lists, got {type(grid).__name__}")
    axes = []
    for key, entry in grid.items():
        if not isinstance(key, str) or not key or any(p == "" for p in key.split(".")):
            raise ScenarioError(f"grid.{key}", "must be a dotted path such as controller or pushes.0.energy_gamma")
        field = f"grid.{key}"
        _check_path(field, split_path(key), base)
        if isinstance(entry, list):
            if not entry:
                raise ScenarioError(field, "empty value list")
            for value in entry:
                _check_value(field, value)
            if len({_freeze(v) for v in entry}) != len(entry):
                raise ScenarioError(field, f"duplicate values in {entry!r}")
            axes.append(GridAxis(path=key, values=tuple(entry)))
        elif isinstance(entry, dict):
            axes.append(_parse_range(field, key, entry))
        else:
            raise ScenarioError(field, f"must be a list of values or a range {{low, high}}, got {entry!r}")
    return tuple(axes)


def _parse_range(field: str, key: str, entry: dict[str, Any]) -> GridAxis:
    allowed = {"low", "high", "integer", "choices"}
    extra = [k for k in entry if k not in allowed]
    if extra:
        raise ScenarioError(f"{field}.{extra[0]}", "unknown range key; allowed: low, high, integer, choices")
    if "choices" in entry:
        if set(entry) != {"choices"}:
            raise ScenarioError(field, "choices cannot be combined with low/high/integer")
        choices = entry["choices"]
        if not isinstance(choices, list) or not choices:
            raise ScenarioError(f"{field}.choices", "must be a non-empty list")
        for value in choices:
            _check_value(f"{field}.choices", value)
        return GridAxis(path=key, choices=tuple(choices))
    for bound in ("low", "high"):
        value = entry.get(bound)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ScenarioError(f"{field}.{bound}", f"must be a finite number, got {value!r}")
    integer = entry.get("integer", False)
    if not isinstance(integer, bool):
        raise ScenarioError(f"{field}.integer", f"must be true or false, got {integer!r}")
    low, high = entry["low"], entry["high"]
    if integer and (int(low) != low or int(high) != high):
        raise ScenarioError(field, f"integer range needs integer bounds, got [{low}, {high}]")
    if not low < high:
        raise ScenarioError(field, f"needs low < high, got low={low}, high={high}")
    return GridAxis(path=key, low=low, high=high, integer=integer)


def _check_path(field: str, parts: tuple[str | int, ...], base: dict[str, Any]) -> None:
    """List indices must exist in ``base`` (in range); missing mappings are created later."""
    if parts[-1] in DIRECTION_KEYS:
        if len(parts) != 3 or parts[0] != "pushes" or not isinstance(parts[1], int):
            raise ScenarioError(field, f"{parts[-1]} (direction helper) only applies as pushes.K.{parts[-1]}")
    node: Any = base
    for depth, part in enumerate(parts):
        where = ".".join(str(p) for p in parts[:depth]) or "the scenario"
        if isinstance(node, list):
            if not isinstance(part, int):
                raise ScenarioError(field, f"{where} is a list: expected an index, got {part!r}")
            if part >= len(node):
                raise ScenarioError(field, f"base has no {where}[{part}] (it has {len(node)})")
            node = node[part]
        elif isinstance(node, dict):
            key = str(part)
            if key not in node or node[key] is None:
                rest = parts[depth + 1:]
                if any(isinstance(p, int) for p in rest):
                    missing = ".".join(str(p) for p in parts[:depth + 1])
                    raise ScenarioError(field, f"base has no {missing} (a list index needs the list in the base)")
                return  # set_path creates the missing mappings
            node = node[key]
        else:
            raise ScenarioError(field, f"{where} is a value ({node!r}), not a mapping or a list")


def _check_value(field: str, value: Any) -> None:
    if value is None or isinstance(value, (bool, str, int)):
        return
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ScenarioError(field, f"values must be finite, got {value!r}")
        return
    if isinstance(value, list):
        for item in value:
            _check_value(field, item)
        return
    if isinstance(value, dict):
        for k, item in value.items():
            if not isinstance(k, str):
                raise ScenarioError(field, f"mapping keys must be strings, got {k!r}")
            _check_value(field, item)
        return
    raise ScenarioError(field, f"unsupported value {value!r} ({type(value).__name__})")


def _freeze(value: Any) -> Any:
    if isinstance(value, list):
        return ("list", tuple(_freeze(v) for v in value))
    if isinstance(value, dict):
        return ("dict", tuple(sorted((k, _freeze(v)) for k, v in value.items())))
    return (type(value).__name__, value)
