"""Checks of assignment 6: the Z-Y-X inverse with atan2, and gimbal lock.

Craig §2.8.  ``zyx_inverse(R)`` returns Craig's Z-Y-X
Euler angles (α, β, γ), ``R = R_Z(α) R_Y(β) R_X(γ)``; it is judged by the
invariant ``euler_to_matrix(angles, "ZYX") ≈ R``, so either branch and, at
the lock, any split of γ − α (β = +90°) or γ + α (β = −90°) earns full marks.
"""

import math
from dataclasses import replace

import numpy as np

import rotlib

from autograder.judge.diagnose import judge_angles
from autograder.tasks._task import case, define, judge_plain, random_rotation, shown, variants

ASSIGNMENT = "ch6_inverse"
# Forbidden in every task of the assignment, as its introduction says: the grader's
# sandbox lacks them for the whole notebook, so the notebook's check must refuse them too.
_SOLVED = ("matrix_to_euler", "is_gimbal_locked")


def _euler_case(label, degrees_angles):
    R = rotlib.euler_to_matrix(degrees_angles, "ZYX", degrees=True)
    a, b, c = degrees_angles
    return case(label, R, show=f"R = R_Z({a:g}°) R_Y({b:g}°) R_X({c:g}°)")


_LOCK_HINT = ("at β = ±90° cos β = 0, so r21/cβ, r11/cβ, r32/cβ and r33/cβ are 0/0: "
              "choose α = 0 and find γ from r12 and r22")


_NEAR_HINT = ("near, not at, the lock cos β is small but not 0, and the lock branch (α = 0) no "
              "longer rebuilds R: take it only when cos β is below about 1e-10")


def _judge_inverse(case_, answer, show):
    outcome = judge_angles(answer, case_["args"][0], "ZYX", label=case_["label"],
                           shown=shown(case_, show), show=show)
    if outcome.mistakes in (("wrong",), ("not_finite",)):
        if case_["label"].startswith("gimbal"):
            return replace(outcome, detail=_LOCK_HINT)
        if case_["label"] == "near the lock":
            return replace(outcome, detail=_NEAR_HINT)
    return outcome


# Every quadrant of α and γ, where atan(y/x) goes wrong for half of them.
_QUADRANTS = [(10, 20, 30), (150, -30, -120), (-100, 60, 170), (-45, -70, 95)]


def _inverse_examples(rng):
    return ([_euler_case("worked example", angles) for angles in _QUADRANTS]
            + [_euler_case("identity", (0, 0, 0)), _euler_case("half turn", (180, 0, 0))])


def _random_away_from_lock(rng, count):
    cases = []
    while len(cases) < count:
        R = random_rotation(rng)
        if not rotlib.is_gimbal_locked(R, "ZYX", tol=0.05):
            cases.append(case("random rotation", R))
    return cases


def _inverse_hidden(rng):
    return (_random_away_from_lock(rng, 10)
            + [case("identity", np.eye(3)), case("half turn", rotlib.rot_x(180, degrees=True)),
               case("half turn", rotlib.rot_z(180, degrees=True))])


define(ASSIGNMENT, "zyx_inverse", title="zyx_inverse(R), away from gimbal lock",
       judge_case=_judge_inverse, forbidden=_SOLVED,
       variants={"examples": _inverse_examples, "hidden": _inverse_hidden})


def _lock_examples(rng):
    return [_euler_case("gimbal lock, β = +90°", (30, 90, 50)),
            _euler_case("gimbal lock, β = -90°", (30, -90, 50)),
            _euler_case("near the lock", (20, 89.99, -40))]


# How far from the lock (degrees) the hidden "near the lock" cases are, one from each band:
# a lock test too loose for any threshold from 1e-6 rad to 0.02 rad treats one of them as locked.
_NEAR_LOCK_BANDS = ((1e-4, 1e-3), (1e-3, 1e-2), (1e-2, 1.0))


def _lock_hidden(rng):
    cases = []
    for low, high in _NEAR_LOCK_BANDS:
        alpha, gamma = rng.uniform(-180, 180, size=2)
        cases.append(_euler_case("gimbal lock, β = +90°", (alpha, 90, gamma)))
        cases.append(_euler_case("gimbal lock, β = -90°", (alpha, -90, gamma)))
        beta = rng.choice([-1, 1]) * (90 - 10 ** rng.uniform(np.log10(low), np.log10(high)))
        cases.append(_euler_case("near the lock", (alpha, beta, gamma)))
    return cases


