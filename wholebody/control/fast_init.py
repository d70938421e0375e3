"""A faster ``__init__`` for the dataclasses built every 1 ms step (issue 11, speed).

A frozen dataclass's generated ``__init__`` sets each field through ``object.__setattr__``
(frozen instances refuse ``self.x = x``): ~0.15 us per field, 2.5 us for the 17 fields of
:class:`~wholebody.control.interface.MeasuredState`, built every step like the body targets and
the inner loop's output. :func:`fast_init` replaces that ``__init__`` by one with the same
signature (the same parameters in the same order, the same defaults) that fills the instance's
``__dict__`` in one call. The class stays a frozen dataclass: equality, ``repr``, hashing,
``dataclasses.replace`` / ``fields`` / ``asdict`` and pickling are the dataclass's, and assigning
an attribute still raises ``FrozenInstanceError``.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

T = TypeVar("T")

_MISSING = dataclasses.MISSING


def fast_init(cls: type[T]) -> type[T]:
    """Decorate a dataclass (applied above ``@dataclass``): its ``__init__`` writes every field
    into the instance ``__dict__`` at once. Only for plain field lists: raises TypeError for a
    ``__post_init__``, ``__slots__``, ``init=False`` / ``InitVar`` fields or default factories
    (what the generated ``__init__`` would do and this one would not)."""
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"{cls.__name__} is not a dataclass")
    if hasattr(cls, "__post_init__") or "__slots__" in cls.__dict__:
        raise TypeError(f"{cls.__name__}: fast_init needs no __post_init__ and no __slots__")
    params, names, defaults = [], [], {}
    for f in dataclasses.fields(cls):
        if not f.init or f.default_factory is not _MISSING:
            raise TypeError(f"{cls.__name__}.{f.name}: fast_init needs init fields without default factories")
        names.append(f.name)
        if f.default is _MISSING:
            params.append(f.name)
        else:
            defaults[f"_d_{f.name}"] = f.default
            params.append(f"{f.name}=_d_{f.name}")
    if len(set(cls.__dataclass_fields__)) != len(names):  # ClassVar / InitVar pseudo-fields
        raise TypeError(f"{cls.__name__}: fast_init needs plain fields only")
    body = ", ".join(f"{n!r}: {n}" for n in names)
    source = f"def __init__(self, {', '.join(params)}):\n    self.__dict__.update({{{body}}})\n"
    namespace: dict[str, Any] = dict(defaults)
    exec(source, namespace)  # noqa: S102 (generated from the field names, like dataclasses does)
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__doc__ = cls.__init__.__doc__
    cls.__init__ = init
    return cls
