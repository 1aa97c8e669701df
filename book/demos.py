"""Interactive demos for the book: turn the angles and watch the frames move.

A chapter shows a demo with one line, for example ``demos.euler_angles()``.
The object it returns displays in three ways, from one definition:

* **with a kernel** (JupyterLab, or the page downloaded as a notebook): live
  ipywidgets; every change of a control recomputes the picture with rotlib
  and redraws it with the book's drawing helpers (``figures.py``);
* **on the static site**, where no Python runs: the same controls as HTML
  inputs, and a plotly 3-D view that turns with the mouse.  Python computes,
  with rotlib, the matrices for every value a control can take (the slider
  grid) and writes them into the page; ``demo_assets/demos.js`` only looks
  them up and multiplies them, the way the chapters compose rotations;
* **in print, or without JavaScript**: a static figure of the demo at its
  starting values, drawn by the live code.

The mime bundle carries the widget view (preferred by Jupyter) and the HTML
(preferred by the site, see ``_ext/demo_pages.py``).  Each demo is a
``scene`` function (state -> what to draw and the numbers to print) plus the
tables its JavaScript twin needs; ``tests/demos`` checks both against rotlib,
and ``tests/site`` checks in a browser that the site's numbers are the same.

A page that downloads as a notebook needs this file and ``figures.py`` next
to it (they live in the course repository's ``book/`` folder).  The build's
execution cache keys on a page's own cells: after editing this file, remove
``_build/.jupyter_cache`` so that the pages run it again.
"""

import base64
import html
import io
import json
from dataclasses import dataclass

import figures
import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

import rotlib as rl

__all__ = ["Choice", "Demo", "Slider", "axes_vs_points", "axis_angle", "euler_angles",
           "fixed_vs_body", "gimbal_lock"]

ELEMENTARY = {"x": rl.rot_x, "y": rl.rot_y, "z": rl.rot_z}
AXIS_CHOICES = (("x", "x"), ("y", "y"), ("z", "z"))
# Distinct radii keep the arcs of successive turns apart; frames between turns are drawn
# shorter, so that their labels do not sit on those of the final frame.
ARC_RADII = (0.3, 0.45, 0.6)
GHOST = 0.7
# Decimals of the tables written into the page: far below what is printed (3).
TABLE_DECIMALS = 9


@dataclass(frozen=True)
class Slider:
    """A slider over an evenly spaced grid of angles (degrees).

    Parameters
    ----------
    name : str
        Key of the value in the demo's state (an argument of its scene).
    label : str
        Text shown next to the slider.
    start, stop, step : float
        The grid: ``start, start + step, ..., stop``.
    value : float
        Starting value; must lie on the grid.
    """

    name: str
    label: str
    start: float
    stop: float
    step: float
    value: float

    def __post_init__(self):
        if not self.step > 0 or self.stop <= self.start:
            raise ValueError(f"slider {self.name!r}: need start < stop and step > 0")
        if not np.isclose((self.stop - self.start) / self.step,
                          round((self.stop - self.start) / self.step)):
            raise ValueError(f"slider {self.name!r}: step {self.step} does not divide the range")
        self.index(self.value)

    @property
    def values(self):
        """The grid of values, as a float array."""
        count = round((self.stop - self.start) / self.step) + 1
        return self.start + self.step * np.arange(count)

    def index(self, value):
        """Position of ``value`` on the grid; ValueError if it is not on it."""
        position = (value - self.start) / self.step
        index = round(position)
        if not (0 <= index < len(self.values) and np.isclose(position, index)):
            raise ValueError(f"slider {self.name!r}: {value} is not on the grid "
                             f"{self.start}:{self.stop}:{self.step}")
        return index

    def widget(self):
        """An ipywidgets slider over the same grid."""
        whole = all(float(v).is_integer() for v in (self.start, self.stop, self.step, self.value))
        kind = widgets.IntSlider if whole else widgets.FloatSlider
        number = int if whole else float
        return kind(value=number(self.value), min=number(self.start), max=number(self.stop),
                    step=number(self.step), description=self.label, continuous_update=False,
                    style={"description_width": "initial"})

    def spec(self):
        """The description the site's JavaScript builds its control from."""
        return {"kind": "slider", "name": self.name, "label": self.label, "start": self.start,
                "stop": self.stop, "step": self.step, "value": self.value}


