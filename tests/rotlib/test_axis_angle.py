"""rotlib.axis_angle: Rodrigues' formula and its inverse, at and near θ = 0 and π."""

import numpy as np
import pytest
from hypothesis import given, settings
from scipy.spatial.transform import Rotation

import rotlib as rl

from .inputs import BACKWARD_TOL, frobenius, near_zero_or_pi, random_rotations, rotations


def unit_vectors(rng, n):
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def test_matches_scipy(rng):
    k, theta = unit_vectors(rng, 300), rng.uniform(-7, 7, 300)
    np.testing.assert_allclose(rl.axis_angle_to_matrix(k, theta),
                               Rotation.from_rotvec(k * theta[:, None]).as_matrix(), atol=1e-14)


def test_craig_eq_2_80_entries(rng):
    kx, ky, kz = unit_vectors(rng, 1)[0]
    t = 0.7
    c, s, v = np.cos(t), np.sin(t), 1 - np.cos(t)
    eq_2_80 = [[kx * kx * v + c, kx * ky * v - kz * s, kx * kz * v + ky * s],
               [kx * ky * v + kz * s, ky * ky * v + c, ky * kz * v - kx * s],
               [kx * kz * v - ky * s, ky * kz * v + kx * s, kz * kz * v + c]]
    np.testing.assert_allclose(rl.axis_angle_to_matrix([kx, ky, kz], t), eq_2_80, atol=1e-15)


def test_e15_five_rotation_derivation(rng):
    """R_x(−α) R_y(β) R_z(θ) R_y(−β) R_x(α) is Rodrigues' formula for every axis.

    sin α = k_y / sqrt(k_y² + k_z²), cos α = k_z / sqrt(k_y² + k_z²) bring k̂ into
    the x-z plane; sin β = k_x, cos β = sqrt(k_y² + k_z²) then bring it onto ẑ.
    """
    for (kx, ky, kz), theta in zip(unit_vectors(rng, 100), rng.uniform(-np.pi, np.pi, 100)):
        d = np.hypot(ky, kz)
        alpha = np.arctan2(ky / d, kz / d)
        beta = np.arctan2(kx, d)
        step1 = rl.rot_x(alpha) @ [kx, ky, kz]
        np.testing.assert_allclose(step1, [kx, 0, d], atol=1e-15)
        np.testing.assert_allclose(rl.rot_y(-beta) @ step1, [0, 0, 1], atol=1e-15)
        product = rl.compose_fixed(rl.rot_x(alpha), rl.rot_y(-beta), rl.rot_z(theta),
                                   rl.rot_y(beta), rl.rot_x(-alpha))
        np.testing.assert_allclose(product, rl.axis_angle_to_matrix([kx, ky, kz], theta),
                                   atol=1e-14)
    # The notes' printed product R_y(α) R_y(β) R_z(θ) R_y(−β) R_x(α) is an OCR error.
    misprint = rl.rot_y(alpha) @ rl.rot_y(beta) @ rl.rot_z(theta) @ rl.rot_y(-beta) @ rl.rot_x(alpha)
    assert frobenius(misprint, product) > 1e-3


def test_e21_rot_minus_axis_minus_angle(rng):
    k, theta = unit_vectors(rng, 100), rng.uniform(-7, 7, 100)
    np.testing.assert_allclose(rl.axis_angle_to_matrix(k, theta),
                               rl.axis_angle_to_matrix(-k, -theta), atol=1e-15)
    for axis, rot in (([1, 0, 0], rl.rot_x), ([0, 1, 0], rl.rot_y), ([0, 0, 1], rl.rot_z)):
        np.testing.assert_allclose(rl.axis_angle_to_matrix(axis, theta), rot(theta), atol=1e-15)


def test_inverse_random(rng):
    R = random_rotations(rng, 1000)
    axis, angle = rl.matrix_to_axis_angle(R)
    assert axis.shape == (1000, 3) and angle.shape == (1000,)
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=1e-15)
    assert (angle >= 0).all() and (angle <= np.pi).all()
    assert frobenius(rl.axis_angle_to_matrix(axis, angle), R).max() <= BACKWARD_TOL


