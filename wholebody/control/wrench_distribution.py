"""Contact wrench distribution between the two feet (issue 10; Caron et al. 2019's stabilizer,
Kajita et al. 2010's force split).

Given the desired net contact wrench, as the total normal force F_z = m (g + z_ddot), the
commanded ZMP u (eq. (6)'s output after the inner loop) and the net horizontal force
F_t = m c_ddot_cmd, and the two sole rectangles, each foot i gets a normal force f_i, a CoP p_i
inside its rectangle shrunk by ``cop_margin_m`` and a tangential force t_i.

Normal forces and CoPs (flat floor). With the shares a_i = f_i / F_z and the ankle moments about
the foot centres c_i, tau_i = a_i (p_i - c_i) (metres, per unit of F_z), the ZMP equation is

    a_L p_L + a_R p_R = u,   a_L + a_R = 1,                                                  (D1)

and the distribution minimises the ankle moments sum ||tau_i||^2 (Caron et al. 2019) subject to
the CoP-in-sole constraints |e_k . (p_i - c_i)| <= h_ik (e_k the sole's axes, h the shrunk
half-sizes; linear in (a_i, a_i p_i)) and 0 <= a_i <= s_i, s_i the foot's share limit
(0 for a foot not in contact; ramps to 0 before a planned lift-off, :func:`share_limits`).

Closed form (exact where it applies). Without active inequalities the optimum of (D1) has equal
moments tau_L = tau_R = (u - a_L c_L - a_R c_R) / 2 and minimises their size over a_L:

    a_L = ((u - c_R) . (c_L - c_R)) / |c_L - c_R|^2,                                         (D2)

the projection of u on the segment between the foot centres (``force_difference.left_share``).
It is the solution whenever 1 - s_R <= a_L <= s_L and both resulting CoPs lie in their shrunk
soles; otherwise a small QP (clarabel, interior point) solves the same problem with the ZMP
equation held by a slack weighted ``zmp_slack_weight`` (so that a u the share limits cannot
realise gives the nearest realisable ZMP instead of no answer; ``zmp_residual_m`` reports it).
With one foot allowed (s of the other = 0) the answer is closed form too: all the force on it, its
CoP u projected on its shrunk sole.

Tangential forces. Zero internal force (:func:`wholebody.sim.contact_metrics.internal_force_n`)
means t_i proportional to f_i: t_i = a_i F_t (the unique zero-internal-force split). Every foot
then uses the same friction |F_t| / F_z; the friction pyramid |t_ix|, |t_iy| <= mu f_i / sqrt(2)
(inner approximation of the cone of ``friction``) holds iff it holds for the net force, else F_t
is scaled down onto it (``friction_saturated``). Pure numpy + clarabel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError
from .options import check_flags, check_lower_bounds

SIDES = ("left", "right")


@dataclass(frozen=True)
class WrenchDistributionConfig:
    """Scenario ``controller_options`` keys (see the module docstring).

    Attributes:
        wrench_distribution: use the distribution in the controller (``force_difference`` then
            tracks its normal forces, :mod:`.force_difference`).
        distribution_cop_margin_m: the CoP of each foot stays this far inside its sole [m].
        distribution_friction: mu of the friction pyramid of the tangential forces.
        distribution_unload_s: a foot's share limit ramps linearly from 1 to 0 over this time
            before its planned lift-off [s].
        distribution_unload_lead_s: ... reaching 0 this long before the lift-off [s].
        distribution_zmp_slack_weight: weight of the ZMP-equation slack in the QP.
        distribution_unload_polygon: the inner loop's support polygon follows the ramp
            (:func:`unloading_polygon`), so that the commanded ZMP leaves the unloading foot with
            its force.
        distribution_release_m: once the ramp has unloaded a foot (its share limit at 0, i.e.
            ``distribution_unload_lead_s`` before the planned lift-off, and its measured normal
            force below ``distribution_release_fraction`` of the weight, or at the planned
            lift-off at the latest), its sole target is raised by this height [m] over
            ``distribution_release_s`` (quintic), so that it leaves the floor then instead of
            grazing it on an edge until the swing's slow start lifts it
            (:func:`release_height_m`); 0: off.
        distribution_release_fraction: that force threshold, a fraction of the weight.
        walk_unloading: on a walk without sensing delay, the controller's default is the
            distribution on, the force difference control at 2e-5 m/(N s) with a 0.2 s leak and
            the release at 0.5 mm (:data:`WALK_UNLOADING`; each of these options given explicitly
            wins); False: every part off unless given (the default before, docs/contact.md
            "Unloading the foot before lift-off, by default on walks").
        distribution_release_s: rise time of that release [s]; the raise then decays linearly
            over ``distribution_release_decay_s`` from the planned lift-off on (the swing's height
            bump is far above it by then).
    """

    wrench_distribution: bool = False
    distribution_cop_margin_m: float = 0.01
    distribution_friction: float = 0.7
    distribution_unload_s: float = 0.15
    distribution_unload_lead_s: float = 0.02
    distribution_zmp_slack_weight: float = 1e4
    distribution_unload_polygon: bool = False
    distribution_release_m: float = 0.0
    distribution_release_s: float = 0.01
    distribution_release_fraction: float = 0.05
    walk_unloading: bool = True
    distribution_release_decay_s: float = 0.1

    def __post_init__(self) -> None:
        check_flags(self, ("wrench_distribution", "distribution_unload_polygon", "walk_unloading"))
        check_lower_bounds(self, (("distribution_cop_margin_m", 0.0), ("distribution_friction", 1e-6),
                         ("distribution_release_m", 0.0), ("distribution_release_s", 1e-3),
                         ("distribution_release_fraction", 0.0),
                         ("distribution_release_decay_s", 1e-3),
                         ("distribution_unload_s", 1e-3), ("distribution_unload_lead_s", 0.0),
                         ("distribution_zmp_slack_weight", 1.0)))


WALK_UNLOADING = {"wrench_distribution": True, "force_difference_gain_mps_per_n": 2e-5,
                  "force_difference_leak_s": 0.2, "distribution_release_m": 5e-4}
"""The walk's default contact options (``walk_unloading``; docs/contact.md "Unloading the foot
before lift-off, by default on walks"): PyBullet, oracle, friction 1.0 / 0.7, 8 steps + the 0.7
gamma_y half-sine: 0 N at every planned lift-off (0-34 N at 0.7), no bounce, peak y 0.662 / 0.674
sigma_y against 0.682 / 0.683 without."""


@dataclass(frozen=True)
class FootRectangle:
    """A sole's support rectangle on the floor: centre (2,) and axes (2, 2) (columns: the sole's
    x and y in the world's horizontal plane), half-sizes (2,) [m]."""

    centre_in_world_m: np.ndarray
    axes_in_world: np.ndarray
    half_size_m: np.ndarray

    @staticmethod
    def from_corners(sole_in_world: np.ndarray, corners_in_sole_m: np.ndarray) -> "FootRectangle":
        """From a sole pose (4, 4) and its 4 rectangle corners in the sole frame (4, 3)."""
        T = np.asarray(sole_in_world, dtype=float)
        c = np.asarray(corners_in_sole_m, dtype=float)
        lo, hi = c[:, :2].min(axis=0), c[:, :2].max(axis=0)
        mid = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, float(c[:, 2].mean())])
        axes = T[:2, :2].copy()
        axes /= np.linalg.norm(axes, axis=0)
        return FootRectangle((T[:3, :3] @ mid + T[:3, 3])[:2], axes, (hi - lo) / 2)


