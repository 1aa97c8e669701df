"""Drawing helpers for the book's figures: frames and vectors, in 2-D and 3-D.

Every chapter draws the same things (a frame's three axes, a vector, a
turn about an axis), so they are drawn here once, in one visual language:

* a frame is its rotation matrix: the columns of ``R`` are its x, y and z
  axes written in the reference frame (the active convention of rotlib);
* each axis carries a text label (``x_b``, ``y_b``, ...), so frames and axes
  are told apart by their labels and line styles, never by colour alone;
* the reference frame is drawn thin and dashed, the moving frames solid, and
  its labels sit part-way along its axes (the moving frames' labels sit past
  the tips);
* :func:`show` moves any label that would print over another a few points
  aside, the small ones (the reference frame's, the projections' feet, the
  arcs' angles) before the main ones, so two frames that share an axis, or a
  foot that lands on a labelled axis, never print one label on the other.

The functions take a matplotlib ``Axes`` and draw on it; they return nothing
or the ``Axes`` they made.  A page that downloads as a notebook needs this
file next to it (it lives in the course repository's ``book/`` folder).
"""

import weakref

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patheffects import withStroke
from matplotlib.transforms import ScaledTranslation
from mpl_toolkits.mplot3d import proj3d

import rotlib

__all__ = ["axes_2d", "axes_3d", "draw_arc", "draw_frame", "draw_frame_2d", "draw_projections",
           "draw_ring", "draw_vector", "draw_vector_2d", "separate_labels", "show"]

# Colour-blind-safe hues (Okabe-Ito) for x, y, z; labels carry the meaning.
AXIS_COLOURS = ("#D55E00", "#009E73", "#0072B2")
POINT_COLOUR = "#CC79A7"

# The small labels, which :func:`show` moves aside before any other.
_YIELDING = weakref.WeakSet()
# Where a yielding label may go, in points from where it was drawn, nearest first.
_NUDGES = sorted(((dx, dy) for dx in range(-18, 19, 6) for dy in range(-15, 16, 5)),
                 key=lambda d: (np.hypot(*d), -d[1], d[0]))


def axes_3d(fig, position=111, title=None, limit=1.2, view=(22, 35)):
    """Add a 3-D axes with equal scales, hidden panes and a chosen viewpoint.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    position : int or tuple, optional
        Subplot position, as for ``fig.add_subplot``.
    title : str, optional
    limit : float, optional
        Half-width of the cube shown.
    view : tuple of float, optional
        ``(elevation, azimuth)`` in degrees.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
    """
    ax = fig.add_subplot(*(position if isinstance(position, tuple) else (position,)),
                         projection="3d")
    ax.set(xlim=(-limit, limit), ylim=(-limit, limit), zlim=(-limit, limit),
           xlabel="x", ylabel="y", zlabel="z")
    ax.set_box_aspect((1, 1, 1), zoom=1.25)  # mplot3d leaves wide margins by default
    ax.view_init(*view)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_alpha(0.0)
        axis.set_ticks([-1.0, 0.0, 1.0])
        axis.set_ticklabels([])  # the grid shows the scale; the labels only crowd small panels
        axis.labelpad = -10
    if title:
        ax.set_title(title, fontsize=12)
    return ax


def _small_label(ax, position, text, colour, fontsize=10, **options):
    """Print a label that gives way to the others (see :func:`separate_labels`).

    It is haloed in white, because it often sits on a line: a reference axis
    under a moving one, a foot on its axis.
    """
    label = ax.text(*position, text, color=colour, fontsize=fontsize,
                    path_effects=[withStroke(linewidth=3, foreground="white")], **options)
    _YIELDING.add(label)


def draw_frame(ax, R, name, origin=(0.0, 0.0, 0.0), length=1.0, reference=False):
    """Draw the frame whose axes are the columns of ``R``, each axis labelled.

    Parameters
    ----------
    ax : Axes3D
    R : array_like, shape (3, 3)
        Orientation of the frame: its columns are the frame's x, y, z axes.
    name : str
        Subscript of the labels, e.g. ``"b"`` gives x_b, y_b, z_b (drawn as
        mathtext, so ``"b'"`` and ``r"\\{s\\}"``-style names work).
    origin : array_like, shape (3,), optional
    length : float, optional
        Length of each drawn axis.
    reference : bool, optional
        Draw as the reference frame: thin, dashed, grey labels placed at 0.7
        of each axis, clear of the labels of a frame drawn over it.
    """
    R = np.asarray(R, dtype=float)
    o = np.asarray(origin, dtype=float)
    style = {"linestyle": "--", "linewidth": 1.0, "alpha": 0.6} if reference else {"linewidth": 2.2}
    for column, (letter, colour) in enumerate(zip("xyz", AXIS_COLOURS)):
        tip = o + length * R[:, column]
        ax.plot(*np.stack([o, tip]).T, color=colour, **style)
        ax.scatter(*tip, color=colour, s=8 if reference else 14, depthshade=False)
        where = 0.7 if reference else 1.12
        if reference:
            _small_label(ax, o + where * length * R[:, column], f"${letter}_{{{name}}}$", "0.35",
                         fontsize=11, ha="center", va="center")
        else:
            ax.text(*(o + where * length * R[:, column]), f"${letter}_{{{name}}}$", color=colour,
                    fontsize=14, ha="center", va="center")


