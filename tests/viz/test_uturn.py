"""The figures, animation and widget of chapter "The U-turn" (dragon_lib.viz.uturn): they
draw the computed values (dragon_lib.uturn, tested in tests/test_uturn.py), where they
should, and are composed of draw_* panels that draw on the Axes they are given."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from drawn import widget_state_panels  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from dragon_lib import CONTEST_DRAGON  # noqa: E402
from dragon_lib import uturn as model  # noqa: E402
from dragon_lib.collision import bench_boxes, bench_outlines, min_separation  # noqa: E402
from dragon_lib.paths import UTurnPath  # noqa: E402
from dragon_lib.uturn import HEAD_BENCH, UTurnClearance, chain_jump, sampled_separation, u_turn  # noqa: E402
from dragon_lib.viz import style  # noqa: E402
from dragon_lib.viz import uturn as up  # noqa: E402
from dragon_lib.viz.animation import CoilInAnimation  # noqa: E402
from dragon_lib.viz.legibility import MIN_TEXT_PX, WIDGET_PX, legibility  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


def _by_gid(ax):
    return {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}


def _by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


def _assert_legible(fig):
    """``fig`` as the book shows a cell's figure: text >= 11 px, no labels overlapping."""
    measured = legibility(fig)
    assert measured.ok, measured.describe()


def _assert_legible_state(fig):
    """``fig`` as a widget shows it (rendered at ``style.WIDGET_DPI``)."""
    from dragon_lib.viz.widgets import render_png

    measured = legibility(fig, render_png(fig), dpi=style.WIDGET_DPI, column_px=WIDGET_PX)
    assert measured.ok, measured.describe()


# --- the construction ---------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(("ratio", "radius"), [(2.0, 4.5), (0.7, 3.8)])
def test_construction_draws_the_arcs_about_their_centres(ratio, radius):
    path = UTurnPath(1.7, radius, ratio)
    fig = up.plot_construction(path)
    ax = fig.axes[0]
    lines = _by_gid(ax)
    pts = path.points
    r1, r2 = path.radii
    for name in ("A", "B", "T", "C1", "C2"):  # each point marked where it is
        np.testing.assert_allclose(np.ravel(lines[name].get_xydata()), pts[name], atol=1e-12)
    arc1, arc2 = lines["arc 1"].get_xydata(), lines["arc 2"].get_xydata()
    np.testing.assert_allclose(np.linalg.norm(arc1 - pts["C1"], axis=1), r1, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(arc2 - pts["C2"], axis=1), r2, atol=1e-9)
    np.testing.assert_allclose(arc1[[0, -1]], [pts["A"], pts["T"]], atol=1e-9)
    np.testing.assert_allclose(arc2[[0, -1]], [pts["T"], pts["B"]], atol=1e-9)
    # the spirals: coil-in ends at A, coil-out starts at B and is the coil-in turned by pi
    coil_in, coil_out = lines["coil-in"].get_xydata(), lines["coil-out"].get_xydata()
    np.testing.assert_allclose(coil_in[-1], pts["A"], atol=1e-9)
    np.testing.assert_allclose(coil_out[0], pts["B"], atol=1e-9)
    np.testing.assert_allclose(coil_out, -coil_in[::-1], atol=1e-9)
    b = 1.7 / (2 * np.pi)
    theta = np.unwrap(np.arctan2(coil_in[:, 1], coil_in[:, 0]))
    np.testing.assert_allclose(np.hypot(*coil_in.T), b * np.abs(theta - theta[-1] + path.theta_a))
    # one arrowhead per piece, pointing along the path's direction of travel
    arrows = [
        t for t in ax.texts if getattr(t, "arrow_patch", None) is not None and not t.get_text()
    ]
    assert len(arrows) == 4
    for arrow in arrows:
        head, tail = np.array(arrow.xy), np.array(arrow.xyann)
        q = _nearest_q(path, 0.5 * (head + tail))
        direction = (head - tail) / np.linalg.norm(head - tail)
        assert direction @ path.tangent(np.array(q)) > 0.99
    assert f"r$_1$ = {r1:.3f} m" in ax.get_title() and f"{path.length:.3f} m" in ax.get_title()
    space = [p for p in ax.patches if p.get_label().startswith("U-turn space")]
    assert space and space[0].get_radius() == 4.5
    _assert_legible(fig)


