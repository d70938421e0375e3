"""--contact-ratios: MuJoCo's walk stances per contact point, beside a free box's creep."""

from __future__ import annotations

import numpy as np

from engine_gaps.library import WALK, library_scenario
from wholebody.analysis.box_creep import box_creep
from wholebody.analysis.creep import heavy_stretches


def contact_ratio_table(scenario: str = WALK, sliding_ratio: float = 0.98) -> None:
    """MuJoCo only: the walk's stances per contact point. After every step the foot-floor contacts
    of the backend (:meth:`MuJoCoBackend.foot_contacts`); per full stance (above 200 N) the contacts
    per sample, the median of the smallest normal force among them, the median and 90th percentile
    of the largest per-contact friction ratio, the fraction of samples with a contact at
    ``sliding_ratio`` or more (sliding at its cone), the sole's displacement over the stance and the
    path it covers on samples with / without such a contact; beside it the free box's creep
    (:func:`box_creep`) at the walk's foot-level ratio 0.13 on a standing foot's load, heavy and
    light (MuJoCo's constraint softness scales with the contact body's inverse inertia), with and
    without noslip."""
    from wholebody.scenario.runner import TalosRun

    run = TalosRun(library_scenario(scenario, "mujoco"))
    backend, step, rec = run.backend, run.backend.step, []

    def recorded_step():
        step()
        rec.append(backend.foot_contacts())

    backend.step = recorded_step
    ts = run.run_to_end().timeseries
    t = ts["time_s"]
    print("| stance (foot, [s]) | contacts per sample | median smallest normal force [N] | largest per-contact ratio: median / 90 % | "
          "samples with a contact at >= 0.98 | sole displacement [mm] | sole path with / without such a contact [mm] |")
    print("|---|---|---|---|---|---|---|")
    for side, a, b in heavy_stretches(ts):
        if b - a < 500:
            continue
        counts, fmin, rmax, sliding = [], [], [], []
        for k in range(a, b):
            pts = rec[k][side]
            counts.append(len(pts))
            fn = np.array([p[3] for p in pts])
            ft = np.array([np.hypot(p[4][0], p[4][1]) for p in pts])
            r = ft / np.maximum(fn, 1e-9)
            fmin.append(fn.min() if fn.size else np.nan)
            rmax.append(r.max() if r.size else np.nan)
            sliding.append(bool(r.size and r.max() >= sliding_ratio))
        sole = ts[f"sole_{side}_m"][a - 1:b, :2]
        step_len = np.hypot(*np.diff(sole, axis=0).T)
        sl = np.array(sliding)
        disp = 1e3 * float(np.hypot(*(sole[-1] - sole[0])))
        u, c = np.unique(counts, return_counts=True)
        print(f"| {side}, {t[a]:.3f}-{t[b - 1]:.3f} | {', '.join(f'{n}: {m}' for n, m in zip(u, c))} | {np.nanmedian(fmin):.0f} | "
              f"{np.nanmedian(rmax):.3f} / {np.nanpercentile(rmax, 90):.3f} | {sl.mean():.3f} | {disp:.3f} | "
              f"{1e3 * step_len[sl].sum():.3f} / {1e3 * step_len[~sl].sum():.3f} |", flush=True)
    print()
    print("| free box (0.2 x 0.13 m) on 441 N (45 kg x g), pushed at 0.13 x 441 N for 0.5 s | creep [mm] |")
    print("|---|---|")
    for name, kw in (("45 kg, impratio 10", {}), ("45 kg, noslip 10", {"noslip": 10}), ("45 kg, impratio 100", {"impratio": 100.0}),
                     ("5 kg pressed down to 441 N", {"mass_kg": 5.0}), ("1 kg pressed down to 441 N", {"mass_kg": 1.0}),
                     ("1 kg pressed down to 441 N, noslip 10", {"mass_kg": 1.0, "noslip": 10})):
        print(f"| {name} | {1e3 * box_creep(0.13, normal_n=45.0 * 9.81, **kw):.4f} |", flush=True)
