"""Why the H-infinity designs command more x ZMP on MuJoCo than on PyBullet (docs/engines.md,
"The controller comparison on both engines").

Law (6): u = mu - K (phi - x_hat), per axis K = (K_p, K_v); for hinf1 K_x = (90.6, 89.7 s), so
1 mm/s of measured CoM velocity is 90 mm of commanded ZMP. Three measurements:

- default: the compare table's x push (50 N x 0.1 s, alone, at 0.5 s, standing, 1.5 s) per engine
  and controller (and MuJoCo settings variants with ``--mujoco-variants``): the peak, the mean
  measured ZMP - ref during the push, the measured ZMP's chatter (RMS above 20 Hz, dominant
  frequency) during, after and before the push, the law's K_v term;
- ``--loop-gain``: the hinf1 law's loop broken at u, by a dither added to u on the robust
  controller (:func:`loop_gain`): L(f) per engine, at 1 ms sampling (500 Hz = Nyquist);
- ``--compare``: scripts/scenarios/compare_controllers.yaml per engine and with MuJoCo kv 500.

    python scripts/hinf_engine_gap.py --mujoco-variants
    python scripts/hinf_engine_gap.py --loop-gain --amplitudes-mm 1,5,20 --mujoco-variants
    python scripts/hinf_engine_gap.py --compare --controllers hinf1,hinf2,hinf3,hinf4,robust
"""

from __future__ import annotations

import argparse

import numpy as np

SCENARIO = """
robot: talos
controller: {controller}
engine: {engine}
duration_s: 1.5
gait: {{type: stand}}
pushes:
  - {{start_s: 0.5, duration_s: 0.1, force_n: [50.0, 0.0, 0.0], profile: rectangle}}
"""
PUSH_END_S = 0.6


class _RecordingLaw:
    """The controller's tracking law, every ``zmp_command`` call recorded; ``dither(j)`` (x, m)
    is added to the j-th call's u (the loop broken at u for :func:`loop_gain`)."""

    def __init__(self, law, dither=None) -> None:
        self._law = law
        self.rows: list[tuple] = []
        self._dither = dither

    def zmp_command(self, mu, phi, x_hat):
        u = np.array(self._law.zmp_command(mu, phi, x_hat), dtype=float)
        if self._dither is not None:
            u[0] += self._dither(len(self.rows))
        self.rows.append((np.array(mu, dtype=float)[:2].copy(), np.array(phi, dtype=float).copy(),
                          np.array(x_hat, dtype=float).copy(), np.array(u, dtype=float)[:2].copy()))
        return u

    def __getattr__(self, name):
        return getattr(self._law, name)


def _band_rms(x: np.ndarray, dt_s: float, lo_hz: float) -> float:
    """RMS of the part of ``x`` above ``lo_hz`` (FFT over the window)."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    X = np.fft.rfft(x)
    X[np.fft.rfftfreq(len(x), dt_s) < lo_hz] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(X, len(x)) ** 2)))


def _dominant_hz(x: np.ndarray, dt_s: float, lo_hz: float) -> float:
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(len(x))))
    f = np.fft.rfftfreq(len(x), dt_s)
    spec[f < lo_hz] = 0.0
    return float(f[int(np.argmax(spec))])


CHATTER_HZ = 20.0
"""The measured ZMP above this is the loop's chatter (the push response and the LIPM are below)."""
PUSH = (510, 600)
AFTER = (600, 1000)
QUIET = (200, 500)


def measure(controller: str, engine: str, sim_overrides: dict | None = None) -> dict:
    """The x push (:data:`SCENARIO`) on one engine: the summary's peak, the mean measured ZMP - ref
    during the push, the measured ZMP's chatter (RMS above :data:`CHATTER_HZ`, dominant frequency)
    during the push, after it and before it, and the tracking law's K_v term peak during the push.
    ``sim_overrides``: fields of the engine's settings (e.g. MuJoCo's ``contact_solref``)."""
    from dataclasses import replace

    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun
    from wholebody.sim.engines import default_settings

    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
    run = TalosRun(load_scenario_text(SCENARIO.format(controller=controller, engine=engine)), sim_settings=settings)
    law = _RecordingLaw(run.controller.law)
    run.controller.law = law
    result = run.run_to_end()
    dt = run.dt
    K = np.array(run.controller.design.law.K_x)
    phi = np.array([r[1][0] for r in law.rows])
    xh = np.array([r[2][0] for r in law.rows])
    vel_term = K[1] * (xh[:, 1] - phi[:, 1])  # call j: after step j
    s = result.summary
    ts = result.timeseries
    e = ts["zmp_contacts_m"][:, 0] - ts["zmp_ref_m"][:, 0]
    out = {"controller": controller, "engine": engine, "fell": s["fell"],
           "peak_x_sigma": s["zmp"]["x"]["peak_error_m"] / s["zmp"]["x"]["sigma_m"],
           "peak_x_mm": 1e3 * s["zmp"]["x"]["peak_error_m"],
           "push_mean_mm": 1e3 * float(np.mean(e[PUSH[0]:PUSH[1]])),  # the push-balancing ZMP F h / (m g) plus the offset
           "peak_vel_term_mm": 1e3 * float(np.max(np.abs(vel_term[PUSH[0]:PUSH[1]])))}
    for name, (a, b) in (("push", PUSH), ("after", AFTER), ("quiet", QUIET)):
        out[f"{name}_chatter_mm"] = 1e3 * _band_rms(e[a:b], dt, CHATTER_HZ)
        out[f"{name}_hz"] = _dominant_hz(e[a:b], dt, CHATTER_HZ)
    return out