def _nearest_q(path, point):
    q = np.linspace(-2 * np.pi, 2 * path.turn_angle + 2 * np.pi, 200_001)
    return q[np.argmin(np.linalg.norm(path.position(q) - point, axis=1))]


def test_construction_with_the_dragon_draws_its_benches():
    motion = u_turn([7.0])
    fig = up.plot_construction(motion.path, motion=motion)
    (benches,) = [c for c in fig.axes[0].collections if c.get_gid() == "benches"]
    np.testing.assert_allclose(
        np.array([p.vertices[:4] for p in benches.get_paths()]), bench_outlines(motion.xy[0])
    )


@pytest.mark.slow
def test_ratio_family_lengths_are_flat():
    fig = up.plot_ratio_family((0.5, 2.0), k_range=(0.3, 5.0))
    ax, ax_len = fig.axes
    lines = _by_label(ax)
    for k in (0.5, 2.0):
        xy = lines[f"k = {k:g}"].get_xydata()
        path = UTurnPath(ratio=k)
        np.testing.assert_allclose(xy[[0, -1]], [path.points["A"], path.points["B"]], atol=1e-9)
    lengths = _by_label(ax_len)
    total = lengths["S-curve"].get_ydata()
    np.testing.assert_allclose(total, UTurnPath().length, rtol=1e-13)
    k = lengths["arc 1"].get_xdata()
    arc1 = np.array([UTurnPath(ratio=x).arc_lengths[0] for x in k])
    np.testing.assert_allclose(lengths["arc 1"].get_ydata(), arc1)
    np.testing.assert_allclose(lengths["arc 1"].get_ydata() + lengths["arc 2"].get_ydata(), total)
    assert k[0] == pytest.approx(0.3) and k[-1] == pytest.approx(5.0)
    assert ax_len.get_position().y1 < ax.get_position().y0  # stacked: the lengths below
    _assert_legible(fig)
    _assert_legible(up.plot_ratio_family((0.5, 1.0, 2.0, 4.0)))  # the chapter's


# --- entering deeper --------------------------------------------------------------------------


def test_deeper_entry_figure_plots_what_it_is_given():
    radii = [3.5, 4.5]
    seps = [sampled_separation(r, before_m=0.0, after_m=5.0, step_m=1.0) for r in radii]
    bounded = UTurnClearance(0.28, 30.0, (0, 16), 0.17, (-100.0, 383.0))
    fig = up.plot_deeper_entry(
        seps,
        radii,
        break_bracket=(4.26, 4.27),
        head_peaks=([4.3, 4.5], [2.0, 1.5]),
        dragon_peaks=([4.5], [1.6]),
        bounded=[(4.5, bounded)],
    )
    ax_l, ax_s, ax_v = fig.axes
    length = _by_label(ax_l)["S-curve length"]
    x = length.get_xdata()
    np.testing.assert_allclose(length.get_ydata(), [UTurnPath(turn_radius_m=r).length for r in x])
    sampled = _by_label(ax_s)["sampled"]
    np.testing.assert_allclose(sampled.get_ydata(), [100 * s.value_m for s in seps])
    bars = [ln for ln in ax_s.get_lines() if len(ln.get_xdata()) == 2]
    bars = [ln for ln in bars if np.ptp(ln.get_xdata()) == 0]
    assert any(np.allclose(ln.get_ydata(), [17.0, 28.0]) for ln in bars)  # lower bound to value, cm
    np.testing.assert_allclose(_by_label(ax_v)["head bench"].get_ydata(), [2.0, 1.5])
    np.testing.assert_allclose(_by_label(ax_v)["whole dragon"].get_ydata(), [1.6])
    assert ax_v.get_yscale() == "log"
    for ax in (ax_l, ax_s, ax_v):  # the broken range is shaded up to the bracket's top
        (span,) = [p for p in ax.patches if p.get_label() == "no continuous motion"]
        assert span.get_x() + span.get_width() == pytest.approx(4.27)
    _assert_legible(fig)


