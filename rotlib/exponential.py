"""Exponential coordinates ω̂θ of rotations, and the so(3) hat and vee maps.

Lynch & Park (§3.2.3) write a rotation as the matrix exponential of a
skew-symmetric matrix: ``R = exp([ω̂]θ)``, where ``ω̂θ`` is a 3-vector (the
*rotation vector*) whose direction is the axis and whose length is the angle.
:func:`skew` is the hat map ℝ³ → so(3), ``[ω] v = ω × v``;
:func:`unskew` is the vee map back.  The exponential is Rodrigues' formula
(:mod:`rotlib.axis_angle`); the logarithm returns θ in [0, π].

Near θ = 0 the axis ω̂ = ω / |ω| is ill-defined but the rotation vector is not:
the exponential divides ω by |ω| (exact to rounding for any |ω| > 0) before
Rodrigues' formula, and the logarithm goes through the quaternion with
``θ = 2 atan2(|v|, w)``, so both directions are accurate at θ = 0, near θ = π
and everywhere between.  At θ = π, ``ω̂π`` and ``-ω̂π`` are the same
rotation; rotlib returns the one whose largest-magnitude component is positive.
"""

import numpy as np

from ._backend import broadcast_batches, evaluate
from ._validate import (all_true, any_true, as_float_array, at_first, check_flag, check_tolerance,
                        first_value)
from .axis_angle import axis_angle_kernel, rodrigues_entries
from .matrix import NotARotationError, check_rotation_matrix, evaluate_on_rotations
from .matrix import _so3_kernel as so3_kernel

__all__ = ["skew", "unskew", "rotvec_to_matrix", "matrix_to_rotvec", "angle_between"]


def _hat_kernel(backend, v):
    x, y, z = v
    return [0.0, -z, y, z, 0.0, -x, -y, x, 0.0]


def skew(v):
    r"""The skew-symmetric matrix :math:`[v]` with :math:`[v]\,u = v \times u` (hat map).

    .. math::

        [v] = \begin{bmatrix} 0 & -v_3 & v_2 \\ v_3 & 0 & -v_1 \\ -v_2 & v_1 & 0 \end{bmatrix}

    MR (3.30).

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> skew([1.0, 2.0, 3.0]) @ [4.0, 5.0, 6.0]
    array([-3.,  6., -3.])
    """
    return evaluate(_hat_kernel, [(as_float_array(v, "v", (3,)), (3,))], (3, 3))


def _vee_kernel(backend, s):
    """The vector of the skew part of S, and the largest |entry| of S + S^T (halved off the diagonal)."""
    s00, s01, s02, s10, s11, s12, s20, s21, s22 = s
    asym = abs(s00)
    for e in (abs(s11), abs(s22), abs(s01 + s10), abs(s02 + s20), abs(s12 + s21)):
        asym = backend.where(e > asym, e, asym)
    return [(s21 - s12) * 0.5, (s02 - s20) * 0.5, (s10 - s01) * 0.5, asym]


def unskew(S, atol=None):
    r"""The vector :math:`v` of a skew-symmetric matrix :math:`S = [v]` (vee map).

    .. math:: v = \tfrac12\,(s_{32} - s_{23},\; s_{13} - s_{31},\; s_{21} - s_{12})

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)
        Must satisfy :math:`S^T = -S` to within ``atol`` in every entry.
    atol : float or None, optional
        Tolerance on each entry of ``S + S^T``.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If ``S`` is not skew-symmetric (the message gives the worst entry of
        ``S + S^T``).
    """
    atol = check_tolerance(atol)
    out = evaluate(_vee_kernel, [(as_float_array(S, "S", (3, 3)), (3, 3))], (4,))
    asym = out[..., 3]
    off = asym > atol
    if any_true(off):
        raise ValueError(f"S must be skew-symmetric (S^T = -S){at_first(off)}: an entry of "
                         f"S + S^T (or of its diagonal) is {first_value(asym, off):.3g}")
    return out[..., :3]


def _exp_kernel(backend, v, degrees):
    x, y, z = v
    theta = backend.norm(x, y, z)
    # At θ = 0 the "axis" v / 1 is the zero vector, and Rodrigues' formula with
    # sin θ = 0, 1 - cos θ = 0 gives the identity exactly: no 0/0, no branch.
    safe = backend.where(theta > 0.0, theta, 1.0)
    s, c = backend.sincos(theta, degrees)
    return rodrigues_entries(x / safe, y / safe, z / safe, s, c)


def _log_kernel(backend, r):
    kx, ky, kz, theta = axis_angle_kernel(backend, r)
    return [kx * theta, ky * theta, kz * theta]


