"""Unit quaternions, stored **scalar first**: ``q = (w, x, y, z)``.

A unit quaternion ``q = (cos(θ/2), sin(θ/2) k̂)`` represents the rotation by
``θ`` about the unit axis ``k̂``; ``q`` and ``-q`` represent the same rotation
(the double cover of SO(3)).  rotlib returns the one with ``w ≥ 0``.  When
``w = 0`` (a half turn, θ = π) both are still valid and rotlib returns the one
whose vector part has its largest-magnitude component positive (the first such
component on a tie).  Rounding in ``R`` leaves ``w`` at ±1e-16 rather than 0,
so every ``w`` up to :data:`HALF_TURN_W` (1.8e-15) is a half turn: ``w`` is set
to 0 and the rule applied, whatever the rounding; :func:`rotlib.matrix_to_axis_angle` and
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
from ._validate import (any_true, as_float_array, as_float_items, at_first, check_flag,
                        check_norm, check_tolerance, evaluate_on_unit_vectors)
from .matrix import evaluate_on_rotations

__all__ = ["quat_to_matrix", "matrix_to_quat", "quat_multiply", "quat_conjugate",
           "quat_inverse", "quat_rotate", "quat_exp", "quat_log", "quat_power"]

#: ``w`` at most this (8 float64 ulps of 1) counts as a half turn: rounding in
#: ``R`` moves ``w`` by ~1e-16 either side of 0, and the sign of the vector
#: part must not follow that noise.
HALF_TURN_W = 8 * float(np.finfo(np.float64).eps)


def canonical_half_turn_sign(backend, w, x, y, z):
    """Where ``0 <= w <= HALF_TURN_W`` set ``w = 0`` and flip ``(x, y, z)`` so that its
    largest-magnitude component is positive."""
    half = w <= HALF_TURN_W
    if not backend.any(half):
        return w, x, y, z
    ax, ay, az = abs(x), abs(y), abs(z)
    largest = backend.where((ax >= ay) & (ax >= az), x, backend.where(ay >= az, y, z))
    f = backend.where(half & (largest < 0.0), -1.0, 1.0)
    return backend.where(half, 0.0, w), x * f + 0.0, y * f + 0.0, z * f + 0.0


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
    w, x, y, z = canonical_half_turn_sign(backend, w, x, y, z)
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


def _normalized(a, atol):
    """``a / |a|`` for the validated quaternions ``a``, none of them zero.

    Scaled first: |q|^2 under- or overflows for tiny or huge q, and so does
    |q| itself beyond 1.3e308 (|(fmax, fmax, 0, 0)| is inf).
    """
    a = _scaled(a)[0]
    return a / check_norm(a, "q", *_QUATERNION_CHECKS, True, atol)[..., None]


def _scaled(a):
    """``a / m`` with ``m`` the largest |component| of each item (1 where ``a`` is zero), and
    ``m``: the squares of the scaled components cannot overflow or underflow."""
    m = np.max(np.abs(a), axis=-1, keepdims=True)
    m = np.where(m == 0.0, 1.0, m)
    return a / m, m


def quat_to_matrix(q, normalize=False, atol=None):
    r"""Rotation matrix of a unit quaternion ``q = (w, x, y, z)``, **scalar first**.

    .. math::

        R = \begin{bmatrix}
        1 - 2(y^2 + z^2) & 2(xy - wz) & 2(xz + wy) \\
        2(xy + wz) & 1 - 2(x^2 + z^2) & 2(yz - wx) \\
        2(xz - wy) & 2(yz + wx) & 1 - 2(x^2 + y^2)
        \end{bmatrix}

    which is Rodrigues' formula (Craig (2.80)) with ``w = cos(θ/2)`` and
    ``(x, y, z) = sin(θ/2) k̂``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions, scalar first (w, x, y, z).
    normalize : bool, optional
        Accept any nonzero quaternion and use ``q / |q|``.  By default a
        quaternion whose norm differs from 1 by more than ``atol`` is an error.
    atol : float or None, optional
        Tolerance on ``|q| - 1``.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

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
    a, _, eps = as_float_items(q, "q", (4,))
    atol = check_tolerance(atol, eps=eps)
    if check_flag(normalize, "normalize"):
        a = _normalized(a, atol)
    return evaluate_on_unit_vectors(_matrix_and_norm_kernel, [(a, (4,))], (3, 3), (),
                                    ("q", *_QUATERNION_CHECKS, normalize, atol))


def matrix_to_quat(R, atol=None):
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
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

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


def _broadcast(a, b, names, trailing):
    """``a`` and ``b`` broadcast to one batch shape (their item shapes are ``trailing``)."""
    (na, nb), (ta, tb) = names, trailing
    batch_a, batch_b = a.shape[: a.ndim - len(ta)], b.shape[: b.ndim - len(tb)]
    if batch_a == batch_b:
        return a, b
    try:
        batch = np.broadcast_shapes(batch_a, batch_b)
    except ValueError:
        raise ValueError(f"{na} (shape {a.shape}) and {nb} (shape {b.shape}) do not broadcast "
                         "together") from None
    return np.broadcast_to(a, batch + ta), np.broadcast_to(b, batch + tb)