@pytest.mark.slow
def test_chain_break_figure():
    fig = up.plot_chain_break(4.2, compare=(4.5,))
    ax, view = fig.axes
    lines = _by_label(ax)
    assert set(lines) >= {"R = 4.5 m", "R = 4.2 m"}
    jump = chain_jump(4.2)
    (reach,) = [p for p in view.patches if p.get_gid() == "reach"]
    m = u_turn([jump.head_arc_m[1]], turn_radius=4.2, dragon=HEAD_BENCH, allow_leaps=True)
    np.testing.assert_allclose(reach.center, m.xy[0, 0])
    assert reach.get_radius() == pytest.approx(2.86)
    assert f"{jump.handle_arc_m[1] - jump.handle_arc_m[0]:.2f} m" in view.get_title()
    assert view.get_position().y1 < ax.get_position().y0  # stacked: the jump below
    _assert_legible(up.plot_chain_break(4.2, compare=(4.5, 4.3)))  # the chapter's
    with pytest.raises(ValueError, match="where the chain jumps"):
        up.plot_chain_break(4.5)


# --- the dragon in the U-turn -------------------------------------------------------------


def test_u_turn_moment_title_reports_the_state():
    fig = up.plot_u_turn_moment(2.0, 4.5, 30.0)
    ax = fig.axes[0]
    m = u_turn([30.0])
    g, i, j = min_separation(bench_boxes(m.xy), 0.5)
    title = ax.get_title()
    assert f"benches {i[0]} and {j[0]}, {100 * g[0]:.1f} cm apart" in title
    fastest = int(np.argmax(m.speed[0]))
    assert f"{CONTEST_DRAGON.handle_names()[fastest]}, {m.speed[0, fastest]:.3f} m/s" in title
    assert "t = 30 s" in title
    assert not [t for t in ax.texts if t.get_gid() == "broken"]
    _assert_legible(up.plot_u_turn_moment(2.0, 4.5, 20.0, keep_place=False))  # the chapter's


@pytest.mark.slow
@pytest.mark.parametrize(
    ("ratio", "radius", "t_s"),
    [
        (1.0, 3.5, 0.0),  # the head's name where A's goes first
        (2.0, 3.5, 30.0),  # unreachable: the warning
        (3.0, 5.5, 20.0),  # unreachable with A and B near the window's top and bottom
        (3.0, 4.5, 30.0),  # C1 close to O
    ],
)
def test_u_turn_moment_states_are_legible(ratio, radius, t_s):
    """States of the widget where names used to overlap: A under the head's name, the
    warning over A, B or the head's name, C1's name over O's."""
    _assert_legible_state(up.plot_u_turn_moment(ratio, radius, t_s))


def test_u_turn_moment_window_stays_put_from_state_to_state():
    """The warning has its place under the legend in every state of the widget, so the
    window does not move as the sliders go from reachable to unreachable states."""
    reachable, broken = up.plot_u_turn_moment(2.0, 4.5, 20.0), up.plot_u_turn_moment(2.0, 3.5, 20.0)
    for fig in (reachable, broken):
        fig.canvas.draw()
    assert reachable.get_size_inches().tolist() == broken.get_size_inches().tolist()
    np.testing.assert_allclose(
        reachable.axes[0].get_position().bounds, broken.axes[0].get_position().bounds, atol=1e-12
    )
    (warning,) = [t for t in broken.axes[0].texts if t.get_gid() == "broken"]
    box = warning.get_window_extent()
    assert box.y1 < broken.axes[0].get_legend().get_window_extent().y0  # under the legend


@pytest.mark.parametrize(("ratio", "radius"), [(4.0, 4.5), (2.0, 4.2)])
def test_u_turn_moment_flags_a_broken_chain(ratio, radius):
    fig = up.plot_u_turn_moment(ratio, radius, 20.0)
    (warning,) = [t for t in fig.axes[0].texts if t.get_gid() == "broken"]
    assert "Not reachable" in warning.get_text()
    # no clearance or speed of a motion the model does not describe
    title = fig.axes[0].get_title()
    assert "does not describe this dance" in title
    assert "fastest handle" not in title and "closest" not in title
    assert title.count("\n") == up.plot_u_turn_moment(2.0, 4.5, 20.0).axes[0].get_title().count(
        "\n"
    )  # as many lines as a reachable state's: the window stays put
    _assert_legible_state(fig)


