#!/usr/bin/env python
"""Identify the constants of :class:`wholebody.control.zmp_force_observer.ZmpForceModel` (issue 12;
docs/realism.md "The 3 ms rectangle").

Talos standing, robust controller, undelayed oracle sensing, ``--engine`` (default pybullet):

1. the body's answer to our CoM target: a +-``--dither`` m PRBS (a fresh sign every sample, both axes,
   from 0.1 s) added to the CoM target the controller sends to the IK, 1.6 s; least squares of the
   measured ZMP's increments on the last ``--taps`` increments of the target -> the step response
   s(n) of the ZMP to a target step; P0 = s(0), P1 = s(1), rho from s(1) .. s(10);
2. the push's answer with the target held: a 100 N, 0.1 s rectangle at the CoM along each axis at
   0.3 s; D = measured ZMP minus the identified answer to the recorded targets; g0 = D(0) / f and
   g1 = D(1) - D(0) over f (the first sample's growth; the growth speeds up slowly after it).
   The fit's later taps are biased by the closed loop (the controller answers the ZMP), so only
   s(0) .. s(10) are used, from a fit with many more taps.

Usage: python scripts/zmp_force_model_id.py [--engine mujoco]
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np


class _Dither:
    """Wraps a controller: + a random +-amp sign per axis on the CoM target from ``start`` on."""

    def __init__(self, controller, amp_m: float, seed: int, start: int) -> None:
        self._c, self._amp, self._rng, self._k, self._start = controller, amp_m, np.random.default_rng(seed), 0, start
        self.name = controller.name

    def reset(self, context, state):
        return self._c.reset(context, state)

    def step(self, state):
        targets = self._c.step(state)
        self._k += 1
        if self._k <= self._start:
            return targets
        d = np.zeros(3)
        d[:2] = self._amp * np.sign(self._rng.standard_normal(2))
        return replace(targets, com_in_world_m=targets.com_in_world_m + d)

    def __getattr__(self, name):
        return getattr(self._c, name)


def _run(engine: str, duration_s: float, push_axis: str | None, dither_m: float = 0.0) -> dict:
    from wholebody.scenario.runner import TalosRun
    from wholebody.scenario.schema import validate_scenario

    pushes = []
    if push_axis is not None:
        f = [100.0, 0.0, 0.0] if push_axis == "x" else [0.0, 100.0, 0.0]
        pushes = [{"start_s": 0.3, "duration_s": 0.1, "force_n": f, "profile": "rectangle"}]
    sc = validate_scenario({"robot": "talos", "controller": "robust", "duration_s": duration_s,
                            "engine": engine, "pushes": pushes})
    run = TalosRun(sc)
    if dither_m > 0:
        run.controller = _Dither(run.controller, dither_m, seed=3, start=100)
    return run.run_to_end().timeseries


def step_response(ts: dict, axis: int, taps: int) -> np.ndarray:
    """s(n), n < taps: the measured ZMP's answer to a unit CoM-target step (from 0.2 s on)."""
    y = np.diff(ts["zmp_contacts_m"][200:, axis])
    u = np.diff(ts["com_cmd_m"][200:, axis])
    X = np.column_stack([np.concatenate([np.zeros(j), u[:len(u) - j]]) for j in range(taps)])
    h, *_ = np.linalg.lstsq(X[taps:], y[taps:], rcond=None)
    return np.cumsum(h)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="pybullet")
    ap.add_argument("--dither", type=float, default=2e-6, help="dither amplitude [m]")
    ap.add_argument("--taps", type=int, default=80)
    a = ap.parse_args()
    dither = _run(a.engine, 1.6, None, a.dither)
    for i, axis in enumerate(("x", "y")):
        s = step_response(dither, i, a.taps)
        p0, p1 = float(s[0]), float(s[1])
        rho = float(np.exp(np.polyfit(np.arange(9), np.log(np.abs(s[1:10] / p1)), 1)[0]))
        ts = _run(a.engine, 0.45, axis)
        ct = ts["com_cmd_m"][:, i].copy()
        ct[~np.isfinite(ct)] = ct[np.isfinite(ct)][0]
        d_ct = np.diff(ct, prepend=ct[0])
        own = np.convolve(d_ct, np.diff(s, prepend=0.0))[:len(ct)]  # the identified answer (taps samples)
        own_level = np.cumsum(own)
        k0 = 300
        D = (ts["zmp_contacts_m"][:, i] - own_level) - (ts["zmp_contacts_m"][k0 - 1, i] - own_level[k0 - 1])
        g0 = float(D[k0]) / 100.0
        g1 = float(D[k0 + 1] - D[k0]) / 100.0
        print(f"{a.engine} {axis}: P0 {p0:.1f} m/m, P1 {p1:.1f} m/m, rho {rho:.3f}, g0 {1e6 * g0:.1f} um/N, "
              f"g1 {1e6 * g1:.1f} um/N per sample; step response s(0..20) "
              f"{np.round(s[:21], 0).tolist()}; D(0..5) per N [um] {np.round(1e4 * D[k0:k0 + 6], 1).tolist()}", flush=True)


if __name__ == "__main__":
    main()
