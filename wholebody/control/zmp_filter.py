"""A first-order low-pass on the measured ZMP the inner loop sees (issue 10, against chatter).

After a capture step the contact of a fresh stance flickers: the measured ZMP jumps by ~150 mm
from one millisecond to the next, the inner loop's ZMP damping k_z turns each jump into a
+-0.29 mm step of the commanded CoM, and the position motors (hard velocity constraints) turn
that into the next jump: a 500 Hz limit cycle with the whole weight hopping between the feet.
A low-pass at 100 Hz (``zmp_lowpass_after_step_hz``, from the first capture step on) removes the 500 Hz content before it reaches the loop; the
inner loop (:mod:`.inner_loop`) itself is unchanged. Measured effect: docs/contact.md.

    p_f[k] = p_f[k-1] + a (p[k] - p_f[k-1]),  a = dt / (dt + 1 / (2 pi f_c))

(the backward-Euler discretisation of 1 / (1 + s / (2 pi f_c))). A NaN sample (no contact)
passes through as NaN and leaves the state unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError


@dataclass(frozen=True)
class ZmpFilterConfig:
    """Scenario ``controller_options`` keys (cut-offs [Hz], None = off).

    Attributes:
        zmp_lowpass_hz: low-pass from the start of the run.
        zmp_lowpass_after_step_hz: low-pass from the first capture step on (where the chatter
            is; from the start it costs the walk with a lateral push 0.68 -> 0.86 sigma_y of
            peak ZMP error, docs/contact.md).
    """

    zmp_lowpass_hz: float | None = None
    zmp_lowpass_after_step_hz: float | None = 100.0

    def __post_init__(self) -> None:
        for name in ("zmp_lowpass_hz", "zmp_lowpass_after_step_hz"):
            f = getattr(self, name)
            if f is not None and (isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f)
                                  or f <= 0):
                raise ParameterError(f"controller_options.{name}", f"must be a number > 0 or null, got {f!r}")


class ZmpLowPass:
    """The filter of the module docstring (identity when the config's cut-off is None)."""

    def __init__(self, config: ZmpFilterConfig, dt_s: float) -> None:
        self.config = config
        self.dt_s = dt_s
        self.set_cutoff(config.zmp_lowpass_hz)
        self._state: np.ndarray | None = None

    def set_cutoff(self, cutoff_hz: float | None) -> None:
        """Change the cut-off (None: identity); the state carries over."""
        f, dt = cutoff_hz, self.dt_s
        self.alpha = 1.0 if f is None else dt / (dt + 1.0 / (2.0 * math.pi * f))

    def on_capture_step(self) -> None:
        """Switch to ``zmp_lowpass_after_step_hz`` (if set) from now on."""
        if self.config.zmp_lowpass_after_step_hz is not None:
            self.set_cutoff(self.config.zmp_lowpass_after_step_hz)

    def __call__(self, zmp_in_world_m: np.ndarray) -> np.ndarray:
        p = np.asarray(zmp_in_world_m, dtype=float)[:2]
        p0, p1 = p.tolist()
        if not (math.isfinite(p0) and math.isfinite(p1)):  # np.all(np.isfinite(p)), on floats
            return p
        if self.alpha == 1.0:
            self._state = p.copy()
            return p
        if self._state is None:
            self._state = p.copy()
        else:
            self._state = self._state + self.alpha * (p - self._state)
        return self._state.copy()