def test_closest_approach_colours_the_pair():
    c = UTurnClearance(0.279, 30.15, (0, 16), 0.17, (-100.0, 383.0))
    fig = up.plot_closest_approach(c)
    ax, zoom = fig.axes
    m = u_turn([30.15])
    corners = bench_outlines(m.xy[0])
    pair = [
        col
        for col in ax.collections
        if isinstance(col, PolyCollection) and len(col.get_paths()) == 2
    ]
    (pair,) = pair
    np.testing.assert_allclose(
        np.array([p.vertices[:4] for p in pair.get_paths()]), corners[[0, 16]]
    )
    np.testing.assert_allclose(
        pair.get_facecolors()[:, :3], [matplotlib.colors.to_rgb(c) for c in style.PAIR]
    )
    assert "head bench and body bench 16" in zoom.get_title()
    assert zoom.get_position().y1 < ax.get_position().y0  # stacked: the zoom below
    _assert_legible(fig)


def test_animation_has_its_frames():
    times = [-5.0, 0.0, 7.0, 20.0]
    anim = up.animate_u_turn(times, dpi=40, figsize_in=3.0)
    assert isinstance(anim, CoilInAnimation)
    html = anim.to_jshtml()
    assert html.count("data:image/jpeg;base64") == len(times)
    ax = anim._fig.axes[0]
    m = u_turn(times)
    for k, t in enumerate(times):
        anim._func(k)
        assert ax.get_title() == f"The U-turn: t = {t:.1f} s"
        (benches,) = [c for c in ax.collections if isinstance(c, PolyCollection)]
        np.testing.assert_allclose(
            np.array([p.vertices[:4] for p in benches.get_paths()]), bench_outlines(m.xy[k])
        )
        trail = [ln for ln in ax.get_lines() if ln.get_color() == style.HEAD][0]
        np.testing.assert_allclose(trail.get_xydata()[-1], m.xy[k, 0], atol=1e-9)


def test_animation_frames_are_legible_at_the_default_size():
    """The chapter's frames are as small as the page's weight asks (the size they had at
    66 dpi), and their text at least 11 px: drawn at ``style.ANIMATION_DPI``."""
    anim = up.animate_u_turn([0.0, 20.0])
    fig = anim._fig
    width_px = round(fig.get_figwidth() * fig.dpi)
    assert width_px <= round(5.5 * 66) and fig.dpi == style.ANIMATION_DPI
    for k in range(2):
        anim._func(k)
        measured = legibility(fig, width_px=width_px)
        assert measured.smallest_px >= MIN_TEXT_PX and not measured.overlaps, measured.describe()


def test_explorer_has_the_break_radius_among_its_states():
    pytest.importorskip("ipywidgets")
    from dragon_lib.viz.widgets import render_png

    explorer = up.u_turn_explorer(  # 12 states, 1 s each
        t_s=0.0, ratio_grid=(1.0, 2.0, 1.0), radius_grid=(4.0, 4.5, 0.5), time_grid=(0, 10, 10)
    )
    ratio, radius, t = explorer.kwargs_widgets
    r_star = model.chain_break_radius()
    assert explorer.grids["turn_radius"].values == (4.0, r_star, 4.5)
    assert explorer.kwargs == {"ratio": 2.0, "turn_radius": 4.5, "t_s": 0.0}
    assert ratio.description.startswith("ratio k") and explorer.n_states == 2 * 3 * 2
    radius.index, ratio.index, t.index = 0, 0, 1  # R = 4 m, k = 1, t = 10 s
    png, _ = explorer.shown()
    assert png == render_png(up.plot_u_turn_moment(1.0, 4.0, 10.0))
    plt.close("all")


# --- the rooms: figures draw, the model computes; figures are made of panels ----------------


MOVED = (
    "HEAD_BENCH",
    "ChainJump",
    "SampledSeparation",
    "chain_break_radius",
    "chain_breaks",
    "chain_jump",
    "head_peak_ratios",
    "sampled_separation",
)


def test_the_computations_live_in_the_model():
    source = Path(up.__file__).read_text(encoding="utf-8")
    assert "brentq" not in source and "scipy" not in source
    for name in MOVED:
        assert name in model.__all__ and name not in up.__all__
        assert f"def {name}(" not in source and f"class {name}(" not in source
        assert f"{name} = " not in source


