"""Rotation matrices: elementary rotations, the SO(3) test, projection, composition.

Conventions
-----------
rotlib is **active** throughout: ``R @ v`` rotates the vector ``v``, and the
columns of ``R`` are the axes of the rotated frame written in the original
frame.  In Lynch & Park's notation ``R_sb`` has the axes of {b} in {s} as its
columns, and ``R_ab @ p_b = p_a`` (subscript cancellation, *Modern Robotics*
§3.2.1).

A real 3x3 matrix has nine entries; it is a rotation when its columns are unit
vectors (three constraints) that are mutually orthogonal (three more), which
is ``R^T R = I``, and when ``det R = +1`` (a right-handed frame; ``det R = -1``
is an *improper rotation*, a rotation combined with a reflection or with the
point inversion -I, which turns a right-handed frame into a left-handed one).  Six constraints leave three degrees
of freedom (Craig, *Introduction to Robotics*, §2.8; Lynch & Park,
MR Def. 3.1).

The **passive** matrices ``[T_x], [T_y], [T_z]`` of the Finite Rotations notes
(FR (1.1)) turn coordinates in the old axes into coordinates in axes rotated by
the angle; they are the transposes of the active ones: ``T = R^T``, so
``passive_z(psi) == rot_z(-psi) == rot_z(psi).T``.

Composition.  A rotation about a *fixed* (space) axis pre-multiplies, one about
a *current* (body) axis post-multiplies (Craig §2.8; Lynch & Park §3.2.1,
MR Fig. 3.9): :func:`compose_fixed` and :func:`compose_body` take the rotations
in the order they are applied.

Every function takes one input or any leading batch shape and broadcasts like
numpy.  Angles are radians unless ``degrees=True``; with degrees, multiples of
90 degrees give exact zeros and ones.
"""

import functools
import math

import numpy as np

from ._backend import SCALAR, evaluate, pack_one
from ._validate import (all_true, as_float_array, as_float_items, check_flag, check_tolerance,
                        index_of_first, real_float64)

__all__ = [
    "NotARotationError",
    "rot_x", "rot_y", "rot_z", "passive_x", "passive_y", "passive_z", "rot_2d",
    "is_rotation_matrix", "check_rotation_matrix", "nearest_rotation",
    "compose_fixed", "compose_body",
]


class NotARotationError(ValueError):
    """Raised when an input that must be a rotation matrix is not one.

    The message says why: the shape, non-finite entries, which column is not
    unit length (and its norm), which columns are not orthogonal (and their dot
    product), or a negative determinant (an improper rotation).
    """


def _elementary_kernel(backend, comps, axis, sign, degrees):
    """Row-major entries of the rotation about coordinate ``axis`` by ``sign * angle``."""
    s, c = backend.sincos(comps[0], degrees)
    s = sign * s
    j, k = (axis + 1) % 3, (axis + 2) % 3
    entries = [0.0] * 9
    entries[4 * axis] = 1.0
    entries[4 * j] = c
    entries[4 * k] = c
    entries[3 * j + k] = -s
    entries[3 * k + j] = s
    return entries


def _elementary(angle, axis, sign, degrees):
    theta = as_float_array(angle, "angle")
    return evaluate(_elementary_kernel, [(theta, ())], (3, 3),
                    args=(axis, sign, check_flag(degrees, "degrees")))


def rot_x(angle, degrees=False):
    r"""Active rotation about the x-axis, Lynch & Park's ``Rot(x̂, θ)``.

    .. math::

        R_X(\theta) = \begin{bmatrix} 1 & 0 & 0 \\ 0 & c\theta & -s\theta \\
        0 & s\theta & c\theta \end{bmatrix}

    (Craig (2.63), the rightmost factor; Lynch & Park §3.2.3.1.)

    Parameters
    ----------
    angle : float or array_like, shape (...)
        Rotation angle, radians (degrees if ``degrees=True``).
    degrees : bool, optional
        Interpret ``angle`` in degrees.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> rot_x(90, degrees=True) @ [0.0, 1.0, 0.0]
    array([0., 0., 1.])
    """
    return _elementary(angle, 0, 1.0, degrees)


def rot_y(angle, degrees=False):
    r"""Active rotation about the y-axis, ``Rot(ŷ, θ)``.

    .. math::

        R_Y(\theta) = \begin{bmatrix} c\theta & 0 & s\theta \\ 0 & 1 & 0 \\
        -s\theta & 0 & c\theta \end{bmatrix}

    (Craig (2.63), the middle factor.)  Parameters and returns as :func:`rot_x`.

    Examples
    --------
    >>> rot_y(90, degrees=True) @ [0.0, 0.0, 1.0]
    array([1., 0., 0.])
    """
    return _elementary(angle, 1, 1.0, degrees)


