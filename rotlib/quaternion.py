"""Unit quaternions, stored **scalar first**: ``q = (w, x, y, z)``.

A unit quaternion ``q = (cos(θ/2), sin(θ/2) k̂)`` represents the rotation by
``θ`` about the unit axis ``k̂``; ``q`` and ``-q`` represent the same rotation
(the double cover of SO(3)).  rotlib returns the one with ``w ≥ 0``.  When
``w = 0`` (a half turn, θ = π) both are still valid and rotlib returns the one
whose vector part has its largest-magnitude component positive (the first such
component on a tie); :func:`rotlib.matrix_to_axis_angle` and
:func:`rotlib.matrix_to_rotvec` inherit this rule at θ = π.

Note the order: scipy's ``Rotation.as_quat`` is scalar *last* by default
(``(x, y, z, w)``); rotlib's is scalar first, as in transforms3d and most
textbooks.  Every function here says so.

Matrix to quaternion, accurately
--------------------------------
The four squares ``4w² = 1 + tr R``, ``4x² = 1 + r11 - r22 - r33``, ... sum
to 4, so the largest is at least 1.  rotlib forms the row of ``4 q q^T`` that
belongs to the largest square (Shepperd's method; Markley 2008 uses the same
pivot) and normalises it.  Every component then comes from sums of entries of
size O(1) divided by a number ≥ 1, so nothing is lost near θ = 0 or θ = π,
which is where the trace formula ``w = sqrt(1 + tr R) / 2`` alone fails.
Dividing by the row's norm also projects a slightly noisy matrix onto the
nearest unit quaternion.

References
----------
Shepperd, S. W. (1978). Quaternion from rotation matrix. *Journal of Guidance
and Control* 1(3), 223-224.
Markley, F. L. (2008). Unit quaternion from rotation matrix. *Journal of
Guidance, Control, and Dynamics* 31(2), 440-442.
"""

import numpy as np

from ._backend import evaluate
from ._validate import as_float_array, check_norm, evaluate_on_unit_vectors
from .matrix import evaluate_on_rotations

__all__ = ["quat_to_matrix", "matrix_to_quat", "quat_multiply", "quat_conjugate"]


def canonical_half_turn_sign(backend, w, x, y, z):
    """Flip ``(x, y, z)`` where ``w == 0`` so its largest-magnitude component is positive."""
    if not backend.any(w == 0.0):
        return x, y, z
    ax, ay, az = abs(x), abs(y), abs(z)
    largest = backend.where((ax >= ay) & (ax >= az), x, backend.where(ay >= az, y, z))
    f = backend.where((w == 0.0) & (largest < 0.0), -1.0, 1.0)
    return x * f + 0.0, y * f + 0.0, z * f + 0.0


