"""Checks of assignment 4: rotations about fixed axes versus body axes.

Craig §2.8, Lynch & Park §3.2.1 (MR Fig. 3.9): about fixed (space) axes
the rotations pre-multiply, ``R = R_n ... R_1``; about the current (body)
axes they post-multiply, ``R = R_1 ... R_n``.  The Finite Rotations notes
(FR (1.4), FR (1.5)) write the same in the passive convention: the
body-fixed sequence φ about x, θ about y, ψ about z is
``[T] = [T_ψ][T_θ][T_φ] = (R_x(φ) R_y(θ) R_z(ψ))^T``.
"""

import numpy as np

import rotlib

from autograder.tasks._task import angle_slips, case, define, judge_matrix, random_rotation, variants

ASSIGNMENT = "ch4_fixed_body"
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_COMPOSERS = ("compose_fixed", "compose_body", "euler_to_matrix")


def _sequence_cases(rng, random_count):
    quarter_x, quarter_z = rotlib.rot_x(90, degrees=True), rotlib.rot_z(90, degrees=True)
    cases = [case("two quarter turns", [quarter_x, quarter_z],
                  show="[Rot(x, 90°), Rot(z, 90°)]"),
             case("one rotation", [quarter_z], show="[Rot(z, 90°)]"),
             case("identity first", [np.eye(3), quarter_x], show="[I, Rot(x, 90°)]")]
    for n in rng.integers(2, 5, size=random_count):
        cases.append(case("random sequence", [random_rotation(rng) for _ in range(n)]))
    return cases


def _sequence_judge(fixed):
    def judge(case_, answer, show):
        Rs = [np.asarray(R) for R in case_["args"][0]]
        right, other = ((rotlib.compose_fixed, rotlib.compose_body) if fixed
                        else (rotlib.compose_body, rotlib.compose_fixed))
        expected = right(*Rs)
        return judge_matrix(case_, answer, show, expected,
                            {"reversed_order": other(*Rs), "transposed": expected.T})
    return judge


define(ASSIGNMENT, "about_fixed", title="about_fixed(rotations), each about the fixed axes",
       judge_case=_sequence_judge(fixed=True), forbidden=_COMPOSERS,
       variants=variants(_sequence_cases, 1, 6))

define(ASSIGNMENT, "about_body", title="about_body(rotations), each about the current axes",
       judge_case=_sequence_judge(fixed=False), forbidden=_COMPOSERS,
       variants=variants(_sequence_cases, 1, 6))

# MR Fig. 3.9's experiment: R = Rot(ẑ, 90°) applied to a frame {b}.
TURN = rotlib.rot_z(90, degrees=True)
R_SB = rotlib.rot_x(90, degrees=True)


def _judge_prediction(case_, answer, show):
    expected = np.stack([TURN @ R_SB, R_SB @ TURN])
    return judge_matrix(case_, answer, show, expected,
                        {"reversed_order": expected[::-1],
                         "transposed": np.swapaxes(expected, 1, 2)}, rotation=False)


define(ASSIGNMENT, "figure_3_9", title="(about_space_z, about_body_z) for MR Fig. 3.9",
       judge_case=_judge_prediction, probe="value",
       variants={"examples": lambda rng: [case("MR Fig. 3.9", show="R_sb = Rot(x, 90°), R = Rot(z, 90°)")]})


def _passive_cases(rng, random_count):
    cases = [case("worked example", np.pi / 6, np.pi / 4, np.pi / 3, show="φ = 30°, θ = 45°, ψ = 60°"),
             case("all zero", 0.0, 0.0, 0.0, show="φ = θ = ψ = 0"),
             case("half turns", np.pi, 0.0, np.pi, show="φ = 180°, θ = 0, ψ = 180°")]
    cases += [case("random angles", *map(float, rng.uniform(-np.pi, np.pi, size=3)))
              for _ in range(random_count)]
    return cases


def _body_xyz(angles):
    return rotlib.compose_body(rotlib.rot_x(angles[0]), rotlib.rot_y(angles[1]), rotlib.rot_z(angles[2]))


def _judge_passive(case_, answer, show):
    angles = case_["args"]
    build = lambda a: _body_xyz(a).T
    expected = build(angles)
    reversed_ = rotlib.compose_fixed(rotlib.rot_x(angles[0]), rotlib.rot_y(angles[1]),
                                     rotlib.rot_z(angles[2])).T
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, "reversed_order": reversed_,
                         **angle_slips(build, angles)})


define(ASSIGNMENT, "passive_body_xyz", title="passive_body_xyz(phi, theta, psi), the matrix [T]",
       judge_case=_judge_passive, forbidden=_COMPOSERS,
       variants=variants(_passive_cases, 1, 6))