@dataclass(frozen=True)
class Choice:
    """A choice among a few named options.

    Parameters
    ----------
    name : str
        Key of the value in the demo's state.
    label : str
        Text shown next to the menu.
    options : tuple of (str, str)
        ``(value, text shown)`` pairs.
    value : str
        Starting value; one of the option values.
    """

    name: str
    label: str
    options: tuple
    value: str

    def __post_init__(self):
        self.index(self.value)

    def index(self, value):
        """Position of ``value`` among the options; ValueError if it is not one."""
        values = [option for option, _ in self.options]
        if value not in values:
            raise ValueError(f"choice {self.name!r}: {value!r} is not one of {values}")
        return values.index(value)

    def widget(self):
        """An ipywidgets drop-down with the same options."""
        return widgets.Dropdown(options=[(text, value) for value, text in self.options],
                                value=self.value, description=self.label,
                                style={"description_width": "initial"})

    def spec(self):
        """The description the site's JavaScript builds its control from."""
        return {"kind": "choice", "name": self.name, "label": self.label,
                "options": [list(option) for option in self.options], "value": self.value}


class Demo:
    """One interactive demo: controls, a scene function and the site's tables.

    Parameters
    ----------
    name : str
        Name of the scene function in ``demo_assets/demos.js``.
    title : str
        One line saying what the demo shows.
    controls : sequence of Slider or Choice
    scene : callable
        ``scene(**state)`` returns ``(panels, rows, summary)``: what to draw
        (see :func:`draw_scene`), the values to print (see :func:`rows_html`)
        and a sentence describing the picture (alt text).
    tables : callable
        ``tables(controls)`` returns the JSON-ready data the JavaScript scene
        looks its matrices up in, computed with rotlib over the control grids.
    """

    def __init__(self, name, title, controls, scene, tables):
        self.name = name
        self.title = title
        self.controls = tuple(controls)
        self._scene = scene
        self._tables = tables

    @property
    def initial(self):
        """The starting state: control name -> value."""
        return {control.name: control.value for control in self.controls}

    def scene(self, **state):
        """What to draw and print for ``state`` (missing controls keep their start)."""
        unknown = set(state) - set(self.initial)
        if unknown:
            raise ValueError(f"{self.name}: unknown control(s) {sorted(unknown)}")
        full = {**self.initial, **state}
        for control in self.controls:
            control.index(full[control.name])
        return self._scene(**full)

    def figure(self, **state):
        """A matplotlib figure of the scene at ``state``."""
        panels, _, _ = self.scene(**state)
        return draw_scene(panels)

    def widget(self):
        """The live version: ipywidgets controls, the figure and the values."""
        controls = [control.widget() for control in self.controls]
        picture = widgets.Output()
        values = widgets.HTML()

        def redraw(change=None):
            state = {control.name: w.value for control, w in zip(self.controls, controls)}
            panels, rows, _ = self.scene(**state)
            fig = draw_scene(panels)
            with picture:
                picture.clear_output(wait=True)
                figures.show(fig)
            plt.close(fig)  # a backend other than inline keeps shown figures open
            values.value = rows_html(rows)

        for w in controls:
            w.observe(redraw, names="value")
        redraw()
        values.layout = widgets.Layout(flex="1 1 22em")
        return widgets.VBox([widgets.HTML(f"<b>{html.escape(self.title)}</b>"),
                             widgets.HBox(controls, layout=widgets.Layout(flex_flow="row wrap")),
                             widgets.HBox([picture, values],
                                          layout=widgets.Layout(flex_flow="row wrap"))])

    def site_data(self):
        """Everything the site's JavaScript needs, as JSON-ready data."""
        return {"demo": self.name, "title": self.title,
                "controls": [control.spec() for control in self.controls],
                "colours": {"axes": list(figures.AXIS_COLOURS), "point": figures.POINT_COLOUR},
                "tables": self._tables(self.controls)}

    def static_png(self):
        """The figure at the starting values, as PNG bytes."""
        fig = self.figure()
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=90)
        plt.close(fig)
        return buffer.getvalue()

    def site_html(self):
        """The HTML for the site: data for demos.js, and the static figure.

        Without JavaScript (or in print) only the figure and the starting
        values show; demos.js adds the controls and the 3-D view.
        """
        _, rows, summary = self.scene()
        data = json.dumps(self.site_data(), separators=(",", ":")).replace("</", "<\\/")
        png = base64.b64encode(self.static_png()).decode("ascii")
        alt = html.escape(f"{self.title}. {summary}", quote=True)
        return (f'<figure class="rot-demo" data-demo="{self.name}" '
                f'aria-label="{html.escape(self.title, quote=True)}">'
                f'<script type="application/json" class="rot-demo-data">{data}</script>'
                f'<div class="rot-demo-controls" hidden></div>'
                f'<div class="rot-demo-plot" role="img" hidden></div>'
                f'<img class="rot-demo-static" alt="{alt}" src="data:image/png;base64,{png}">'
                f'<div class="rot-demo-values" aria-live="polite">{rows_html(rows)}</div>'
                f'<figcaption class="rot-demo-caption">{html.escape(self.title)} '
                f'<span class="rot-demo-hint">(interactive on the course site and in Jupyter; '
                f'shown here at its starting values)</span></figcaption></figure>')

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = self.widget()._repr_mimebundle_(include=include, exclude=exclude)
        bundle["text/html"] = self.site_html()
        bundle["text/plain"] = f"<{self.title}: interactive demo>"
        return bundle


