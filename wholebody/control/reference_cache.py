"""Values derived from one reference motion, kept while that reference is in use.

The controller and its contact stage look up per-sample values of the reference (the planned
support polygon, the soles' centres) that repeat for hundreds of samples; a capture step or a
settle replaces the reference, and with it every derived value.
"""

from __future__ import annotations

from typing import Any


class ReferenceCache:
    """A dict of values derived from ``ref``: :meth:`of` returns it, emptied when the reference
    changes or when it holds more than ``max_entries`` values (a walk visits many sole positions)."""

    def __init__(self, max_entries: int = 512) -> None:
        self.max_entries = max_entries
        self._ref: Any = None
        self._values: dict = {}

    def of(self, ref: Any) -> dict:
        """The values derived from ``ref`` (a fresh dict for a new reference)."""
        if self._ref is not ref or len(self._values) > self.max_entries:
            self._ref, self._values = ref, {}
        return self._values
