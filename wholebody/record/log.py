"""The on-disk format of a recorded run's full time series (documented in
``docs/recording_format.md``).

``timeseries.npz`` is a ZIP archive readable by :func:`numpy.load`: one ``<channel>.npy``
entry per channel (NumPy ``.npy`` format 1.0, little-endian ``float64`` or ``bool``,
C order), entries sorted by name, every entry's timestamp fixed at 1980-01-01 00:00:00,
permissions 0644, deflate level 6. ``numpy.savez`` stamps entries with the wall clock, so
two identical runs would differ; this writer controls every byte, so two runs of the same
scenario produce byte-identical files.

Channel names, shapes and units are those of the shared contract (INTERFACES.md), listed in
:data:`CHANNELS`; every listed channel must be present (channels a controller does not have
are filled with the reference or NaN, never omitted). Extra channels are stored as well.
"""

from __future__ import annotations

import io
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from ..exceptions import ParameterError

FORMAT_NAME = "wholebody-run"
FORMAT_VERSION = 1
TIMESERIES_FILE = "timeseries.npz"
FIXED_ZIP_DATE = (1980, 1, 1, 0, 0, 0)
DEFLATE_LEVEL = 6


@dataclass(frozen=True)
class ChannelSpec:
    """One time-series channel.

    Attributes:
        name: channel name (the ``.npy`` entry is ``<name>.npy``).
        trailing_shape: shape after the sample axis; ``None`` entries are free (``q_pin``'s nq).
        dtype: ``"float64"`` or ``"bool"``.
        unit: SI unit of the values (``"m"``, ``"N"``, ``"s"``, ``"m/s"``, ``"-"``).
        description: what the channel holds and in which frame.
    """

    name: str
    trailing_shape: tuple[int | None, ...]
    dtype: str
    unit: str
    description: str


CHANNELS: dict[str, ChannelSpec] = {
    spec.name: spec
    for spec in (
        ChannelSpec("time_s", (), "float64", "s", "sample time since the start of the run"),
        ChannelSpec("q_pin", (None,), "float64", "m, -, rad",
                    "pinocchio configuration: base xyz [m], base quaternion xyzw, joints [rad] "
                    "(order: metadata joint_names); width 0 for LIPM-only runs"),
        ChannelSpec("com_ref_m", (2,), "float64", "m", "reference CoM phi[k] (x, y), world frame"),
        ChannelSpec("com_cmd_m", (3,), "float64", "m", "commanded CoM sent to the IK, world frame"),
        ChannelSpec("com_meas_m", (3,), "float64", "m", "measured CoM (pinocchio on the simulated state)"),
        ChannelSpec("com_vel_meas_mps", (3,), "float64", "m/s", "measured CoM velocity, world frame"),
        ChannelSpec("zmp_ref_m", (2,), "float64", "m", "reference ZMP mu[k], world frame"),
        ChannelSpec("zmp_cmd_m", (2,), "float64", "m", "commanded ZMP u[k] of the controller, world frame"),
        ChannelSpec("zmp_contacts_m", (2,), "float64", "m", "measured ZMP from contact points/normal forces"),
        ChannelSpec("zmp_ft_m", (2,), "float64", "m", "measured ZMP from the ankle force-torque sensors"),
        ChannelSpec("force_left_n", (3,), "float64", "N", "total contact force on the left foot, world frame"),
        ChannelSpec("force_right_n", (3,), "float64", "N", "total contact force on the right foot, world frame"),
        ChannelSpec("cop_left_m", (2,), "float64", "m", "centre of pressure of the left foot, world frame"),
        ChannelSpec("cop_right_m", (2,), "float64", "m", "centre of pressure of the right foot, world frame"),
        ChannelSpec("contact_left", (), "bool", "-", "left foot in contact"),
        ChannelSpec("contact_right", (), "bool", "-", "right foot in contact"),
        ChannelSpec("push_force_n", (3,), "float64", "N", "external push force, world frame"),
        ChannelSpec("push_point_m", (3,), "float64", "m", "point of application of the push, world frame"),
        ChannelSpec("support_polygon_m", (8, 2), "float64", "m",
                    "support polygon vertices, counter-clockwise, NaN-padded to 8"),
        ChannelSpec("support_margin_m", (), "float64", "m",
                    "signed distance of the measured ZMP to the support polygon edge (> 0 inside)"),
    )
}
"""The channels of the shared contract, in the order the documentation lists them."""


