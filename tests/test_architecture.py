"""The data path is a one-way street: each stage imports only the stages before it.

See docs/architecture.md. A stage that needs a later one is a sign the boundary is wrong.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "wholebody"

STAGES = [
    "exceptions", "compiled", "code_version", "yaml_numbers", "params", "lipm", "synthesis", "disturbances", "gait",
    "control", "body", "sim", "sensing", "scenario", "record", "analysis", "reproduce", "campaign", "report", "cli",
]
"""Stages in data-path order (top-level modules and subpackages of wholebody)."""


def _stage(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "wholebody" else None


def _imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    package = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if path.name == "__init__.py":
        package = package[:-1] + ["__init__"]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level]
                found.append(".".join(base + ([node.module] if node.module else [])))
            elif node.module:
                found.append(node.module)
        elif isinstance(node, ast.Import):
            found.extend(alias.name for alias in node.names)
    return [m for m in found if m.startswith("wholebody")]


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if _stage(".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts)) not in (None, "__init__", "__main__"))


def test_every_stage_is_listed():
    names = {_stage(".".join(p.relative_to(PACKAGE.parent).with_suffix("").parts)) for p in MODULES}
    assert names <= set(STAGES), f"stages missing from the data-path order: {sorted(names - set(STAGES))}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE.parent)))
def test_imports_only_earlier_stages(path: Path):
    me = _stage(".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts))
    later = [
        m for m in _imports(path)
        if (s := _stage(m)) is not None and STAGES.index(s) > STAGES.index(me)
    ]
    assert not later, f"{path.name} ({me}) imports later stages: {later}"


def test_controllers_and_references_never_import_the_simulator():
    for path in list((PACKAGE / "control").rglob("*.py")) + list((PACKAGE / "gait").rglob("*.py")):
        source = path.read_text()
        assert "pybullet" not in source.replace("PyBullet", ""), f"{path.name} mentions pybullet"