def test_panels_draw_on_the_axes_they_are_given():
    fig, axes = plt.subplots(2, 4)
    path = UTurnPath()
    axes = axes.ravel()
    assert up.draw_construction(axes[0], path) is axes[0]
    assert up.plot_construction(path, ax=axes[1]) is fig
    assert up.draw_ratio_family(axes[2], (1.0, 2.0)) is axes[2]
    assert up.draw_arc_lengths(axes[3], k_range=(0.5, 4.0)) is axes[3]
    assert up.draw_entry_length(axes[4], (4.0, 4.6)) is axes[4]
    assert up.draw_entry_peaks(axes[5], ([4.3, 4.5], [2.0, 1.5])) is axes[5]
    assert up.plot_u_turn_moment(2.0, 4.5, 5.0, ax=axes[6]) is fig
    assert up.draw_path(axes[7], path, arrows=False) is axes[7]
    assert len(fig.axes) == 8  # nothing else was created
    # the construction panel draws what plot_construction draws
    alone = up.plot_construction(path).axes[0]
    for a, b in zip(axes[0].get_lines(), alone.get_lines(), strict=True):
        np.testing.assert_array_equal(a.get_xydata(), b.get_xydata())
    assert axes[0].get_title() == alone.get_title()


def test_handle_tracks_panel_draws_the_model_track():
    fig, ax = plt.subplots()
    up.draw_handle_tracks(ax, 4.2, 1, compare=(4.5,))
    lines = _by_label(ax)
    for r in (4.5, 4.2):
        s, arc = model.handle_track(r, 1)
        np.testing.assert_array_equal(lines[f"R = {r:g} m"].get_xydata(), np.c_[s, arc])
    assert matplotlib.colors.same_color(lines["R = 4.2 m"].get_color(), style.HEAD)


def test_benches_and_pair_panels():
    fig, ax = plt.subplots()
    m = u_turn([30.15])
    corners = bench_outlines(m.xy[0])
    benches = up.draw_benches(ax, corners, lw=0.3)
    assert benches in ax.collections and len(benches.get_paths()) == CONTEST_DRAGON.n_benches
    np.testing.assert_allclose(
        benches.get_facecolors()[0, :3], matplotlib.colors.to_rgb(style.HEAD)
    )
    up.draw_pair(ax, m.xy[0], (0, 16))
    (pair,) = [c for c in ax.collections if len(c.get_paths()) == 2]
    np.testing.assert_allclose(
        np.array([p.vertices[:4] for p in pair.get_paths()]), corners[[0, 16]]
    )


def test_a_u_turn_moment_is_drawn_in_the_layout_its_names_were_placed_for():
    """plot_u_turn_moment, outside the widget (no warning's place kept), lays its figure
    out once, places the point names for that layout and fixes it (labels.fix_layout):
    drawing it, even at another dpi, moves no axes; and an animation's frames keep the
    first frame's layout, the engine restored after saving."""
    from dragon_lib.viz.widgets import render_png

    fig = up.plot_u_turn_moment(2.0, 4.5, 5.0, keep_place=False)
    before = [ax.get_position().bounds for ax in fig.axes]
    render_png(fig)  # draws at the widget dpi
    assert [ax.get_position().bounds for ax in fig.axes] == before
    fig.set_layout_engine("constrained")  # undone: a draw lays it out again
    fig.axes[0].set_title("a\nmuch\ntaller\ntitle")
    fig.canvas.draw()
    assert fig.axes[0].get_position().bounds != before[0]
    plt.close(fig)

    anim = up.animate_u_turn(np.array([0.0, 5.0, 10.0]))
    engine = anim._fig.get_layout_engine()
    anim.to_jshtml()
    assert anim._fig.get_layout_engine() is engine


def test_the_widgets_states_share_one_panel_with_every_text_inside():
    """The widget's states (new figures keeping the warning's place) have one fixed
    panel, and every text inside the figure: the title's three lines and, where the
    state is unreachable, the warning's last line (a constrained layout cut both off);
    no two labels overlap, the head's name on A included (t = 0)."""
    places = set()
    for ratio, radius, t in [(2.0, 4.5, 10.0), (2.0, 3.5, 0.0), (1.0, 4.0, 0.0)]:
        fig = up.plot_u_turn_moment(ratio, radius, t)
        broken = model.chain_breaks(radius, ratio=ratio)
        assert broken == (radius == 3.5)  # one unreachable state, with its warning
        assert any(x.get_gid() == "broken" for x in fig.axes[0].texts) == broken
        places.add(widget_state_panels(fig, ratio, radius, t))
    assert len(places) == 1
