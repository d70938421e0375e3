"""Capture-step landings with and without PyBullet friction anchors (docs/contact.md, "The landing
bounce with anchors").

Usage: python scripts/contact_landing.py --cases 12 [--sim 'key=value,...']
       python scripts/contact_landing.py --probe [--sim 'key=value,...'] [--force 450]
``--sim``: SimSettings fields overriding the defaults (Python literals), e.g.
'friction_anchor=False' or 'contact_breaking_threshold=None' (PyBullet's 0.02).

``--cases 12``: 0.1 s rectangles of 450 / 475 / 500 / 525 N in +x at the CoM at 0.3 / 0.4 / 0.5 s,
robust, 2.7 s after the push; prints the chatter samples (chatter_fraction x samples) per case and
their total. ``--probe``: the 3 s run of tests/test_closed_loop.py's capture step (push at 0.3 s);
every 4 ms from 40 ms before to 160 ms after the capture step's first impact, per foot the contact
points PyBullet reports: count, the largest tangential distance between the point on the foot and
the point on the floor (how far the foot is from an anchored point's anchor), the smallest
distance along the normal, the normal force; and the samples where a foot that carried > 20 % of
the weight carries < 2 % one sample later. Engine PyBullet, oracle sensing, friction 1.0.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np

from wholebody.scenario.runner import TalosRun
from wholebody.scenario.schema import Scenario
from wholebody.sim.backend import SimSettings


def _scenario(force_n: float, start_s: float, duration_s: float) -> Scenario:
    return Scenario.model_validate({
        "robot": "talos", "controller": "robust", "duration_s": duration_s, "gait": {"type": "stand"},
        "pushes": [{"start_s": start_s, "duration_s": 0.1, "force_n": [force_n, 0.0, 0.0], "profile": "rectangle"}]})


def _points(backend) -> dict[str, list[tuple[float, float, float]]]:
    """Per foot: (tangential foot-to-floor point distance [m], normal distance [m], normal force [N])."""
    p = backend.p
    out: dict[str, list] = {"left": [], "right": []}
    for c in p.getContactPoints(backend.robot, backend.plane, physicsClientId=backend.client):
        side = backend._foot_side_of_link.get(c[3])
        if side is None:
            continue
        d, n = np.subtract(c[5], c[6]), np.asarray(c[7])
        out[side].append((float(np.linalg.norm(d - d.dot(n) * n)), float(c[8]), float(c[9])))
    return out


def run(scenario: Scenario, settings: SimSettings, probe: bool):
    """The run's result, and (``probe``) the per-step contact points."""
    tr = TalosRun(scenario, sim_settings=settings)
    log = []
    try:
        for k in range(tr.n_steps):
            ok = tr.step(k)
            if probe:
                log.append(_points(tr.backend))
            if not ok:
                break
        return tr.result(0.0), log, float(tr.params.mass_kg * tr.settings.gravity_mps2)
    finally:
        tr.close()


def cases(settings: SimSettings) -> None:
    total, per = 0, []
    for start_s in (0.3, 0.4, 0.5):
        for force_n in (450.0, 475.0, 500.0, 525.0):
            r, _, _ = run(_scenario(force_n, start_s, start_s + 2.7), settings, False)
            n = round(r.summary["contact"]["chatter_fraction"] * len(r.timeseries["time_s"]))
            total += n
            per.append(f"{force_n:g} N at {start_s:g} s: {n}{' FELL' if r.summary['fell'] else ''}")
    print(f"chatter samples over 12 capture steps: {total} ({'; '.join(per)})", flush=True)


def probe(settings: SimSettings, force_n: float) -> None:
    r, log, weight_n = run(_scenario(force_n, 0.3, 3.0), settings, True)
    s, ts = r.summary, r.timeseries
    t = ts["time_s"]
    n = round(s["contact"]["chatter_fraction"] * len(t))
    print(f"fell {s['fell']} capture steps {s['capture_steps']} chatter samples {n} contact {s['contact']}")
    fz = {"left": ts["force_left_n"][:, 2], "right": ts["force_right_n"][:, 2]}
    for side, f in fz.items():
        drops = np.where((f[:-1] > 0.2 * weight_n) & (f[1:] < 0.02 * weight_n))[0] + 1
        print(f"{side}: weight drops at {[round(float(t[i]), 3) for i in drops]} s")
    if not s["capture_steps"]:
        return
    swing = s["capture_steps"][0]["swing_side"]
    lift = int(round(s["capture_steps"][0]["lift_off_s"] / (t[1] - t[0])))
    impact = next(k for k in range(lift + 50, len(t)) if fz[swing][k] > 0.05 * weight_n)
    print(f"first impact of the {swing} foot at {t[impact]:.3f} s")
    for k in range(max(impact - 40, 0), min(impact + 160, len(t)), 4):
        cols = []
        for side in ("left", "right"):
            pts = log[k][side]
            cols.append(f"{side[0].upper()} -" if not pts else
                        f"{side[0].upper()} n{len(pts)} off-anchor {max(q[0] for q in pts) * 1e3:5.2f} mm "
                        f"gap {min(q[1] for q in pts) * 1e3:6.2f} mm fn {sum(q[2] for q in pts):5.0f} N")
        print(f"{t[k]:.3f} s  " + " | ".join(cols))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, choices=(12,), default=None)
    ap.add_argument("--probe", action="store_true")
    ap.add_argument("--force", type=float, default=450.0)
    ap.add_argument("--sim", default="")
    a = ap.parse_args()
    settings = replace(SimSettings(), **eval(f"dict({a.sim})"))  # noqa: S307 (typed by hand)
    print(f"settings: friction_anchor {settings.friction_anchor}, friction_erp {settings.friction_erp}, "
          f"contact_breaking_threshold {settings.contact_breaking_threshold}", flush=True)
    if a.probe:
        probe(settings, a.force)
    if a.cases:
        cases(settings)


if __name__ == "__main__":
    main()
