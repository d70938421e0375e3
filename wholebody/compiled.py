"""The optional compiled kernels (issue 11, speed; docs/engines.md "Speed"): Cython twins of hot
Python code, built by setup.py (``pip install -e .``, or ``python setup.py build_ext --inplace``
in a source tree). Each kernel module carries a ``KERNEL_VERSION``; the Python module it serves
states the version it was written for, and uses the kernel only when the two match. Otherwise
(not built, or built from an older source) the Python code runs: the same numbers
(``tests/test_hot_path.py`` checks each pair with ``==``)."""

from __future__ import annotations

import importlib
from types import ModuleType


def load_kernel(package: str, name: str, version: int) -> ModuleType | None:
    """The compiled module ``package.name`` if it is built and its ``KERNEL_VERSION`` equals
    ``version``, else None."""
    try:
        module = importlib.import_module(f"{package}.{name}")
    except ImportError:
        return None
    return module if getattr(module, "KERNEL_VERSION", None) == version else None
