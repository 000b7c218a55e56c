"""What a reader sees in the figures: units on every axis, legends that say what line styles mean, curves that
follow their data in order, labels that do not overlap."""

from __future__ import annotations

import re

import numpy as np
import pytest

from railhunt.figures.bifurcation import bifurcation_figure, place_labels, steady_figure, structure_range
from railhunt.figures.compare import exact_vs_approximations
from railhunt.figures.orbits import orbit_branches
from railhunt.figures.phase import phase_portraits

UNIT = re.compile(r"\((mm|m/s|km/h|%|Hz|1/s|s|rad|dB re 1 m)\)")


def _data_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.lines]


def assert_axes_have_units(fig):
    fig.canvas.draw()
    for ax in _data_axes(fig):
        for label, axis in ((ax.get_xlabel(), ax.xaxis), (ax.get_ylabel(), ax.yaxis)):
            if not any(t.get_visible() and t.get_text() for t in axis.get_ticklabels()):
                continue  # an axis shared with the panel below shows its numbers (and unit) there
            assert UNIT.search(label), f"axis label without a unit: {label!r}"
            # a scale factor or offset printed beside the axis would change what the numbers mean
            assert axis.get_offset_text().get_text() == "", \
                f"{label!r} has an offset {axis.get_offset_text().get_text()!r}"


def legend_entries(ax) -> dict:
    leg = ax.get_legend()
    assert leg is not None
    return {t.get_text(): h for t, h in zip(leg.get_texts(), leg.legend_handles)}


def assert_line_styles_mean_stability(ax):
    """Only the 'unstable' entry of a legend is dashed; 'stable' and 'unstable' are both there."""
    ent = legend_entries(ax)
    assert {"stable", "unstable"} <= set(ent)
    for text, h in ent.items():
        ls = h.get_linestyle() if hasattr(h, "get_linestyle") else "-"
        if text == "unstable":
            assert ls == "--"
        elif getattr(h, "get_marker", lambda: "None")() in ("None", None, ""):
            assert ls == "-", f"legend entry {text!r} is drawn {ls!r}: line style means stability"


def _branch_rows():
    """Two branches of a steady-state table: branch 1 from a subcritical Hopf point at 380 km/h, unstable down
    to a fold at 330 km/h and stable above; branch 2 an isola with a fold at 340 km/h."""
    rows = []
    for k, (v, y) in enumerate([(380, 0.0001), (360, 0.003), (340, 0.006), (330, 0.0085), (340, 0.0095),
                                (380, 0.0102), (420, 0.0106)]):
        rows.append({"v_kmh": float(v), "y_max_m": y, "stable": k >= 3, "branch": 1, "piece": 1,
                     "point_type": "fold" if k == 3 else "regular", "a1": y, "a2": y / 10, "theta": 0.1 * k,
                     "chart": 0})
    for k, (v, y) in enumerate([(400, 0.0098), (345, 0.0099), (340, 0.0100), (345, 0.0101), (400, 0.0103)]):
        rows.append({"v_kmh": float(v), "y_max_m": y, "stable": k >= 2, "branch": 2, "piece": 1,
                     "point_type": "regular", "a1": y, "a2": y / 5, "theta": -0.1 * k, "chart": 0})
    summary = {"v_cr_kmh": 380.0, "v_nl_kmh": 330.0, "flange_clearance_m": 0.0091,
               "settings": {"v_range_kmh": [250.0, 750.0]},
               "labels": {"A": {"v_kmh": 380.0}, "B": {"v_kmh": 330.0, "y_max_m": 0.0085},
                          "C": {"v_kmh": 340.0, "y_max_m": 0.0100}, "D": {"v_kmh": 341.0, "y_max_m": 0.0101}},
               "v_nl_candidates": [{"v_kmh": 330.0, "y_max_m": 0.0085}]}
    return rows, summary


@pytest.mark.slow
def test_bifurcation_diagram_legend_zoom_and_labels():
    rows, summary = _branch_rows()
    fig = bifurcation_figure([(rows, summary, "Case II, linear creep")], zoom=True)
    assert_axes_have_units(fig)
    top, zoom = fig.axes[0], fig.axes[1]
    assert_line_styles_mean_stability(top)
    assert {"branch 1", "branch 2"} <= set(legend_entries(top))
    # the zoom shows where the labelled points, v_nl and v_cr lie, not the whole 250-750 km/h
    lo, hi = zoom.get_xlim()
    assert (lo, hi) == pytest.approx(structure_range(summary)) and lo < 330 and hi > 380 and hi - lo < 100
    # C and D sit 1 km/h apart: their labels must not overlap (in either panel)
    fig.canvas.draw()
    for ax in (top, zoom):
        boxes = {t.get_text(): t.get_window_extent() for t in ax.texts}
        assert {"A", "B", "C", "D"} <= set(boxes)
        names = sorted(boxes)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                assert not boxes[a].overlaps(boxes[b]), f"labels {a} and {b} overlap"


