"""Checks of assignment 1: SO(3) — what makes a matrix a rotation.

Lynch & Park §3.2, Craig §2.8: ``R^T R = I`` and ``det R = +1``;
nine entries, six constraints, three degrees of freedom.
"""

from dataclasses import replace

import numpy as np

import rotlib

from autograder.judge.diagnose import judge_array
from autograder.tasks._task import (
    angle_slips,
    case,
    define,
    judge_matrix,
    judge_plain,
    random_rotation,
    shown,
    variants,
)

ASSIGNMENT = "ch1_so3"
_MIRROR = np.diag([1.0, 1.0, -1.0])
_SHEAR = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])   # det = +1, not orthogonal
_R_B = rotlib.rot_z(90, degrees=True)                                      # MR Fig. 3.7
_R_C = rotlib.compose_body(_R_B, rotlib.rot_y(-90, degrees=True))

# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_SOLVED = ("is_rotation_matrix", "check_rotation_matrix", "nearest_rotation", "rot_2d", "rot_z",
           "axis_angle_to_matrix")


def _noisy(R, size, rng):
    return R + size * rng.uniform(-1, 1, size=(3, 3))


def _membership_cases(rng, random_count):
    """(label, M, atol) triples: rotations, reflections, non-orthogonal, noisy matrices."""
    rotations = [("MR Fig. 3.7's R_b", _R_B), ("MR Fig. 3.7's R_c", _R_C), ("identity", np.eye(3)),
                 ("half turn", rotlib.rot_x(180, degrees=True))]
    rotations += [("random rotation", random_rotation(rng)) for _ in range(random_count)]
    cases = []
    for label, R in rotations:
        cases.append(case(label, R, 1e-9, show=f"{label}, atol = 1e-9"))
    R = random_rotation(rng)
    extra = [("reflection", R @ _MIRROR, 1e-9), ("reflection", -R, 1e-9),
             ("not orthogonal", R @ _SHEAR, 1e-9), ("not orthogonal", 2 * R, 1e-9),
             ("rotation plus rounding noise", _noisy(R, 1e-13, rng), 1e-9),
             ("off by 1e-4, atol = 1e-9", _noisy(R, 1e-4, rng), 1e-9),
             ("off by 1e-4, atol = 1e-2", _noisy(R, 1e-4, rng), 1e-2)]
    cases += [case(label, M, atol, show=f"{label}: M = {np.round(M, 4).tolist()}, atol = {atol:g}")
              for label, M, atol in extra]
    return cases


# Rotations whose entries are exact: even an == test accepts them.
_EXACT = {"MR Fig. 3.7's R_b", "MR Fig. 3.7's R_c", "identity", "half turn"}


def _membership_slips(M, atol, label, expected):
    """``{mistake: what that wrong test answers for M}``, the usual wrong tests of R^T R = I, det R = 1."""
    M = np.asarray(M, dtype=np.float64)
    gram = float(np.max(np.abs(M.T @ M - np.eye(3))))
    det = float(np.linalg.det(M))
    return {"accepts_reflection": [gram <= atol],
            # a tolerance of one's own, or np.allclose's defaults, in place of atol
            "ignores_tolerance": [gram <= t and abs(det - 1) <= t for t in (1e-9, 1e-6, 1e-3)]
                                 + [bool(np.allclose(M.T @ M, np.eye(3)) and np.isclose(det, 1))],
            # rejecting a rotation that only rounding separates from SO(3) is testing with ==
            "no_tolerance": [False] if expected and label not in _EXACT else [],
            "det_only": [abs(det - 1) <= atol]}


def _judge_membership(case_, answer, show):
    M, atol = case_["args"]
    expected = bool(rotlib.is_rotation_matrix(M, atol=atol))
    return judge_plain(case_, answer, expected, show,
                       _membership_slips(M, atol, case_["label"], expected))


define(ASSIGNMENT, "is_rotation", title="is_rotation(M, atol)", judge_case=_judge_membership,
       forbidden=_SOLVED, share=False,
       variants=variants(_membership_cases, 0, 4))


def _kind(M):
    if rotlib.is_rotation_matrix(M):
        return "rotation"
    if rotlib.is_rotation_matrix(M @ _MIRROR):
        return "reflection"
    return "neither"


def _classify_cases(rng, repeat):
    cases = [case("rotation", _R_C, show="MR Fig. 3.7's R_c"),
             case("reflection", _MIRROR, show="diag(1, 1, -1)"),
             case("not orthogonal, det = +1", _SHEAR, show=f"M = {_SHEAR.tolist()}"),
             case("not orthogonal, det = -1", _SHEAR @ _MIRROR,
                  show=f"M = {(_SHEAR @ _MIRROR).tolist()}")]
    for _ in range(repeat):
        R = random_rotation(rng)
        cases += [case("rotation", R), case("reflection", -R),
                  case("not orthogonal, det = +1", R @ _SHEAR),
                  case("not orthogonal, det = -1", R @ _SHEAR @ _MIRROR),
                  case("not orthogonal", 3 * R)]
    return cases


def _judge_classify(case_, answer, show):
    M = np.asarray(case_["args"][0])
    expected = _kind(M)
    # Calling a det = ±1 matrix a rotation or reflection without testing R^T R = I.
    by_det = "rotation" if np.linalg.det(M) > 0 else "reflection"
    mistake = "det_only" if expected == "neither" and answer == by_det else "wrong"
    return judge_plain(case_, answer, expected, show, mistake)


define(ASSIGNMENT, "classify", title="classify(M)", judge_case=_judge_classify, forbidden=_SOLVED,
       share=False,
       variants=variants(_classify_cases, 0, 3))


def _so2_cases(rng, random_count):
    angles = [np.pi / 6, 0.0, np.pi / 2, np.pi, -2 * np.pi / 3]
    angles += list(rng.uniform(-2 * np.pi, 2 * np.pi, size=random_count))
    return [case("θ = 0" if a == 0 else "half turn" if a == np.pi else "other angle", float(a),
                 show=f"θ = {a:.6g} rad") for a in angles]


def _judge_so2(case_, answer, show):
    theta = case_["args"][0]
    build = lambda a: rotlib.rot_2d(a[0])
    return judge_matrix(case_, answer, show, build([theta]),
                        {"transposed": build([theta]).T, **angle_slips(build, [theta])},
                        rotation=False)


define(ASSIGNMENT, "so2", title="so2(theta)", judge_case=_judge_so2,
       forbidden=_SOLVED,
       variants=variants(_so2_cases, 0, 6))


_COUNTS_HINT = ("a 3x3 matrix has 9 entries; R^T R = I is symmetric, so it is 6 equations "
                "(3 unit lengths, 3 right angles), which leaves 9 - 6 free parameters")


def _judge_counts(case_, answer, show):
    outcome = judge_array(answer, [9.0, 6.0, 3.0], label=case_["label"],
                          shown=shown(case_, show), show=show, atol=0.0)
    return outcome if outcome.correct else replace(outcome, detail=outcome.detail or _COUNTS_HINT)


define(ASSIGNMENT, "counts", title="counts = (entries, constraints, degrees of freedom)",
       judge_case=_judge_counts, probe="value",
       variants={"examples": lambda rng: [case("the counts", show="counts")]})