# --- drawing (live and static) --------------------------------------------------------------


def draw_scene(panels):
    """Draw a scene's panels side by side with the book's helpers; return the figure.

    Each panel is a dict: ``title``, ``dims`` (2 or 3), ``limit`` (half-width
    shown) and lists ``frames`` of ``(R, name, reference, length)``, ``vectors`` of
    ``(v, label, muted)``, ``arcs`` of ``(axis, start, angle_rad, radius,
    label)`` (3-D) and ``lines`` of ``(points, label, style)`` where style is
    ``"axis"`` (a rotation axis, solid), ``"highlight"`` (the same, in the
    point colour), ``"guide"`` (dotted) or ``"arc"``.
    """
    fig = plt.figure(figsize=(4.6 * len(panels), 4.4))
    for k, panel in enumerate(panels):
        if panel["dims"] == 3:
            ax = figures.axes_3d(fig, (1, len(panels), k + 1), panel["title"],
                                 limit=panel["limit"])
            for R, name, reference, length in panel.get("frames", ()):
                figures.draw_frame(ax, R, name, length=length, reference=reference)
            for v, label, muted in panel.get("vectors", ()):
                figures.draw_vector(ax, v, label, colour="0.55" if muted else figures.POINT_COLOUR)
            for axis, start, angle, radius, label in panel.get("arcs", ()):
                figures.draw_arc(ax, axis, start, angle, radius=radius, label=label)
        else:
            ax = fig.add_subplot(1, len(panels), k + 1)
            extent = (-panel["limit"], panel["limit"])
            figures.axes_2d(ax, xlim=extent, ylim=extent, title=panel["title"])
            for R, name, reference, length in panel.get("frames", ()):
                figures.draw_frame_2d(ax, R, name, length=length, reference=reference)
            for v, label, muted in panel.get("vectors", ()):
                figures.draw_vector_2d(ax, v, label,
                                       colour="0.55" if muted else figures.POINT_COLOUR)
        for points, label, style in panel.get("lines", ()):
            points = np.asarray(points, dtype=float)
            colour = {"axis": "0.2", "highlight": figures.POINT_COLOUR}.get(style, "0.45")
            ax.plot(*points.T, color=colour, linewidth=2.0 if style in ("axis", "highlight") else 1.0,
                    linestyle=":" if style == "guide" else "-")
            if label:
                ax.text(*points[-1], label, fontsize=9, color="0.2")
    return fig