def rot_z(angle, degrees=False):
    r"""Active rotation about the z-axis, ``Rot(ẑ, θ)``.

    .. math::

        R_Z(\theta) = \begin{bmatrix} c\theta & -s\theta & 0 \\ s\theta & c\theta & 0 \\
        0 & 0 & 1 \end{bmatrix}

    (Craig (2.63), the leftmost factor.)  Parameters and returns as :func:`rot_x`.

    Examples
    --------
    >>> rot_z(90, degrees=True) @ [1.0, 0.0, 0.0]
    array([0., 1., 0.])
    """
    return _elementary(angle, 2, 1.0, degrees)


def passive_x(angle, degrees=False):
    r"""Passive (coordinate) transformation ``[T_x](φ)`` of FR (1.1).

    .. math::

        [T_x](\phi) = \begin{bmatrix} 1 & 0 & 0 \\ 0 & c\phi & s\phi \\
        0 & -s\phi & c\phi \end{bmatrix} = R_X(\phi)^T = R_X(-\phi)

    It takes the coordinates of a fixed point in the old axes to its
    coordinates in axes rotated by ``φ`` about x.  Parameters and returns as
    :func:`rot_x`.
    """
    return _elementary(angle, 0, -1.0, degrees)


def passive_y(angle, degrees=False):
    r"""Passive transformation ``[T_y](θ)`` (FR (1.1)).

    .. math::

        [T_y](\theta) = \begin{bmatrix} c\theta & 0 & -s\theta \\ 0 & 1 & 0 \\
        s\theta & 0 & c\theta \end{bmatrix} = R_Y(\theta)^T

    Note ``-sin θ`` in row 1, column 3.  Parameters and returns as :func:`rot_x`.
    """
    return _elementary(angle, 1, -1.0, degrees)


def passive_z(angle, degrees=False):
    r"""Passive transformation ``[T_z](ψ)`` (FR (1.1)).

    .. math::

        [T_z](\psi) = \begin{bmatrix} c\psi & s\psi & 0 \\ -s\psi & c\psi & 0 \\
        0 & 0 & 1 \end{bmatrix} = R_Z(\psi)^T

    Examples
    --------
    Axes rotated 45° about z see the point (2, 3, 0) at (3.536, 0.707, 0)
    (FR (1.2) and FR (1.3)):

    >>> passive_z(45, degrees=True) @ [2.0, 3.0, 0.0]
    array([3.53553391, 0.70710678, 0.        ])
    """
    return _elementary(angle, 2, -1.0, degrees)


def _so2_kernel(backend, comps, degrees):
    s, c = backend.sincos(comps[0], degrees)
    return [c, -s, s, c]


def rot_2d(angle, degrees=False):
    r"""A rotation of the plane, an element of SO(2) (Lynch & Park, MR Def. 3.2).

    .. math::

        R(\theta) = \begin{bmatrix} \cos\theta & -\sin\theta \\ \sin\theta & \cos\theta \end{bmatrix}

    Parameters
    ----------
    angle : float or array_like, shape (...)
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 2, 2)
    """
    return evaluate(_so2_kernel, [(as_float_array(angle, "angle"), ())], (2, 2),
                    args=(check_flag(degrees, "degrees"),))