def _normalized(name: str, values: object) -> np.ndarray:
    """Little-endian float64 / bool, C-ordered copy of a channel."""
    arr = np.asarray(values)
    if arr.dtype == np.bool_:
        return np.ascontiguousarray(arr, dtype=np.bool_)
    if arr.dtype.kind not in "biuf":
        raise ParameterError(f"timeseries.{name}", f"must be numeric or bool, got dtype {arr.dtype}")
    return np.ascontiguousarray(arr, dtype="<f8")


def validate_timeseries(timeseries: Mapping[str, object]) -> dict[str, np.ndarray]:
    """Check the contract channels (presence, sample count, trailing shape, dtype) and
    return normalized arrays. Raises :class:`ParameterError` naming the channel."""
    if "time_s" not in timeseries:
        raise ParameterError("timeseries.time_s", "missing (every recorded run needs the sample times)")
    out = {name: _normalized(name, timeseries[name]) for name in timeseries}
    n = out["time_s"].shape[0] if out["time_s"].ndim == 1 else -1
    if n < 0:
        raise ParameterError("timeseries.time_s", f"must be 1-D, got shape {out['time_s'].shape}")
    for name, spec in CHANNELS.items():
        if name not in out:
            raise ParameterError(f"timeseries.{name}", "missing (fill channels a controller does not have "
                                 "with the reference or NaN, never omit them)")
        arr = out[name]
        expected = (n, *spec.trailing_shape)
        ok = arr.ndim == len(expected) and all(e is None or e == a for e, a in zip(expected, arr.shape))
        if not ok:
            shape = "(N" + "".join(f", {'*' if e is None else e}" for e in spec.trailing_shape) + ")"
            raise ParameterError(f"timeseries.{name}", f"must have shape {shape} with N = {n}, got {arr.shape}")
        if spec.dtype == "bool" and arr.dtype != np.bool_:
            raise ParameterError(f"timeseries.{name}", f"must be bool, got {arr.dtype}")
    for name, arr in out.items():
        if name not in CHANNELS and (arr.ndim == 0 or arr.shape[0] != n):
            raise ParameterError(f"timeseries.{name}", f"must have N = {n} samples on its first axis, got {arr.shape}")
    return out


def write_timeseries(path: str | Path, timeseries: Mapping[str, object]) -> Path:
    """Write the channels to ``path`` (normally ``<run dir>/timeseries.npz``) byte-deterministically."""
    arrays = validate_timeseries(timeseries)
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=DEFLATE_LEVEL) as zf:
        for name in sorted(arrays):
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, arrays[name], version=(1, 0), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=FIXED_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.create_system = 3
            info.external_attr = 0o100644 << 16
            zf.writestr(info, buffer.getvalue(), compresslevel=DEFLATE_LEVEL)
    tmp.replace(path)
    return path


def read_timeseries(path: str | Path) -> dict[str, np.ndarray]:
    """Read every channel of a ``timeseries.npz`` (plain :func:`numpy.load`, no pickles)."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError("run_dir", f"no time series file {path}")
    with np.load(path, allow_pickle=False) as data:
        return {name: np.array(data[name]) for name in data.files}


def channel_table() -> dict[str, dict[str, object]]:
    """The channel list as JSON-ready data (stored in ``metadata.json``)."""
    return {
        name: {
            "shape": ["N", *("*" if e is None else e for e in spec.trailing_shape)],
            "dtype": spec.dtype,
            "unit": spec.unit,
            "description": spec.description,
        }
        for name, spec in CHANNELS.items()
    }
