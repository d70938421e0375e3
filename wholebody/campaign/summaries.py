"""Campaign summaries: survival maps, admissible energy vs gamma_certified, a Markdown table.

Definitions (per controller and push direction, over the ``ok`` rows of the store):

* push direction: of the case's first push -- ``atan2(fy, fx)`` of ``force_n``, an energy push's
  ``direction_deg``, or 0/90 deg for
  ``axis: x|y`` pushes (180/270 when ``energy_gamma`` < 0); degrees in [0, 360).
* push energy: the summary's ``pushes.0.energy_l2`` (paper sense, ``(sum_k f[k]^2)^(1/2)`` over
  1 ms samples); in units of gamma: ``energy_l2 / gamma_certified`` when the summary reports
  ``pushes.0.gamma_certified``, else the scenario's ``energy_gamma``, else (a force push along
  an axis) ``energy_l2 / gamma_certified`` of the robot's robust controller on that axis
  (:func:`gamma_certified`, synthesized here).
* *ZMP inside*: ``zmp_left_support`` is false (the measured ZMP stayed strictly inside the support
  polygon); *survived*: ``fell`` is false.
* admissible energy (inside / survived): the largest tested energy such that every tested
  energy up to it passed -- i.e. the largest pass below the first failure -- over every case of
  that controller and direction (other grid entries such as push timing are pooled, so it is
  the worst case over them). When the campaign mixes push shapes, each shape is its own curve
  (``robust (worst_case)``). If nothing failed it
  is a lower bound (marked ``>=`` in the table, hollow markers in the plots); if the smallest
  tested energy already failed it is 0 (marked ``<``).

Files written into the campaign directory: ``survival_<controller>.png`` (polar: direction vs
admissible energy, both criteria), ``admissible_vs_gamma.png`` (per axis x / y and controller:
admissible energy in units of gamma_certified, the certified level 1 drawn), ``summary.md``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable

from .case import push_direction_deg
from .store import read_results


@dataclass(frozen=True)
class Admissible:
    """Admissible energy of one (controller, direction) from the tested energies.

    Attributes:
        energy: largest passing energy below the first failure (0.0 if the smallest failed).
        first_failure: smallest failing energy (None if nothing failed: ``energy`` is a lower bound).
        n_tested: number of tested energies.
    """

    energy: float
    first_failure: float | None
    n_tested: int

    @property
    def bounded(self) -> bool:
        return self.first_failure is not None

    def text(self, digits: int = 3) -> str:
        if self.first_failure is None:
            return f">= {self.energy:.{digits}g}"
        if self.energy == 0.0:
            return f"< {self.first_failure:.{digits}g}"
        return f"{self.energy:.{digits}g}"


def admissible(points: Iterable[tuple[float, bool]]) -> Admissible:
    """Largest energy e such that every tested energy <= e passed (see module docstring)."""
    pts = sorted(points)
    best = 0.0
    for energy, passed in pts:
        if not passed:
            return Admissible(best, energy, len(pts))
        best = energy
    return Admissible(best, None, len(pts))


@dataclass(frozen=True)
class CaseView:
    """What the summaries need from one ok row."""

    controller: str
    direction_deg: float | None
    axis: str | None
    energy_l2: float | None
    energy_gamma: float | None
    inside: bool
    survived: bool
    profile: str | None = None


def case_views(rows: list[dict[str, Any]]) -> list[CaseView]:
    """CaseViews of the ok rows of a result table (``table.to_pylist()``)."""
    views = []
    for row in rows:
        if row.get("status") != "ok":
            continue
        scenario = json.loads(row["scenario_json"]) if row.get("scenario_json") else {}
        pushes = scenario.get("pushes") or []
        push = pushes[0] if pushes else {}
        controller = row.get("controller") or scenario.get("controller") or "?"
        energy = _num(row.get("pushes.0.energy_l2"))
        gamma_cert = _num(row.get("pushes.0.gamma_certified"))
        direction = push_direction_deg(push) if push else None
        axis = _axis_of(push, direction)
        if energy is not None and gamma_cert:
            energy_gamma = energy / gamma_cert
        elif push.get("energy_gamma") is not None:
            energy_gamma = abs(float(push["energy_gamma"]))
        elif energy is not None and axis is not None and scenario.get("robot"):
            gamma = gamma_certified(str(scenario["robot"]), axis)
            energy_gamma = energy / gamma if gamma else None
        else:
            energy_gamma = None
        views.append(CaseView(
            controller=str(controller), direction_deg=direction, axis=axis,
            energy_l2=energy, energy_gamma=energy_gamma,
            inside=not bool(row.get("zmp_left_support")), survived=not bool(row.get("fell")),
            profile=push.get("profile"),
        ))
    if len({v.profile for v in views}) > 1:  # one curve per controller and push shape
        views = [replace(v, controller=f"{v.controller} ({v.profile})") for v in views]
    return views


@lru_cache(maxsize=None)
def gamma_certified(robot: str, axis: str) -> float | None:
    """gamma_certified of ``robot``'s robust controller (Theorem 1 optimum) on ``axis``, for
    force pushes along an axis (energy pushes carry it in their summary). None if unavailable."""
    try:
        from ..synthesis import synthesize_robust

        if robot == "paper":
            from ..params import load_robot_params

            params = load_robot_params("paper")
        else:
            from ..body import load_robot_model

            params = load_robot_model(robot).robot_params()
        return float(synthesize_robust(params, axis).gamma_certified)
    except Exception:  # noqa: BLE001 - a summary without this plot is still a summary
        return None


def _num(value: Any) -> float | None:
    if value is None:
        return None
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def _axis_of(push: dict[str, Any], direction: float | None) -> str | None:
    if push.get("axis") in ("x", "y"):
        return push["axis"]
    if direction is None:
        return None
    for axis, angles in (("x", (0.0, 180.0, 360.0)), ("y", (90.0, 270.0))):
        if any(abs(direction - a) < 1e-6 for a in angles):
            return axis
    return None


def survival_table(views: list[CaseView], *, units: str = "l2") -> dict[str, dict[float, dict[str, Admissible]]]:
    """controller -> direction -> {"inside": Admissible, "survived": Admissible}.

    ``units``: ``"l2"`` (energy_l2) or ``"gamma"`` (units of gamma_certified).
    """
    groups: dict[str, dict[float, list[CaseView]]] = {}
    for v in views:
        energy = v.energy_l2 if units == "l2" else v.energy_gamma
        if v.direction_deg is None or energy is None:
            continue
        groups.setdefault(v.controller, {}).setdefault(round(v.direction_deg, 3), []).append(v)
    out: dict[str, dict[float, dict[str, Admissible]]] = {}
    for ctrl, by_dir in groups.items():
        out[ctrl] = {}
        for direction, vs in sorted(by_dir.items()):
            energies = [(v.energy_l2 if units == "l2" else v.energy_gamma) for v in vs]
            out[ctrl][direction] = {
                "inside": admissible(zip(energies, (v.inside for v in vs))),
                "survived": admissible(zip(energies, (v.survived for v in vs))),
            }
    return out


def write_summaries(out_dir: str | Path) -> list[Path]:
    """Write the plots and ``summary.md`` of a campaign directory; returns the written paths."""
    out_dir = Path(out_dir)
    table = read_results(out_dir)
    rows = table.to_pylist()
    views = case_views(rows)
    l2 = survival_table(views, units="l2")
    gamma = survival_table(views, units="gamma")
    written = write_plots(l2, gamma, out_dir)
    md = out_dir / "summary.md"
    md.write_text(markdown_summary(rows, l2, _per_axis(gamma), gamma))
    written.append(md)
    return written


def write_plots(l2: dict[str, dict[float, dict[str, Admissible]]],
                gamma: dict[str, dict[float, dict[str, Admissible]]], dest_dir: str | Path) -> list[Path]:
    """Draw ``survival_<controller>.png`` (from ``l2``, the ``units="l2"`` :func:`survival_table`)
    and ``admissible_vs_gamma.png`` (from ``gamma``, the ``units="gamma"`` one, when an axis has
    entries) into ``dest_dir``; returns the written paths."""
    dest_dir = Path(dest_dir)
    written: list[Path] = []
    if l2:
        plt = _pyplot()
        for ctrl, by_dir in l2.items():
            path = dest_dir / f"survival_{_safe(ctrl)}.png"
            _plot_survival(plt, ctrl, by_dir, path)
            written.append(path)
    per_axis = _per_axis(gamma)
    if per_axis:
        plt = _pyplot()
        path = dest_dir / "admissible_vs_gamma.png"
        _plot_axis(plt, per_axis, path)
        written.append(path)
    return written


def _per_axis(gamma: dict[str, dict[float, dict[str, Admissible]]]) -> dict[str, dict[str, dict[str, Admissible]]]:
    """controller -> axis -> criterion -> Admissible (the worst of the axis' two directions)."""
    out: dict[str, dict[str, dict[str, Admissible]]] = {}
    for ctrl, by_dir in gamma.items():
        for direction, adm in by_dir.items():
            axis = _axis_of({}, direction)
            if axis is None:
                continue
            slot = out.setdefault(ctrl, {}).setdefault(axis, {})
            for crit, a in adm.items():
                if crit not in slot or a.energy < slot[crit].energy:
                    slot[crit] = a
    return out


def markdown_summary(rows: list[dict[str, Any]], l2: dict, per_axis: dict, gamma: dict | None = None) -> str:
    """The Markdown summary: counts per controller, admissible energies per direction and axis
    (per direction also in units of gamma when ``gamma``, the ``units="gamma"`` table, has them:
    gamma_certified of the push, gamma(theta) for a push along ``direction_deg``)."""
    lines = ["# Campaign summary", ""]
    counts: dict[str, dict[str, int]] = {}
    for row in rows:
        scenario = json.loads(row["scenario_json"]) if row.get("scenario_json") else {}
        ctrl = str(row.get("controller") or scenario.get("controller") or "?")
        c = counts.setdefault(ctrl, {"cases": 0, "ok": 0, "error": 0, "fell": 0, "zmp_left": 0})
        c["cases"] += 1
        c[row.get("status", "error")] = c.get(row.get("status", "error"), 0) + 1
        if row.get("status") == "ok":
            c["fell"] += bool(row.get("fell"))
            c["zmp_left"] += bool(row.get("zmp_left_support"))
    lines += ["| controller | cases | ok | error | fell | ZMP left support |", "|---|---|---|---|---|---|"]
    for ctrl, c in sorted(counts.items()):
        lines.append(f"| {ctrl} | {c['cases']} | {c['ok']} | {c['error']} | {c['fell']} | {c['zmp_left']} |")
    if l2:
        lines += ["", "## Admissible push energy per direction (energy_l2 of the summary)", "",
                  "Largest tested energy with every smaller tested energy passing; `>=`: nothing failed "
                  "(lower bound), `<`: the smallest tested energy failed.", "",
                  "| controller | direction [deg] | ZMP strictly inside | survived (no fall) | tested "
                  "| inside [gamma] | survived [gamma] |",
                  "|---|---|---|---|---|---|---|"]
        for ctrl, by_dir in sorted(l2.items()):
            for direction, adm in by_dir.items():
                in_gamma = ((gamma or {}).get(ctrl) or {}).get(direction)
                cells = ([in_gamma["inside"].text(), in_gamma["survived"].text()] if in_gamma else ["-", "-"])
                lines.append(f"| {ctrl} | {direction:g} | {adm['inside'].text()} | {adm['survived'].text()} "
                             f"| {adm['inside'].n_tested} | {cells[0]} | {cells[1]} |")
    if per_axis:
        lines += ["", "## Admissible energy in units of gamma_certified (worst direction of each axis)", "",
                  "| controller | axis | ZMP strictly inside [gamma] | survived [gamma] |", "|---|---|---|---|"]
        for ctrl, axes in sorted(per_axis.items()):
            for axis, adm in sorted(axes.items()):
                lines.append(f"| {ctrl} | {axis} | {adm['inside'].text()} | {adm['survived'].text()} |")
    errors = [r for r in rows if r.get("status") == "error"]
    if errors:
        lines += ["", f"## Errors ({len(errors)})", ""]
        for r in errors[:20]:
            lines.append(f"- `{r['case_id']}`: {r.get('error')}")
        if len(errors) > 20:
            lines.append(f"- ... {len(errors) - 20} more")
    return "\n".join(lines) + "\n"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name)


