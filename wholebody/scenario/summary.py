"""The run summary (``wholebody run --json``) computed from the recorded time series.

Fields (issue 3, kept by later stages):
- ``controller_options``: the options the controller ran with (the scenario's
  ``controller_options`` merged with a ``run_scenario(..., controller_options=...)`` keyword,
  the keyword winning per key; ``{}`` for none: every other option at its default);
- ``robot``, ``controller``, ``duration_s``, ``simulated_s`` (shorter after a fall), ``seed``;
- ``fell``, ``fall_time_s`` (null if none), ``fall_reason``;
- ``zmp_left_support``: the measured ZMP (contact points) ever came within
  :data:`~wholebody.sim.support.EDGE_TOLERANCE_M` of the support polygon's edge or left it
  (or no foot touched the floor), before any fall;
- ``min_support_margin_m``: smallest signed margin (> 0 inside) before any fall;
- ``zmp``: per axis ``peak_error_m`` = max |measured ZMP - reference ZMP|, ``sigma_m``,
  ``lipm_peak_error_m`` (same push on the LIPM; null here, the closed-loop stage fills it)
  and ``commanded_vs_measured_rms_m`` (null without a ZMP command);
- ``pushes``: per push ``impulse_ns`` (norm of sum f T), ``energy_l2`` (the paper's
  (sum ||f[k]||^2)^(1/2)), ``peak_force_n``, ``lipm_equivalent_scale`` = z_point / z_CoM at
  onset and the LIPM-equivalent energy and peak force;
- ``zmp_methods_rms_diff_m`` (contact points vs ankle F/T, whole run while both feet carry
  load... i.e. wherever both are defined) and ``zmp_methods_rms_diff_pushes_m`` (push windows
  plus 0.5 s), ``zmp_methods_max_diff_m``;
- ``base_drift_m``, ``max_foot_tilt_rad``, ``foot_lifted``, ``max_trunk_tilt_rad``;
- ``final_trunk_tilt_rad`` and ``upright_at_end`` (no fall and final trunk tilt below
  :data:`UPRIGHT_TILT_RAD`): a rigid Talos pushed near its limit can linger tipped for seconds
  before falling (a 402 N CoM push in x fell at 3.1 s), so a short run without a fall is not
  proof of survival;
- ``contact`` (Talos runs, issue 10; the runner fills it): ``peak_friction_ratio``,
  ``peak_internal_force_n``, ``max_slip_m``, ``chatter_fraction``
  (:mod:`wholebody.sim.contact_metrics`) and the floor ``friction`` they hold for;
- ``sim`` (Talos runs): ``{friction_anchor, friction_erp, contact_breaking_threshold}``, the
  PyBullet friction-anchor settings the run used (anchors on by default, the scenario key
  ``sim: {friction_anchor: false}`` opts out; docs/contact.md "Standing slip"); null on MuJoCo;
- ``realtime_factor`` = simulated time / wall time of the loop (the only field that differs
  between two identical runs).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ..disturbances import energy_l2, impulse_ns
from ..sim.support import EDGE_TOLERANCE_M, LIFT_THRESHOLD_M, TILT_THRESHOLD_RAD

PUSH_WINDOW_TAIL_S = 0.5
UPRIGHT_TILT_RAD = 0.05
NONDETERMINISTIC_FIELDS = ("realtime_factor",)


def _f(x: Any) -> float | None:
    """JSON-friendly float (None for NaN / None)."""
    if x is None:
        return None
    x = float(x)
    return None if math.isnan(x) else x


def build_summary(*, scenario: Any, params: Any, timeseries: dict, pushes: list, fall: Any, wall_s: float,
                  dt_s: float, onset_points: dict, com_height_m: float, controller_has_zmp_cmd: bool) -> dict:
    ts = timeseries
    t = ts["time_s"]
    n = len(t)
    valid = np.ones(n, dtype=bool) if not fall.fell else t < fall.time_s + 1e-12
    zmp = ts["zmp_contacts_m"][valid]
    ref = ts["zmp_ref_m"][valid]
    margin = ts["support_margin_m"][valid]
    err = np.abs(zmp - ref)
    zmp_axes = {}
    for i, axis in enumerate("xy"):
        cmd_rms = None
        if controller_has_zmp_cmd:
            cmd = ts["zmp_cmd_m"][valid][:, i]
            d = zmp[:, i] - cmd
            d = d[np.isfinite(d)]
            cmd_rms = _f(np.sqrt(np.mean(d * d))) if d.size else None
        e = err[:, i]
        zmp_axes[axis] = {
            "peak_error_m": _f(np.nanmax(e)) if np.any(np.isfinite(e)) else None,
            "sigma_m": float(params.sigma(axis)),
            "lipm_peak_error_m": None,
            "commanded_vs_measured_rms_m": cmd_rms,
        }
    finite_margin = margin[np.isfinite(margin)]
    left_support = bool(finite_margin.size < margin.size or
                        (finite_margin.size and finite_margin.min() < EDGE_TOLERANCE_M))
    diff = ts["zmp_contacts_m"] - ts["zmp_ft_m"]
    dn = np.hypot(diff[:, 0], diff[:, 1])
    ok = valid & np.isfinite(dn)
    in_push = np.zeros(n, dtype=bool)
    push_rows = []
    for rp in pushes:
        prof = rp.push.profile
        in_push |= (t >= prof.start_s) & (t < prof.end_s + PUSH_WINDOW_TAIL_S)
        point = onset_points.get(rp.index)
        scale = float(point[2] / com_height_m) if point is not None else None
        row = push_summary(rp, dt_s, scale, applied=point is not None)
        push_rows.append(row)

    def rms(mask: np.ndarray) -> float | None:
        m = mask & ok
        return _f(np.sqrt(np.mean(dn[m] ** 2))) if m.any() else None

    q = ts["q_pin"]
    tilt = np.maximum(ts["foot_tilt_left_rad"], ts["foot_tilt_right_rad"])[valid]
    lift = np.maximum(ts["foot_lift_left_m"], ts["foot_lift_right_m"])[valid]
    simulated = float(t[-1]) if n else 0.0
    return {
        "robot": scenario.robot,
        "controller": scenario.controller,
        "engine": scenario.engine,
        "duration_s": float(scenario.duration_s),
        "simulated_s": simulated,
        "seed": int(scenario.seed),
        "fell": bool(fall.fell),
        "fall_time_s": _f(fall.time_s),
        "fall_reason": fall.reason,
        "zmp_left_support": left_support,
        "min_support_margin_m": _f(finite_margin.min()) if finite_margin.size else None,
        "zmp": zmp_axes,
        "pushes": push_rows,
        "zmp_methods_rms_diff_m": rms(np.ones(n, dtype=bool)),
        "zmp_methods_rms_diff_pushes_m": rms(in_push),
        "zmp_methods_max_diff_m": _f(dn[ok].max()) if ok.any() else None,
        "base_drift_m": float(np.linalg.norm(q[-1, :3] - q[0, :3])) if n else 0.0,
        "max_foot_tilt_rad": _f(tilt.max()) if tilt.size else None,
        "foot_lifted": bool(tilt.size and (tilt.max() > TILT_THRESHOLD_RAD or lift.max() > LIFT_THRESHOLD_M)),
        "max_trunk_tilt_rad": _f(fall.max_trunk_tilt_rad),
        "final_trunk_tilt_rad": _f(ts["trunk_tilt_rad"][-1]) if n else None,
        "upright_at_end": bool(n and not fall.fell and ts["trunk_tilt_rad"][-1] < UPRIGHT_TILT_RAD),
        "realtime_factor": simulated / wall_s if wall_s > 0 else None,
        **realism_fields(scenario),
    }


def realism_fields(scenario: Any) -> dict:
    """Issue 12: the sensing profile, model error and payload the run used (the realism keys of
    the scenario, defaults written out)."""
    sensing = getattr(scenario, "sensing", None)
    if sensing is None:
        return {}
    noise = sensing.noise if isinstance(sensing.noise, str) else sensing.noise.model_dump(mode="json", exclude_none=True)
    return {
        "sensing": {"estimator": sensing.estimator, "noise": noise, "delay_ms": int(sensing.delay_ms)},
        "model_error": scenario.model_error.model_dump(mode="json"),
        "payload": scenario.payload.model_dump(mode="json"),
    }


def format_realism(summary: dict) -> str | None:
    """The verdict's sensing line (None when a summary predates the realism keys)."""
    s = summary.get("sensing")
    if s is None:
        return None
    noise = s["noise"] if isinstance(s["noise"], str) else ", ".join(f"{k} {v:g}" for k, v in s["noise"].items())
    me, pl = summary["model_error"], summary["payload"]
    line = f"  sensing              {s['estimator']}, noise {noise}, delay {s['delay_ms']} ms"
    if (me["mass_scale"], me["com_height_scale"], tuple(me["com_offset_m"])) != (1.0, 1.0, (0.0, 0.0)):
        line += (f"; model error mass x{me['mass_scale']:g}, height x{me['com_height_scale']:g}, CoM offset "
                 f"[{me['com_offset_m'][0] * 1e3:+.1f}, {me['com_offset_m'][1] * 1e3:+.1f}] mm")
    if pl["mass_kg"] > 0.0:
        line += f"; payload {pl['mass_kg']:g} kg at {pl['offset_m']} m"
    est = summary.get("estimation") or {}
    if est.get("com_rms_error_m") is not None:
        line += (f"\n  estimation error     CoM {1e3 * max(est['com_rms_error_m']):.2f} mm, CoM velocity "
                 f"{1e3 * max(est['com_vel_rms_error_mps']):.2f} mm/s, ZMP {1e3 * max(est['zmp_rms_error_m']):.2f} mm RMS")
    return line


