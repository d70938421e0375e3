"""The per-step fast paths give the same numbers as the array code they replaced (issue 11,
speed): MuJoCo foot contacts and ankle F/T wrench, the float signed margin, and the
controller's cached planned polygons. Exact equality (==): the fast paths do the same float
operations in the same order; a tolerance would hide a reordering. One exception, stated where
it is tested: the ankle F/T wrench (recorded only, never fed back) sums its 3x3 products on
floats, which BLAS may fuse differently (<= 1e-9 N, N m)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wholebody.gait.support_region import _signed_margin, signed_margin
from wholebody.sim.zmp import foot_contact_wrench


def _contacts_reference(b):
    """foot_contacts as written before (one MjContact wrapper per contact)."""
    out = {"left": [], "right": []}
    w = np.zeros(6)
    d = b.d
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        if g1 == b.floor_geom:
            g, sign = g2, 1.0
        elif g2 == b.floor_geom:
            g, sign = g1, -1.0
        else:
            continue
        side = b._foot_side_of_geom.get(g)
        if side is None:
            continue
        b.mujoco.mj_contactForce(b.m, d, i, w)
        fr = c.frame
        fn, t1, t2 = float(w[0]), float(w[1]), float(w[2])
        f = (sign * (fn * fr[0] + t1 * fr[3] + t2 * fr[6]), sign * (fn * fr[1] + t1 * fr[4] + t2 * fr[7]),
             sign * (fn * fr[2] + t1 * fr[5] + t2 * fr[8]))
        out[side].append((float(c.pos[0]), float(c.pos[1]), float(c.pos[2]), fn, f))
    return out


def _wrench_reference(b, side):
    """ankle_floor_wrench as written before (numpy arrays, np.cross)."""
    d = b.d
    site = b._site[side]
    R = d.site_xmat[site].reshape(3, 3)
    fa, ta = b._force_adr[side], b._torque_adr[side]
    Fs, Ms, r = R @ d.sensordata[fa:fa + 3], R @ d.sensordata[ta:ta + 3], d.site_xpos[site]
    body, mass = b.foot_body[side], b._foot_mass[side]
    if b.settings.ft_foot_inertia:
        acc = np.zeros(6)
        b.mujoco.mj_objectAcceleration(b.m, d, b.mujoco.mjtObj.mjOBJ_BODY, body, acc, 0)
        specific = acc[3:]
        Ri = d.ximat[body].reshape(3, 3)
        I_world = Ri @ (b.m.body_inertia[body][:, None] * Ri.T)
        w = d.cvel[body][:3]
        dH = I_world @ acc[:3] + np.cross(w, I_world @ w)
    else:
        specific, dH = np.array([0.0, 0.0, b.settings.gravity_mps2]), np.zeros(3)
    force = -Fs + mass * specific
    moment = -Ms + np.cross(d.xipos[body] - r, mass * specific) + dH
    return tuple(force.tolist()), tuple(moment.tolist()), tuple(r.tolist())


@pytest.mark.parametrize("foot_inertia", [True, False])
def test_mujoco_contacts_wrench_and_push_equal_the_array_code(foot_inertia):
    pytest.importorskip("mujoco")
    from dataclasses import replace

    from wholebody.body.model import load_robot_model
    from wholebody.sim.engines import default_settings
    from wholebody.sim.mujoco_backend import MuJoCoBackend

    model = load_robot_model("talos")
    settings = replace(default_settings("mujoco", 1e-3), ft_foot_inertia=foot_inertia)
    b = MuJoCoBackend(model, model.half_sitting, settings)
    checked, worst = 0, 0.0
    for k in range(300):
        if 100 <= k < 200:  # a push: the feet roll, the foot inertia terms are not zero
            before = b.d.xfrc_applied[b.root_body].copy()
            f, p = np.array([30.0, -80.0, 5.0]), b.d.xipos[b.root_body] + np.array([0.01, 0.02, 0.1])
            b.apply_force(f, p)
            lever = p - b.d.xipos[b.root_body]
            assert np.array_equal(b.d.xfrc_applied[b.root_body], before + np.concatenate([f, np.cross(lever, f)]))
        b.step()
        if k % 10 == 0:
            assert b.foot_contacts() == _contacts_reference(b)
            # the one-pass per-foot sums equal foot_contact_wrench over the point lists (==)
            assert b.foot_contact_wrenches() == {s: foot_contact_wrench(p) for s, p in b.foot_contacts().items()}
            for side in ("left", "right"):
                # the wrench's 3x3 products are summed on floats (numpy's BLAS may fuse them): the
                # same wrench to the last bits; the F/T ZMP is recorded, not fed back
                got, ref = b.ankle_floor_wrench(side), _wrench_reference(b, side)
                assert got[2] == ref[2]
                for g, r in zip(got[:2], ref[:2]):
                    assert np.allclose(g, r, rtol=1e-12, atol=1e-9), (g, r)
                worst = max(worst, max(float(np.max(np.abs(np.subtract(g, r)))) for g, r in zip(got[:2], ref[:2])))
            checked += 1
    assert checked == 30 and sum(len(v) for v in b.foot_contacts().values()) >= 4
    assert worst < 1e-9  # [N, N m] (measured: ~1e-13, rounding of ~500 N)


def test_signed_margin_on_floats_equals_the_numpy_scalar_code():
    rng = np.random.default_rng(3)
    for _ in range(200):
        a = np.sort(rng.uniform(0.0, 2.0 * math.pi, 6))
        poly = np.stack([0.1 * np.cos(a), 0.07 * np.sin(a)], axis=1) + rng.normal(0.0, 0.01, 2)
        p = rng.normal(0.0, 0.1, 2)
        assert signed_margin(p, poly) == _signed_margin(float(p[0]), float(p[1]), poly)
    # a repeated vertex (zero-length edge): numpy's inf / nan arithmetic, as before, not an error
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    with np.errstate(invalid="ignore", divide="ignore"):
        assert signed_margin((0.5, 0.5), square) == pytest.approx(0.5, abs=0.0)
        assert signed_margin((2.0, 0.5), square) == pytest.approx(-1.0, abs=0.0)


def test_signed_margin_on_cached_edges_of_a_read_only_polygon_equals_the_plain_one():
    rng = np.random.default_rng(4)
    for _ in range(200):
        a = np.sort(rng.uniform(0.0, 2.0 * math.pi, 7))
        poly = np.stack([0.1 * np.cos(a), 0.07 * np.sin(a)], axis=1) + rng.normal(0.0, 0.01, 2)
        frozen = poly.copy()
        frozen.setflags(write=False)
        for p in rng.normal(0.0, 0.1, (5, 2)):  # inside and outside
            assert signed_margin(p, frozen) == signed_margin(p, poly)
            assert signed_margin(p, frozen) == signed_margin(p, frozen)  # from the cache
    assert math.isnan(signed_margin((math.nan, 0.0), frozen))


def test_foot_admittance_on_floats_equals_the_2_vector_code():
    from types import SimpleNamespace

    from wholebody.control.foot_admittance import FootAdmittance, FootAdmittanceConfig

    cfg = FootAdmittanceConfig(internal_force_admittance_mps_per_n=1e-4, internal_force_max_offset_m=0.002)
    adm = FootAdmittance(cfg, 890.0, 0.001)
    ref = SimpleNamespace(n=400, in_contact={"left": np.ones(400, bool), "right": np.ones(400, bool)})
    ref.in_contact["right"][300:] = False
    off = {"left": np.zeros(2), "right": np.zeros(2)}  # the code before, on 2-vectors
    rng = np.random.default_rng(5)
    for k in range(400):
        fl, fr = rng.normal([10, -30, 400], [20, 20, 50]), rng.normal([-12, 25, 480], [20, 20, 50])
        adm.update(k, ref, SimpleNamespace(force_left_n=fl, force_right_n=fr))
        planned = {s: bool(ref.in_contact[s][k]) for s in off}
        if planned["left"] and planned["right"] and fl[2] > adm._loaded_n and fr[2] > adm._loaded_n:
            step = cfg.internal_force_admittance_mps_per_n * 0.001 * ((fr[2] * fl[:2] - fl[2] * fr[:2]) / (fl[2] + fr[2]))
            for side, sign in (("left", 1.0), ("right", -1.0)):
                o = off[side] + sign * step
                norm = float(np.hypot(o[0], o[1]))
                if norm > cfg.internal_force_max_offset_m:
                    o *= cfg.internal_force_max_offset_m / norm
                off[side] = o
        for side in off:
            if not planned[side]:
                off[side] *= adm._decay
        for side in off:
            assert np.array_equal(adm.offset_m(side), off[side])
    assert 0.0 < np.hypot(*off["left"]) <= 0.002


def test_foot_contact_wrenches_without_contact_are_nan_like_foot_contact_wrench():
    pytest.importorskip("mujoco")
    from wholebody.body.model import load_robot_model
    from wholebody.sim.engines import default_settings
    from wholebody.sim.mujoco_backend import MuJoCoBackend

    model = load_robot_model("talos")
    q = model.half_sitting.copy()
    q[2] += 0.5  # in the air: no contact
    b = MuJoCoBackend(model, q, default_settings("mujoco", 1e-3))
    b.step()
    got = b.foot_contact_wrenches()
    assert b.foot_contacts() == {"left": [], "right": []}
    for side in ("left", "right"):
        ref = foot_contact_wrench([])
        assert got[side][0] == ref[0] == 0.0 and got[side][3] == ref[3]
        assert math.isnan(got[side][1]) and math.isnan(got[side][2])


def test_zmp_command_of_errors_equals_the_array_code():
    from wholebody.control.tracking import TrackingLaw

    rng = np.random.default_rng(6)
    for _ in range(50):
        law = TrackingLaw(tuple(rng.uniform(-5.0, 5.0, 2)), tuple(rng.uniform(-5.0, 5.0, 2)))
        for _ in range(40):
            mu, phi, x_hat = rng.normal(0.0, 0.1, 2), rng.normal(0.0, 0.1, (2, 2)), rng.normal(0.0, 0.1, (2, 2))
            (c0, cd0), (c1, cd1) = x_hat.tolist()
            (r0, rd0), (r1, rd1) = phi.tolist()
            fast = law.zmp_command_of_errors(float(mu[0]), float(mu[1]), (r0 - c0, rd0 - cd0), (r1 - c1, rd1 - cd1))
            assert np.array_equal(fast, law.zmp_command(mu, phi, x_hat))


def _walking_reference(duration_s=3.0):
    from wholebody.body.model import load_robot_model
    from wholebody.control.interface import ControllerContext
    from wholebody.gait.walking import walking_reference
    from wholebody.lipm import discretize

    model = load_robot_model("talos")
    q0 = model.half_sitting
    ctx = ControllerContext(
        params=model.robot_params(), dt_s=1e-3, duration_s=duration_s, joint_names=model.joint_names, q_init=q0,
        com_init_in_world_m=model.com(q0), left_sole_init_in_world=model.sole_pose(q0, "left"),
        right_sole_init_in_world=model.sole_pose(q0, "right"),
        trunk_rotation_init_in_world=model.frame_pose(q0, model.trunk_frame)[:3, :3],
        foot_corners_in_sole_m={s: f.corners_in_sole_m for s, f in model.feet.items()})
    return walking_reference(ctx, discretize(ctx.params), n_steps=3)


def test_sole_pose_shifted_equals_sole_pose_plus_offsets():
    ref = _walking_reference()
    rng = np.random.default_rng(7)
    for k in list(range(0, ref.n, 97)) + [ref.n + 5]:
        for side in ("left", "right"):
            dx, dy, dz = rng.normal(0.0, 0.003, 3).tolist()
            T = ref.sole_pose(side, k)
            T[:2, 3] += np.array([dx, dy])
            T[2, 3] += dz
            assert np.array_equal(ref.sole_pose_shifted(side, k, dx, dy, dz), T)


def test_planned_support_changes_mark_every_change_of_the_polygon_key():
    from wholebody.control.tracking_controller import planned_support_changes

    ref = _walking_reference()
    changes = planned_support_changes(ref)

    def key(kk):
        return tuple((bool(ref.in_contact[s][kk]), ref.sole_position_m[s][kk].tobytes() if ref.in_contact[s][kk]
                      else None) for s in ("left", "right"))

    expected = [True] + [key(kk) != key(kk - 1) for kk in range(1, ref.n)]
    assert changes.tolist() == expected
    assert 4 <= int(changes.sum()) < ref.n // 10  # the walk's contact phases (and each swing sample)



def test_fast_init_builds_the_same_frozen_dataclass():
    import dataclasses

    from wholebody.control.fast_init import fast_init
    from wholebody.control.interface import BodyTargets
    from wholebody.control.inner_loop import InnerLoopOutput

    @dataclasses.dataclass(frozen=True)
    class Slow:
        a: float
        b: tuple
        c: int = 3
        d: object = None

    Fast = fast_init(dataclasses.dataclass(frozen=True)(type("Fast", (), {"__annotations__": Slow.__annotations__,
                                                                          "c": 3, "d": None})))
    for args, kw in (((1.0, (2,)), {}), ((1.0,), {"b": (2,), "d": "x"}), ((), {"a": 0.5, "b": (), "c": 7})):
        slow, fast = Slow(*args, **kw), Fast(*args, **kw)
        assert dataclasses.astuple(slow) == dataclasses.astuple(fast)
        assert fast == dataclasses.replace(fast) and repr(fast).split("(", 1)[1] == repr(slow).split("(", 1)[1]
        with pytest.raises(dataclasses.FrozenInstanceError):
            fast.a = 2.0
    with pytest.raises(TypeError):
        Fast(1.0)  # b is required, as in the generated __init__
    # the per-step classes keep their defaults
    out = InnerLoopOutput(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2), True)
    assert (out.guard_active, out.capturing, out.saturated) == (False, False, True)
    t = BodyTargets(np.zeros(3), np.eye(4), np.eye(4), np.eye(3), np.zeros(2), np.zeros(2))
    assert t.zmp_cmd_in_world_m is None and t.joint_positions is None

    @dataclasses.dataclass
    class WithPostInit:
        a: float

        def __post_init__(self):
            pass

    with pytest.raises(TypeError):
        fast_init(WithPostInit)


def test_mujoco_read_equals_the_per_element_code():
    pytest.importorskip("mujoco")
    import pinocchio as pin

    from wholebody.body.model import load_robot_model
    from wholebody.sim.engines import default_settings
    from wholebody.sim.mujoco_backend import MuJoCoBackend

    model = load_robot_model("talos")
    b = MuJoCoBackend(model, model.half_sitting, default_settings("mujoco", 1e-3))
    assert b._q_take is not None  # pinocchio's joints in one block: the fast path runs
    rng = np.random.default_rng(8)
    q, v = np.zeros(model.nq), np.zeros(model.nv)
    for k in range(40):
        if k == 20:  # a base orientation with w < 0 (MuJoCo's quaternion is free to be either sign)
            b._qpos[3:7] *= -1.0
        b._qvel[:] += rng.normal(0.0, 0.01, model.nv)
        b.read(q, v)
        qpos, qvel = b._qpos, b._qvel
        p0, p1, p2, w, x, y, z = qpos[:7].tolist()
        if w < 0.0:
            w, x, y, z = -w, -x, -y, -z
        q_ref, v_ref = np.zeros(model.nq), np.zeros(model.nv)
        q_ref[:7] = (p0, p1, p2, x, y, z, w)
        # the base's linear velocity in the frame of the NEW orientation (pinocchio's rotation of
        # the quaternion in q; d.xmat after mj_step is still the pre-integration one)
        R = pin.Quaternion(w, x, y, z).toRotationMatrix()
        v_ref[:3] = R.T @ qvel[:3]
        v_ref[3:6] = qvel[3:6]
        q_ref[b.pin_q_indices] = qpos[b.mj_q_indices]
        v_ref[b.pin_v_indices] = qvel[b.mj_v_indices]
        assert np.array_equal(q, q_ref) and np.array_equal(v[3:], v_ref[3:])
        np.testing.assert_allclose(v[:3], v_ref[:3], rtol=0.0, atol=1e-15)
        b.step()


def test_planned_support_reused_equals_the_plan_at_every_sample():
    from wholebody.control.reference_cache import ReferenceCache
    from wholebody.control.tracking_controller import TrackingController

    ref = _walking_reference()
    ctl = object.__new__(TrackingController)  # only the planned-polygon lookup's state
    ctl._cache, ctl._last_planned = ReferenceCache(), None
    distinct = set()
    for k in list(range(ref.n)) + [ref.n, ref.n + 3]:  # past the end: the last sample's polygon
        got = ctl._planned_support(ref, k)
        assert np.array_equal(got, ref.support_polygon(min(k, ref.n - 1)))
        distinct.add(id(got))
    assert len(distinct) >= 4  # double support, left, right stance: new polygons where the key changes


def test_a_law_put_in_the_controllers_place_gets_zmp_command_every_step():
    """Scripts record or dither (6) by replacing ``controller.law`` with a wrapper of
    ``zmp_command`` (scripts/hinf_engine_gap.py, scripts/plant_response.py --dither zmp): the
    controller's float fast path is only for the plain TrackingLaw, a wrapper is called."""
    pytest.importorskip("mujoco")
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    text = "robot: talos\ncontroller: robust\nengine: mujoco\nduration_s: 0.03\n"
    plain = TalosRun(load_scenario_text(text))
    wrapped = TalosRun(load_scenario_text(text))
    law, calls = wrapped.controller.law, []

    class Recording:
        def zmp_command(self, mu, phi, x_hat):
            calls.append(np.array(x_hat))
            u = np.array(law.zmp_command(mu, phi, x_hat))
            return u + np.array([1e-3, 0.0]) if len(calls) > 10 else u

        def __getattr__(self, name):
            return getattr(law, name)

    wrapped.controller.law = Recording()
    try:
        for k in range(plain.n_steps):
            plain.step(k)
            wrapped.step(k)
        assert len(calls) == plain.n_steps
        a, b = plain.result(1.0).timeseries["zmp_cmd_m"], wrapped.result(1.0).timeseries["zmp_cmd_m"]
        assert np.array_equal(a[:11], b[:11], equal_nan=True) and not np.array_equal(a[12:], b[12:])
    finally:
        plain.close()
        wrapped.close()