def quat_from_matrix_kernel(backend, r):
    """Unit quaternion (w ≥ 0, canonical at w = 0) from row-major matrix entries ``r``."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    u0, u1, u2 = r21 - r12, r02 - r20, r10 - r01          # 4 w (x, y, z)
    s01, s02, s12 = r01 + r10, r02 + r20, r12 + r21      # 4 xy, 4 xz, 4 yz
    squares = (1.0 + r00 + r11 + r22, 1.0 + r00 - r11 - r22,
               1.0 - r00 + r11 - r22, 1.0 - r00 - r11 + r22)
    rows = ((squares[0], u0, u1, u2), (u0, squares[1], s01, s02),
            (u1, s01, squares[2], s12), (u2, s02, s12, squares[3]))
    q = backend.pick_largest(squares, rows)
    w, x, y, z = q
    inv_norm = 1.0 / backend.sqrt(w * w + x * x + y * y + z * z)
    signed = backend.copysign(inv_norm, w)  # makes w >= 0
    w, x, y, z = abs(w) * inv_norm, x * signed, y * signed, z * signed
    x, y, z = canonical_half_turn_sign(backend, w, x, y, z)
    return [w, x, y, z]


def _matrix_and_norm_kernel(backend, q):
    """Row-major entries of the rotation by the nonzero quaternion (w, x, y, z), then |q|.

    Scaling by ``2 / |q|^2`` makes the result orthogonal to rounding for any
    nonzero ``q``.
    """
    w, x, y, z = q
    n2 = w * w + x * x + y * y + z * z
    t = 2.0 / n2
    tx, ty, tz = t * x, t * y, t * z
    xx, yy, zz = tx * x, ty * y, tz * z
    xy, xz, yz = tx * y, tx * z, ty * z
    wx, wy, wz = tx * w, ty * w, tz * w
    return [1.0 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1.0 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1.0 - (xx + yy),
            backend.norm_from_squares(n2, q)]


_QUATERNION_CHECKS = ("a unit quaternion (w, x, y, z)", "a zero quaternion is no rotation")


def _quaternions(q, name, normalize, atol):
    """Validated float array of quaternions (unit norm unless ``normalize``)."""
    a = as_float_array(q, name, (4,))
    check_norm(a, name, *_QUATERNION_CHECKS, normalize, atol)
    return a


def quat_to_matrix(q, normalize=False, atol=1e-9):
    r"""Rotation matrix of a unit quaternion ``q = (w, x, y, z)``, **scalar first**.

    .. math::

        R = \begin{bmatrix}
        1 - 2(y^2 + z^2) & 2(xy - wz) & 2(xz + wy) \\
        2(xy + wz) & 1 - 2(x^2 + z^2) & 2(yz - wx) \\
        2(xz - wy) & 2(yz + wx) & 1 - 2(x^2 + y^2)
        \end{bmatrix}

    which is Rodrigues' formula (Craig eq. 2.80) with ``w = cos(θ/2)`` and
    ``(x, y, z) = sin(θ/2) k̂``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions, scalar first (w, x, y, z).
    normalize : bool, optional
        Accept any nonzero quaternion and use ``q / |q|``.  By default a
        quaternion whose norm differs from 1 by more than ``atol`` is an error.
    atol : float, optional

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> np.round(quat_to_matrix([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]), 12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    a = as_float_array(q, "q", (4,))
    if normalize:  # scale first: |q|^2 in the kernel would underflow for tiny q
        a = a / check_norm(a, "q", *_QUATERNION_CHECKS, True, atol)[..., None]
    return evaluate_on_unit_vectors(_matrix_and_norm_kernel, [(a, (4,))], (3, 3), (),
                                    ("q", *_QUATERNION_CHECKS, normalize, atol))


def matrix_to_quat(R, atol=1e-9):
    r"""Unit quaternion ``(w, x, y, z)``, **scalar first**, of a rotation matrix.

    With ``w = cos(θ/2) ≥ 0``; at ``w = 0`` (a half turn) the vector part has
    its largest-magnitude component positive.  Computed from the row of
    :math:`4qq^T` with the largest diagonal entry,

    .. math::

        4qq^T = \begin{bmatrix}
        1 + r_{11} + r_{22} + r_{33} & r_{32} - r_{23} & r_{13} - r_{31} & r_{21} - r_{12} \\
        \cdot & 1 + r_{11} - r_{22} - r_{33} & r_{12} + r_{21} & r_{13} + r_{31} \\
        \cdot & \cdot & 1 - r_{11} + r_{22} - r_{33} & r_{23} + r_{32} \\
        \cdot & \cdot & \cdot & 1 - r_{11} - r_{22} + r_{33}
        \end{bmatrix}

    (symmetric; Shepperd 1978), so it is accurate for every angle.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float, optional
        Tolerance for checking that ``R`` is a rotation.

    Returns
    -------
    ndarray, shape (..., 4)
        Scalar first: (w, x, y, z).

    Raises
    ------
    NotARotationError
        If ``R`` is not a rotation matrix (the message says why).
    """
    return evaluate_on_rotations(quat_from_matrix_kernel, R, atol, (4,))


def _hamilton_kernel(backend, c):
    pw, px, py, pz, qw, qx, qy, qz = c
    return [pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + qw * px + py * qz - pz * qy,
            pw * qy + qw * py + pz * qx - px * qz,
            pw * qz + qw * pz + px * qy - py * qx]


def quat_multiply(p, q, atol=1e-9):
    r"""Hamilton product ``p ⊗ q`` of quaternions, **scalar first** (w, x, y, z).

    .. math::

        p \otimes q = (p_w q_w - \mathbf p_v \cdot \mathbf q_v,\;
                       p_w \mathbf q_v + q_w \mathbf p_v + \mathbf p_v \times \mathbf q_v)

    The rotation of ``p ⊗ q`` is ``quat_to_matrix(p) @ quat_to_matrix(q)``:
    first ``q``, then ``p`` about the fixed axes.  The sign of the result is
    left as the product gives it (it may have w < 0).

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Unit quaternions; batch shapes broadcast.
    atol : float, optional
        Tolerance on their norms.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    a, b = _quaternions(p, "p", False, atol), _quaternions(q, "q", False, atol)
    if a.shape != b.shape:
        try:
            a, b = np.broadcast_arrays(a, b)
        except ValueError:
            raise ValueError(f"p (shape {a.shape}) and q (shape {b.shape}) do not broadcast "
                             "together") from None
    return evaluate(_hamilton_kernel, [(a, (4,)), (b, (4,))], (4,))


def quat_conjugate(q, atol=1e-9):
    """Conjugate ``(w, -x, -y, -z)`` of a unit quaternion (scalar first): its inverse rotation.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    atol : float, optional

    Returns
    -------
    ndarray, shape (..., 4)
    """
    return _quaternions(q, "q", False, atol) * np.array([1.0, -1.0, -1.0, -1.0])