def format_summary(summary: dict) -> str:
    """A short human-readable verdict table."""
    lines = [f"robot {summary['robot']}  controller {summary['controller']}  engine {summary.get('engine', 'pybullet')}  "
             f"duration {summary['duration_s']:g} s (simulated {summary['simulated_s']:.3f} s)"]
    fell = "yes at %.3f s (%s)" % (summary["fall_time_s"], summary["fall_reason"]) if summary["fell"] else "no"
    lines.append(f"  fell                 {fell}")
    m = summary["min_support_margin_m"]
    lines.append(f"  ZMP left support     {'yes' if summary['zmp_left_support'] else 'no'}"
                 f"   (min margin {'n/a' if m is None else f'{m * 1000:.2f} mm'})")
    for axis in "xy":
        z = summary["zmp"][axis]
        pe = z["peak_error_m"]
        ratio = "n/a" if pe is None else f"{pe / z['sigma_m']:.3f}"
        pe_s = "n/a" if pe is None else f"{pe * 1000:.2f} mm"
        lines.append(f"  ZMP peak error {axis}     {pe_s}  = {ratio} sigma (sigma {z['sigma_m'] * 1000:.1f} mm)")
    options = summary.get("controller_options") or {}
    if options:
        shown = ", ".join(f"{k}={json.dumps(v)}" for k, v in sorted(options.items()))
        lines.insert(1, f"  controller options   {shown}")
    realism = format_realism(summary)
    if realism is not None:
        lines.append(realism)
    d = summary["zmp_methods_rms_diff_m"]
    lines.append(f"  ZMP contacts vs F/T  {'n/a' if d is None else f'{d * 1000:.3f} mm RMS'}")
    for st in summary.get("capture_steps") or []:
        lines.append(f"  capture step         {st['swing_side']} foot at {st['lift_off_s']:.3f} s, down at "
                     f"{st['touchdown_s']:.3f} s on x {st['landing_xy_m'][0]:+.3f} m")
    for p in summary["pushes"]:
        lines.append(f"  push {p['index']}: {p['profile']} at {p['link'] or 'CoM'} peak {p['peak_force_n']:.1f} N, "
                     f"impulse {p['impulse_ns']:.2f} N s, energy {p['energy_l2']:.1f}")
        frac = p.get("energy_delivered_fraction")
        if frac is not None and frac < 0.99:
            lines.append(f"    warning: the run ended before push {p['index']} did: "
                         f"{frac:.1%} of its requested energy delivered")
    c = summary.get("contact")
    if c:
        def num(v: Any, fmt: str, scale: float = 1.0) -> str:
            return "n/a" if v is None else format(v * scale, fmt)
        lines.append(f"  contact              friction ratio {num(c['peak_friction_ratio'], '.3f')} "
                     f"(floor {c['friction']:g}), internal force {num(c['peak_internal_force_n'], '.1f')} N, "
                     f"slip {num(c['max_slip_m'], '.3f', 1e3)} mm, chatter {c['chatter_fraction']:.4f}")
    sim = summary.get("sim")
    if sim:
        erp, cbt = sim["friction_erp"], sim.get("contact_breaking_threshold")
        anchors = (f"on (the default; frictionERP {'PyBullet default' if erp is None else format(erp, 'g')}, "
                   f"contactBreakingThreshold {'PyBullet default' if cbt is None else format(cbt, 'g')})"
                   if sim["friction_anchor"] else "off (opted out)")
        lines.append(f"  sim                  PyBullet friction anchors {anchors}")
    rtf = summary["realtime_factor"]
    lines.append(f"  real-time factor     {'n/a' if rtf is None else f'{rtf:.2f}'}")
    return "\n".join(lines)