@dataclass(frozen=True)
class FootWrench:
    """One foot's share of the contact wrench: normal force [N], CoP (2,) [m], tangential (2,) [N]."""

    normal_force_n: float
    cop_in_world_m: np.ndarray
    tangential_force_n: np.ndarray


@dataclass(frozen=True)
class Distribution:
    """Per side a :class:`FootWrench`; how it was found (``closed_form``), the ZMP the forces
    realise minus u (``zmp_residual_m``) and whether F_t was scaled onto the friction pyramid."""

    feet: dict
    closed_form: bool
    zmp_residual_m: np.ndarray
    friction_saturated: bool


def share_limits(t_s: float, liftoff_s: dict, in_contact: dict, config: WrenchDistributionConfig) -> dict:
    """s_i of the module docstring: 0 out of contact, else clip((t_lo - lead - t) / T, 0, 1) with
    t_lo the foot's next planned lift-off (None: none coming), T = ``distribution_unload_s``."""
    out = {}
    for side in SIDES:
        if not in_contact[side]:
            out[side] = 0.0
        elif liftoff_s.get(side) is None:
            out[side] = 1.0
        else:
            rem = float(liftoff_s[side]) - config.distribution_unload_lead_s - float(t_s)
            out[side] = float(np.clip(rem / config.distribution_unload_s, 0.0, 1.0))
    if out["left"] + out["right"] < 1.0:  # both unloading (or none in contact): keep them summing to 1
        if out["left"] == out["right"] == 0.0:
            out = {s: (1.0 if in_contact[s] else 0.0) for s in SIDES}
            if not any(out.values()):
                out = {"left": 1.0, "right": 1.0}
        else:
            tot = out["left"] + out["right"]
            out = {s: out[s] / tot for s in SIDES}
    return out


