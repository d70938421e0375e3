"""Which code computed a result: the package version and the source revision.

:func:`code_version` returns, once per process:

* ``package_version``: ``wholebody.__version__`` (pyproject's version);
* ``source_hash``: the first 16 hex digits of the SHA-256 over the package's source files
  (``wholebody/**/*.py``, ``*.pyx`` (the compiled hot paths' sources) and ``*.yaml``, and the robot files ``robots/*.yaml`` beside the package
  when present), path and content, sorted by path. It changes with any edit of the code that
  runs a case, committed or not, and with nothing else (docs, tests, scripts);
* ``git_commit``: ``git rev-parse HEAD`` of the checkout the package lives in, with ``-dirty``
  appended when ``wholebody/`` or ``robots/`` differ from that commit; None outside a git
  checkout (an installed wheel) or without git.

Campaign rows store all three; a resumed sweep treats a row as computed by *this* code when
its ``package_version`` and ``source_hash`` equal the running ones (the git commit is
informative: it also moves with documentation-only commits).
"""

from __future__ import annotations

import hashlib
import subprocess
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
SOURCE_SUFFIXES = (".py", ".pyx", ".yaml")
HASH_HEX_DIGITS = 16


@dataclass(frozen=True)
class CodeVersion:
    """Package version, source hash and git commit (see module docstring)."""

    package_version: str
    source_hash: str
    git_commit: str | None

    @property
    def key(self) -> tuple[str, str]:
        """What must match for two results to come from the same code."""
        return (self.package_version, self.source_hash)

    def text(self) -> str:
        commit = f", git {self.git_commit}" if self.git_commit else ""
        return f"wholebody {self.package_version} (source {self.source_hash}{commit})"


def source_files(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """The files :func:`source_hash` covers, sorted."""
    files = [p for p in package_dir.rglob("*") if p.is_file() and p.suffix in SOURCE_SUFFIXES
             and "__pycache__" not in p.parts]
    robots = package_dir.parent / "robots"
    if robots.is_dir():
        files += [p for p in robots.glob("*.yaml") if p.is_file()]
    return sorted(files)


def source_hash(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 (first 16 hex digits) over the relative path and bytes of every source file."""
    digest = hashlib.sha256()
    root = package_dir.parent
    for path in source_files(package_dir):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:HASH_HEX_DIGITS]


def git_commit(package_dir: Path = PACKAGE_DIR) -> str | None:
    """HEAD of the git checkout holding the package (``-dirty`` if its sources differ), or None."""
    root = package_dir.parent

    def git(*args: str) -> str | None:
        try:
            proc = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.SubprocessError):
            return None
        return proc.stdout.strip() if proc.returncode == 0 else None

    top = git("rev-parse", "--show-toplevel")
    if top is None or Path(top).resolve() != root.resolve():
        return None  # not a checkout of this project (e.g. a site-packages inside some other repo)
    commit = git("rev-parse", "HEAD")
    if not commit:
        return None
    status = git("status", "--porcelain", "--", package_dir.name, "robots")
    return commit + ("-dirty" if status else "")


@lru_cache(maxsize=1)
def code_version() -> CodeVersion:
    """The running code's :class:`CodeVersion` (computed once per process)."""
    from . import __version__

    return CodeVersion(package_version=__version__, source_hash=source_hash(), git_commit=git_commit())
