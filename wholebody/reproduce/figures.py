"""Figures of the LIPM reproduction (paper Figs. 2-6 analogs), drawn with matplotlib (Agg)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import DependencyError

if TYPE_CHECKING:  # pragma: no cover
    from .reproduction import Reproduction


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover
        raise DependencyError("figures need matplotlib: pip install matplotlib") from exc
    return plt


def _support(ax, ref, i, t):
    ax.fill_between(t, ref.support_min_m[:, i], ref.support_max_m[:, i], color="0.85", step="post",
                    label="support region")


def draw_figures(rep: "Reproduction", out_dir: Path) -> list[Path]:
    plt = _plt()
    out_dir = Path(out_dir)
    t = rep.ref.time_s
    files = []

    def save(fig, name):
        path = out_dir / name
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)

    # Fig. 2: reference CoM and ZMP.
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, axis in enumerate(("x", "y")):
        ax = axes[i]
        _support(ax, rep.ref, i, t)
        ax.plot(t, rep.ref.zmp_m[:, i], "b", lw=1.2, label="reference ZMP mu")
        ax.plot(t, rep.phi[axis][:-1, 0], "r", lw=1.2, label="reference CoM phi (5)")
        ax.set_ylabel(f"{axis} [m]")
        ax.legend(loc="upper left", fontsize=8)
    axes[1].set_xlabel("time [s]")
    fig.suptitle("Fig. 2 analog: reference CoM and ZMP trajectories")
    save(fig, "fig2_reference.png")

    # Fig. 3: worst-case disturbance (16) at gamma and 2 gamma.
    for i, axis in enumerate(("x", "y")):
        wc = rep.worst_case[axis]
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        for ax, scale in zip(axes, (1.0, 2.0)):
            run, _ = wc["runs"][scale]
            _support(ax, rep.ref, i, t)
            ax.plot(t, rep.ref.zmp_m[:, i], "b--", lw=1, label="reference ZMP")
            ax.plot(t, run.u, "r", lw=1.2, label="real ZMP u")
            ax.axvline(wc["k_peak"] * rep.lipm.dt_s, color="k", lw=0.6, ls=":")
            verdict = "inside" if run.inside_support else "LEAVES the support region"
            ax.set_title(f"||w||_2 = {scale:g} gamma_{axis} = {scale * rep.robust[axis].gamma_certified:.1f}: "
                         f"peak |z| = {run.zmp_error_inf_m:.4f} m (sigma {rep.robust[axis].sigma_m}) -> {verdict}",
                         fontsize=9)
            ax.set_ylabel(f"{axis} [m]")
            ax.legend(loc="upper left", fontsize=8)
        axes[1].set_xlabel("time [s]")
        fig.suptitle(f"Fig. 3 analog ({axis}): ZMP under the worst-case disturbance (16)")
        save(fig, f"fig3_worst_case_{axis}.png")

    # Fig. 3 analog with random forces: distribution of peak |z| / sigma.
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, axis in zip(axes, ("x", "y")):
        for scale, color in ((1.0, "tab:green"), (2.0, "tab:red")):
            peaks = rep.random[axis][scale]
            ax.hist(peaks, bins=40, alpha=0.6, color=color,
                    label=f"{scale:g} gamma: max {peaks.max():.3f}, {100 * np.mean(peaks > 1):.0f}% > 1")
        ax.axvline(1.0, color="k", lw=1)
        ax.set_xlabel("peak |z| / sigma")
        ax.set_title(f"{axis}: {rep.random[axis][1.0].size} random forces per level", fontsize=9)
        ax.legend(fontsize=8)
    fig.suptitle("Random finite-energy forces at gamma and 2 gamma")
    save(fig, "fig3_random.png")

    # Fig. 4: the table disturbances.
    fig, axes = plt.subplots(2, 1, figsize=(9, 4.5), sharex=True)
    for ax, axis in zip(axes, ("x", "y")):
        for dist in ("push", "impacts"):
            ax.plot(t, rep.table_w[(axis, dist)], lw=1, label=dist)
        ax.set_ylabel(f"f_{axis} [N]")
        ax.set_xlim(3.5, 6.0)
        ax.legend(fontsize=8)
    axes[1].set_xlabel("time [s]")
    fig.suptitle("Fig. 4 analog: external forces of the Tables II/III runs")
    save(fig, "fig4_disturbance.png")

    # Figs. 5 and 6: CoM and ZMP, robust vs H-infinity (this implementation's gains).
    for dist in ("push", "impacts"):
        for name, key, title in ((f"fig5_com_{dist}.png", "com", "reference and real CoM"),
                                 (f"fig6_zmp_{dist}.png", "zmp", "reference and real ZMP")):
            fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
            for i, (ax, axis) in enumerate(zip(axes, ("x", "y"))):
                if key == "zmp":
                    _support(ax, rep.ref, i, t)
                    ax.plot(t, rep.ref.zmp_m[:, i], "k--", lw=1, label="reference")
                else:
                    ax.plot(t, rep.phi[axis][:-1, 0], "k--", lw=1, label="reference")
                for run in rep.tables[(axis, dist)][:5]:
                    y = run.u if key == "zmp" else run.x[:-1, 0]
                    ax.plot(t, y, lw=1, label=run.label)
                ax.set_ylabel(f"{axis} [m]")
                ax.set_xlim(3.5, 7.0)
                win = (t >= 3.5) & (t <= 7.0)
                ax.set_ylim(rep.ref.zmp_m[win, i].min() - 0.2, rep.ref.zmp_m[win, i].max() + 0.2)
                ax.legend(loc="upper left", fontsize=7, ncol=2)
            axes[1].set_xlabel("time [s]")
            fig.suptitle(f"Fig. {name[3]} analog: {title}, disturbance '{dist}'")
            save(fig, name)
    return files