# --- printed values (the same layout as demos.js writes) ------------------------------------


def format_number(x):
    """Three decimals, without a minus sign on zero."""
    text = f"{x:.3f}"
    return "0.000" if text == "-0.000" else text


def format_angle(x):
    """An angle in degrees with one decimal and a degree sign."""
    text = f"{x:.1f}"
    return ("0.0" if text == "-0.0" else text) + "°"


def format_value(kind, value):
    """The HTML of one printed value; ``kind`` says how to read ``value``."""
    if kind == "matrix":
        body = "".join("<tr>" + "".join(f"<td>{format_number(x)}</td>" for x in row) + "</tr>"
                       for row in np.asarray(value, dtype=float))
        return f'<table class="rot-demo-matrix">{body}</table>'
    if kind == "vector":
        return "(" + ", ".join(format_number(x) for x in value) + ")"
    if kind == "angles":
        return "(" + ", ".join(format_angle(x) for x in value) + ")"
    if kind == "angle":
        return format_angle(value)
    if kind == "text":
        return html.escape(value)
    raise ValueError(f"kind: unknown value kind {kind!r}")


def rows_html(rows):
    """The printed values, one labelled row each: ``rows`` lists ``(label, kind, value)``.

    A plain two-column table, readable without the site's style sheet (in
    JupyterLab, or printed).
    """
    items = "".join(f'<tr><th scope="row">{html.escape(label)}</th>'
                    f"<td>{format_value(kind, value)}</td></tr>" for label, kind, value in rows)
    return f'<table class="rot-demo-rows"><tbody>{items}</tbody></table>'



# --- tables for the site --------------------------------------------------------------------


def _table(array):
    return np.round(np.asarray(array, dtype=float), TABLE_DECIMALS).tolist()


def elementary_tables(slider, axes="xyz"):
    """``{axis letter: [R_axis(angle) for angle on the slider's grid]}``, from rotlib."""
    return {axis: _table(ELEMENTARY[axis](slider.values, degrees=True)) for axis in axes}


def _g(x):
    """A number as short text (as demos.js writes it; no minus sign on zero)."""
    return f"{x + 0.0:g}"


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _perpendicular(axis):
    """A unit vector perpendicular to the unit ``axis`` (where an arc about it starts)."""
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    return _unit(np.cross(axis, helper))


def _turn_of(letter):
    """Index of an axis letter (either case): x -> 0, y -> 1, z -> 2."""
    return "xyz".index(letter.lower())


# --- Euler and fixed angles -----------------------------------------------------------------

SUBSCRIPTS = ("₁", "₂", "₃")


def describe_sequence(seq):
    """Words for a rotlib sequence: which axes, body or fixed, and the product."""
    letters = seq.upper()
    if seq.isupper():
        primes = ("", "′", "″")
        turns = ", then ".join(f"{a}{p}" for a, p in zip(letters, primes))
        product = " ".join(f"R_{a}(θ{s})" for a, s in zip(letters, SUBSCRIPTS))
        return f"about the body axes {turns}", product
    turns = ", then ".join(f"fixed {a.lower()}" for a in letters)
    product = " ".join(f"R_{a}(θ{s})" for a, s in reversed(list(zip(letters, SUBSCRIPTS))))
    return f"about {turns}", product


def euler_stages(seq, angles):
    """The frames after each turn of ``seq`` (degrees): body axes post-multiply, fixed pre-."""
    stages = [np.eye(3)]
    for letter, angle in zip(seq, angles):
        turn = ELEMENTARY[letter.lower()](angle, degrees=True)
        stages.append(stages[-1] @ turn if seq.isupper() else turn @ stages[-1])
    return stages