MUJOCO_VARIANTS = {
    "solref 0.003, solimp 0.95-0.99": {"contact_solref": (0.003, 1.0), "contact_solimp": (0.95, 0.99, 0.001, 0.5, 2.0)},
    "kv 2e3": {"servo_damping_nms": 2.0e3},
    "kv 500": {"servo_damping_nms": 500.0},
}
"""MuJoCo contact / servo settings of docs/engines.md's settings table, to see which one moves the chatter."""

LOCK_IN = (390, 990)
"""Law calls over which the dither response is fitted (600 samples: whole periods of 2 to 20 ms)."""


def loop_gain(engine: str, period_samples: int, amplitude_m: float = 0.005, controller: str = "robust",
              design: str = "hinf1", sim_overrides: dict | None = None) -> dict:
    """The H-infinity law's loop, broken at u, measured on the robust controller (K_v 0.6 s, 150x
    below hinf1's: its own loop is nearly open): a sinusoid of ``period_samples`` (1 ms samples)
    and ``amplitude_m`` is added to u (x), standing, no push, 1 s; the response of the measured CoM
    state x_hat that the law reads is fitted by lock-in over :data:`LOCK_IN`. The law ``design``
    would add K_p dx + K_v dv to u, so its loop transfer is L = (K_p X_p + K_v X_v) / D; the
    closed loop 1 / (1 - L) is unstable where L = 1 (at 500 Hz, period 2, L is real); L includes the
    loop's one-sample delay between the x_hat a call reads and the u it returns."""
    from wholebody.body.model import load_robot_model
    from wholebody.control.robust import design_gains
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    from dataclasses import replace

    from wholebody.sim.engines import default_settings

    w = 2.0 * np.pi / period_samples
    settings = replace(default_settings(engine, 0.001), **sim_overrides) if sim_overrides else None
    run = TalosRun(load_scenario_text(SCENARIO.format(controller=controller, engine=engine).split("pushes:")[0]
                                      .replace("duration_s: 1.5", "duration_s: 1.0")), sim_settings=settings)
    law = _RecordingLaw(run.controller.law, dither=lambda j: amplitude_m * np.cos(w * j) if j >= 200 else 0.0)
    run.controller.law = law
    try:
        for k in range(run.n_steps):
            if not run.step(k):
                break
    finally:
        run.close()
    a, b = LOCK_IN
    j = np.arange(a, b)
    basis = np.exp(-1j * w * j)
    def phasor(x):
        x = np.asarray(x, dtype=float)[a:b]
        return 2.0 * np.mean((x - x.mean()) * basis)
    # the dither of call j acts from the next step on; x_hat of call j + 1 sees it first
    xp = phasor([r[2][0][0] for r in law.rows[1:]] + [np.nan])
    xv = phasor([r[2][0][1] for r in law.rows[1:]] + [np.nan])
    d = amplitude_m  # phasor of amplitude_m cos(w j)
    K = design_gains(design, load_robot_model("talos").robot_params()).law.K_x
    # the fit aligns x_hat of call j + 1 with the dither of call j; in the loop u of call j + 1 is
    # computed from that x_hat: the loop holds that one-sample delay, exp(-i w)
    L = (K[0] * xp + K[1] * xv) / d * np.exp(-1j * w)
    return {"engine": engine, "hz": 1000.0 / period_samples, "xp_per_u": abs(xp) / d, "xv_per_u": abs(xv) / d,
            "L_abs": abs(L), "L_deg": float(np.degrees(np.angle(L))), "L_real": float(L.real)}