def draw_vector(ax, v, label, origin=(0.0, 0.0, 0.0), colour=POINT_COLOUR):
    """Draw the vector ``v`` from ``origin`` as an arrow with a text label.

    Parameters
    ----------
    ax : Axes3D
    v : array_like, shape (3,)
    label : str
        Text at the tip (mathtext allowed).
    origin : array_like, shape (3,), optional
    colour : str, optional
    """
    o = np.asarray(origin, dtype=float)
    v = np.asarray(v, dtype=float)
    ax.quiver(*o, *v, color=colour, linewidth=2.0, arrow_length_ratio=0.12)
    ax.text(*(o + 1.08 * v), label, color=colour, fontsize=13)


def draw_projections(ax, R, p, colour="0.4"):
    """Drop dotted lines from the point ``p`` onto each axis of the frame ``R``.

    The foot on axis ``j`` is ``(p · r_j) r_j``, where ``r_j`` is column ``j``
    of ``R``, so the three feet show the point's coordinates in that frame,
    ``R^T p``; each foot is labelled with its coordinate.

    Parameters
    ----------
    ax : Axes3D
    R : array_like, shape (3, 3)
        The frame's orientation (its columns are its axes).
    p : array_like, shape (3,)
        The point, in the coordinates the plot is drawn in.
    colour : str, optional
    """
    R = np.asarray(R, dtype=float)
    p = np.asarray(p, dtype=float)
    for column in range(3):
        coordinate = float(p @ R[:, column])
        if abs(coordinate) < 1e-12:
            continue  # the point is at the axis' origin end: nothing to drop
        foot = coordinate * R[:, column]
        ax.plot(*np.stack([p, foot]).T, ":", color=colour, linewidth=1.2)
        ax.scatter(*foot, color=colour, s=10, depthshade=False)
        _small_label(ax, foot + 0.08, f"{coordinate:g}", colour)


def draw_ring(ax, pivot, span, radius, colour, label=None, linewidth=4.0):
    """Draw one ring of a gimbal: a circle through its pivot axis.

    The ring lies in the plane of the unit vectors ``pivot`` and ``span``
    (perpendicular to each other).  It turns about ``pivot``, drawn as a thin
    line through the two bearings where the ring meets the axis.

    Parameters
    ----------
    ax : Axes3D
    pivot : array_like, shape (3,)
        The ring's axis of rotation.
    span : array_like, shape (3,)
        A second direction in the ring's plane.
    radius : float
    colour : str
    label : str, optional
        Text placed beside the ring, at its ``span`` end.
    linewidth : float, optional
    """
    pivot = np.asarray(pivot, dtype=float)
    span = np.asarray(span, dtype=float)
    t = np.linspace(0.0, 2.0 * np.pi, 121)
    circle = radius * (np.cos(t)[:, None] * pivot + np.sin(t)[:, None] * span)
    ax.plot(*circle.T, color=colour, linewidth=linewidth, solid_capstyle="round")
    bearings = 1.2 * radius * np.stack([-pivot, pivot])
    ax.plot(*bearings.T, color=colour, linewidth=1.2, linestyle="-.")
    if label:
        _small_label(ax, 1.08 * radius * span, label, colour)


