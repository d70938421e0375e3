"""A recorded run on disk: ``wholebody run SCENARIO --out DIR`` writes

- ``timeseries.npz``  every channel at 1 ms (format: :mod:`wholebody.record.log`),
- ``metadata.json``   format name/version, the channel table, the run's metadata
  (joint names in pinocchio order, URDF path, dt, foot sizes ...), the scenario,
- ``summary.json``    the run summary (the ``wholebody run --json`` object) without its
  wall-clock fields,
- ``timing.json``     the wall-clock fields (``realtime_factor`` ...): they measure the machine,
  not the run, so they are the one file that differs between two runs of a scenario,
- ``*.png``           the plots of :mod:`wholebody.record.plots`.

JSON files are canonical (sorted keys, 2-space indent, non-finite floats as ``null``), so two
runs of the same scenario produce byte-identical files (``timing.json`` excepted).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..exceptions import ParameterError
from .log import FORMAT_NAME, FORMAT_VERSION, TIMESERIES_FILE, channel_table, read_timeseries, write_timeseries

SUMMARY_FILE = "summary.json"
METADATA_FILE = "metadata.json"
TIMING_FILE = "timing.json"
WALL_CLOCK_FIELDS = ("realtime_factor", "wall_time_s", "physics_only_realtime_factor", "elapsed_s")
"""Summary fields that measure the machine; written to ``timing.json`` instead."""


@dataclass(frozen=True)
class RunPaths:
    """The files :func:`write_run` wrote."""

    directory: Path
    timeseries: Path
    metadata: Path
    summary: Path
    timing: Path
    plots: tuple[Path, ...]


@dataclass(frozen=True)
class RecordedRun:
    """A run read back from disk (same attribute names as the runner's ``RunResult``)."""

    summary: dict[str, Any]
    timeseries: dict[str, np.ndarray]
    metadata: dict[str, Any]
    timing: dict[str, Any]
    directory: Path

    @property
    def fell(self) -> bool:
        return bool(self.summary.get("fell", False))


def jsonable(value: Any) -> Any:
    """Plain-JSON version of ``value``: numpy scalars/arrays to Python, non-finite to None."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return jsonable(dataclasses.asdict(value))
    if hasattr(value, "model_dump"):  # pydantic models (the scenario)
        return jsonable(value.model_dump(mode="json"))
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, str):
        return value
    return str(value)


def canonical_json(value: Any) -> str:
    """Deterministic JSON text (sorted keys, indent 2, trailing newline)."""
    return json.dumps(jsonable(value), sort_keys=True, indent=2, allow_nan=False) + "\n"


def _write_text(path: Path, text: str) -> Path:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return path


def split_summary(summary: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(deterministic summary, wall-clock fields)."""
    kept = {k: v for k, v in summary.items() if k not in WALL_CLOCK_FIELDS}
    timing = {k: v for k, v in summary.items() if k in WALL_CLOCK_FIELDS}
    return kept, timing


def write_run(result: Any, out_dir: str | Path, *, plots: bool = True) -> RunPaths:
    """Record a run (anything with ``summary``, ``timeseries``, ``metadata``: the runner's
    ``RunResult`` or a :class:`RecordedRun`) into ``out_dir`` (created if needed)."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ParameterError("out", f"{out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    summary, timing = split_summary(dict(result.summary))
    metadata = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "channels": channel_table(),
        "run": jsonable(dict(result.metadata)),
    }
    ts_path = write_timeseries(out / TIMESERIES_FILE, result.timeseries)
    meta_path = _write_text(out / METADATA_FILE, canonical_json(metadata))
    summary_path = _write_text(out / SUMMARY_FILE, canonical_json(summary))
    timing_path = _write_text(out / TIMING_FILE, canonical_json(timing))
    pngs: tuple[Path, ...] = ()
    if plots:
        from .plots import write_plots

        pngs = tuple(write_plots(result.timeseries, summary, dict(result.metadata), out))
    return RunPaths(out, ts_path, meta_path, summary_path, timing_path, pngs)


def read_run(run_dir: str | Path) -> RecordedRun:
    """Read a directory written by :func:`write_run`."""
    d = Path(run_dir)
    if not d.is_dir():
        raise ParameterError("run_dir", f"{d} is not a directory (expected the DIR of `wholebody run ... --out DIR`)")
    meta_path = d / METADATA_FILE
    if not meta_path.is_file():
        raise ParameterError("run_dir", f"{d} has no {METADATA_FILE}; not a recorded run")
    meta = json.loads(meta_path.read_text())
    if meta.get("format") != FORMAT_NAME or meta.get("format_version") != FORMAT_VERSION:
        raise ParameterError(
            "run_dir", f"{meta_path} is format {meta.get('format')!r} version {meta.get('format_version')!r}; "
            f"this wholebody reads {FORMAT_NAME!r} version {FORMAT_VERSION}"
        )
    summary = json.loads((d / SUMMARY_FILE).read_text()) if (d / SUMMARY_FILE).is_file() else {}
    timing = json.loads((d / TIMING_FILE).read_text()) if (d / TIMING_FILE).is_file() else {}
    return RecordedRun(summary, read_timeseries(d / TIMESERIES_FILE), dict(meta.get("run", {})), timing, d)