def test_inner_loop_step_observes_like_observe():
    """ZmpInnerLoop.step hands its float ZMP to the observer (fourth speed pass): the same f_hat,
    step by step (==), as observe() on the same inputs, a ZMP lost (NaN) on some steps included."""
    from wholebody.control.inner_loop import InnerLoopGains, ZmpInnerLoop

    rng = np.random.default_rng(4)
    loop, twin = (ZmpInnerLoop(InnerLoopGains(), 90.27, 3.6, 1e-3) for _ in range(2))
    for lp in (loop, twin):
        lp.reset(np.zeros(2), np.zeros(2))
    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    for k in range(300):
        p = rng.normal(0.0, 0.03, 2) if k % 37 else np.array([math.nan, math.nan])
        c, cd, u = rng.normal(0.0, 0.02, 2), rng.normal(0.0, 0.1, 2), rng.normal(0.0, 0.03, 2)
        out = loop.step(u, p, c, cd, square)
        assert np.array_equal(out.force_hat_in_world_n, twin.observe(p, c, cd))
    assert np.any(loop.f_hat != 0.0)


def test_zmp_filter_on_floats_keeps_the_nan_pass_through():
    """The ZMP filter's finiteness test on floats (fourth speed pass): a NaN ZMP is handed back
    as it came, a finite one filtered as before (the 2-vector update, ==)."""
    from wholebody.control.zmp_filter import ZmpFilterConfig, ZmpLowPass

    f = ZmpLowPass(ZmpFilterConfig(zmp_lowpass_hz=50.0), 1e-3)
    alpha = f.alpha
    assert 0.0 < alpha < 1.0
    nan = np.array([math.nan, 0.1])
    got = f(nan)
    assert np.isnan(got[0]) and got[1] == 0.1 and f._state is None
    state = None
    for p in np.random.default_rng(5).normal(0.0, 0.05, (50, 2)):
        state = p.copy() if state is None else state + alpha * (p - state)
        assert np.array_equal(f(p), state)
    assert f(np.array([0.0, math.inf]))[1] == math.inf and np.array_equal(f._state, state)