def _hamilton_kernel(backend, c):
    pw, px, py, pz, qw, qx, qy, qz = c
    return [pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + qw * px + py * qz - pz * qy,
            pw * qy + qw * py + pz * qx - px * qz,
            pw * qz + qw * pz + px * qy - py * qx]


def quat_multiply(p, q):
    r"""Hamilton product ``p ⊗ q`` of any quaternions, **scalar first** (w, x, y, z).

    .. math::

        p \otimes q = (p_w q_w - \mathbf p_v \cdot \mathbf q_v,\;
                       p_w \mathbf q_v + q_w \mathbf p_v + \mathbf p_v \times \mathbf q_v)

    (Hamilton 1844; Craig §2.8 for Euler parameters.)  It is defined for every
    pair of quaternions, so the sandwich ``q ⊗ (0, v) ⊗ q*`` with a pure
    quaternion ``(0, v)`` can be written; ``|p ⊗ q| = |p| |q|``.  For unit
    quaternions the rotation of ``p ⊗ q`` is
    ``quat_to_matrix(p) @ quat_to_matrix(q)``: first ``q``, then ``p`` about
    the fixed axes.  The sign of the result is left as the product gives it
    (it may have w < 0).

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (any norm); batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    The sandwich product rotates ``(1, 0, 0)`` a quarter turn about z:

    >>> q = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]
    >>> np.round(quat_multiply(quat_multiply(q, [0, 1, 0, 0]), quat_conjugate(q)), 12) + 0.0
    array([0., 0., 1., 0.])
    """
    a, b = _broadcast(as_float_array(p, "p", (4,)), as_float_array(q, "q", (4,)), ("p", "q"),
                      ((4,), (4,)))
    return evaluate(_hamilton_kernel, [(a, (4,)), (b, (4,))], (4,))


