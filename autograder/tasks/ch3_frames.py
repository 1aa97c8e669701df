"""Checks of assignment 3: frames, and the three uses of a rotation matrix.

Lynch & Park §3.2.1 (MR Fig. 3.7): ``R_ab`` holds the axes of {b}
in {a}; ``R_ab = R_sa^T R_sb``; ``p_a = R_ab p_b``; subscripts cancel,
``R_ab R_bc = R_ac``.  MR Fig. 3.7: ``R_b = Rot(ẑ, 90°)``,
``R_c = R_b Rot(ŷ, -90°)``, ``p_a = (1, 1, 0)``, ``p_b = (1, -1, 0)``.
"""

import numpy as np

import rotlib

from autograder.tasks._task import case, define, judge_matrix, random_rotation, variants

ASSIGNMENT = "ch3_frames"
_R_B = rotlib.rot_z(90, degrees=True)
_R_C = rotlib.compose_body(_R_B, rotlib.rot_y(-90, degrees=True))
_HALF_TURN = rotlib.rot_y(180, degrees=True)
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_SOLVED = ("compose_body", "compose_fixed")


def _pair_cases(rng, random_count):
    cases = [case("MR Fig. 3.7", np.eye(3), _R_B, show="R_sa = R_a = I, R_sb = R_b"),
             case("MR Fig. 3.7", _R_B, _R_C, show="R_sa = R_b, R_sb = R_c"),
             case("identity", np.eye(3), np.eye(3), show="R_sa = R_sb = I"),
             case("half turn", _HALF_TURN, _R_C, show="R_sa = Rot(y, 180°), R_sb = R_c")]
    cases += [case("random frames", random_rotation(rng), random_rotation(rng))
              for _ in range(random_count)]
    return cases


def _judge_relative(case_, answer, show):
    R_sa, R_sb = (np.asarray(a) for a in case_["args"])
    expected = R_sa.T @ R_sb
    return judge_matrix(case_, answer, show, expected,
                        {"transposed": expected.T, "missing_inverse": [R_sa @ R_sb, R_sb @ R_sa],
                         "reversed_order": R_sb @ R_sa.T})


define(ASSIGNMENT, "relative", title="relative(R_sa, R_sb), the orientation R_ab",
       judge_case=_judge_relative, forbidden=_SOLVED,
       variants=variants(_pair_cases, 1, 6))


def _vector_cases(rng, random_count):
    cases = [case("MR Fig. 3.7", _R_B, [1.0, 1.0, 0.0], show="R_ab = R_b, p_a = (1, 1, 0)"),
             case("identity", np.eye(3), [1.0, 2.0, 3.0], show="R_ab = I, p_a = (1, 2, 3)"),
             case("half turn", _HALF_TURN, [1.0, 2.0, 3.0], show="R_ab = Rot(y, 180°), p_a = (1, 2, 3)")]
    cases += [case("random frame", random_rotation(rng), rng.uniform(-3, 3, size=3))
              for _ in range(random_count)]
    return cases


def _judge_vector(case_, answer, show):
    R_ab, p_a = (np.asarray(a) for a in case_["args"])
    return judge_matrix(case_, answer, show, R_ab.T @ p_a, {"transposed": R_ab @ p_a}, rotation=False,
                        vector=True)


define(ASSIGNMENT, "in_frame_b", title="in_frame_b(R_ab, p_a), the vector's coordinates in {b}",
       judge_case=_judge_vector, forbidden=_SOLVED,
       variants=variants(_vector_cases, 1, 6))


def _chain_cases(rng, random_count):
    cases = [case("MR Fig. 3.7", [_R_B, _R_B.T @ _R_C], show="[R_ab, R_bc] of MR Fig. 3.7"),
             case("one frame", [_R_C], show="[R_c] alone")]
    for n in rng.integers(2, 5, size=random_count):
        cases.append(case("random chain", [random_rotation(rng) for _ in range(n)]))
    return cases


def _judge_chain(case_, answer, show):
    Rs = [np.asarray(R) for R in case_["args"][0]]
    return judge_matrix(case_, answer, show, rotlib.compose_body(*Rs),
                        {"reversed_order": rotlib.compose_fixed(*Rs),
                         "transposed": rotlib.compose_body(*Rs).T})


define(ASSIGNMENT, "chain", title="chain(rotations): R_01 R_12 ... = R_0n",
       judge_case=_judge_chain, forbidden=_SOLVED,
       variants=variants(_chain_cases, 1, 6))


def _judge_r_c(case_, answer, show):
    turn = rotlib.rot_y(-90, degrees=True)
    return judge_matrix(case_, answer, show, _R_C,
                        {"reversed_order": turn @ _R_B, "transposed": _R_C.T,
                         "sign_flipped": _R_B @ turn.T,
                         "degrees_as_radians": rotlib.rot_z(90.0) @ rotlib.rot_y(-90.0)})


define(ASSIGNMENT, "R_c", title="R_c, frame {c} of MR Fig. 3.7", judge_case=_judge_r_c,
       probe="value", variants={"examples": lambda rng: [case("MR Fig. 3.7", show="R_c")]})
