"""Checks of assignment 7: equivalent angle-axis and Rodrigues' formula.

Craig §2.8, Craig (2.80); Lynch & Park §3.2.3.  Rodrigues:
``R = cos θ I + sin θ [k̂] + (1 - cos θ) k̂ k̂^T``.  The inverse is judged by
the invariant ``Rot(k̂, θ) ≈ R`` with ``|k̂| = 1``, so (-k̂, -θ), θ + 2π, any
axis at θ = 0 and either axis at θ = π earn full marks.  The five-rotation
derivation is ``R_x(-α) R_y(β) R_z(θ) R_y(-β) R_x(α)`` with
``sin α = k_y / d``, ``cos α = k_z / d``, ``d = sqrt(k_y² + k_z²)``,
``sin β = k_x``, ``cos β = d``; the notes misprint its first factor as R_y(α).
"""

from dataclasses import replace

import numpy as np

import rotlib

from autograder.judge.diagnose import judge_axis_angle
from autograder.tasks._task import angle_slips, case, define, judge_matrix, random_rotation, random_unit, shown, variants

ASSIGNMENT = "ch7_rodrigues"
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
# skew: exercise 1 says "write [k̂] yourself".
_SOLVED = ("axis_angle_to_matrix", "rotvec_to_matrix", "quat_to_matrix", "matrix_to_axis_angle",
           "matrix_to_rotvec", "matrix_to_quat", "skew")


def _rodrigues_raw(k, theta):
    """Rodrigues' formula with ``k`` used as given (the unnormalised-axis slip)."""
    k = np.asarray(k, dtype=np.float64)
    return (np.cos(theta) * np.eye(3) + np.sin(theta) * rotlib.skew(k)
            + (1 - np.cos(theta)) * np.outer(k, k))


def _forward_cases(rng, random_count, unit_only):
    cases = [case("coordinate axis", [0.0, 0.0, 1.0], np.pi / 2, show="axis = ẑ, θ = 90°"),
             case("θ = 0", [1.0, 2.0, 2.0] if not unit_only else [0.6, 0.0, 0.8], 0.0,
                  show="θ = 0"),
             case("θ = π", [0.0, 0.6, 0.8], np.pi, show="axis = (0, 0.6, 0.8), θ = π"),
             case("axis along x", [1.0, 0.0, 0.0], 1.0, show="axis = x̂, θ = 1 rad"),
             case("negative angle", [0.0, 0.8, 0.6], -2.0, show="axis = (0, 0.8, 0.6), θ = -2 rad")]
    if not unit_only:
        cases.append(case("axis not of unit length", [1.0, 2.0, 2.0], 0.7,
                          show="axis = (1, 2, 2), θ = 0.7 rad"))
    for _ in range(random_count):
        k = random_unit(rng) * (1.0 if unit_only else rng.uniform(0.2, 3.0))
        cases.append(case("random axis and angle", k, float(rng.uniform(-np.pi, np.pi))))
    return cases


def _judge_rodrigues(case_, answer, show):
    axis, theta = case_["args"]
    unit = np.asarray(axis) / np.linalg.norm(axis)
    build = lambda a: rotlib.axis_angle_to_matrix(unit, a[0])
    expected = build([theta])
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, "unnormalised_axis": _rodrigues_raw(axis, theta),
                         **angle_slips(build, [theta])})


define(ASSIGNMENT, "rodrigues", title="rodrigues(axis, theta)", judge_case=_judge_rodrigues,
       forbidden=_SOLVED,
       variants=variants(_forward_cases, 1, 6, unit_only=False))


def _near_pi_pair(k, gap, show):
    """Rot(k, π - gap) and Rot(-k, π - gap): the same symmetric part, so the same diagonal.

    An axis read from the diagonal alone, its sign never fixed, is the same
    for both, so it is wrong for one of them.
    """
    return [case("θ near π", rotlib.axis_angle_to_matrix(sign * k, np.pi - gap),
                 show=f"R = Rot({(sign * k).round(2).tolist()}, π - {gap:g})" if show else "")
            for sign in (1.0, -1.0)]