def draw_arc(ax, axis, start, angle, radius=0.45, colour="0.25", label=None):
    """Draw the turn by ``angle`` (radians) about the unit ``axis``, from ``start``.

    The arc is traced by rotating ``radius * start`` about ``axis`` with
    Rodrigues' formula, so it shows the sense of a positive (or negative)
    angle; an arrowhead marks its end.

    Parameters
    ----------
    ax : Axes3D
    axis : array_like, shape (3,)
        Unit vector; ``start`` should be perpendicular to it.
    start : array_like, shape (3,)
        Unit vector where the arc begins.
    angle : float
        Signed angle in radians.
    radius : float, optional
    colour : str, optional
    label : str, optional
        Text placed at the middle of the arc.
    """
    ts = np.linspace(0.0, angle, 40)
    points = rotlib.axis_angle_to_matrix(np.broadcast_to(axis, (ts.size, 3)), ts) @ (
        radius * np.asarray(start, dtype=float))
    ax.plot(*points.T, color=colour, linewidth=1.4)
    ax.quiver(*points[-2], *(points[-1] - points[-2]), color=colour, linewidth=1.4,
              arrow_length_ratio=3.0, length=1.0)
    if label:
        _small_label(ax, 1.15 * points[ts.size // 2], label, colour)


def axes_2d(ax, xlim=(-4.0, 4.0), ylim=(-4.0, 4.0), title=None):
    """Prepare a 2-D axes: equal scales, a light grid, the given ranges.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    xlim, ylim : tuple of float, optional
    title : str, optional
    """
    ax.set(xlim=xlim, ylim=ylim, aspect="equal")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.axhline(0, color="0.8", linewidth=0.6)
    ax.axvline(0, color="0.8", linewidth=0.6)
    if title:
        ax.set_title(title, fontsize=10)


def draw_frame_2d(ax, R2, name, length=3.0, reference=False):
    """Draw a planar frame: the columns of the 2x2 matrix ``R2`` as labelled axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    R2 : array_like, shape (2, 2)
        Its columns are the frame's x and y axes.
    name : str
        Label subscript, as in :func:`draw_frame`.
    length : float, optional
    reference : bool, optional
        Draw as the reference frame (thin, dashed).
    """
    R2 = np.asarray(R2, dtype=float)
    style = {"linestyle": "--", "linewidth": 1.0} if reference else {"linewidth": 2.0}
    for column, (letter, colour) in enumerate(zip("xy", AXIS_COLOURS)):
        tip = length * R2[:, column]
        ax.annotate("", xy=tip, xytext=(0, 0),
                    arrowprops={"arrowstyle": "-|>", "color": colour, "shrinkA": 0, "shrinkB": 0,
                                **style})
        ax.text(*(1.1 * tip), f"${letter}_{{{name}}}$", color=colour, fontsize=11,
                ha="center", va="center")


def draw_vector_2d(ax, v, label, colour=POINT_COLOUR):
    """Draw the planar vector ``v`` from the origin, with a label at its tip.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    v : array_like, shape (2,)
    label : str
    colour : str, optional
    """
    v = np.asarray(v, dtype=float)
    ax.annotate("", xy=v, xytext=(0, 0),
                arrowprops={"arrowstyle": "-|>", "color": colour, "linewidth": 2.0, "shrinkA": 0,
                            "shrinkB": 0})
    ax.plot(*v, "o", color=colour, markersize=5)
    ax.text(v[0] + 0.15, v[1] + 0.15, label, color=colour, fontsize=11)


def _label_box(text, renderer):
    """The box a label covers on the canvas, in display units.

    A 3-D label knows only its 3-D position; it is projected with the axes'
    current view, as ``Text3D.draw`` does, to measure where it is printed.
    """
    if not hasattr(text, "get_position_3d"):
        return text.get_window_extent(renderer)
    position = text.get_position_3d()
    x, y, _ = proj3d.proj_transform(*position, text.axes.get_proj())
    text.set_x(x)
    text.set_y(y)
    box = text.get_window_extent(renderer)
    text.set_position_3d(position)
    return box


def separate_labels(fig):
    """Move each label that would print over another a few points aside.

    Labels are placed one by one, the main ones (the moving frames' axes, the
    vectors) before the yielding ones (the reference frame's axes, the
    projections' feet, the arcs' angles).  Each takes the nearest offset in
    ``_NUDGES`` at which its box, padded by 1 pt, meets no label placed
    before it, or stays where it was drawn if none is free.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Drawn once here, so that the layout and the 3-D views are final.
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pad = fig.dpi / 72.0  # 1 pt in display units
    for ax in fig.axes:
        placed = []
        for text in sorted((text for text in ax.texts if text.get_visible() and text.get_text()),
                           key=lambda text: text in _YIELDING):
            box = _label_box(text, renderer).padded(pad)
            for dx, dy in _NUDGES:
                moved = box.translated(dx * pad, dy * pad)
                if not any(moved.overlaps(other) for other in placed):
                    break
            else:
                dx, dy, moved = 0, 0, box
            if (dx, dy) != (0, 0):
                text.set_transform(text.get_transform()
                                   + ScaledTranslation(dx / 72.0, dy / 72.0, fig.dpi_scale_trans))
            placed.append(moved)


def show(fig):
    """Tighten the layout, move clashing labels apart and display ``fig``."""
    fig.tight_layout()
    separate_labels(fig)
    plt.show()