def test_place_labels_separates_coincident_points():
    from railhunt.figures import new_figure

    fig, ax = new_figure()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    texts = place_labels(ax, [("B", 5.0, 5.0), ("D", 5.0, 5.0), ("C", 5.01, 5.0)])
    fig.canvas.draw()
    boxes = [t.get_window_extent() for t in texts]
    assert not any(boxes[i].overlaps(boxes[j]) for i in range(3) for j in range(i + 1, 3))


def test_steady_figure_says_what_dashed_means():
    rows, summary = _branch_rows()
    fig = steady_figure([(rows, summary, "Case I, linear creep")])
    assert_line_styles_mean_stability(fig.axes[0])
    assert "(mm)" in fig.axes[0].get_ylabel() and "(rad)" in fig.axes[1].get_ylabel()


def _orbits_table():
    v = np.array([380.0, 350.0, 330.0, 340.0, 380.0, 420.0, 480.0, 400.0, 397.0])
    y = np.array([0.0001, 0.004, 0.0085, 0.0095, 0.0102, 0.0106, 0.0110, 0.0099, 0.0098])
    st = np.array([False, False, False, True, True, True, True, True, True])
    br = np.array(["hopf"] * 7 + ["simulation"] * 2)
    pt = np.array(["hopf", "regular", "fold", "regular", "regular", "regular", "regular", "regular", "regular"])
    return {"v_kmh": v, "y_max_m": y, "stable": st, "branch": br, "point_type": pt,
            "period_s": 1 / (1.4 + 0 * v)}


def test_orbit_branches_legend_names_branches_with_solid_lines():
    fig = orbit_branches(_orbits_table(), title="Case I, linear creep", v_nl_kmh=330.0, v_cr_kmh=380.0)
    assert_axes_have_units(fig)
    ax = fig.axes[0]
    assert_line_styles_mean_stability(ax)
    ent = legend_entries(ax)
    assert "shooting: hopf" in ent and ent["shooting: hopf"].get_linestyle() == "-"


def test_error_curves_follow_the_exact_branches_in_order():
    """The last rows of the orbits table belong to a second branch at lower speed: the error panel must not
    draw a line back from the end of the first branch to them."""
    from railhunt import compare

    t = _orbits_table()
    orbit_rows = [dict(zip(t, vals)) for vals in zip(*t.values())]
    rows, _ = _branch_rows()
    errs = compare.approximation_errors(orbit_rows, {1: rows, 2: rows}, min_y_m=1e-4)
    assert len({e["segment"] for e in errs}) == 2
    fig = exact_vs_approximations(orbit_rows, {1: rows, 2: rows}, None, errs, title="Case I, linear creep",
                                  v_range=(250.0, 500.0))
    assert_axes_have_units(fig)
    top, bottom = fig.axes
    assert_line_styles_mean_stability(top)
    curves = [ln for ln in bottom.lines if len(ln.get_xdata()) > 1 and ln.get_linestyle() != "None"
              and ln.get_marker() == "."]
    assert curves
    for ln in curves:
        x = np.asarray(ln.get_xdata(), float)
        d = np.diff(x)
        assert (d >= 0).all() or (d <= 0).all(), f"error curve goes back and forth in speed: {x}"
    assert {"approximation 1", "approximation 2"} <= set(legend_entries(bottom))


def test_phase_portraits_in_mm_without_offset():
    th = np.linspace(0, 2 * np.pi, 200)
    pan = {"key": "linear", "y": 0.0102 * np.sin(th), "dy": 0.0102 * 9.4 * np.cos(th), "title": "(a) linear creep"}
    fig = phase_portraits([pan, dict(pan, key="heuristic", title="(b) heuristic creep")],
                          extra={"linear": [{"y": 0.01 * np.sin(th), "dy": 0.094 * np.cos(th),
                                             "label": "approximation 2"}]})
    assert_axes_have_units(fig)
    ax = fig.axes[0]
    assert "(mm)" in ax.get_xlabel() and np.abs(ax.lines[0].get_xdata()).max() == pytest.approx(10.2, rel=1e-3)


@pytest.mark.slow
def test_other_figures_have_units():
    from railhunt.figures.rootlocus import root_locus_figure
    from railhunt.figures.spectra import spectra_figure
    from railhunt.figures.validation import started_on_steady_states

    v = np.linspace(100, 700, 31)
    lam = np.stack([(-1 + v / 380) + 1j * 2 * np.pi * 1.5, (-2 + v / 400) + 1j * 2 * np.pi * 1.6], axis=1)
    assert_axes_have_units(root_locus_figure(v, lam, 0, 1, 380.0, title="Case I, linear creep"))
    t = np.arange(0, 20, 0.01)
    y = {f"y_order{k}": 0.01 * np.sin(2 * np.pi * 1.5 * t) + 1e-4 * k * np.sin(6 * np.pi * 1.5 * t) for k in (1, 2, 3)}
    assert_axes_have_units(spectra_figure({"linear": {"t": t, **y}}, {"linear": (t, y["y_order2"])}))
    th = np.linspace(0, 20, 400)
    ex = [{"t": th, "y": 0.01 * np.sin(th), "dy": 0.094 * np.cos(th), "held": True, "title": "340.0 km/h"}]
    fig = started_on_steady_states(ex, title="Case II, heuristic creep")
    assert_axes_have_units(fig)