def _euler_scene(seq, first, second, third):
    angles = (first, second, third)
    stages = euler_stages(seq, angles)
    R = rl.euler_to_matrix(angles, seq, degrees=True)
    arcs = []
    for k, letter in enumerate(seq):
        a = _turn_of(letter)
        # A body turn is about an axis of the frame before it; a fixed turn about the fixed axis.
        frame = stages[k] if seq.isupper() else np.eye(3)
        arcs.append((frame[:, a], frame[:, (a + 1) % 3], np.radians(angles[k]), ARC_RADII[k],
                     str(k + 1)))
    frames = [(np.eye(3), "A", True, 1.0), (stages[1], "1", True, GHOST), (stages[2], "2", True, GHOST),
              (R, "B", False, 1.0)]
    words, product = describe_sequence(seq)
    rows = [("sequence", "text", f"{seq}: {words}"),
            ("angles θ₁, θ₂, θ₃", "angles", angles),
            (f"R = {product} =", "matrix", R)]
    summary = (f"Frame B (solid, axes labelled x_B, y_B, z_B) after turning by "
               f"{_g(first)}°, {_g(second)}° and {_g(third)}° {words}; frame A dashed, the frames "
               f"after the first and second turns (labelled 1 and 2) dashed too, and an arc "
               f"numbered 1, 2 or 3 around the axis of each turn.")
    panel = {"title": f"{seq} ({_g(first)}°, {_g(second)}°, {_g(third)}°)", "dims": 3, "limit": 1.2,
             "frames": frames, "arcs": arcs}
    return [panel], rows, summary


def _euler_tables(controls):
    return {"turns": elementary_tables(controls[1]),
            "descriptions": {seq: list(describe_sequence(seq)) for seq in rl.EULER_SEQUENCES}}


def euler_angles(seq="ZYX", angles=(40, 30, 60)):
    """Three angle sliders and a sequence menu: the frame, the matrix and the frames between.

    Parameters
    ----------
    seq : str, optional
        Starting rotlib sequence (any of ``rotlib.EULER_SEQUENCES``).
    angles : tuple of float, optional
        Starting angles in degrees, multiples of 5.

    Returns
    -------
    Demo
    """
    options = tuple((s, f"{s}: {describe_sequence(s)[0]}") for s in rl.EULER_SEQUENCES)
    names = ("first", "second", "third")
    controls = [Choice("seq", "sequence", options, seq)]
    controls += [Slider(name, f"θ{s} (turn {k + 1})", -180, 180, 5, value)
                 for k, (name, s, value) in enumerate(zip(names, SUBSCRIPTS, angles))]
    return Demo("euler", "Euler and fixed angles: three turns, one frame", controls,
                _euler_scene, _euler_tables)


# --- gimbal lock (Craig's Z-Y-X Euler angles) -----------------------------------------------