def test_runner_push_rows_equal_the_per_step_writes():
    """TalosRun's pushes (fourth speed pass): the steps a push is applied at are those where its
    sample is not (0, 0, 0) (the former per-step test of f[0], f[1], f[2]), and the recorded
    push_force_n, filled from push_total at the start, equals what the per-step write stored
    (push_total where any push acts, zeros elsewhere)."""
    pytest.importorskip("mujoco")
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    text = ("robot: talos\ncontroller: robust\nengine: mujoco\nduration_s: 0.06\npushes:\n"
            "  - {start_s: 0.01, duration_s: 0.02, force_n: [40.0, 0.0, 0.0], profile: rectangle}\n"
            "  - {start_s: 0.02, duration_s: 0.02, force_n: [0.0, -30.0, 0.0], profile: half_sine}\n")
    run = TalosRun(load_scenario_text(text))
    try:
        applied = []
        apply = run.backend.apply_force
        run.backend.apply_force = lambda f, p, link=None: (applied.append((run.backend.step_count, tuple(f))),
                                                             apply(f, p, link))
        for k in range(run.n_steps):
            run.step(k)
        expected, rows = [], np.zeros((run.n_steps, 3))
        for k in range(run.n_steps):
            if run.push_total[k].any():
                rows[k] = run.push_total[k]
            for rp in run.pushes:
                f = rp.samples_n[k]
                if not (f[0] == 0.0 and f[1] == 0.0 and f[2] == 0.0):
                    expected.append((k, tuple(f)))
        assert applied == expected and len(expected) > 30
        assert np.array_equal(run.result(1.0).timeseries["push_force_n"], rows)
    finally:
        run.close()


