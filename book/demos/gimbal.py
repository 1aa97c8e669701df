"""Gimbal lock, on Craig's Z-Y-X Euler angles: the 1st and 3rd axes line up at β = ±90°."""

import numpy as np

import rotlib as rl

from .core import Choice, Demo, Slider, elementary_tables, short, table
from .euler import STAGE_NAMES, STEPS, euler_stages, partial_product


def _line_angle(u, v):
    """Angle in degrees between the lines along u and v (0 to 90), well conditioned."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), abs(np.dot(u, v))))


def _gimbal_scene(alpha, beta, gamma, step):
    shown = int(step)
    stages = euler_stages("ZYX", (alpha, beta, gamma))
    R = rl.euler_to_matrix([alpha, beta, gamma], "ZYX", degrees=True)
    first, second, third = np.array([0.0, 0.0, 1.0]), stages[1][:, 1], stages[2][:, 0]
    between = _line_angle(first, third)
    recovered = rl.matrix_to_euler(R, "ZYX", degrees=True)
    locked = bool(rl.is_gimbal_locked(R, "ZYX"))
    # Each line is drawn towards its negative end, where its label goes: the frames' own
    # labels sit at the positive tips, and after a turn a frame axis lies on these lines.
    span = np.array([1.25, -1.25])[:, None]
    lines = [(span * first, "1st axis z_a", "axis"), (span * second, "2nd axis y_b′", "guide"),
             (span * third, "3rd axis x_b″", "highlight")]
    rows = [("α, β, γ (Z-Y-X Euler)", "angles", (alpha, beta, gamma)),
            ("γ − α and γ + α", "angles", (gamma - alpha, gamma + alpha)),
            ("angle between the 1st and 3rd axes", "angle", between),
            ("rotlib recovers α, β, γ", "angles", recovered),
            ("gimbal lock (rotlib.is_gimbal_locked)", "text", "yes" if locked else "no"),
            ("R =", "matrix", R)]
    angles = f"α = {short(alpha)}°, β = {short(beta)}°, γ = {short(gamma)}°"
    title = angles
    if shown < 3:
        # The step-through: the frame after the first turns, and their product, above R.
        rows.insert(-1, (f"shown: {dict(STEPS)[step]}, {partial_product('ZYX', shown)} =",
                         "matrix", stages[shown]))
        title += f" ({shown} of 3 turns)"
    name = STAGE_NAMES[shown] if 0 < shown < 3 else "b"
    summary = (f"Z-Y-X Euler angles {angles}: frame {name} solid"
               + (f" ({dict(STEPS)[step]})" if shown < 3 else "")
               + ", frame a dashed, and the three rotation axes drawn as labelled lines; the 1st "
               f"(z_a) and 3rd (x_b″) axes are {between:.1f}° apart"
               + (", on one line: gimbal lock." if locked else "."))
    panel = {"title": title, "dims": 3, "limit": 1.3,
             "frames": [(np.eye(3), "a", True, 1.0), (stages[shown], name, False, 1.0)],
             "lines": lines}
    return [panel], rows, summary


def _gimbal_tables(controls):
    alpha, beta, gamma, _ = controls
    grid = np.stack(np.meshgrid(alpha.values, beta.values, gamma.values, indexing="ij"), axis=-1)
    matrices = rl.euler_to_matrix(grid, "ZYX", degrees=True)
    recovered = rl.matrix_to_euler(matrices, "ZYX", degrees=True)
    locked = rl.is_gimbal_locked(matrices, "ZYX")
    # Away from the lock rotlib gives each angle back whatever the others are (wrapped into
    # its range: -180° comes back as 180°), so the page stores one list per angle; at the
    # lock, which takes whole rows of β, it stores rotlib's triples, keyed by β's position.
    zero = (alpha.index(0), beta.index(0), gamma.index(0))
    each = [recovered[:, zero[1], zero[2], 0], recovered[zero[0], :, zero[2], 1],
            recovered[zero[0], zero[1], :, 2]]
    expected = np.stack(np.meshgrid(*each, indexing="ij"), axis=-1)
    if not np.allclose(recovered[~locked], expected[~locked], rtol=0, atol=1e-9):
        raise RuntimeError("gimbal demo: away from the lock, rotlib's angles depend on the others")
    rows = np.nonzero(locked.any(axis=(0, 2)))[0]
    if not locked[:, rows, :].all():
        raise RuntimeError("gimbal demo: the lock does not take whole rows of β")
    return {"z": elementary_tables(alpha, "z")["z"], "y": elementary_tables(beta, "y")["y"],
            "x": elementary_tables(gamma, "x")["x"],
            "alpha": table(each[0]), "beta": table(each[1]), "gamma": table(each[2]),
            "locked": {str(j): table(recovered[:, j, :]) for j in rows},
            "partial": [partial_product("ZYX", k) for k in range(4)]}


def gimbal_lock(angles=(10, 70, 40), step="3"):
    """Push β towards ±90° and watch the first and third rotation axes line up.

    Parameters
    ----------
    angles : tuple of float, optional
        Starting Z-Y-X Euler angles (α, β, γ) in degrees: α and γ multiples of
        10 in [-180, 180]; β in [-90, 90], a whole number, or a multiple of 0.1
        within 5° of the lock, where the slider takes steps of 0.1°.
    step : str, optional
        How many of the three turns are shown at the start, ``"0"`` to ``"3"``
        (the step-through, as in the Euler-angle demo).

    Returns
    -------
    Demo
    """
    alpha, beta, gamma = angles
    # Within 5° of the lock the error of the recovered angles grows like 1/cos β: the
    # slider walks there in steps of 0.1°.
    near_lock = ((-90, -85, 0.1), (85, 90, 0.1))
    controls = [Slider("alpha", "α (1st turn, about Z)", -180, 180, 10, alpha),
                Slider("beta", "β (2nd turn, about y′)", -90, 90, 1, beta, fine=near_lock),
                Slider("gamma", "γ (3rd turn, about x″)", -180, 180, 10, gamma),
                Choice("step", "show", STEPS, step)]
    return Demo("gimbal", "Gimbal lock: the 1st and 3rd axes line up at β = ±90°", controls,
                _gimbal_scene, _gimbal_tables)
