"""The same two turns about fixed and about body axes (MR Fig. 3.9)."""

import numpy as np

import rotlib as rl

from .core import (ARC_RADII, AXIS_CHOICES, ELEMENTARY, GHOST, Choice, Demo, Slider, axis_index,
                   elementary_tables, short)


def _fixed_body_scene(first_axis, first, second_axis, second):
    R1 = ELEMENTARY[first_axis](first, degrees=True)
    R2 = ELEMENTARY[second_axis](second, degrees=True)
    fixed, body = rl.compose_fixed(R1, R2), rl.compose_body(R1, R2)
    a1, a2 = axis_index(first_axis), axis_index(second_axis)
    I = np.eye(3)
    first_arc = (I[:, a1], I[:, (a1 + 1) % 3], np.radians(first), ARC_RADII[0], "α")
    panels = []
    for title, name, M, frame in ((f"fixed axes: R₂R₁ (2nd turn about {second_axis}_s)", "b'",
                                   fixed, I),
                                  (f"body axes: R₁R₂ (2nd turn about {second_axis}_1)", "b''",
                                   body, R1)):
        second_arc = (frame[:, a2], frame[:, (a2 + 1) % 3], np.radians(second), ARC_RADII[2], "β")
        panels.append({"title": title, "dims": 3, "limit": 1.2,
                       "frames": [(I, "s", True, 1.0), (R1, "1", True, GHOST), (M, name, False, 1.0)],
                       "arcs": [first_arc, second_arc]})
    # Grid angles are 5° apart: two different products differ by far more than 1e-6.
    same = bool(np.allclose(fixed, body, rtol=0, atol=1e-6))
    turns = (f"R₁ = R_{first_axis.upper()}(α), α = {short(first)}°, "
             f"then R₂ = R_{second_axis.upper()}(β), β = {short(second)}°")
    rows = [("the two turns", "text", turns),
            ("about the fixed axes: R₂R₁ =", "matrix", fixed),
            ("about the body axes: R₁R₂ =", "matrix", body),
            ("the same orientation?", "text", "yes" if same else "no")]
    summary = (f"Two 3-D plots of the same two turns, {short(first)}° about {first_axis} and then "
               f"{short(second)}° about {second_axis}. Left: the second turn about the fixed axis "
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
        turn; the default is MR Fig. 3.9.

    Returns
    -------
    Demo
    """
    controls = [Choice("first_axis", "1st turn about", AXIS_CHOICES, first[0]),
                Slider("first", "α", -180, 180, 5, first[1]),
                Choice("second_axis", "2nd turn about", AXIS_CHOICES, second[0]),
                Slider("second", "β", -180, 180, 5, second[1])]
    return Demo("fixed_body", "Fixed vs body axes: the same two turns, both ways", controls,
                _fixed_body_scene, _fixed_body_tables)
