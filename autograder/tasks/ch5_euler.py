"""Checks of assignment 5: Z-Y-X Euler angles, X-Y-Z fixed angles, one more sequence.

Craig §2.8: ``R_Z'Y'X'(α, β, γ) = R_Z(α) R_Y(β) R_X(γ)`` (about the
current axes, post-multiplied) equals ``R_XYZ(γ, β, α)`` (about the fixed
axes, X first: pre-multiplied), Craig (2.64).  rotlib names them ``"ZYX"`` with
angles (α, β, γ) and ``"xyz"`` with angles (γ, β, α).
"""

import numpy as np

import rotlib

from autograder.judge.diagnose import Outcome
from autograder.tasks._task import angle_slips, case, define, judge_matrix, variants

ASSIGNMENT = "ch5_euler"
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_SOLVED = ("euler_to_matrix", "compose_body", "compose_fixed")


def _angle_cases(rng, random_count, names):
    worked = np.radians([30.0, 40.0, 50.0])
    cases = [case("worked example", *map(float, worked),
                  show=", ".join(f"{n} = {v:g}°" for n, v in zip(names, (30, 40, 50)))),
             case("all zero", 0.0, 0.0, 0.0, show="all angles 0"),
             case("gimbal lock", 0.3, np.pi / 2, -1.1, show=f"{names[1]} = 90°"),
             case("half turns", np.pi, 0.0, np.pi, show=f"{names[0]} = {names[2]} = 180°")]
    cases += [case("random angles", *map(float, rng.uniform(-np.pi, np.pi, size=3)))
              for _ in range(random_count)]
    return cases


def _zyx(angles):
    return rotlib.rot_z(angles[0]) @ rotlib.rot_y(angles[1]) @ rotlib.rot_x(angles[2])


def _xyz_reversed(angles):
    """R_X(a0) R_Y(a1) R_Z(a2): the factors of _zyx in the other order."""
    return rotlib.rot_x(angles[2]) @ rotlib.rot_y(angles[1]) @ rotlib.rot_z(angles[0])


def _judge_zyx(case_, answer, show):
    angles = case_["args"]
    expected = _zyx(angles)
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, "reversed_order": _xyz_reversed(angles),
                         "angle_order": _zyx(angles[::-1]), **angle_slips(_zyx, angles)})


define(ASSIGNMENT, "zyx_euler", title="zyx_euler(alpha, beta, gamma)", judge_case=_judge_zyx,
       forbidden=_SOLVED,
       variants=variants(_angle_cases, 1, 6, names=("α", "β", "γ")))


def _judge_xyz(case_, answer, show):
    gamma, beta, alpha = case_["args"]
    build = lambda a: _zyx(a[::-1])
    expected = build([gamma, beta, alpha])
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T,
                         "reversed_order": _xyz_reversed([alpha, beta, gamma]),
                         "angle_order": _zyx([gamma, beta, alpha]),
                         **angle_slips(build, [gamma, beta, alpha])})


define(ASSIGNMENT, "xyz_fixed", title="xyz_fixed(gamma, beta, alpha)", judge_case=_judge_xyz,
       forbidden=_SOLVED,
       variants=variants(_angle_cases, 1, 6, names=("γ", "β", "α")))

# The two the assignment has already done (the same convention, either name).
_DONE = {"ZYX", "xyz"}


def _judge_choice(case_, answer, show):
    angles = case_["args"][0]
    sequence = answer[0] if isinstance(answer, list) and len(answer) == 2 else None
    if not isinstance(sequence, str) or sequence not in rotlib.EULER_SEQUENCES or sequence in _DONE:
        return Outcome(case_["label"], False, ("wrong_shape",),
                       "MY_SEQUENCE must name one of rotlib.EULER_SEQUENCES other than 'ZYX' "
                       "and 'xyz', e.g. 'ZYZ' or 'zxz'")
    build = lambda a: rotlib.euler_to_matrix(a, sequence)
    expected = build(angles)
    return judge_matrix(case_, answer[1], show, expected,
                        {"transposed": expected.T,
                         "reversed_order": rotlib.euler_to_matrix(angles, sequence.swapcase()),
                         "angle_order": build(angles[::-1]), **angle_slips(build, angles)})


define(ASSIGNMENT, "my_sequence", title="my_euler(angles) for MY_SEQUENCE",
       judge_case=_judge_choice, forbidden=_SOLVED, probe="value_and_call",
       variants={"examples": lambda rng: [case(c["label"], c["args"], show=c["show"])
                                          for c in _angle_cases(rng, 1, ("1st", "2nd", "3rd"))],
                 "hidden": lambda rng: [case(c["label"], c["args"])
                                        for c in _angle_cases(rng, 6, ("1st", "2nd", "3rd"))]})
