"""Checks of assignment 2: rotating the axes versus rotating the point.

The Finite Rotations notes: the passive matrix ``[T_z](ψ)`` of FR (1.1)
turns coordinates in frame {a} into coordinates in frame {b}, rotated by ψ about
``ẑ_a``; the active ``R_z(ψ) = [T_z](ψ)^T`` rotates the point instead.  With
``p_a = (2, 3, 0)`` and ψ = 45°: ``p_b = (3.536, 0.707, 0)`` (FR (1.2), FR (1.3))
and the rotated point ``(-0.707, 3.536, 0)``.
"""

import numpy as np

import rotlib

from autograder.tasks._task import angle_slips, case, define, judge_matrix, variants

ASSIGNMENT = "ch2_axes_points"

# What writes an elementary rotation for the student.
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_SOLVED = ("passive_x", "passive_y", "passive_z", "rot_x", "rot_y", "rot_z",
           "axis_angle_to_matrix", "euler_to_matrix", "rotvec_to_matrix", "quat_to_matrix")
_PASSIVE = {"x": rotlib.passive_x, "y": rotlib.passive_y, "z": rotlib.passive_z}
_EDGE_ANGLES = [(0.0, "ψ = 0"), (np.pi, "half turn"), (np.pi / 2, "quarter turn")]


def _angle_label(psi):
    return next((label for a, label in _EDGE_ANGLES if a == psi), "other angle")


def _angles(rng, random_count):
    return ([np.pi / 4, -np.pi / 6] + [a for a, _ in _EDGE_ANGLES]
            + list(rng.uniform(-2 * np.pi, 2 * np.pi, size=random_count)))


def _tz_cases(rng, random_count):
    return [case(_angle_label(a), float(a), show=f"ψ = {a:.6g} rad") for a in _angles(rng, random_count)]


def _judge_tz(case_, answer, show):
    psi = case_["args"][0]
    build = lambda a: rotlib.passive_z(a[0])
    expected = build([psi])
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, **angle_slips(build, [psi])})


define(ASSIGNMENT, "T_z", title="T_z(psi)", judge_case=_judge_tz, forbidden=_SOLVED,
       variants=variants(_tz_cases, 0, 6))


def _point_cases(rng, random_count):
    cases = [case("worked example", [2.0, 3.0, 0.0], np.pi / 4, show="p_a = (2, 3, 0), ψ = 45°")]
    for a in _angles(rng, random_count)[1:]:
        p = rng.uniform(-5, 5, size=3)
        cases.append(case(_angle_label(a), p, float(a),
                          show=f"p_a = {np.round(p, 4).tolist()}, ψ = {a:.6g} rad"))
    return cases


def _point_judge(active):
    def judge(case_, answer, show):
        p, psi = case_["args"]
        build = (lambda a: rotlib.rot_z(a[0]) @ p) if active else (lambda a: rotlib.passive_z(a[0]) @ p)
        expected = build([psi])
        other = (rotlib.passive_z(psi) if active else rotlib.rot_z(psi)) @ p
        return judge_matrix(case_, answer, show, expected,
                            {"transposed": other, **angle_slips(build, [psi])}, rotation=False,
                            vector=True)
    return judge


define(ASSIGNMENT, "in_rotated_axes", title="in_rotated_axes(p_a, psi), the point in frame {b}",
       judge_case=_point_judge(active=False), forbidden=_SOLVED,
       variants=variants(_point_cases, 0, 5))

define(ASSIGNMENT, "rotate_point", title="rotate_point(p_a, psi), the point rotated",
       judge_case=_point_judge(active=True), forbidden=_SOLVED,
       variants=variants(_point_cases, 0, 5))


def _axis_cases(rng, random_count):
    cases = []
    for axis in "xyz":
        for a in [np.pi / 4, np.pi] + list(rng.uniform(-np.pi, np.pi, size=random_count)):
            cases.append(case(f"about {axis}", axis, float(a), show=f"axis = {axis!r}, angle = {a:.6g} rad"))
    return cases


def _judge_axis(case_, answer, show):
    axis, angle = case_["args"]
    build = lambda a: _PASSIVE[axis](a[0])
    expected = build([angle])
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, **angle_slips(build, [angle])})


define(ASSIGNMENT, "passive", title="passive(axis, angle) for axis 'x', 'y' or 'z'",
       judge_case=_judge_axis, forbidden=_SOLVED,
       variants=variants(_axis_cases, 0, 3))