def release_height_m(t_s: float, release_start_s: float | None, last_liftoff_s: float | None,
                     config: WrenchDistributionConfig) -> float:
    """The release raise of a foot's sole target at time ``t_s`` [m] (``distribution_release_m``):
    h times a quintic rise from 0 to 1 over ``distribution_release_s`` from ``release_start_s``
    (None: not released, 0), times a linear decay from 1 to 0 over
    ``distribution_release_decay_s`` after the planned lift-off ``last_liftoff_s`` (None, or
    before it: 1)."""
    h = config.distribution_release_m
    if h == 0.0 or release_start_s is None:
        return 0.0
    x = min((t_s - release_start_s) / config.distribution_release_s, 1.0)
    if x <= 0.0:
        return 0.0
    rise = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    decay = 1.0
    if last_liftoff_s is not None and t_s >= last_liftoff_s:
        decay = max(0.0, 1.0 - (t_s - last_liftoff_s) / config.distribution_release_decay_s)
    return h * rise * decay


def unloading_polygon(corners_in_world_m: dict, limits: dict) -> np.ndarray:
    """Support vertices (V, 2) for the inner loop during the ramp: a foot with share limit s < 1
    has its corners pulled toward the other foot's centre by the factor s (at s = 0 only the other
    foot remains), so the polygon the commanded ZMP is clamped to shrinks with the force the foot
    may carry. ``corners_in_world_m``: per side in contact the (4, 2) corners."""
    pts = []
    for side in SIDES:
        if side not in corners_in_world_m:
            continue
        c = np.asarray(corners_in_world_m[side], dtype=float)[:, :2]
        other = "right" if side == "left" else "left"
        s = float(limits[side])
        if s < 1.0 and other in corners_in_world_m:
            centre = np.asarray(corners_in_world_m[other], dtype=float)[:, :2].mean(axis=0)
            c = centre + s * (c - centre)
        pts.append(c)
    return np.vstack(pts)


def _project(point: np.ndarray, rect: FootRectangle, margin: float) -> np.ndarray:
    h = np.maximum(rect.half_size_m - margin, 0.0)
    local = rect.axes_in_world.T @ (point - rect.centre_in_world_m)
    return rect.centre_in_world_m + rect.axes_in_world @ np.clip(local, -h, h)


def _inside(point: np.ndarray, rect: FootRectangle, margin: float, tol: float = 1e-9) -> bool:
    h = np.maximum(rect.half_size_m - margin, 0.0)
    local = rect.axes_in_world.T @ (point - rect.centre_in_world_m)
    return bool(np.all(np.abs(local) <= h + tol))


def _qp(u: np.ndarray, rects: dict, limits: dict, config: WrenchDistributionConfig):
    """(a_L, p_L, a_R, p_R) by clarabel. x = [a_L, m_L (2), a_R, m_R (2), e (2)], m_i = a_i (p_i - u)
    (so the numbers stay small), tau_i = m_i - a_i (c_i - u), sum m_i = e."""
    import clarabel
    from scipy import sparse

    n = 8
    P = np.zeros((n, n))
    q = np.zeros(n)
    for j, side in enumerate(SIDES):
        i = 3 * j
        d = rects[side].centre_in_world_m - u
        # ||m - a d||^2 = m.m - 2 a d.m + a^2 d.d
        P[i, i] += 2 * d @ d
        P[i + 1:i + 3, i + 1:i + 3] += 2 * np.eye(2)
        P[i, i + 1:i + 3] += -2 * d
        P[i + 1:i + 3, i] += -2 * d
    P[6:8, 6:8] += 2 * config.distribution_zmp_slack_weight * np.eye(2)
    P = P / 2  # clarabel minimises x'Px/2 + q'x
    rows_eq, b_eq = [], []
    r = np.zeros(n); r[0] = 1; r[3] = 1
    rows_eq.append(r); b_eq.append(1.0)
    for k in range(2):
        r = np.zeros(n); r[1 + k] = 1; r[4 + k] = 1; r[6 + k] = -1
        rows_eq.append(r); b_eq.append(0.0)
    rows_in, b_in = [], []
    for j, side in enumerate(SIDES):
        i = 3 * j
        rect = rects[side]
        h = np.maximum(rect.half_size_m - config.distribution_cop_margin_m, 0.0)
        d = rect.centre_in_world_m - u
        for k in range(2):
            e = rect.axes_in_world[:, k]
            for sgn in (1.0, -1.0):  # sgn e.(m - a d) <= h a
                r = np.zeros(n)
                r[i + 1:i + 3] = sgn * e
                r[i] = -sgn * (e @ d) - h[k]
                rows_in.append(r); b_in.append(0.0)
        r = np.zeros(n); r[i] = -1; rows_in.append(r); b_in.append(0.0)
        r = np.zeros(n); r[i] = 1; rows_in.append(r); b_in.append(float(limits[side]))
    A = sparse.csc_matrix(np.vstack(rows_eq + rows_in))
    b = np.array(b_eq + b_in)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(sparse.csc_matrix(np.triu(P)), q, A, b,
                                    [clarabel.ZeroConeT(len(b_eq)), clarabel.NonnegativeConeT(len(b_in))], settings)
    sol = solver.solve()
    if str(sol.status) not in ("Solved", "AlmostSolved", "SolverStatus.Solved", "SolverStatus.AlmostSolved"):
        raise ParameterError("wrench_distribution", f"QP not solved: {sol.status}")
    x = np.asarray(sol.x, dtype=float)
    out = {}
    for j, side in enumerate(SIDES):
        a = float(np.clip(x[3 * j], 0.0, 1.0))
        p = u + x[3 * j + 1:3 * j + 3] / a if a > 1e-9 else rects[side].centre_in_world_m.copy()
        out[side] = (a, _project(p, rects[side], config.distribution_cop_margin_m))
    return out