def test_controller_reference_rows_as_floats_equal_the_array_rows():
    """The controller reads phi and mu of (5)-(6) from its reference's rows as floats, made once
    per reference (fourth speed pass): equal (==) to ``ref.com_m[k, :2].tolist()`` and the like at
    every sample, on a walk (the reference the controller holds at the end of the run)."""
    pytest.importorskip("mujoco")
    from wholebody.scenario.loader import load_scenario_text
    from wholebody.scenario.runner import TalosRun

    run = TalosRun(load_scenario_text("robot: talos\ncontroller: robust\nengine: mujoco\nduration_s: 0.02\n"
                                      "gait: {type: walk, n_steps: 2, step_length_m: 0.1, step_duration_s: 0.8}\n"))
    try:
        for k in range(run.n_steps):
            run.step(k)
        c = run.controller
        ref, com, vel, zmp = c._ref_rows
        assert ref is c._reference and ref.is_walking and len(com) == len(ref.com_m) and len(zmp) == ref.n
        for k in range(ref.n):
            assert com[k] == ref.com_m[k, :2].tolist() and vel[k] == ref.com_vel_mps[k, :2].tolist()
            assert zmp[k] == ref.zmp_m[k].tolist()
    finally:
        run.close()


def _python_contact_wrenches(b):
    """foot_contact_wrenches on the Python code (the compiled sums switched off)."""
    compiled, b._compiled = b._compiled, None
    try:
        return b.foot_contact_wrenches()
    finally:
        b._compiled = compiled