def compare(controllers: str, engines: str) -> None:
    """The compare table's fields (peak / sigma x and y, min margin, fell) of
    ``scripts/scenarios/compare_controllers.yaml`` per engine and MuJoCo variant."""
    from pathlib import Path

    from wholebody.scenario.loader import load_scenario
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario, with_engine
    from dataclasses import replace as dc_replace
    from wholebody.sim.engines import default_settings

    sc = load_scenario(Path(__file__).resolve().parent / "scenarios" / "compare_controllers.yaml")
    print("| controller | engine | settings | fell | peak x / sigma | peak y / sigma | min margin [mm] |")
    print("|---|---|---|---|---|---|---|")
    variants = [(e.strip(), "default", None) for e in engines.split(",")] + [("mujoco", "kv 500", MUJOCO_VARIANTS["kv 500"])]
    for c in controllers.split(","):
        for e, name, ov in variants:
            settings = dc_replace(default_settings(e, 0.001), **ov) if ov else None
            data = with_engine(sc, e).model_dump(mode="json", exclude_none=True)
            data["controller"] = c.strip()
            s = run_scenario(validate_scenario(data), sim_settings=settings).summary
            z = s["zmp"]
            print(f"| {c.strip()} | {e} | {name} | {'yes' if s['fell'] else 'no'} | "
                  f"{z['x']['peak_error_m'] / z['x']['sigma_m']:.3f} | {z['y']['peak_error_m'] / z['y']['sigma_m']:.3f} | "
                  f"{1e3 * s['min_support_margin_m']:.1f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controllers", default="hinf1,robust")
    ap.add_argument("--engines", default="pybullet,mujoco")
    ap.add_argument("--mujoco-variants", action="store_true", help="also MuJoCo with MUJOCO_VARIANTS' settings")
    ap.add_argument("--loop-gain", action="store_true", help="the hinf1 loop broken at u, per engine (loop_gain)")
    ap.add_argument("--periods", default="2,3,4,6,8,10,20", help="dither periods [samples] for --loop-gain")
    ap.add_argument("--amplitudes-mm", default="5", help="dither amplitudes [mm] for --loop-gain")
    ap.add_argument("--compare", action="store_true",
                    help="scripts/scenarios/compare_controllers.yaml (both pushes, 4 s) per engine and MuJoCo variant")
    args = ap.parse_args()
    if args.compare:
        compare(args.controllers, args.engines)
        return
    if args.loop_gain:
        print("| engine | settings | dither [mm] | f [Hz] | abs(X_p / D) [m/m] | abs(X_v / D) [1/s] | abs(L) hinf1 | arg L [deg] | Re L |")
        print("|---|---|---|---|---|---|---|---|---|")
        variants = [(e.strip(), "default", None) for e in args.engines.split(",")]
        if args.mujoco_variants:
            variants += [("mujoco", "kv 500", MUJOCO_VARIANTS["kv 500"])]
        for e, name, ov in variants:
            for amp in args.amplitudes_mm.split(","):
                for p in args.periods.split(","):
                    r = loop_gain(e, int(p), 1e-3 * float(amp), sim_overrides=ov)
                    print(f"| {r['engine']} | {name} | {float(amp):g} | {r['hz']:.0f} | {r['xp_per_u']:.2e} | {r['xv_per_u']:.2e} | "
                          f"{r['L_abs']:.2f} | {r['L_deg']:.0f} | {r['L_real']:.2f} |", flush=True)
        return
    print("| controller | engine | settings | fell | peak abs(ZMP - ref) / sigma_x [mm] | mean ZMP - ref during the push [mm] | "
          "chatter RMS during the push [mm] (dominant Hz) | after [mm] (Hz) | before [mm] (Hz) | K_v term peak [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    variants = [(c.strip(), e.strip(), "default", None) for c in args.controllers.split(",") for e in args.engines.split(",")]
    if args.mujoco_variants:
        variants += [(c.strip(), "mujoco", name, ov) for c in args.controllers.split(",") for name, ov in MUJOCO_VARIANTS.items()]
    for c, e, name, ov in variants:
        r = measure(c, e, ov)
        print(f"| {c} | {e} | {name} | {'yes' if r['fell'] else 'no'} | {r['peak_x_sigma']:.3f} ({r['peak_x_mm']:.1f}) | {r['push_mean_mm']:.1f} | "
              f"{r['push_chatter_mm']:.2f} ({r['push_hz']:.0f}) | {r['after_chatter_mm']:.2f} ({r['after_hz']:.0f}) | "
              f"{r['quiet_chatter_mm']:.2f} ({r['quiet_hz']:.0f}) | {r['peak_vel_term_mm']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
