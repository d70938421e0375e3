"""Validation shared by the controller parts' option dataclasses (scenario ``controller_options``).

Each part (:mod:`.foot_admittance`, :mod:`.force_difference`, :mod:`.cop_admittance`,
:mod:`.wrench_distribution`, :mod:`.stance_anchor`) keeps its options in a frozen dataclass and
checks them in ``__post_init__`` with these helpers, so that every bad value gets the same
one-line error naming ``controller_options.KEY``; :func:`pop_config` builds such a dataclass
from the options that are its fields.
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import Any, Iterable

from ..exceptions import ParameterError


def check_lower_bounds(config: Any, bounds: Iterable[tuple[str, float]]) -> None:
    """Each field ``name`` of ``config`` is a finite real number (not a bool) >= its bound."""
    for name, lo in bounds:
        v = getattr(config, name)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < lo:
            raise ParameterError(f"controller_options.{name}", f"must be a finite number >= {lo:g}, got {v!r}")


def check_flags(config: Any, names: Iterable[str]) -> None:
    """Each field ``name`` of ``config`` is a bool."""
    for name in names:
        if not isinstance(getattr(config, name), bool):
            raise ParameterError(f"controller_options.{name}", "must be true or false")


def pop_config(cls: type, options: dict[str, Any]) -> Any:
    """``cls`` built from the options that are its fields (removed from ``options``)."""
    return cls(**{f.name: options.pop(f.name) for f in fields(cls) if f.name in options})