def _so3_kernel(backend, m, atol):
    """[True] where ``max |R^T R - I| <= atol`` and ``det R > 0``; m is row-major."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    g00 = r00 * r00 + r10 * r10 + r20 * r20 - 1.0
    g11 = r01 * r01 + r11 * r11 + r21 * r21 - 1.0
    g22 = r02 * r02 + r12 * r12 + r22 * r22 - 1.0
    g01 = r00 * r01 + r10 * r11 + r20 * r21
    g02 = r00 * r02 + r10 * r12 + r20 * r22
    g12 = r01 * r02 + r11 * r12 + r21 * r22
    det = (r00 * (r11 * r22 - r21 * r12) - r10 * (r01 * r22 - r21 * r02)
           + r20 * (r01 * r12 - r11 * r02))
    ok = det > 0.0
    for g in (g00, g11, g22, g01, g02, g12):
        ok = ok & (abs(g) <= atol)
    return [ok]


def is_rotation_matrix(R, atol=None):
    r"""Whether ``R`` is a rotation matrix: ``R^T R = I`` and ``det R = +1``.

    Tests :math:`\max_{ij} |(R^T R - I)_{ij}| \le` ``atol`` (the six
    constraints of Lynch & Park §3.2.1: unit, mutually orthogonal columns) and
    :math:`\det R > 0` (right-handed; an orthogonal matrix has det ±1).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float or None, optional
        Tolerance on each entry of ``R^T R - I``.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    bool or ndarray of bool, shape (...)
        NaN or inf entries give False.

    Raises
    ------
    NotARotationError
        If ``R`` does not have shape (..., 3, 3) or is not numeric.

    Examples
    --------
    >>> is_rotation_matrix(rot_z(0.3))
    True
    >>> is_rotation_matrix(np.diag([1.0, 1.0, -1.0]))   # a reflection: improper
    False
    """
    a, eps = real_float64(R, "R", NotARotationError)
    atol = check_tolerance(atol, eps=eps)
    if a.shape[-2:] != (3, 3):
        raise NotARotationError(f"R must have shape (..., 3, 3); got shape {a.shape}")
    with np.errstate(invalid="ignore"):  # NaN compares False, as documented
        return evaluate(_so3_kernel, [(a, (3, 3))], (), bool, (atol,))


def _diagnose(M, atol):
    """Say in words why the single 3x3 matrix ``M`` fails the SO(3) test, and what to do."""
    problems = []
    for j in range(3):
        n2 = float(M[:, j] @ M[:, j])
        if abs(n2 - 1.0) > atol:
            problems.append(f"column {j} has norm {math.sqrt(n2):.10g}, not 1 (its squared norm "
                            f"is off by {abs(n2 - 1.0):.3g}, more than atol={atol:.3g})")
    for i, j in ((0, 1), (0, 2), (1, 2)):
        d = float(M[:, i] @ M[:, j])
        if abs(d) > atol:
            problems.append(f"columns {i} and {j} are not orthogonal (dot product {d:.3g}, "
                            f"more than atol={atol:.3g})")
    if problems:
        problems[-1] += ("; if it is a rotation given to few digits, pass a larger atol=, or "
                         "repair it with rotlib.nearest_rotation")
    det = float(np.linalg.det(M))
    if det <= 0.0:
        if not problems and det < 0.0:
            problems.append(f"det = {det:.6g}: it is an improper rotation (a rotation combined "
                            "with a reflection, which makes the frame left-handed), not a "
                            "rotation; a rotation has det = +1")
        else:
            problems.append(f"det = {det:.6g}, not +1")
    if not problems:  # only when a huge atol accepted a matrix the conversion cannot handle
        problems.append(f"it is too far from a rotation to convert (atol={atol:g} is too loose)")
    return "; ".join(problems)


def _raise_unless_all(ok, a, atol, name):
    """Raise NotARotationError describing the first matrix of ``a`` where ``ok`` is False."""
    if all_true(ok):
        return
    if a.ndim > 2:
        bad = ~np.asarray(ok)
        first = index_of_first(bad)
        where = f"{name}[{', '.join(map(str, first))}]"
        count = f" ({int(bad.sum())} of {bad.size} fail; the first is shown)"
        M = a[first]
    else:
        where, count, M = name, "", a
    raise NotARotationError(f"{where} is not a rotation matrix{count}: {_diagnose(M, atol)}")


def check_rotation_matrix(R, atol=None, name="R"):
    """Return ``R`` as a float64 array if it is a rotation matrix, else raise.

    The test is that of :func:`is_rotation_matrix`.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float or None, optional
        Tolerance on each entry of ``R^T R - I``.
        None (the default) follows the dtype: 1e-6 for float64 and float32.
    name : str, optional
        The argument's name in error messages.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    NotARotationError
        Saying what fails: the shape, non-finite entries, which column is not
        of unit length (with its norm), which columns are not orthogonal (with
        their dot product), or ``det = -1`` (an improper rotation, a
        left-handed frame).  For a batch, the first failing matrix is described.

    Examples
    --------
    >>> check_rotation_matrix(np.diag([1.0, 1.0, -1.0]))
    Traceback (most recent call last):
    ...
    rotlib.matrix.NotARotationError: R is not a rotation matrix: det = -1: it is an improper rotation (a rotation combined with a reflection, which makes the frame left-handed), not a rotation; a rotation has det = +1
    """
    a, _, eps = as_float_items(R, name, (3, 3), error=NotARotationError)
    atol = check_tolerance(atol, eps=eps)
    _raise_unless_all(evaluate(_so3_kernel, [(a, (3, 3))], (), bool, (atol,)), a, atol, name)
    return a


def _with_so3_test(backend, r, kernel, atol, args):
    return kernel(backend, r, *args) + _so3_kernel(backend, r, atol)


def evaluate_on_rotations(kernel, R, atol, out_trailing, args=(), dtype=np.float64, name="R"):
    """Run ``kernel(backend, r, *args)`` on rotation matrices ``R``, checked first.

    The check is that of :func:`check_rotation_matrix`.  For a batch it is
    computed in the same pass as the kernel, so the entries are read from
    memory once; the kernel's results are discarded if any matrix fails.
    """
    a, r, eps = as_float_items(R, name, (3, 3), error=NotARotationError)
    atol = check_tolerance(atol, eps=eps)
    if r is not None:
        # One matrix: check, then convert, on Python floats (the math module
        # would raise on what numpy turns into NaN for a non-rotation).
        _raise_unless_all(_so3_kernel(SCALAR, r, atol)[0], a, atol, name)
        return pack_one(kernel(SCALAR, r, *args), out_trailing, dtype)
    out, ok = evaluate(_with_so3_test, [(a, (3, 3))], out_trailing, dtype,
                       (kernel, atol, args), extra=[((), bool)])
    _raise_unless_all(ok, a, atol, name)
    return out


def nearest_rotation(M):
    r"""The rotation matrix closest to ``M`` in the Frobenius norm.

    With the singular value decomposition :math:`M = U \Sigma V^T`,

    .. math::

        R = U \,\mathrm{diag}(1, 1, \det(U V^T))\, V^T

    minimises :math:`\|R - M\|_F` over SO(3) (the orthogonal Procrustes
    problem with the determinant forced to +1).  Use it to clean up a matrix
    that has drifted from SO(3) by rounding or measurement noise.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
        If ``M`` has rank < 2 the closest rotation is not unique and one of
        them is returned.
    """
    a = as_float_array(M, "M", (3, 3))
    U, _, Vt = np.linalg.svd(a)
    d = np.sign(np.linalg.det(U @ Vt))
    d = np.where(d == 0.0, 1.0, d)
    U[..., :, 2] *= d[..., None]
    return U @ Vt


def _checked_rotations(Rs, func, atol):
    if not Rs:
        raise ValueError(f"{func} needs at least one rotation matrix")
    return [check_rotation_matrix(R, atol, name=f"{func} argument {i + 1}") for i, R in enumerate(Rs)]


def compose_fixed(*Rs, atol=None):
    r"""Compose rotations applied in the given order about **fixed** (space) axes.

    .. math::

        R = R_n \cdots R_2 R_1

    Each new rotation about an axis of the fixed frame pre-multiplies (Craig
    §2.8, Craig (2.63); Lynch & Park: :math:`R R_{sb}` rotates {b} about an axis
    of {s}).  In the passive convention of the Finite Rotations notes the same
    physical sequence reads :math:`[T] = [T_1][T_2] \cdots [T_n]` (FR (1.5)),
    which is this product transposed.

    Parameters
    ----------
    *Rs : array_like, each shape (..., 3, 3)
        Rotation matrices in the order they are applied; batch shapes broadcast.
    atol : float or None, optional
        Tolerance for checking that each is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    X-Y-Z fixed angles (Craig (2.63)):

    >>> g, b, a = 0.1, 0.2, 0.3
    >>> np.allclose(compose_fixed(rot_x(g), rot_y(b), rot_z(a)), rot_z(a) @ rot_y(b) @ rot_x(g))
    True
    """
    mats = _checked_rotations(Rs, "compose_fixed", atol)
    return functools.reduce(lambda acc, R: np.matmul(R, acc), mats[1:], mats[0])


def compose_body(*Rs, atol=None):
    r"""Compose rotations applied in the given order about **current** (body) axes.

    .. math::

        R = R_1 R_2 \cdots R_n

    Each new rotation about an axis of the moving frame post-multiplies (Craig
    §2.8, Z-Y-X Euler angles; Lynch & Park: :math:`R_{sb} R` rotates {b} about
    its own axis).  In the passive convention of the Finite Rotations notes the
    same sequence reads :math:`[T] = [T_n] \cdots [T_2][T_1]` (FR (1.4)), this
    product transposed.

    Parameters and returns as :func:`compose_fixed`.

    Examples
    --------
    Z-Y-X Euler angles equal X-Y-Z fixed angles taken in reverse (Craig (2.64)):

    >>> a, b, g = 0.3, 0.2, 0.1
    >>> np.allclose(compose_body(rot_z(a), rot_y(b), rot_x(g)),
    ...             compose_fixed(rot_x(g), rot_y(b), rot_z(a)))
    True
    """
    mats = _checked_rotations(Rs, "compose_body", atol)
    return functools.reduce(np.matmul, mats)