def distribute(normal_force_n: float, zmp_in_world_m: np.ndarray, tangential_force_n: np.ndarray,
               rects: dict, limits: dict, config: WrenchDistributionConfig) -> Distribution:
    """The distribution of the module docstring ((D1), (D2) or the QP; proportional tangential split).

    Args:
        normal_force_n: F_z (> 0) [N].
        zmp_in_world_m: commanded ZMP u (2,) [m].
        tangential_force_n: net horizontal contact force F_t (2,) [N].
        rects: per side a :class:`FootRectangle`.
        limits: per side the share limit s_i in [0, 1] (:func:`share_limits`); s_L + s_R >= 1.
    """
    fz = float(normal_force_n)
    if not fz > 0.0:
        raise ParameterError("normal_force_n", f"must be > 0, got {normal_force_n!r}")
    if limits["left"] + limits["right"] < 1.0 - 1e-12:
        raise ParameterError("limits", f"the share limits must sum to >= 1, got {limits}")
    u = np.asarray(zmp_in_world_m, dtype=float)[:2]
    margin = config.distribution_cop_margin_m
    shares = cops = None
    closed = True
    if limits["left"] == 0.0 or limits["right"] == 0.0:
        one = "left" if limits["right"] == 0.0 else "right"
        shares = {one: 1.0, ("right" if one == "left" else "left"): 0.0}
        cops = {s: (_project(u, rects[s], margin) if s == one else rects[s].centre_in_world_m.copy()) for s in SIDES}
    else:
        cl, cr = rects["left"].centre_in_world_m, rects["right"].centre_in_world_m
        d = cl - cr
        a = float((u - cr) @ d / (d @ d))
        if 1.0 - limits["right"] <= a <= limits["left"]:
            tau = 0.5 * (u - a * cl - (1.0 - a) * cr)
            pl = cl + tau / a if a > 0 else cl.copy()
            pr = cr + tau / (1.0 - a) if a < 1 else cr.copy()
            if (a == 0 or _inside(pl, rects["left"], margin)) and (a == 1 or _inside(pr, rects["right"], margin)):
                shares, cops = {"left": a, "right": 1.0 - a}, {"left": pl, "right": pr}
        if shares is None:
            closed = False
            sol = _qp(u, rects, limits, config)
            shares = {s: sol[s][0] for s in SIDES}
            tot = shares["left"] + shares["right"]
            shares = {s: shares[s] / tot for s in SIDES}
            cops = {s: sol[s][1] for s in SIDES}
    realised = shares["left"] * cops["left"] + shares["right"] * cops["right"]
    ft = np.asarray(tangential_force_n, dtype=float)[:2].copy()
    cap = config.distribution_friction / math.sqrt(2.0) * fz
    saturated = bool(np.max(np.abs(ft)) > cap)
    if saturated:
        ft *= cap / float(np.max(np.abs(ft)))
    feet = {s: FootWrench(shares[s] * fz, cops[s], shares[s] * ft) for s in SIDES}
    return Distribution(feet, closed, realised - u, saturated)