define(ASSIGNMENT, "gimbal_lock", title="zyx_inverse(R) at and near gimbal lock",
       judge_case=_judge_inverse, forbidden=_SOLVED,
       variants={"examples": _lock_examples, "hidden": _lock_hidden})


def _locked_case(label, beta_degrees, tol, rng):
    alpha, gamma = rng.uniform(-180, 180, size=2)
    R = rotlib.euler_to_matrix([alpha, beta_degrees, gamma], "ZYX", degrees=True)
    return case(label, R, tol, show=f"β = {beta_degrees:.10g}°, tol = {tol:g}")


def _lock_slips(R, tol):
    """``{mistake: what that wrong test answers for R}``: the usual wrong tests of |cos β| <= sin(tol)."""
    R = np.asarray(R, dtype=np.float64)
    cos_b, sin_b = math.hypot(R[0, 0], R[1, 0]), abs(R[2, 0])
    delta = math.atan2(cos_b, sin_b)  # the distance of β from ±90°, radians
    return {"tolerance_in_degrees": [math.degrees(delta) <= tol],
            "lock_wrong_quantity": [abs(sin_b - 1) <= tol],
            "ignores_tolerance": [cos_b <= 1e-6, delta <= 1e-6, abs(sin_b - 1) <= 1e-6,
                                  bool(np.isclose(sin_b, 1))],
            "no_tolerance": [cos_b == 0, sin_b == 1]}


def _judge_locked(case_, answer, show):
    R, tol = case_["args"]
    expected = bool(rotlib.is_gimbal_locked(R, "ZYX", tol=tol))
    return judge_plain(case_, answer, expected, show, _lock_slips(R, tol))


def _signed(rng, beta):
    return float(rng.choice([-1, 1])) * beta


def _locked_cases(rng, repeat):
    """``repeat`` rounds of the kinds of matrices; the first at fixed distances from the lock.

    The distances δ = 90° - |β| and tolerances are where the usual wrong tests
    differ from |cos β| <= sin(tol) (= δ <= tol): 1 - |r31| ≈ δ²/2 <= tol
    holds for δ up to 0.08° at tol = 1e-6 and 0.8° at tol = 1e-3 ("very close",
    "loose tolerance, not locked", "tight tolerance"); a tolerance of one's own
    is wrong at tol = 0.01 or 1e-9; δ in degrees compared with tol misses the
    lock at tol = 0.01 and δ = 0.1°, but not at δ = 0.003°, where |r31| == 1 does.  Every δ is at least 1.15 times from tol, so the right
    tests (on cos β, on β itself, with sin(tol) or tol) all agree.
    """
    cases = []
    for round_ in range(repeat):
        first = round_ == 0
        pick = lambda fixed, low, high: fixed if first else float(rng.uniform(low, high))
        cases += [_locked_case("at the lock", 90.0, 1e-6, rng),
                  _locked_case("at the lock", -90.0, 1e-6, rng),
                  _locked_case("within rounding of the lock", 90 - 1e-9, 1e-6, rng),
                  _locked_case("within rounding of the lock", -90 + 1e-9, 1e-6, rng),
                  _locked_case("close, not locked", _signed(rng, 90 - pick(0.1, 0.09, 0.2)), 1e-6, rng),
                  _locked_case("very close, not locked", _signed(rng, 90 - pick(0.05, 0.01, 0.06)),
                               1e-6, rng),
                  _locked_case("close, with a loose tolerance",
                               _signed(rng, 90 - pick(0.1, 0.05, 0.5)), 0.01, rng),
                  _locked_case("near, with a loose tolerance",
                               _signed(rng, 90 - pick(0.003, 0.001, 0.005)), 0.01, rng),
                  _locked_case("loose tolerance, not locked", _signed(rng, 90 - pick(0.2, 0.1, 0.5)),
                               1e-3, rng),
                  _locked_case("tight tolerance, not locked",
                               _signed(rng, 90 - np.degrees(pick(1e-7, 2e-8, 5e-7))), 1e-9, rng),
                  _locked_case("far from the lock", rng.uniform(-80, 80), 1e-6, rng)]
    return cases


define(ASSIGNMENT, "is_locked", title="is_locked(R, tol)", judge_case=_judge_locked,
       forbidden=_SOLVED, share=False,
       variants=variants(_locked_cases, 1, 3))