def _line_angle(u, v):
    """Angle in degrees between the lines along u and v (0 to 90), well conditioned."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), abs(np.dot(u, v))))


def _gimbal_scene(alpha, beta, gamma):
    first_turn = rl.rot_z(alpha, degrees=True)
    after_two = first_turn @ rl.rot_y(beta, degrees=True)
    R = rl.euler_to_matrix([alpha, beta, gamma], "ZYX", degrees=True)
    first, second, third = np.array([0.0, 0.0, 1.0]), first_turn[:, 1], after_two[:, 0]
    between = _line_angle(first, third)
    recovered = rl.matrix_to_euler(R, "ZYX", degrees=True)
    locked = bool(rl.is_gimbal_locked(R, "ZYX"))
    span = np.array([-1.25, 1.25])[:, None]
    lines = [(span * first, "1st axis Z", "axis"), (span * second, "2nd axis y′", "guide"),
             (span * third, "3rd axis x″", "highlight")]
    rows = [("α, β, γ (Z-Y-X Euler)", "angles", (alpha, beta, gamma)),
            ("γ − α and γ + α", "angles", (gamma - alpha, gamma + alpha)),
            ("angle between the 1st and 3rd axes", "angle", between),
            ("rotlib recovers α, β, γ", "angles", recovered),
            ("gimbal lock (rotlib.is_gimbal_locked)", "text", "yes" if locked else "no"),
            ("R =", "matrix", R)]
    summary = (f"Z-Y-X Euler angles α = {_g(alpha)}°, β = {_g(beta)}°, γ = {_g(gamma)}°: frame B solid, "
               f"frame A dashed, and the three rotation axes drawn as labelled lines; the 1st "
               f"(Z) and 3rd (x″) axes are {between:.1f}° apart"
               + (", on one line: gimbal lock." if locked else "."))
    panel = {"title": f"α = {_g(alpha)}°, β = {_g(beta)}°, γ = {_g(gamma)}°", "dims": 3, "limit": 1.3,
             "frames": [(np.eye(3), "A", True, 1.0), (R, "B", False, 1.0)], "lines": lines}
    return [panel], rows, summary


def _gimbal_tables(controls):
    alpha, beta, gamma = controls
    grid = np.stack(np.meshgrid(alpha.values, beta.values, gamma.values, indexing="ij"), axis=-1)
    matrices = rl.euler_to_matrix(grid, "ZYX", degrees=True)
    recovered = rl.matrix_to_euler(matrices, "ZYX", degrees=True)
    locked = rl.is_gimbal_locked(matrices, "ZYX")
    # rotlib gives back the angles put in, except at the lock (and nowhere else on this grid):
    # the page stores only those triples, keyed "i,j,k" by grid position.
    changed = ~np.isclose(recovered, grid, rtol=0, atol=1e-9).all(axis=-1) | locked
    exceptions = {",".join(map(str, index)): np.round(recovered[index], TABLE_DECIMALS).tolist()
                  + [bool(locked[index])] for index in zip(*np.nonzero(changed))}
    return {"z": elementary_tables(alpha, "z")["z"], "y": elementary_tables(beta, "y")["y"],
            "x": elementary_tables(gamma, "x")["x"], "recovered": exceptions}


def gimbal_lock(angles=(10, 70, 40)):
    """Push β towards ±90° and watch the first and third rotation axes line up.

    Parameters
    ----------
    angles : tuple of float, optional
        Starting Z-Y-X Euler angles (α, β, γ) in degrees: α and γ multiples of
        10 in [-90, 90], β a whole number in [-90, 90].

    Returns
    -------
    Demo
    """
    alpha, beta, gamma = angles
    controls = [Slider("alpha", "α (1st turn, about Z)", -90, 90, 10, alpha),
                Slider("beta", "β (2nd turn, about y′)", -90, 90, 1, beta),
                Slider("gamma", "γ (3rd turn, about x″)", -90, 90, 10, gamma)]
    return Demo("gimbal", "Gimbal lock: the 1st and 3rd axes line up at β = ±90°", controls,
                _gimbal_scene, _gimbal_tables)


# --- rotating axes vs rotating points (the Finite Rotations notes' 45° example) -------------

POINT = np.array([2.0, 3.0, 0.0])


def _axes_points_scene(theta):
    R2 = rl.rot_2d(theta, degrees=True)
    p_B = rl.passive_z(theta, degrees=True) @ POINT
    p_turned = rl.rot_z(theta, degrees=True) @ POINT
    p_back = rl.rot_z(-theta, degrees=True) @ POINT
    feet = [(p_B[k] * R2[:, k], f"{format_number(p_B[k])}") for k in range(2)]
    sweep = rl.rot_2d(np.linspace(0.0, theta, 24), degrees=True) @ POINT[:2]
    left = {"title": f"axes turned {_g(theta)}°: p_B = [T_z] p_A", "dims": 2, "limit": 4.2,
            "frames": [(np.eye(2), "A", True, 3.0), (R2, "B", False, 3.0)],
            "vectors": [(POINT[:2], "p", False)],
            "lines": [(np.stack([POINT[:2], foot]), label, "guide") for foot, label in feet]}
    right = {"title": f"point turned {_g(theta)}°: p′ = R_Z p", "dims": 2, "limit": 4.2,
             "frames": [(np.eye(2), "A", True, 3.0)],
             "vectors": [(POINT[:2], "p", True), (p_turned[:2], "p′", False)],
             "lines": [(sweep, "", "arc")]}
    rows = [("p_A", "vector", POINT),
            (f"p_B = [T_z]({_g(theta)}°) p_A", "vector", p_B),
            (f"p′ = R_Z({_g(theta)}°) p_A", "vector", p_turned),
            (f"R_Z({_g(-theta)}°) p_A (= p_B)", "vector", p_back)]
    summary = (f"Two planar plots for {_g(theta)}°. Left: frame B (solid, axes x_B, y_B) turned "
               f"{_g(theta)}° from frame A (dashed) while the point p = (2, 3) stays; dotted lines "
               f"mark its B coordinates {format_number(p_B[0])} and {format_number(p_B[1])}. "
               f"Right: the point itself turned by {_g(theta)}° to "
               f"({format_number(p_turned[0])}, {format_number(p_turned[1])}).")
    return [left, right], rows, summary


def _axes_points_tables(controls):
    (theta,) = controls
    return {"passive": _table(rl.passive_z(theta.values, degrees=True)),
            "active": _table(rl.rot_z(theta.values, degrees=True)),
            "planar": _table(rl.rot_2d(theta.values, degrees=True)), "point": POINT.tolist()}


def axes_vs_points(theta=45):
    """The 45° example with an angle slider: turn the axes (left) or the point (right).

    Parameters
    ----------
    theta : float, optional
        Starting angle in degrees, a multiple of 5.

    Returns
    -------
    Demo
    """
    return Demo("axes_points", "Rotating the axes vs rotating the point p = (2, 3)",
                [Slider("theta", "θ", -180, 180, 5, theta)], _axes_points_scene,
                _axes_points_tables)


# --- fixed vs body composition (Lynch & Park, Figure 3.9) -----------------------------------


def _fixed_body_scene(first_axis, first, second_axis, second):
    R1 = ELEMENTARY[first_axis](first, degrees=True)
    R2 = ELEMENTARY[second_axis](second, degrees=True)
    fixed, body = rl.compose_fixed(R1, R2), rl.compose_body(R1, R2)
    a1, a2 = _turn_of(first_axis), _turn_of(second_axis)
    I = np.eye(3)
    first_arc = (I[:, a1], I[:, (a1 + 1) % 3], np.radians(first), ARC_RADII[0], "1")
    panels = []
    for title, name, M, frame in ((f"fixed axes: R₂R₁ (2nd turn about {second_axis}_s)", "b'",
                                   fixed, I),
                                  (f"body axes: R₁R₂ (2nd turn about {second_axis}_1)", "b''",
                                   body, R1)):
        second_arc = (frame[:, a2], frame[:, (a2 + 1) % 3], np.radians(second), ARC_RADII[2], "2")
        panels.append({"title": title, "dims": 3, "limit": 1.2,
                       "frames": [(I, "s", True, 1.0), (R1, "1", True, GHOST), (M, name, False, 1.0)],
                       "arcs": [first_arc, second_arc]})
    # Grid angles are 5° apart: two different products differ by far more than 1e-6.
    same = bool(np.allclose(fixed, body, rtol=0, atol=1e-6))
    turns = (f"R₁ = R_{first_axis.upper()}({_g(first)}°), "
             f"then R₂ = R_{second_axis.upper()}({_g(second)}°)")
    rows = [("the two turns", "text", turns),
            ("about the fixed axes: R₂R₁ =", "matrix", fixed),
            ("about the body axes: R₁R₂ =", "matrix", body),
            ("the same orientation?", "text", "yes" if same else "no")]
    summary = (f"Two 3-D plots of the same two turns, {_g(first)}° about {first_axis} and then "
               f"{_g(second)}° about {second_axis}. Left: the second turn about the fixed axis "
               f"gives frame b′; right: about the body axis gives frame b″. Frame s is dashed, "
               f"the frame after the first turn (labelled 1) dashed, arcs mark both turns.")
    return panels, rows, summary


def _fixed_body_tables(controls):
    return {"turns": elementary_tables(controls[1])}


def fixed_vs_body(first=("x", 90), second=("z", 90)):
    """The same two turns composed about fixed axes and about body axes, side by side.

    Parameters
    ----------
    first, second : tuple of (str, float), optional
        Starting axis letter and angle (degrees, a multiple of 5) of each
        turn; the default is Lynch and Park's Figure 3.9.

    Returns
    -------
    Demo
    """
    controls = [Choice("first_axis", "1st turn about", AXIS_CHOICES, first[0]),
                Slider("first", "θ₁", -180, 180, 5, first[1]),
                Choice("second_axis", "2nd turn about", AXIS_CHOICES, second[0]),
                Slider("second", "θ₂", -180, 180, 5, second[1])]
    return Demo("fixed_body", "Fixed vs body axes: the same two turns, both ways", controls,
                _fixed_body_scene, _fixed_body_tables)


# --- axis-angle and Rodrigues' formula ------------------------------------------------------

AXIS_PRESETS = {
    "x": ("x̂ = (1, 0, 0)", (1, 0, 0)),
    "y": ("ŷ = (0, 1, 0)", (0, 1, 0)),
    "z": ("ẑ = (0, 0, 1)", (0, 0, 1)),
    "xy": ("(1, 1, 0)/√2", (1, 1, 0)),
    "yz": ("(0, 1, 1)/√2", (0, 1, 1)),
    "diagonal": ("(1, 1, 1)/√3", (1, 1, 1)),
    "minus_diagonal": ("−(1, 1, 1)/√3", (-1, -1, -1)),
    "skew": ("(1, 2, 3)/√14", (1, 2, 3)),
}


def _axis_angle_scene(axis, theta):
    k = _unit(AXIS_PRESETS[axis][1])
    R = rl.axis_angle_to_matrix(k, theta, degrees=True)
    start = _perpendicular(k)
    sweep = rl.axis_angle_to_matrix(np.broadcast_to(k, (24, 3)), np.linspace(0, theta, 24),
                                    degrees=True)
    tips = [(sweep[:, :, j], "", "guide") for j in range(3)]   # paths of the axis tips
    span = np.array([-1.3, 1.3])[:, None]
    panel = {"title": f"θ = {_g(theta)}° about {AXIS_PRESETS[axis][0]}", "dims": 3, "limit": 1.3,
             "frames": [(np.eye(3), "s", True, 1.0), (R, "b", False, 1.0)],
             "vectors": [(1.25 * k, "k̂", False)],
             "arcs": [(k, start, np.radians(theta), 0.45, "θ")],
             "lines": [(span * k, "", "axis")] + tips}
    rows = [("axis k̂", "vector", k), ("angle θ", "angle", theta),
            ("R = I + sin θ [k̂] + (1 − cos θ) [k̂]² =", "matrix", R),
            ("(trace R − 1) / 2 = cos θ", "vector", [(np.trace(R) - 1) / 2, np.cos(np.radians(theta))]),
            ("R k̂ (= k̂: the axis does not move)", "vector", R @ k)]
    summary = (f"Frame b (solid) is frame s (dashed) turned {_g(theta)}° about the axis "
               f"{AXIS_PRESETS[axis][0]}, drawn as the arrow k̂ with an arc for the turn; dotted "
               f"curves are the paths of the three axis tips.")
    return [panel], rows, summary


def _axis_angle_tables(controls):
    _, theta = controls
    tables = {}
    for name, (_, direction) in AXIS_PRESETS.items():
        k = _unit(direction)
        matrices = rl.axis_angle_to_matrix(np.broadcast_to(k, (theta.values.size, 3)),
                                           theta.values, degrees=True)
        tables[name] = {"axis": _table(k), "start": _table(_perpendicular(k)),
                        "matrices": _table(matrices)}
    return {"axes": tables}


def axis_angle(axis="diagonal", theta=120):
    """Choose an axis and an angle: the turned frame and its Rodrigues matrix.

    Parameters
    ----------
    axis : str, optional
        Starting axis, a key of ``AXIS_PRESETS``.
    theta : float, optional
        Starting angle in degrees, a multiple of 5.

    Returns
    -------
    Demo
    """
    options = tuple((name, text) for name, (text, _) in AXIS_PRESETS.items())
    controls = [Choice("axis", "axis k̂", options, axis),
                Slider("theta", "θ", -180, 180, 5, theta)]
    return Demo("axis_angle", "Axis-angle: one turn θ about one axis k̂", controls,
                _axis_angle_scene, _axis_angle_tables)