def quat_conjugate(q):
    r"""Conjugate :math:`q^* = (w, -x, -y, -z)` of any quaternion, scalar first.

    :math:`q \otimes q^* = |q|^2`, so for a unit quaternion the conjugate is
    the inverse, the opposite rotation (Craig §2.8).

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    return as_float_array(q, "q", (4,)) * np.array([1.0, -1.0, -1.0, -1.0]) + 0.0


def _nonzero(q, name, zero_message):
    """Validated quaternions, none of them zero."""
    a = as_float_array(q, name, (4,))
    zero = ~np.any(a != 0.0, axis=-1)
    if any_true(zero):
        raise ValueError(f"{name} is zero{at_first(zero)}: {zero_message}")
    return a


def quat_inverse(q):
    r"""Inverse :math:`q^{-1} = q^* / |q|^2` of any nonzero quaternion, scalar first.

    :math:`q \otimes q^{-1} = q^{-1} \otimes q = (1, 0, 0, 0)`; for a unit
    quaternion it equals :func:`quat_conjugate`.  Computed from ``q / m``
    (``m`` its largest component), so it neither overflows nor underflows.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Nonzero quaternions.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If a quaternion is zero (it has no inverse).
    """
    s, m = _scaled(_nonzero(q, "q", "a zero quaternion has no inverse"))
    n2 = np.sum(s * s, axis=-1, keepdims=True)
    return s * np.array([1.0, -1.0, -1.0, -1.0]) / (n2 * m) + 0.0


def quat_rotate(q, v, normalize=False, atol=None):
    r"""Rotate vectors ``v`` by unit quaternions ``q``: the vector part of :math:`q (0, v) q^*`.

    With :math:`q = (w, \mathbf u)` and :math:`\mathbf t = 2\,\mathbf u \times \mathbf v`,

    .. math::

        q \otimes (0, \mathbf v) \otimes q^* = (0,\; \mathbf v + w\,\mathbf t + \mathbf u \times \mathbf t),

    which equals ``quat_to_matrix(q) @ v`` (Craig §2.8; the two-cross-product
    form is in Kuipers, *Quaternions and Rotation Sequences*, §5.15) in 15
    multiplications instead of the 28 of two Hamilton products.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions, scalar first.
    v : array_like, shape (..., 3)
        Vectors; the batch shapes of ``q`` and ``v`` broadcast.
    normalize : bool, optional
        Accept any nonzero quaternion and use ``q / |q|``.
    atol : float or None, optional
        Tolerance on ``|q| - 1``; None is 1e-6 (:func:`rotlib._validate.check_tolerance`).

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> np.round(quat_rotate([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], [1, 0, 0]), 12) + 0.0
    array([0., 1., 0.])
    """
    a, _, eps = as_float_items(q, "q", (4,))
    atol = check_tolerance(atol, eps=eps)
    if check_flag(normalize, "normalize"):
        a = _normalized(a, atol)
    else:
        check_norm(a, "q", *_QUATERNION_CHECKS, False, atol)
    b = as_float_array(v, "v", (3,))
    a, b = _broadcast(a, b, ("q", "v"), ((4,), (3,)))
    w, u = a[..., :1], a[..., 1:]
    t = 2.0 * np.cross(u, b)
    return b + w * t + np.cross(u, t)


def _polar(a):
    """``(|q|, |v|, v̂)`` of quaternions ``a = (w, v)``, with ``v̂ = 0`` where ``v = 0``."""
    vn = np.sqrt(np.sum(a[..., 1:] ** 2, axis=-1))
    safe = np.where(vn > 0.0, vn, 1.0)
    return np.hypot(a[..., 0], vn), vn, a[..., 1:] / safe[..., None]


def _from_polar(scale, angle, axis):
    """The quaternion ``scale (cos angle, sin angle axis)``."""
    return np.concatenate([(scale * np.cos(angle))[..., None],
                           (scale * np.sin(angle))[..., None] * axis], axis=-1)


def quat_exp(q):
    r"""Exponential of any quaternion :math:`q = (w, \mathbf v)`, scalar first.

    .. math::

        e^q = e^w \left(\cos\|\mathbf v\|,\; \sin\|\mathbf v\|\, \frac{\mathbf v}{\|\mathbf v\|}\right)

    (the power series; Kuipers §10.2).  For a pure quaternion
    :math:`(0, \tfrac\theta2 \hat k)` it is the unit quaternion of the
    rotation by θ about :math:`\hat k`.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If :math:`e^w` overflows (``w`` > 709.78).
    """
    a = as_float_array(q, "q", (4,))
    big = a[..., 0] > np.log(np.finfo(np.float64).max)
    if any_true(big):
        raise ValueError(f"exp(q) overflows{at_first(big)}: its scalar part w exceeds 709.78")
    _, vn, axis = _polar(a)
    return _from_polar(np.exp(a[..., 0]), vn, axis)


def _log_parts(q):
    """``(ln|q|, angle, axis)`` of nonzero quaternions, with ``q = |q| (cos angle, sin angle axis)``."""
    a = _nonzero(q, "q", "a zero quaternion has no logarithm")
    norm, vn, axis = _polar(a)
    negative_real = (vn == 0.0) & (a[..., 0] < 0.0)
    if any_true(negative_real):
        raise ValueError(f"q is a negative real number{at_first(negative_real)}: its logarithm "
                         "(ln|w|, π n̂) holds for every unit n̂, so it is not defined; for a "
                         "rotation use -q (the same rotation, w > 0)")
    return np.log(norm), np.arctan2(vn, a[..., 0]), axis


def quat_log(q):
    r"""Principal logarithm of a nonzero quaternion :math:`q = (w, \mathbf v)`, scalar first.

    .. math::

        \ln q = \left(\ln|q|,\; \operatorname{atan2}(\|\mathbf v\|, w)\,
        \frac{\mathbf v}{\|\mathbf v\|}\right)

    the inverse of :func:`quat_exp` with the vector part of length in [0, π)
    (Kuipers §10.2).  For the unit quaternion of a rotation by θ ≤ π about
    :math:`\hat k` it is :math:`(0, \tfrac\theta2 \hat k)`: half the rotation
    vector.  The angle comes from atan2, not arccos, so it is accurate near 0
    and π.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Nonzero, and not a negative real number (w < 0, v = 0), whose
        logarithm is not unique.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    log_norm, angle, axis = _log_parts(q)
    return np.concatenate([log_norm[..., None], angle[..., None] * axis], axis=-1)


def quat_power(q, t):
    r"""Power :math:`q^t = e^{t \ln q}` of a nonzero quaternion, for real ``t``, scalar first.

    With :math:`q = |q| (\cos\phi, \sin\phi\, \hat n)`,

    .. math::

        q^t = |q|^t (\cos t\phi,\; \sin t\phi\, \hat n)

    (de Moivre's formula; Shoemake 1985, the basis of slerp).  For the unit
    quaternion of a rotation by θ about :math:`\hat n` (``w ≥ 0``) it is the
    rotation by tθ about the same axis; ``q`` and ``-q`` give different
    powers (the long and the short way round).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Nonzero, not a negative real number (see :func:`quat_log`).
    t : float or array_like, shape (...)
        Exponents; broadcasts with the batch shape of ``q``.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    log_norm, angle, axis = _log_parts(q)
    power = as_float_array(t, "t")
    log_norm, power = _broadcast(log_norm, power, ("q", "t"), ((), ()))
    angle, axis = np.broadcast_to(angle, power.shape), np.broadcast_to(axis, power.shape + (3,))
    with np.errstate(over="ignore"):
        scale = np.exp(power * log_norm)
    if not np.all(np.isfinite(scale)):
        raise ValueError("q**t overflows: |q|**t is larger than 1.8e308")
    return _from_polar(scale, power * angle, axis)