def _python_ankle_wrench(b, side):
    """ankle_floor_wrench on the Python floats (the compiled wrench switched off)."""
    compiled, b._ft_compiled = b._ft_compiled, None
    try:
        return b.ankle_floor_wrench(side)
    finally:
        b._ft_compiled = compiled


@pytest.mark.parametrize("foot_inertia", [True, False])
def test_compiled_contact_sums_and_ankle_wrench_equal_the_python_code(foot_inertia):
    """The compiled per-foot contact sums and ankle F/T wrench (wholebody/sim/_mujoco_readout.pyx,
    built by setup.py) give the Python code's numbers (==) while the contacts change: standing,
    a push rolling the feet, one side unloading, the robot in the air."""
    from dataclasses import replace

    pytest.importorskip("mujoco")
    from wholebody.body.model import load_robot_model
    from wholebody.sim.engines import default_settings
    from wholebody.sim.mujoco_backend import MuJoCoBackend, _compiled_readout

    if _compiled_readout() is None:
        pytest.skip("the compiled readout is not built (pip install -e . or python setup.py build_ext --inplace)")
    model = load_robot_model("talos")
    settings = replace(default_settings("mujoco", 1e-3), ft_foot_inertia=foot_inertia)
    b = MuJoCoBackend(model, model.half_sitting, settings)
    assert b._compiled is not None and b._ft_compiled is not None
    counts = set()
    for k in range(400):
        if 100 <= k < 250:  # a lateral push at the base: the feet roll, one side unloads
            b.apply_force(np.array([20.0, -160.0, 0.0]), b.d.xipos[b.root_body])
        b.step()
        got, ref = b.foot_contact_wrenches(), _python_contact_wrenches(b)
        assert got == ref or all(  # NaN (no contact on a side) compares unequal: compare the rest
            g[0] == r[0] and g[3] == r[3] and (math.isnan(g[1]) and math.isnan(r[1]) or g[1:3] == r[1:3])
            for g, r in zip(got.values(), ref.values()))
        for side in ("left", "right"):
            assert b.ankle_floor_wrench(side) == _python_ankle_wrench(b, side)
        counts.add(int(b.d.ncon))
    assert len(counts) >= 2  # the number of contacts changed during the run
    q = model.half_sitting.copy()
    q[2] += 0.5  # in the air: no contact at all
    b.reset_configuration(q)
    b.step()
    assert b.d.ncon == 0 and b.foot_contact_wrenches() == b.foot_contact_wrenches()  # no NaN sums
    assert b.foot_contact_wrenches()["left"][0] == 0.0 and math.isnan(b.foot_contact_wrenches()["left"][1])


def test_a_stale_compiled_readout_is_not_used(monkeypatch):
    """An extension built from another version of the .pyx is ignored (the Python code runs)."""
    import sys
    import types

    from wholebody.sim import mujoco_backend

    stale = types.SimpleNamespace(KERNEL_VERSION=mujoco_backend.KERNEL_VERSION - 1)
    monkeypatch.setitem(sys.modules, "wholebody.sim._mujoco_readout", stale)
    assert mujoco_backend._compiled_readout() is None
    monkeypatch.setitem(sys.modules, "wholebody.sim._mujoco_readout", types.SimpleNamespace(
        KERNEL_VERSION=mujoco_backend.KERNEL_VERSION, foot_contact_sums=None))
    assert mujoco_backend._compiled_readout() is not None


