"""Quiet standing under simulator-setting variants (docs/contact.md, step 1).

Usage: python scripts/contact_trials.py rigid|robust DURATION_S VARIANT [VARIANT ...]
Variants: default (the SimSettings defaults), old, pg05, cfm, pg05cfm, all, cfmfa, all07 (see V below;
each overrides the defaults). Prints the peak ZMP error (measured - reference, whole run incl. t = 0),
the largest 1 ms ZMP jump, the tangential internal force (mean / end), the load split, friction
ratio, slip and chatter (wholebody/sim/contact_metrics.py).
"""
import sys, json, numpy as np, time
from wholebody.scenario.loader import load_scenario_text
from wholebody.scenario.runner import run_talos_scenario
from wholebody.sim.backend import SimSettings
from wholebody.sim.contact_metrics import contact_metrics, internal_force_n
ctrl = sys.argv[1]; dur = float(sys.argv[2]); variants = sys.argv[3:]
# the step-1 variants keep the settings they were measured with (frictionAnchor off, or on at
# PyBullet's frictionERP 0.2 and contact breaking threshold); "default" is today's SimSettings
# (anchor on, frictionERP 0.005, contact breaking threshold 0.005)
V = {"default": {}, "old": dict(global_cfm=None, friction_anchor=False, position_gain=0.1),
     "pg05": dict(position_gain=0.05, global_cfm=None, friction_anchor=False),
     "cfm": dict(global_cfm=1e-5, friction_anchor=False),
     "pg05cfm": dict(position_gain=0.05, global_cfm=1e-5, friction_anchor=False),
     "all": dict(position_gain=0.05, global_cfm=1e-5, friction_anchor=True, friction_erp=None,
                 contact_breaking_threshold=None),
     "cfmfa": dict(global_cfm=1e-5, friction_anchor=True, friction_erp=None, contact_breaking_threshold=None),
     "all07": dict(position_gain=0.05, global_cfm=1e-5, friction_anchor=True, friction_erp=None,
                   contact_breaking_threshold=None, lateral_friction=0.7)}
for v in variants:
    sc = load_scenario_text(f"robot: talos\ncontroller: {ctrl}\nduration_s: {dur}\n")
    t0=time.time()
    r = run_talos_scenario(sc, sim_settings=SimSettings(**V[v]))
    ts = r.timeseries; s = r.summary
    e = np.abs(ts["zmp_contacts_m"] - ts["zmp_ref_m"])
    k = np.argmax(e.max(axis=1))
    jump = np.abs(np.diff(ts["zmp_contacts_m"], axis=0)).max()
    fi = np.hypot(*internal_force_n(ts["force_left_n"], ts["force_right_n"]).T)
    cm = contact_metrics(ts, 9.81*r.metadata["robot_params"]["mass_kg"], 0.001)
    n=len(fi)
    print(f"{ctrl:6s} {v:8s} peak err x {e[:,0].max()*1e3:6.2f} y {e[:,1].max()*1e3:6.2f} mm at {ts['time_s'][k]:.3f}s; "
          f"after 0.1s {e[100:].max()*1e3:5.2f}; max jump {jump*1e3:5.2f}; int mean/end {fi.mean():6.1f}/{fi[-1]:6.1f} N (1s {fi[min(999,n-1)]:.1f}); "
          f"split {ts['force_left_n'][-1,2]:.0f}/{ts['force_right_n'][-1,2]:.0f}; ratio {cm.peak_friction_ratio:.3f} slip {cm.max_slip_m*1e3:.4f} mm chatter {cm.chatter_fraction:.4f} fell {s['fell']} ({time.time()-t0:.0f}s)", flush=True)