def push_summary(rp: Any, dt_s: float, scale: float | None, applied: bool) -> dict:
    """One entry of the summary's ``pushes`` list for a resolved push ``rp``.

    ``scale`` is the LIPM-equivalent factor z_point / z_CoM (None if the push never met the
    robot); the energy is the paper's l2 norm of the 1 ms samples actually applied in the run.
    """
    prof = rp.push.profile
    s = rp.samples_n
    imp = impulse_ns(s, dt_s)
    norms = np.linalg.norm(s, axis=1)
    peak = float(norms.max()) if len(norms) else 0.0
    e2 = energy_l2(s)
    row = {
        "index": rp.index,
        "profile": rp.spec.profile,
        "link": rp.spec.link,
        "start_s": float(prof.start_s),
        "duration_s": float(prof.end_s - prof.start_s),
        "peak_force_n": peak,
        "impulse_ns": float(np.linalg.norm(imp)),
        "impulse_vector_ns": [float(x) for x in imp],
        "energy_l2": e2,
        "lipm_equivalent_scale": scale,
        "lipm_equivalent_energy_l2": None if scale is None else e2 * scale,
        "lipm_equivalent_peak_force_n": None if scale is None else peak * scale,
        "applied": applied,
    }
    if rp.spec.energy_gamma is not None:
        delivered = e2 * (scale if scale is not None else 1.0)
        row.update(axis=rp.spec.axis, direction_deg=rp.spec.direction_deg,  # gamma(theta) with a direction
                   energy_gamma=rp.spec.energy_gamma, gamma_certified=rp.gamma_certified,
                   energy_target_l2=rp.energy_target_l2,
                   # < 1 when the run (or a fall) ended before the push did: a worst case (16)
                   # puts its energy at its end, so a cut push is a much weaker push
                   energy_delivered_fraction=(float(delivered / rp.energy_target_l2)
                                              if rp.energy_target_l2 else None))
    return row