def _ik_pair(model, q0):
    """A WholeBodyIK and a reference one whose every step is PlaCo's solve(True) with the joint
    limits in the QP (the code before the check-then-resolve path). A subclass, not a closure on
    the instance: no reference cycle keeps an IK (and its PlaCo wrapper) alive after the test
    (tests/test_ik_reuse.py counts on wrappers released at once)."""
    from wholebody.body.ik import WholeBodyIK

    class WithLimits(WholeBodyIK):
        def _solve_step(self) -> None:
            self.solver.enable_joint_limits(True)
            self.solver.solve(True)

    return WholeBodyIK(model, q0), WithLimits(model, q0)


def _grippers_inside(model, q0, rad):
    """q0 with both grippers ``rad`` inside their upper limit (0 rad, where they rest)."""
    q = np.array(q0)
    for side in ("left", "right"):
        q[model.q_index[f"gripper_{side}_joint"]] = -rad
    return q


@pytest.fixture(params=["compiled", "numpy"])  # numpy: the reference tests in the same logic
def ik_limit_tests(request, monkeypatch):
    """The IK's joint-limit tests: the compiled ones (skipped when not built) or the numpy reference."""
    from wholebody.body import ik as ik_module

    if request.param == "numpy":
        monkeypatch.setattr(ik_module, "_limit_tests", lambda: (ik_module._joints_clear_numpy, ik_module._step_clear_numpy))
    elif ik_module._limit_tests() is None:
        pytest.skip("the compiled joint-limit tests are not built (pip install -e . or python setup.py build_ext --inplace)")
    return request.param


def test_ik_without_active_limits_equals_the_solve_with_limits(ik_limit_tests):
    from wholebody.body.model import load_robot_model

    model = load_robot_model()
    q0 = _grippers_inside(model, model.half_sitting, 0.01)
    ik, ref = _ik_pair(model, q0)
    soles = {s: model.sole_pose(q0, s) for s in ("left", "right")}
    com0 = model.com(q0)
    for k in range(60):  # a CoM target swinging 3 cm sideways and 1 cm down
        target = com0 + np.array([0.01 * math.sin(0.1 * k), 0.03 * math.sin(0.2 * k), -0.01 * k / 60])
        for x in (ik, ref):
            x.set_targets(com_in_world_m=target, left_sole_in_world=soles["left"],
                          right_sole_in_world=soles["right"], trunk_rotation_in_world=np.eye(3))
        assert np.array_equal(ik.solve(1), ref.solve(1))
    assert ik.limit_solves == 0  # every step took the path without the limits


def test_ik_with_a_violated_limit_solves_again_with_the_limits(ik_limit_tests):
    from wholebody.body.model import load_robot_model

    model = load_robot_model()
    q0 = _grippers_inside(model, model.half_sitting, 1e-3)
    ik, ref = _ik_pair(model, q0)
    # a posture target beyond the gripper's upper limit: the limit cuts the step
    name = "gripper_left_joint"
    j = ik.robot.get_joint_offset(name)
    upper = float(ik.robot.model.upperPositionLimit[j])
    for x in (ik, ref):
        x.posture_task.set_joints({**model.joints_to_dict(q0), name: upper + 0.5})
        x.posture_task.configure("posture", "soft", 1.0)
    for _ in range(20):
        q, q_ref = ik.solve(1), ref.solve(1)
        assert np.array_equal(q, q_ref)
        assert q[j] <= upper + 1e-12  # the active constraint holds to rounding
    # the first step, from inside, went without the limits, violated and was solved again; the
    # gripper then sat at its limit, and the next steps were solved with the limits at once
    assert (ik.limit_resolves, ik.limit_solves) == (1, 20)
    # and the same posture target without the limit does cross it (the test can fail)
    ik.solver.solve(True)
    assert float(ik.robot.state.q[j]) > upper


def test_half_sitting_equals_the_solve_with_limits(monkeypatch):
    from wholebody.body import ik as ik_module
    from wholebody.body.model import load_robot_model

    model = load_robot_model()
    q = ik_module.half_sitting_configuration(model)

    def step_with_limits(self):
        self.solver.enable_joint_limits(True)
        try:
            self.solver.solve(True)
        finally:
            self.solver.enable_joint_limits(False)
    monkeypatch.setattr(ik_module.WholeBodyIK, "_solve_step", step_with_limits)
    assert np.array_equal(q, ik_module.half_sitting_configuration(model))


def test_compiled_joint_limit_tests_equal_the_numpy_ones():
    """wholebody/body/_joint_limits.pyx answers as the numpy tests of wholebody.body.ik, on random
    configurations and steps near, at and across the limits, with NaN."""
    from wholebody.body import ik as ik_module

    compiled = ik_module._limit_tests()
    if compiled is None:
        pytest.skip("the compiled joint-limit tests are not built (pip install -e . or python setup.py build_ext --inplace)")
    joints_clear, step_clear = compiled
    rng = np.random.default_rng(3)
    n = 32
    lower, upper = -rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 2.0, n)
    upper[5] = 0.0  # a gripper-like limit at 0
    answers = set()
    for trial in range(2000):
        q = rng.normal(size=n + 7)
        q[7:] = rng.uniform(lower - 0.01, upper + 0.01)
        if trial % 3 == 0:  # joints exactly at, or within rounding of, a limit
            j = rng.integers(n)
            q[7 + j] = (upper if trial % 2 else lower)[j] + rng.choice([0.0, 1e-13, -1e-13, 1e-11])
        dq = rng.normal(scale=10.0 ** rng.uniform(-14, -1), size=n + 6)
        if trial % 50 == 0:
            dq[6 + rng.integers(n)] = np.nan
        for margin in (0.0, 1e-12):
            a = joints_clear(q, upper, lower, margin)
            assert a == ik_module._joints_clear_numpy(q, upper, lower, margin)
            b = step_clear(q, dq, upper, lower, margin)
            assert b == ik_module._step_clear_numpy(q, dq, upper, lower, margin)
            answers.add((a, b))
    assert answers == {(True, True), (True, False), (False, True), (False, False)}
    with pytest.raises(ValueError):
        joints_clear(np.zeros(n + 6), upper, lower, 0.0)


