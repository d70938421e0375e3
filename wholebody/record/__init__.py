"""Recorded runs: the time-series file format, plots, and meshcat replays.

``write_run(result, out_dir) -> RunPaths`` records a run; ``read_run(dir) -> RecordedRun``
reads it back. Plots (matplotlib) and replays (meshcat, pinocchio) are imported late.
"""

from .log import CHANNELS, FORMAT_NAME, FORMAT_VERSION, read_timeseries, write_timeseries
from .run_dir import RecordedRun, RunPaths, read_run, write_run

__all__ = [
    "CHANNELS", "FORMAT_NAME", "FORMAT_VERSION", "RecordedRun", "RunPaths",
    "read_run", "read_timeseries", "write_run", "write_timeseries",
]
