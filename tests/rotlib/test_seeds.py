"""The worked examples of the source notes (../shared/SEEDS.md), as golden values.

E3/E4: Finite Rotations notes, eqs. 1.2-1.3.  E9-E12: Craig ch. 2, eqs. 2.63,
2.64 and the inverse.  E14/E15/E21: Craig eq. 2.80, Lynch & Park Rot(ω̂, θ).
E19/E20/E22: Lynch & Park Figures 3.7 and 3.9.
"""

import numpy as np
import pytest

import rotlib as rl

P_A = np.array([2.0, 3.0, 0.0])


def test_e2_basis_vectors_of_rotated_axes():
    # Rows of [T_z](ψ) are i_B, j_B, k_B in A; its columns are I_A, J_A, K_A in B.
    psi = 0.6
    T = rl.passive_z(psi)
    np.testing.assert_allclose(T[0], [np.cos(psi), np.sin(psi), 0])     # i_B = cψ I + sψ J
    np.testing.assert_allclose(T[1], [-np.sin(psi), np.cos(psi), 0])    # j_B = -sψ I + cψ J
    np.testing.assert_allclose(rl.passive_z(-psi), T.T)                 # back: negative angle


def test_e3_axes_rotated_45_degrees():
    p_B = rl.passive_z(45, degrees=True) @ P_A
    np.testing.assert_allclose(p_B, [3.536, 0.707, 0.0], atol=5e-4)
    np.testing.assert_allclose(p_B, [5 / np.sqrt(2), 1 / np.sqrt(2), 0], atol=1e-15)


def test_e4_point_rotated_45_degrees():
    p_A = rl.rot_z(45, degrees=True) @ P_A
    np.testing.assert_allclose(p_A, [-0.707, 3.536, 0.0], atol=5e-4)


def test_e5_points_rotate_with_the_negative_angle():
    np.testing.assert_allclose(rl.passive_z(-45, degrees=True) @ P_A,
                               rl.rot_z(45, degrees=True) @ P_A, atol=1e-15)


def test_e6_e7_passive_orders_are_the_active_ones_transposed():
    phi, theta, psi = 0.3, -0.5, 1.1
    T1, T2, T3 = rl.passive_x(phi), rl.passive_y(theta), rl.passive_z(psi)
    R1, R2, R3 = rl.rot_x(phi), rl.rot_y(theta), rl.rot_z(psi)
    body = T3 @ T2 @ T1                                   # eq. 1.4: [T] = [Tψ][Tθ][Tφ]
    np.testing.assert_allclose(body, rl.compose_body(R1, R2, R3).T, atol=1e-15)
    space = T1 @ T2 @ T3                                  # eq. 1.5: [T] = [T1][T2][T3]
    np.testing.assert_allclose(space, rl.compose_fixed(R1, R2, R3).T, atol=1e-15)


def test_e9_e10_same_matrix():
    a, b, g = np.deg2rad([20.0, 35.0, -60.0])
    np.testing.assert_allclose(rl.euler_to_matrix([a, b, g], "ZYX"),
                               rl.euler_to_matrix([g, b, a], "xyz"), atol=1e-15)


def test_e12_lock_form():
    R = rl.euler_to_matrix([0.2, np.pi / 2, 0.9], "ZYX")
    d = 0.7
    np.testing.assert_allclose(R, [[0, np.sin(d), np.cos(d)], [0, np.cos(d), -np.sin(d)],
                                   [-1, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(rl.matrix_to_euler(R, "ZYX"), [0, np.pi / 2, d], atol=1e-15)


R_A = np.eye(3)
R_B = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], float)
R_C = np.array([[0, -1, 0], [0, 0, -1], [1, 0, 0]], float)
P_a, P_b, P_c = np.array([1, 1, 0.0]), np.array([1, -1, 0.0]), np.array([0, -1, -1.0])


def test_e19_figure_3_7_frames():
    np.testing.assert_array_equal(rl.rot_z(90, degrees=True), R_B)            # {b}: {a} about z_a by 90°
    np.testing.assert_array_equal(rl.compose_body(R_B, rl.rot_y(-90, degrees=True)), R_C)  # about y_b by -90°
    for R in (R_A, R_B, R_C):
        assert rl.is_rotation_matrix(R)
    # The same point p in the three frames: p_s = R_sx p_x.
    np.testing.assert_array_equal(R_B @ P_b, P_a)
    np.testing.assert_array_equal(R_C @ P_c, P_a)


def test_e20_inverse_and_subscript_cancellation():
    R_ac, R_ab = R_C, R_B
    R_ca = R_ac.T
    np.testing.assert_array_equal(R_ac @ R_ca, np.eye(3))
    R_bc = R_ab.T @ R_ac
    np.testing.assert_array_equal(R_ab @ R_bc, R_ac)
    np.testing.assert_array_equal(R_ab @ P_b, P_a)
    np.testing.assert_array_equal(R_bc @ P_c, P_b)


def test_e22_figure_3_9_fixed_vs_body():
    R = rl.rot_z(90, degrees=True)
    R_sb = rl.euler_to_matrix([0, 0, 90], "ZYX", degrees=True)    # some body frame
    spatial, body = R @ R_sb, R_sb @ R
    np.testing.assert_array_equal(spatial, rl.compose_fixed(R_sb, R))
    np.testing.assert_array_equal(body, rl.compose_body(R_sb, R))
    # Rotating about the fixed z_s keeps z_s; about the body z_b keeps z_b.
    np.testing.assert_allclose(spatial[:, 2], R @ R_sb[:, 2])
    np.testing.assert_allclose(body[:, 2], R_sb[:, 2])
    assert not np.allclose(spatial, body)


@pytest.mark.parametrize("axis, rot", [([1, 0, 0], rl.rot_x), ([0, 1, 0], rl.rot_y),
                                       ([0, 0, 1], rl.rot_z)])
def test_e21_rot_about_coordinate_axes(axis, rot):
    np.testing.assert_allclose(rl.axis_angle_to_matrix(axis, 0.8), rot(0.8), atol=1e-15)
    np.testing.assert_allclose(rl.axis_angle_to_matrix(-np.array(axis), -0.8), rot(0.8), atol=1e-15)