def test_ik_without_the_compiled_limit_tests_solves_every_step_with_the_limits(monkeypatch):
    from wholebody.body import ik as ik_module
    from wholebody.body.model import load_robot_model

    monkeypatch.setattr(ik_module, "_limit_tests", lambda: None)
    model = load_robot_model()
    q0 = _grippers_inside(model, model.half_sitting, 0.01)
    ik, ref = _ik_pair(model, q0)
    target = model.com(q0) + np.array([0.0, 0.02, -0.005])
    for x in (ik, ref):
        x.set_targets(com_in_world_m=target)
    for _ in range(10):
        assert np.array_equal(ik.solve(1), ref.solve(1))
    assert (ik.limit_solves, ik.limit_resolves) == (10, 0)


def _inner_loop_kernel_inputs(rng, n):
    """Random inputs of the inner loop's observe / integrate, a few NaN and inf among them."""
    for i in range(n):
        x = rng.normal(0.0, 0.1, 14).tolist()
        if i % 23 == 0:
            x[int(rng.integers(0, 14))] = (math.nan, math.inf, -math.inf)[i % 3]
        yield x


def test_compiled_inner_loop_kernels_equal_the_python_code():
    """The compiled momentum observer and commanded-CoM integration (sixth speed pass,
    ``_inner_loop_kernels.pyx``) give the Python functions' floats (==, NaN = NaN), every observer
    order per axis and with the ZMP servo on and off."""
    compiled = pytest.importorskip("wholebody.control._inner_loop_kernels")
    from wholebody.control import inner_loop

    assert compiled.KERNEL_VERSION == inner_loop.KERNEL_VERSION
    assert inner_loop._OBSERVE is compiled.observe and inner_loop._INTEGRATE is compiled.integrate
    assert inner_loop._UNCLAMPED_STEP is compiled.unclamped_step

    def same(a, b):
        return all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b, strict=True))

    rng = np.random.default_rng(11)
    orders = ((1, 1), (2, 2), (1, 2), (2, 1))
    for i, x in enumerate(_inner_loop_kernel_inputs(rng, 4000)):
        o0, o1 = orders[i % 4]
        a0, a1 = rng.uniform(0.01, 1.0, 2).tolist()
        args = (*x[:12], o0, o1, a0, a1, 12.96 * (1.0 + x[12]), 90.27, 1e-3)
        assert same(compiled.observe(*args), inner_loop._observe_floats(*args))
        servo = bool(i % 5)
        kp0, kp1, kd0, kd1 = rng.uniform(0.0, 40.0, 4).tolist()
        args = (*x[:8], 12.96, 1e-3, 90.27, servo, x[8], x[9], kp0, kp1, kd0, kd1)
        assert same(compiled.integrate(*args), inner_loop._integrate_floats(*args))


def test_compiled_unclamped_inner_loop_step_equals_the_python_code():
    """The compiled common inner-loop step (u inside the shrunk polygon) gives the Python
    function's floats (==, NaN = NaN) and the same None where u must be clamped: points inside,
    outside, on an edge and NaN, observer orders 1 and 2, with and without the previous velocity."""
    compiled = pytest.importorskip("wholebody.control._inner_loop_kernels")
    from wholebody.control import inner_loop
    from wholebody.gait.support_region import _edges_of

    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    square.setflags(write=False)
    edges = _edges_of(square)
    rng = np.random.default_rng(13)
    results = {"none": 0, "step": 0}
    for i, x in enumerate(_inner_loop_kernel_inputs(rng, 4000)):
        u0, u1 = rng.uniform(-0.13, 0.13, 2).tolist()
        if i % 50 == 0:
            u0 = 0.1  # on the edge x = 0.1
        if i % 97 == 0:
            u1 = math.nan
        o = (1, 2)[i % 2]
        args = (u0, u1, edges, *x[:6], bool(i % 3), *x[6:12], o, 2 if i % 4 else 1, 0.2, 0.3, *x[12:14],
                *rng.normal(0.0, 0.1, 2).tolist(),
                bool(i % 7), 32.0, 30.0, 2.0, 1.5, 12.96, 90.27, 1e-3)
        got, want = compiled.unclamped_step(*args), inner_loop._unclamped_step_floats(*args)
        if want is None:
            assert got is None
            results["none"] += 1
        else:
            assert got is not None and all(a == b or (math.isnan(a) and math.isnan(b)) for a, b in zip(got, want, strict=True))
            results["step"] += 1
    assert min(results.values()) > 500


