"""Plots: the five PNGs exist with fixed size, are byte-deterministic, and draw the data
they claim (lines checked against the channels on the open figures)."""

from __future__ import annotations

import numpy as np
import pytest

from record_synthetic import synthetic_talos_run
from wholebody.record import plots


@pytest.fixture(scope="module")
def run():
    return synthetic_talos_run(0.6)


def _line(ax, label):
    for line in ax.get_lines():
        if line.get_label() == label:
            return line
    raise AssertionError(f"no line {label!r} in {[l.get_label() for l in ax.get_lines()]}")


def test_five_pngs_fixed_size_and_deterministic(run, tmp_path):
    import matplotlib.image as mpimg

    a = plots.write_plots(run.timeseries, run.summary, run.metadata, tmp_path / "a")
    b = plots.write_plots(run.timeseries, run.summary, run.metadata, tmp_path / "b")
    assert [p.name for p in a] == list(plots.PLOT_FILES)
    sizes = {}
    for pa, pb in zip(a, b):
        assert pa.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert pa.read_bytes() == pb.read_bytes(), pa.name
        sizes[pa.name] = mpimg.imread(pa).shape[:2]
    assert sizes["zmp.png"] == (650, 900) and sizes["zmp_top_view.png"] == (700, 700)


def test_zmp_plot_draws_reference_commanded_measured_and_support_band(run):
    ts = run.timeseries
    fig = plots.plot_zmp(ts, run.summary, run.metadata, None)
    try:
        for i, ax in enumerate(fig.axes[:2]):
            np.testing.assert_array_equal(_line(ax, "measured (contacts)").get_ydata(), ts["zmp_contacts_m"][:, i])
            np.testing.assert_array_equal(_line(ax, "reference mu").get_ydata(), ts["zmp_ref_m"][:, i])
            np.testing.assert_array_equal(_line(ax, "commanded u").get_ydata(), ts["zmp_cmd_m"][:, i])
            sigma = run.summary["zmp"]["xy"[i]]["sigma_m"]
            band = [l for l in ax.get_lines() if l.get_label().startswith("mu +- sigma")][0]
            np.testing.assert_allclose(band.get_ydata(), ts["zmp_ref_m"][:, i] + sigma)
            # the support band spans the polygon extent on that axis
            verts = ax.collections[0].get_paths()[0].vertices[:, 1]
            poly = ts["support_polygon_m"][0, :, i]
            assert verts.max() == pytest.approx(np.nanmax(poly)) and verts.min() == pytest.approx(np.nanmin(poly))
    finally:
        plots._plt().close(fig)


def test_push_plot_and_margin_plot_data(run):
    ts = run.timeseries
    fig = plots.plot_push(ts, run.summary, None)
    try:
        np.testing.assert_array_equal(_line(fig.axes[0], "f_y").get_ydata(), ts["push_force_n"][:, 1])
        spans = [p for p in fig.axes[0].patches]
        assert len(spans) == 1  # one shaded push interval
        assert "impulse 6.00 N s" in fig.axes[0].get_title()
    finally:
        plots._plt().close(fig)
    fig = plots.plot_margin(ts, run.summary, None)
    try:
        m = ts["support_margin_m"]
        np.testing.assert_allclose(_line(fig.axes[0], "margin of the measured ZMP").get_ydata(), m * 1e3)
        k = int(np.argmin(m))
        assert any(l.get_label() == f"min {m[k] * 1e3:.2f} mm at {ts['time_s'][k]:.3f} s" for l in fig.axes[0].get_lines())
    finally:
        plots._plt().close(fig)


def test_top_view_footprints_are_the_box_feet(run):
    from wholebody.body import load_robot_model

    robot = load_robot_model("talos")
    feet = plots.footprints_from_run(run.timeseries, run.metadata)
    assert len(feet) == 2  # both feet, in contact from the first sample
    for corners, side in zip(feet, ("left", "right")):
        sides = np.linalg.norm(np.diff(np.vstack([corners, corners[:1]]), axis=0), axis=1)
        np.testing.assert_allclose(sorted(sides), sorted([robot.feet[side].length_m] * 2 + [robot.feet[side].width_m] * 2),
                                   atol=1e-5)  # SRDF posture: feet tilted by ~1e-3 rad
    fig = plots.plot_top_view(run.timeseries, run.summary, run.metadata, None, feet)
    try:
        ax = fig.axes[0]
        assert ax.get_aspect() == 1.0
        np.testing.assert_array_equal(_line(ax, "measured (contacts)").get_xdata(), run.timeseries["zmp_contacts_m"][:, 0])
    finally:
        plots._plt().close(fig)