def rotvec_to_matrix(rotvec, degrees=False):
    r"""The rotation :math:`\exp([\hat\omega]\theta)` of exponential coordinates ω̂θ.

    MR (3.51) (Rodrigues):

    .. math::

        \exp([\hat\omega]\theta) = I + \sin\theta\,[\hat\omega] + (1 - \cos\theta)\,[\hat\omega]^2,
        \qquad \theta = \|\hat\omega\theta\|.

    Any length is accepted (θ > π too); θ = 0 gives exactly the identity, and
    with ``degrees=True`` multiples of 90° give exact zeros and ones.

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
        Axis times angle; the length in radians (degrees if ``degrees=True``).
    degrees : bool, optional

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    v = as_float_array(rotvec, "rotvec", (3,))
    return evaluate(_exp_kernel, [(v, (3,))], (3, 3), args=(check_flag(degrees, "degrees"),))


def matrix_to_rotvec(R, degrees=False, atol=None):
    r"""Exponential coordinates ω̂θ of a rotation matrix (the matrix logarithm), θ in [0, π].

    With the quaternion :math:`(w, \mathbf v)` of ``R``, :math:`\theta = 2\,\operatorname{atan2}(\|\mathbf v\|, w)`
    and :math:`\hat\omega\theta = \theta\,\mathbf v / \|\mathbf v\|` (zero at the
    identity).  This is Lynch & Park's Algorithm for the matrix logarithm
    (§3.2.3.3) done without the case split at ``tr R = -1``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    degrees : bool, optional
        Return the vector with its length in degrees.
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    ndarray, shape (..., 3)
    """
    rotvec = evaluate_on_rotations(_log_kernel, R, atol, (3,))
    return np.rad2deg(rotvec) if check_flag(degrees, "degrees") else rotvec


def _relative_angle_kernel(backend, r, atol):
    """θ of R1^T R2 from the row-major entries of R1 then R2, and whether each is a rotation."""
    a, b = r[:9], r[9:]
    product = [a[i] * b[j] + a[3 + i] * b[3 + j] + a[6 + i] * b[6 + j]
               for i in range(3) for j in range(3)]
    return ([axis_angle_kernel(backend, product)[3]]
            + so3_kernel(backend, a, atol) + so3_kernel(backend, b, atol))


def angle_between(R1, R2, degrees=False, atol=None):
    r"""The angle of the rotation taking ``R1`` to ``R2``: the geodesic distance on SO(3).

    .. math::

        d(R_1, R_2) = \|\log(R_1^T R_2)\| = \theta(R_1^T R_2) \in [0, \pi]

    (Lynch & Park §3.2.3.3 for the logarithm; Huynh, "Metrics for 3D
    rotations", *J. Math. Imaging Vis.* 35, 2009, metric Φ6).  It is
    symmetric, zero only for ``R1 = R2``, obeys the triangle inequality and
    is bi-invariant: unchanged when both are replaced by ``Q R`` or by
    ``R Q`` for any rotation ``Q`` (tested).  θ is ``2 atan2(|v|, w)`` of the
    quaternion of :math:`R_1^T R_2`, as in :func:`matrix_to_rotvec`, so it is
    accurate to rounding at every angle: the textbook
    :math:`\arccos((\operatorname{tr}(R_1^T R_2) - 1)/2)` loses half the
    digits near 0 and near π (an error of 1e-8 rad at 1e-16 in the trace).

    Parameters
    ----------
    R1, R2 : array_like, shape (..., 3, 3)
        Rotation matrices; batch shapes broadcast.
    degrees : bool, optional
        Return degrees.
    atol : float or None, optional
        Tolerance for checking that both are rotations.
        None (the default) follows the dtype, as in :func:`rotlib.is_rotation_matrix`.

    Returns
    -------
    float or ndarray, shape (...)

    Raises
    ------
    NotARotationError
        If ``R1`` or ``R2`` is not a rotation matrix (the message names which).
    ValueError
        If the batch shapes do not broadcast.

    Examples
    --------
    >>> from rotlib import rot_x, rot_z
    >>> round(float(angle_between(rot_z(10, degrees=True), rot_z(-30, degrees=True),
    ...                           degrees=True)), 12)
    40.0
    >>> round(float(angle_between(rot_x(np.pi), rot_z(np.pi))), 15) == round(np.pi, 15)
    True
    """
    atol = check_tolerance(atol)
    a = as_float_array(R1, "R1", (3, 3), error=NotARotationError)
    b = as_float_array(R2, "R2", (3, 3), error=NotARotationError)
    if a.ndim == 2 and b.ndim == 2:  # math raises on what numpy makes NaN: check first
        check_rotation_matrix(a, atol, "R1")
        check_rotation_matrix(b, atol, "R2")
    # For a batch the SO(3) tests run in the same pass as the angle, so the
    # entries are read once; a failure is then described by check_rotation_matrix.
    a_b, b_b = broadcast_batches([("R1", a, (3, 3)), ("R2", b, (3, 3))])
    theta, ok1, ok2 = evaluate(_relative_angle_kernel, [(a_b, (3, 3)), (b_b, (3, 3))], (),
                               args=(atol,), extra=[((), bool), ((), bool)])
    for ok, R, name in ((ok1, a, "R1"), (ok2, b, "R2")):
        if not all_true(ok):
            check_rotation_matrix(R, atol, name)
    return np.rad2deg(theta) if check_flag(degrees, "degrees") else theta