def test_unclamped_inner_loop_step_equals_the_general_step():
    """ZmpInnerLoop.step's common path (u not clamped, no guard, no delay: sixth speed pass) gives
    the general path's output and state (==): twin loops, one with the common path cut off, on
    random inputs where u is sometimes clamped and the ZMP sometimes lost."""
    from wholebody.control import inner_loop

    loop, twin = (inner_loop.ZmpInnerLoop(inner_loop.InnerLoopGains(actuator_lead_s=0.01), 90.27, 3.6, 1e-3)
                  for _ in range(2))
    twin._unclamped_step = lambda *a: None  # the general path only
    for lp in (loop, twin):
        lp.set_axis_observer((2, 1), (25.0, None))
        lp.reset(np.zeros(2), np.zeros(2))
    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    rng = np.random.default_rng(14)
    clamped = 0
    for k in range(400):
        p = rng.normal(0.0, 0.03, 2) if k % 37 else np.array([math.nan, math.nan])
        c, cd, u = rng.normal(0.0, 0.02, 2), rng.normal(0.0, 0.1, 2), rng.normal(0.0, 0.06, 2)
        a, b = (lp.step(u, p, c, cd, square, yield_to_force=bool(k % 5)) for lp in (loop, twin))
        clamped += b.saturated
        for name in ("com_cmd_in_world_m", "com_vel_cmd_in_world_mps", "zmp_cmd_in_world_m", "force_hat_in_world_n"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert (a.saturated, a.guard_active, a.capturing) == (b.saturated, b.guard_active, b.capturing)
        for name in ("c_cmd", "cd_cmd", "f_hat", "_f_stage", "_cd_prev"):
            assert np.array_equal(getattr(loop, name), getattr(twin, name)), name
        assert loop._time_s == twin._time_s
    assert 50 < clamped < 350


def test_inner_loop_without_the_compiled_kernels_gives_the_same_run(monkeypatch):
    """The inner loop on its Python functions (the extension missing or stale) against the
    compiled ones: the same commanded CoM, velocity and f_hat, step by step (==), with the
    second-order observer on one axis and a few NaN ZMPs."""
    pytest.importorskip("wholebody.control._inner_loop_kernels")
    from wholebody.control import inner_loop

    def run():
        rng = np.random.default_rng(12)
        loop = inner_loop.ZmpInnerLoop(inner_loop.InnerLoopGains(), 90.27, 3.6, 1e-3)
        loop.set_axis_observer((1, 2), (None, 20.0))
        loop.reset(np.zeros(2), np.zeros(2))
        square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
        rows = []
        for k in range(300):
            p = rng.normal(0.0, 0.03, 2) if k % 37 else np.array([math.nan, math.nan])
            c, cd, u = rng.normal(0.0, 0.02, 2), rng.normal(0.0, 0.1, 2), rng.normal(0.0, 0.03, 2)
            out = loop.step(u, p, c, cd, square, yield_to_force=bool(k % 7))
            rows.append(np.concatenate([out.com_cmd_in_world_m, out.com_vel_cmd_in_world_mps,
                                        out.force_hat_in_world_n, loop._f_stage]))
        return np.array(rows)

    fast = run()
    monkeypatch.setattr(inner_loop, "_OBSERVE", inner_loop._observe_floats)
    monkeypatch.setattr(inner_loop, "_INTEGRATE", inner_loop._integrate_floats)
    monkeypatch.setattr(inner_loop, "_UNCLAMPED_STEP", inner_loop._unclamped_step_floats)
    slow = run()
    assert np.array_equal(fast, slow) and np.any(fast[:, 4:] != 0.0)


def test_a_stale_compiled_inner_loop_is_not_used(monkeypatch):
    """A compiled inner loop of another KERNEL_VERSION (or none): the Python functions run."""
    import sys
    import types

    from wholebody.control import inner_loop

    monkeypatch.setitem(sys.modules, "wholebody.control._inner_loop_kernels",
                        types.SimpleNamespace(KERNEL_VERSION=-1, observe=None, integrate=None,
                                              unclamped_step=None))
    python = (inner_loop._observe_floats, inner_loop._integrate_floats, inner_loop._unclamped_step_floats)
    assert inner_loop._kernels() == python
    monkeypatch.setitem(sys.modules, "wholebody.control._inner_loop_kernels", None)  # import fails
    assert inner_loop._kernels() == python


def test_compiled_inside_margin_equals_the_python_signed_margin():
    """The compiled inside test of signed_margin (sixth speed pass, ``gait/_support_margin.pyx``)
    gives ``_signed_margin_edges``' value (==) wherever it answers, None exactly where the point is
    outside or NaN (then the Python code answers); and signed_margin itself equals the plain
    polygon code on a read-only polygon with and without the kernel."""
    compiled = pytest.importorskip("wholebody.gait._support_margin")
    from wholebody.gait import support_region as sr

    assert sr._INSIDE_MARGIN is compiled.inside_margin and compiled.KERNEL_VERSION == sr.KERNEL_VERSION
    rng = np.random.default_rng(15)
    answered = outside = 0
    for _ in range(100):
        poly = sr.convex_hull(rng.uniform(-0.2, 0.2, (8, 2)))
        poly.setflags(write=False)
        edges = sr._edges_of(poly)
        for px, py in rng.uniform(-0.25, 0.25, (40, 2)).tolist() + [(math.nan, 0.0), (0.0, math.inf)]:
            got, want = compiled.inside_margin(px, py, edges), sr._signed_margin_edges(px, py, edges)
            if got is None:
                assert math.isnan(want) or want < 0.0 or math.isinf(py)
                outside += 1
            else:
                assert got == want and want >= 0.0
                answered += 1
            plain = sr._signed_margin(px, py, poly.tolist())
            assert sr.signed_margin((px, py), poly) == plain or (math.isnan(plain) and math.isnan(sr.signed_margin((px, py), poly)))
    assert answered > 500 and outside > 500
