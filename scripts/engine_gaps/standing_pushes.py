"""--inside-check, --survival-scan: the bisections' standing cases, "ZMP strictly inside" and survival."""

from __future__ import annotations

import numpy as np

from wholebody.analysis.zmp_jumps import planar_jumps, running_median


def standing_push(profile: str, direction_deg: float, magnitude: float) -> dict:
    """The bisections' standing push along ``direction_deg``: ``profile`` "worst_case", the push (16)
    of ``magnitude`` gamma(theta) from 0.3 s; otherwise a 0.1 s push of ``magnitude`` N at 1.0 s
    with that profile."""
    if profile == "worst_case":
        return {"start_s": 0.3, "profile": "worst_case", "direction_deg": float(direction_deg), "energy_gamma": float(magnitude)}
    a = np.radians(direction_deg)
    return {"start_s": 1.0, "duration_s": 0.1, "profile": profile,
            "force_n": [float(magnitude * np.cos(a)), float(magnitude * np.sin(a)), 0.0]}


def inside_check(engine: str, profile: str, direction_deg: float, magnitude: float) -> dict:
    """The bisections' standing case (robust; a 0.1 s rectangle of ``magnitude`` N at 1.0 s, 3 s
    run, or the worst case (16) of ``magnitude`` gamma(theta) from 0.3 s, 4 s run) on one engine:
    the samples whose support margin is <= 0 (what fails "ZMP strictly inside"), how many of them
    lie within 3 samples of a one-sample ZMP jump, the min margin, and the min margin of the
    :data:`MEDIAN_SAMPLES` running median of the margin."""
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    duration = 4.0 if profile == "worst_case" else 3.0
    data = {"robot": "talos", "controller": "robust", "duration_s": duration, "gait": {"type": "stand"},
            "pushes": [standing_push(profile, direction_deg, magnitude)], "engine": engine}
    ts = run_scenario(validate_scenario(data)).timeseries
    margin = ts["support_margin_m"]
    jumps = planar_jumps(ts["zmp_contacts_m"])
    bad = np.flatnonzero(margin <= 0.0)
    near = int(sum(np.any(np.abs(jumps - k) <= 3) for k in bad))
    return {"bad": int(bad.size), "bad_at_jump": near, "jumps": int(jumps.size),
            "min_margin_mm": 1e3 * float(np.nanmin(margin)), "median_min_margin_mm": 1e3 * float(np.nanmin(running_median(margin)))}


def inside_table(engines: list[str], cases: list[str]) -> None:
    print("| push | engine | samples with margin <= 0 (of them within 3 samples of a CoP jump) | one-sample ZMP jumps > 10 mm | "
          "min margin [mm] | 11 ms running median: min margin [mm] |")
    print("|---|---|---|---|---|---|")
    for case in cases:
        profile, direction, magnitude = case.split(":")
        for engine in engines:
            r = inside_check(engine, profile, float(direction), float(magnitude))
            unit = "gamma" if profile == "worst_case" else "N"
            print(f"| {profile} {direction} deg {magnitude} {unit} | {engine} | {r['bad']} ({r['bad_at_jump']}) | {r['jumps']} | "
                  f"{r['min_margin_mm']:.1f} | {r['median_min_margin_mm']:.1f} |", flush=True)


def survival_scan_table(engines: list[str], direction_deg: float, forces_n: list[float], no_anchor: bool = False,
                        profile: str = "rectangle") -> None:
    """The bisections' standing rectangle case (robust, 0.1 s at 1.0 s, 3 s run) at each force, per
    engine (and PyBullet with friction anchors off): fell or not (and when), and the capture steps
    taken (count, last touchdown). ``profile`` "worst_case": the worst-case bisection's case instead
    (the push (16) of ``forces_n`` read as energy_gamma in gamma(theta), from 0.3 s, 8 s runs)."""
    from wholebody.scenario.runner import run_scenario
    from wholebody.scenario.schema import validate_scenario

    runs = [(e, e, None) for e in engines] + ([("pybullet", "pybullet, anchors off", {"friction_anchor": False})] if no_anchor else [])
    head = "energy [gamma]" if profile == "worst_case" else "force [N]"
    print(f"| {head} at {direction_deg:g} deg | " + " | ".join(f"{n}: fell (capture steps, last touchdown [s])" for _, n, _ in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for f in forces_n:
        cells = []
        for engine, _, sim in runs:
            push = standing_push("worst_case" if profile == "worst_case" else "rectangle", direction_deg, f)
            data = {"robot": "talos", "controller": "robust", "duration_s": 8.0 if profile == "worst_case" else 3.0,
                    "gait": {"type": "stand"}, "engine": engine, "pushes": [push]}
            if sim:
                data["sim"] = sim
            s = run_scenario(validate_scenario(data)).summary
            steps = s["capture_steps"]
            last = f"{steps[-1]['touchdown_s']:.3f}" if steps else "-"
            fell = f"yes at {s['fall_time_s']:.2f} s" if s["fell"] and s["fall_time_s"] is not None else ("yes" if s["fell"] else "no")
            cells.append(f"{fell} ({len(steps)}, {last})")
        print(f"| {f:g} | " + " | ".join(cells) + " |", flush=True)