# π - θ of the hidden "θ near π" pairs, one pair per band (log-uniform within it): the diagonal
# method switched on anywhere from π - 0.1 to π - 1e-5 without fixing the axis sign is wrong
# for one of them.  (Closer than about 1e-6 to π the two signs give matrices within the
# judge's 1e-6.)
_NEAR_PI_BANDS = ((3e-6, 1e-5), (1e-5, 1e-3), (1e-3, 1e-2), (1e-2, 1e-1))


def _inverse_cases(rng, random_count):
    diagonal = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    k = random_unit(rng)
    cases = [case("worked example", rotlib.axis_angle_to_matrix([0.0, 0.6, 0.8], 1.2),
                  show="R = Rot((0, 0.6, 0.8), 1.2 rad)"),
             case("θ = 0", np.eye(3), show="R = I"),
             case("θ near 0", rotlib.axis_angle_to_matrix(k, 1e-9), show="θ = 1e-9 rad"),
             case("θ = π", rotlib.rot_x(180, degrees=True), show="R = Rot(x̂, 180°)"),
             case("θ = π", rotlib.axis_angle_to_matrix(diagonal, np.pi),
                  show="R = Rot((1, 1, 0)/√2, 180°)"),
             case("θ near π", rotlib.axis_angle_to_matrix(k, np.pi - 1e-7), show="θ = π - 1e-7")]
    if random_count <= 1:
        cases += (_near_pi_pair(np.array([0.36, -0.48, 0.8]), 1e-4, show=True)
                  + _near_pi_pair(np.array([0.36, -0.48, 0.8]), 0.05, show=True))
    else:
        for low, high in _NEAR_PI_BANDS:
            gap = 10 ** rng.uniform(np.log10(low), np.log10(high))
            cases += _near_pi_pair(random_unit(rng), gap, show=False)
    for _ in range(random_count):
        k = random_unit(rng)
        cases += [case("θ = π", rotlib.axis_angle_to_matrix(k, np.pi)),
                  case("random rotation", random_rotation(rng))]
    return cases


_EDGE_HINT = {
    "θ = 0": "at θ = 0 every unit axis is right, but dividing by sin θ gives 0/0: "
             "return any unit axis there",
    "θ near 0": "near θ = 0, arccos((tr R - 1) / 2) rounds to 0 and the axis to 0/0; "
                "θ = atan2(|v| / 2, (tr R - 1) / 2) with v = (r32 - r23, r13 - r31, r21 - r12) "
                "keeps both",
    "θ = π": "at θ = π sin θ = 0 and the skew part of R vanishes: take the axis from the "
             "diagonal, k_i² = (r_ii + 1) / 2, and the signs from the off-diagonal entries",
}


def _judge_inverse(case_, answer, show):
    outcome = judge_axis_angle(answer, case_["args"][0], label=case_["label"],
                               shown=shown(case_, show), show=show)
    hint = _EDGE_HINT.get(case_["label"])
    if hint and not outcome.correct and outcome.mistakes in (("wrong",), ("not_finite",)):
        return replace(outcome, detail=hint)
    return outcome


define(ASSIGNMENT, "axis_angle", title="axis_angle(R)", judge_case=_judge_inverse,
       forbidden=_SOLVED,
       variants=variants(_inverse_cases, 1, 5))


def _five(axis, theta, first):
    """The five-rotation product; ``first`` is its first factor, built from α."""
    kx, ky, kz = axis
    d = np.hypot(ky, kz)
    alpha, beta = np.arctan2(ky, kz), np.arctan2(kx, d)
    return (first(alpha) @ rotlib.rot_y(beta) @ rotlib.rot_z(theta) @ rotlib.rot_y(-beta)
            @ rotlib.rot_x(alpha))


def _judge_five(case_, answer, show):
    axis, theta = case_["args"]
    build = lambda a: rotlib.axis_angle_to_matrix(axis, a[0])
    expected = build([theta])
    return judge_matrix(case_, answer, show, expected,
                        {"notes_typo": _five(axis, theta, rotlib.rot_y),
                         "transposed": expected.T, **angle_slips(build, [theta])})


define(ASSIGNMENT, "five_rotations", title="five_rotations(axis, theta)", judge_case=_judge_five,
       forbidden=_SOLVED,
       variants=variants(_forward_cases, 1, 6, unit_only=True))