@pytest.mark.parametrize("target", ["zero", "pi"])
@pytest.mark.parametrize("noise", [False, True])
def test_backward_error_near_zero_and_pi(target, noise, rng):
    worst = 0.0
    for R in near_zero_or_pi(rng, target, noise):
        axis, angle = rl.matrix_to_axis_angle(R)
        worst = max(worst, frobenius(rl.axis_angle_to_matrix(axis, angle), R).max())
    assert worst <= BACKWARD_TOL


def test_identity_and_half_turn_conventions():
    axis, angle = rl.matrix_to_axis_angle(np.eye(3))
    np.testing.assert_array_equal(axis, [0, 0, 1])
    assert angle == 0.0
    # θ = π: k̂ and −k̂ are the same rotation; the largest component is made positive.
    for k in ([0, -1, 0], [-1, 2, -2], [3, -4, 0], [0, 0, -1]):
        k = np.array(k, float) / np.linalg.norm(k)
        R = rl.axis_angle_to_matrix(k, 180, degrees=True)
        axis, angle = rl.matrix_to_axis_angle(R)
        assert angle == pytest.approx(np.pi, abs=1e-15)
        largest = axis[np.argmax(np.abs(axis))]
        assert largest > 0
        np.testing.assert_allclose(np.abs(axis), np.abs(k), atol=1e-15)


def test_small_angles_keep_relative_accuracy():
    for theta in (1e-3, 1e-8, 1e-12, 1e-15):
        R = rl.axis_angle_to_matrix([0, 0, 1], theta)
        _, angle = rl.matrix_to_axis_angle(R)
        assert angle == pytest.approx(theta, rel=1e-12)


def test_degrees():
    R = rl.axis_angle_to_matrix([0, 0, 1], 90, degrees=True)
    np.testing.assert_array_equal(R, [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    axis, angle = rl.matrix_to_axis_angle(rl.axis_angle_to_matrix([0, -1, 0], 30, degrees=True),
                                          degrees=True)
    np.testing.assert_allclose(axis, [0, -1, 0], atol=1e-15)
    assert angle == pytest.approx(30.0, abs=1e-12)


def test_broadcasting(rng):
    k = unit_vectors(rng, 1)[0]
    R = rl.axis_angle_to_matrix(k, np.linspace(0, 1, 5))
    assert R.shape == (5, 3, 3)
    R = rl.axis_angle_to_matrix(unit_vectors(rng, 4), 0.5)
    assert R.shape == (4, 3, 3)


def test_unit_axis_required_unless_normalize():
    with pytest.raises(ValueError, match=r"axis must be a unit vector: its norm is 1\.414"):
        rl.axis_angle_to_matrix([1, 1, 0], 0.3)
    with pytest.raises(ValueError, match=r"axis must be a unit vector \(at index \(1,\)\)"):
        rl.axis_angle_to_matrix([[1, 0, 0], [0, 2, 0]], 0.3)
    np.testing.assert_allclose(rl.axis_angle_to_matrix([1, 1, 0], 0.3, normalize=True),
                               rl.axis_angle_to_matrix(np.array([1, 1, 0]) / np.sqrt(2), 0.3))
    with pytest.raises(ValueError, match="axis is zero"):
        rl.axis_angle_to_matrix([0, 0, 0], 0.3, normalize=True)
    with pytest.raises(ValueError, match=r"axis is zero \(at index \(1,\)\)"):
        rl.axis_angle_to_matrix([[0, 0, 1], [0, 0, 0]], 0.3)
    with pytest.raises(ValueError, match="angle contains NaN"):
        rl.axis_angle_to_matrix([0, 0, 1], np.nan)
    with pytest.raises(ValueError, match=r"axis \(batch shape \(3,\)\) and angle \(shape \(2,\)\) do not broadcast"):
        rl.axis_angle_to_matrix(np.eye(3), [0.1, 0.2])


@given(rotations())
@settings(max_examples=200, deadline=None)
def test_round_trip_hypothesis(R):
    axis, angle = rl.matrix_to_axis_angle(R)
    assert frobenius(rl.axis_angle_to_matrix(axis, angle), R) <= BACKWARD_TOL
