"""What every demo shares: its controls, the Demo object, drawing and printed values.

Each demo module (``axes_points``, ``fixed_body``, ``euler``, ``gimbal``,
``angle_axis``) defines a scene function (state -> what to draw and print)
and the tables its JavaScript twin in ``demo_assets/demos.js`` looks its
matrices up in; this module turns them into the three ways a demo shows
(see the package's docstring).
"""

import base64
import html
import io
import json
from dataclasses import dataclass
from pathlib import Path

import figures
import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

import rotlib as rl

ELEMENTARY = {"x": rl.rot_x, "y": rl.rot_y, "z": rl.rot_z}
AXIS_CHOICES = (("x", "x"), ("y", "y"), ("z", "z"))
# Distinct radii keep the arcs of successive turns apart; frames between turns are drawn
# shorter, so that their labels do not sit on those of the final frame.
ARC_RADII = (0.3, 0.45, 0.6)
GHOST = 0.7
# Decimals of the tables written into the page: far below what is printed (3).
TABLE_DECIMALS = 9
# The site's style sheet for the demos, also written into the live view, so that Jupyter
# shows the same value table and matrices between brackets.
STYLE = Path(__file__).with_name("demos.css")


@dataclass(frozen=True)
class Slider:
    """A slider over a grid of values (angles in degrees, unless ``unit`` says otherwise).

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
    fine : tuple of (float, float, float), optional
        ``(start, stop, step)`` stretches inside ``[start, stop]`` where the
        grid is finer (the gimbal demo's β near ±90°); their values join the
        grid.
    unit : tuple of (str, str), optional
        The unit the site shows after the value and the words a screen reader
        says for it: degrees by default, ``(" s", "seconds")`` for a time.
    """

    name: str
    label: str
    start: float
    stop: float
    step: float
    value: float
    fine: tuple = ()
    unit: tuple = ("°", "degrees")

    def __post_init__(self):
        for start, stop, step in ((self.start, self.stop, self.step), *self.fine):
            if not step > 0 or stop <= start:
                raise ValueError(f"slider {self.name!r}: need start < stop and step > 0")
            if not np.isclose((stop - start) / step, round((stop - start) / step)):
                raise ValueError(f"slider {self.name!r}: step {step} does not divide the range")
            if start < self.start or stop > self.stop:
                raise ValueError(f"slider {self.name!r}: fine stretch {start}:{stop} lies "
                                 f"outside {self.start}:{self.stop}")
        self.index(self.value)

    @property
    def values(self):
        """The grid of values, ascending, as a float array (rounded to 1e-6)."""
        stretches = [start + step * np.arange(round((stop - start) / step) + 1)
                     for start, stop, step in ((self.start, self.stop, self.step), *self.fine)]
        return np.unique(np.round(np.concatenate(stretches), 6))

    def index(self, value):
        """Position of ``value`` on the grid; ValueError if it is not on it."""
        values = self.values
        index = int(np.argmin(np.abs(values - value)))
        if not np.isclose(values[index], value, rtol=0, atol=1e-9):
            raise ValueError(f"slider {self.name!r}: {value} is not on the grid "
                             f"{self.start}:{self.stop}:{self.step}"
                             + "".join(f" (finer {a}:{b}:{c})" for a, b, c in self.fine))
        return index

    def widget(self):
        """An ipywidgets slider over the same grid."""
        values = self.values
        if not self.fine:
            whole = all(float(v).is_integer() for v in (self.start, self.stop, self.step, self.value))
            kind = widgets.IntSlider if whole else widgets.FloatSlider
            number = int if whole else float
            return kind(value=number(self.value), min=number(self.start), max=number(self.stop),
                        step=number(self.step), description=self.label, continuous_update=False,
                        style={"description_width": "initial"})
        # An uneven grid: a slider over its values, shown as they are.
        return widgets.SelectionSlider(options=[(f"{v:g}", float(v)) for v in values],
                                       value=float(values[self.index(self.value)]),
                                       description=self.label, continuous_update=False,
                                       style={"description_width": "initial"})

    def spec(self):
        """The description the site's JavaScript builds its control from."""
        return {"kind": "slider", "name": self.name, "label": self.label,
                "values": self.values.tolist(), "value": self.value, "unit": list(self.unit)}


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
        title = f"<style>{STYLE.read_text(encoding='utf-8')}</style><b>{html.escape(self.title)}</b>"
        return widgets.VBox([widgets.HTML(title),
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

        Without JavaScript (or in print) only the figure and its starting
        values show, with a hint (``noscript``, or for print) saying what the
        live demo offers; demos.js adds the controls, the 3-D view and the
        live values.
        """
        _, rows, summary = self.scene()
        data = json.dumps(self.site_data(), separators=(",", ":")).replace("</", "<\\/")
        png = base64.b64encode(self.static_png()).decode("ascii")
        alt = html.escape(f"{self.title}. {summary}", quote=True)
        title = html.escape(self.title)
        can = ("change the angles and turn the 3-D view" if self.has_3d()
               else "change the angle")
        return (f'<figure class="rot-demo" data-demo="{self.name}" '
                f'aria-label="{html.escape(self.title, quote=True)}">'
                f'<script type="application/json" class="rot-demo-data">{data}</script>'
                f'<div class="rot-demo-controls" hidden></div>'
                f'<div class="rot-demo-plot" role="img" hidden></div>'
                f'<img class="rot-demo-static" alt="{alt}" src="data:image/png;base64,{png}">'
                f'<div class="rot-demo-values">{rows_html(rows)}</div>'
                f'<figcaption class="rot-demo-caption">{title} '
                f'<noscript><span class="rot-demo-hint rot-demo-hint--screen">Shown at its '
                f'starting values: turn JavaScript on to {can}; the same demo runs live in '
                f'Jupyter.</span></noscript>'
                f'<span class="rot-demo-hint rot-demo-hint--print">Printed at its starting '
                f'values; on the course site and in Jupyter you can {can}.</span>'
                f'</figcaption></figure>')

    def has_3d(self):
        """Whether the scene at the starting values has a 3-D panel."""
        panels, _, _ = self.scene()
        return any(panel["dims"] == 3 for panel in panels)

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

    A plain two-column table, readable without a style sheet; the site and
    the live view style it with :data:`STYLE` (matrices between brackets).
    """
    items = "".join(f'<tr><th scope="row">{html.escape(label)}</th>'
                    f"<td>{format_value(kind, value)}</td></tr>" for label, kind, value in rows)
    return f'<table class="rot-demo-rows"><tbody>{items}</tbody></table>'



# --- tables for the site --------------------------------------------------------------------


def table(array):
    return np.round(np.asarray(array, dtype=float), TABLE_DECIMALS).tolist()


def elementary_tables(slider, axes="xyz"):
    """``{axis letter: [R_axis(angle) for angle on the slider's grid]}``, from rotlib."""
    return {axis: table(ELEMENTARY[axis](slider.values, degrees=True)) for axis in axes}


def short(x):
    """A number as short text (as demos.js writes it; no minus sign on zero)."""
    return f"{x + 0.0:g}"


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def perpendicular(axis):
    """A unit vector perpendicular to the unit ``axis`` (where an arc about it starts)."""
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    return unit(np.cross(axis, helper))


def axis_index(letter):
    """Index of an axis letter (either case): x -> 0, y -> 1, z -> 2."""
    return "xyz".index(letter.lower())