def _plot_survival(plt, ctrl: str, by_dir: dict[float, dict[str, Admissible]], path: Path) -> None:
    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="polar")
    dirs = sorted(by_dir)
    for crit, color, label in (("inside", "tab:blue", "ZMP strictly inside"),
                               ("survived", "tab:orange", "survived (no fall)")):
        theta = [math.radians(d) for d in dirs]
        radius = [by_dir[d][crit].energy for d in dirs]
        if len(dirs) > 1:
            gaps = [b - a for a, b in zip(dirs, dirs[1:])]
            closed = len(dirs) > 2 and 360.0 - dirs[-1] + dirs[0] <= max(gaps) + 1e-9  # full circle
            ax.plot(theta + theta[:1] if closed else theta, radius + radius[:1] if closed else radius,
                    color=color, label=label)
        bounded = [by_dir[d][crit].bounded for d in dirs]
        ax.scatter([t for t, b in zip(theta, bounded) if b], [r for r, b in zip(radius, bounded) if b],
                   color=color, zorder=3, label=None if len(dirs) > 1 else label)
        ax.scatter([t for t, b in zip(theta, bounded) if not b], [r for r, b in zip(radius, bounded) if not b],
                   facecolors="none", edgecolors=color, zorder=3)
    ax.set_title(f"{ctrl}: admissible push energy_l2 per direction\n(hollow: lower bound, nothing failed)",
                 fontsize=9)
    ax.legend(loc="lower left", fontsize=8, bbox_to_anchor=(-0.1, -0.12))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_axis(plt, per_axis: dict[str, dict[str, dict[str, Admissible]]], path: Path) -> None:
    ctrls = sorted(per_axis)
    fig, axes = plt.subplots(2, 1, figsize=(max(7.0, 0.5 * len(ctrls) + 2.0), 8), sharey=True)
    width = 0.38
    for ax, axis in zip(axes, ("x", "y")):
        xs = range(len(ctrls))
        for k, (crit, color) in enumerate((("inside", "tab:blue"), ("survived", "tab:orange"))):
            vals = [per_axis[c].get(axis, {}).get(crit) for c in ctrls]
            heights = [v.energy if v is not None else 0.0 for v in vals]
            bars = ax.bar([x + (k - 0.5) * width for x in xs], heights, width, color=color,
                          label="ZMP strictly inside" if crit == "inside" else "survived (no fall)")
            for bar, v in zip(bars, vals):
                if v is not None and not v.bounded:
                    bar.set_hatch("//")
        ax.axhline(1.0, color="k", lw=1, ls="--", label="gamma_certified")
        ax.set_xticks(list(xs))
        ax.set_xticklabels(ctrls, rotation=35, ha="right", fontsize=8)
        ax.set_title(f"axis {axis}")
        ax.set_ylabel("admissible energy / gamma_certified")
    axes[0].legend(fontsize=8)
    fig.suptitle("Admissible push energy vs the certified bound (hatched: lower bound)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
