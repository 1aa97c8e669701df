"""Bad input: every public function names the argument and says what is wrong."""

import numpy as np
import pytest

import rotlib as rl

R0 = rl.rot_z(0.3)

# (call taking the bad value, argument name, the shape of one good item)
CALLS = [
    (lambda x: rl.rot_x(x), "angle", ()),
    (lambda x: rl.passive_y(x), "angle", ()),
    (lambda x: rl.rot_2d(x), "angle", ()),
    (lambda x: rl.euler_to_matrix(x, "ZYX"), "angles", (3,)),
    (lambda x: rl.axis_angle_to_matrix(x, 0.1), "axis", (3,)),
    (lambda x: rl.axis_angle_to_matrix([0, 0, 1], x), "angle", ()),
    (lambda x: rl.rotvec_to_matrix(x), "rotvec", (3,)),
    (lambda x: rl.skew(x), "v", (3,)),
    (lambda x: rl.unskew(x), "S", (3, 3)),
    (lambda x: rl.quat_to_matrix(x), "q", (4,)),
    (lambda x: rl.quat_conjugate(x), "q", (4,)),
    (lambda x: rl.matrix_to_euler(x, "ZYX"), "R", (3, 3)),
    (lambda x: rl.matrix_to_axis_angle(x), "R", (3, 3)),
    (lambda x: rl.matrix_to_rotvec(x), "R", (3, 3)),
    (lambda x: rl.matrix_to_quat(x), "R", (3, 3)),
    (lambda x: rl.is_gimbal_locked(x, "ZYX"), "R", (3, 3)),
    (lambda x: rl.check_rotation_matrix(x), "R", (3, 3)),
    (lambda x: rl.nearest_rotation(x), "M", (3, 3)),
]


@pytest.mark.parametrize("call, name, item", CALLS)
def test_nan_and_inf_are_named(call, name, item):
    for bad in (np.nan, np.inf, -np.inf):
        x = np.zeros((2,) + item)
        x[(1,) + (0,) * len(item)] = bad
        with pytest.raises(ValueError, match=rf"^{name} contains NaN or inf \(first at index \(1"):
            call(x)


@pytest.mark.parametrize("call, name, item", [c for c in CALLS if c[2]])
def test_wrong_shape_is_named(call, name, item):
    bad = np.zeros(item[:-1] + (item[-1] + 1,))
    with pytest.raises(ValueError, match=rf"^{name} must have shape \(\.\.\., "):
        call(bad)


@pytest.mark.parametrize("call, name, item", CALLS)
def test_non_numeric_is_named(call, name, item):
    with pytest.raises(ValueError, match=rf"^{name} must contain real numbers"):
        call([["a"]])


def test_inputs_are_never_modified(rng):
    R = rl.quat_to_matrix(rng.standard_normal((5, 4)), normalize=True)
    copy = R.copy()
    for f in (rl.matrix_to_quat, rl.matrix_to_axis_angle, rl.matrix_to_rotvec, rl.nearest_rotation,
              lambda M: rl.matrix_to_euler(M, "XYZ"), rl.check_rotation_matrix):
        f(R)
        np.testing.assert_array_equal(R, copy)
    q = rng.standard_normal((5, 4))
    q_copy = q.copy()
    rl.quat_to_matrix(q, normalize=True)
    np.testing.assert_array_equal(q, q_copy)


def test_lists_and_integer_input_accepted():
    np.testing.assert_array_equal(rl.euler_to_matrix([0, 90, 0], "ZYX", degrees=True),
                                  rl.euler_to_matrix(np.array([0.0, 90.0, 0.0]), "ZYX", degrees=True))
    assert rl.matrix_to_quat([[1, 0, 0], [0, 1, 0], [0, 0, 1]]).tolist() == [1.0, 0.0, 0.0, 0.0]


def test_empty_batches(rng):
    assert rl.euler_to_matrix(np.zeros((0, 3)), "ZYX").shape == (0, 3, 3)
    assert rl.matrix_to_quat(np.zeros((0, 3, 3))).shape == (0, 4)
    assert rl.is_rotation_matrix(np.zeros((0, 3, 3))).shape == (0,)


def test_tiny_and_huge_vectors_keep_their_direction():
    # Regression: sums of squares underflowed for an off-diagonal of 5e-161.
    R = np.eye(3)
    R[1, 2], R[2, 1] = -5.36116507e-161, 5.36116507e-161
    axis, angle = rl.matrix_to_axis_angle(R)
    np.testing.assert_allclose(axis, [1, 0, 0])
    assert angle == pytest.approx(1.072233014e-160, rel=1e-9)
    for scale in (1e-170, 1e170):
        np.testing.assert_allclose(rl.axis_angle_to_matrix([scale, 0, 0], 0.5, normalize=True),
                                   rl.rot_x(0.5), atol=1e-15)
        np.testing.assert_allclose(rl.quat_to_matrix([scale, 0, 0, scale], normalize=True),
                                   rl.rot_z(90, degrees=True), atol=1e-15)
        batch = np.array([[scale, 0, 0], [0, scale, 0]])
        np.testing.assert_allclose(rl.axis_angle_to_matrix(batch, 0.5, normalize=True),
                                   [rl.rot_x(0.5), rl.rot_y(0.5)], atol=1e-15)
    np.testing.assert_allclose(rl.rotvec_to_matrix([1e-170, 0, 0]), np.eye(3) + rl.skew([1e-170, 0, 0]),
                               rtol=1e-12, atol=0)
