"""rotlib.exponential: exponential coordinates and the so(3) hat and vee maps."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotlib as rl

from .inputs import BACKWARD_TOL, frobenius, near_zero_or_pi, random_rotations, rotations

vectors = st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3)


@given(vectors, vectors)
def test_skew_is_the_cross_product(v, u):
    np.testing.assert_allclose(rl.skew(v) @ u, np.cross(v, u), atol=1e-12)
    np.testing.assert_array_equal(rl.skew(v).T, -rl.skew(v))
    np.testing.assert_array_equal(rl.unskew(rl.skew(v)), v)


def test_unskew_rejects_non_skew_matrices():
    with pytest.raises(ValueError, match="S must be skew-symmetric"):
        rl.unskew(np.eye(3))
    S = rl.skew([1.0, 2.0, 3.0])
    S[0, 1] += 1e-3
    with pytest.raises(ValueError, match=r"is 0\.001"):
        rl.unskew(S)
    assert rl.unskew(S, atol=1e-2).shape == (3,)
    with pytest.raises(ValueError, match=r"\(at index \(1,\)\)"):
        rl.unskew(np.stack([rl.skew([1, 2, 3]), np.eye(3)]))


def test_matches_scipy(rng):
    R = random_rotations(rng, 500)
    np.testing.assert_allclose(rl.matrix_to_rotvec(R), Rotation.from_matrix(R).as_rotvec(),
                               atol=1e-14)
    v = rng.uniform(-9, 9, (500, 3))   # any length, not only |v| <= π
    np.testing.assert_allclose(rl.rotvec_to_matrix(v), Rotation.from_rotvec(v).as_matrix(),
                               atol=1e-14)


def test_exponential_is_rodrigues_lynch_park_3_51(rng):
    w = rng.standard_normal(3)
    theta = np.linalg.norm(w)
    W = rl.skew(w / theta)
    expected = np.eye(3) + np.sin(theta) * W + (1 - np.cos(theta)) * W @ W
    np.testing.assert_allclose(rl.rotvec_to_matrix(w), expected, atol=1e-15)


def test_zero_and_tiny_vectors():
    np.testing.assert_array_equal(rl.rotvec_to_matrix([0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(rl.matrix_to_rotvec(np.eye(3)), [0, 0, 0])
    for t in (1e-5, 1e-10, 1e-15, 1e-300):
        v = rl.matrix_to_rotvec(rl.rotvec_to_matrix([t, 0, 0]))
        assert v[0] == pytest.approx(t, rel=1e-10)


@pytest.mark.parametrize("target", ["zero", "pi"])
@pytest.mark.parametrize("noise", [False, True])
def test_backward_error_near_zero_and_pi(target, noise, rng):
    worst = max(frobenius(rl.rotvec_to_matrix(rl.matrix_to_rotvec(R)), R).max()
                for R in near_zero_or_pi(rng, target, noise))
    assert worst <= BACKWARD_TOL


def test_log_length_at_most_pi_and_half_turn_sign(rng):
    v = rl.matrix_to_rotvec(random_rotations(rng, 1000))
    assert (np.linalg.norm(v, axis=1) <= np.pi + 1e-15).all()
    v = rl.matrix_to_rotvec(rl.rot_y(180, degrees=True))
    np.testing.assert_allclose(v, [0, np.pi, 0], atol=1e-15)
    v = rl.matrix_to_rotvec(rl.axis_angle_to_matrix([0, 0, -1], 180, degrees=True))
    np.testing.assert_allclose(v, [0, 0, np.pi], atol=1e-15)


def test_degrees():
    np.testing.assert_array_equal(rl.rotvec_to_matrix([0, 0, 90], degrees=True),
                                  rl.rot_z(90, degrees=True))
    np.testing.assert_allclose(rl.matrix_to_rotvec(rl.rot_x(30, degrees=True), degrees=True),
                               [30, 0, 0], atol=1e-12)


def test_bad_input():
    with pytest.raises(ValueError, match=r"rotvec must have shape \(\.\.\., 3\)"):
        rl.rotvec_to_matrix([1, 2])
    with pytest.raises(ValueError, match="rotvec contains NaN or inf"):
        rl.rotvec_to_matrix([1, np.inf, 2])
    with pytest.raises(rl.NotARotationError):
        rl.matrix_to_rotvec(2 * np.eye(3))


@given(rotations())
@settings(max_examples=200, deadline=None)
def test_round_trip_hypothesis(R):
    assert frobenius(rl.rotvec_to_matrix(rl.matrix_to_rotvec(R)), R) <= BACKWARD_TOL
