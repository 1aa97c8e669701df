"""Equivalent angle-axis: the rotation by θ about a unit axis k̂ (Rodrigues).

Every rotation is a single turn by some angle θ about some unit axis k̂
(Euler's rotation theorem).  Craig writes it :math:`R_K(θ)`, Craig (2.80), Lynch
& Park :math:`\\mathrm{Rot}(\\hat\\omega, θ)` (§3.2.3).  The closed form is
Rodrigues' formula

.. math::

    R = \\cos θ\\, I + \\sin θ\\, [\\hat k] + (1 - \\cos θ)\\, \\hat k \\hat k^T,

with :math:`[\\hat k]` the skew-symmetric matrix of k̂ (:func:`rotlib.skew`).

The pair is not unique: ``(k̂, θ)`` and ``(-k̂, -θ)`` are the same rotation,
as are ``θ`` and ``θ + 2π``.  :func:`matrix_to_axis_angle` returns θ in
[0, π] and:

* at θ = 0 (the identity) the axis is undefined; rotlib returns ẑ = (0, 0, 1);
* at θ = π, ``k̂`` and ``-k̂`` give the same matrix; rotlib returns the axis
  whose largest-magnitude component is positive (the first such on a tie).

The inverse goes through the quaternion (:mod:`rotlib.quaternion`) and
``θ = 2 atan2(|v|, w)``, which is accurate at every angle; the textbook
``θ = arccos((tr R - 1) / 2)`` loses half the digits near 0 and near π, and
``k̂ = (r32 - r23, r13 - r31, r21 - r12) / (2 sin θ)`` fails at π.
"""

import numpy as np

from ._validate import as_float_array, as_float_items, check_flag, check_tolerance, evaluate_on_unit_vectors
from .matrix import evaluate_on_rotations
from .quaternion import quat_from_matrix_kernel

__all__ = ["axis_angle_to_matrix", "matrix_to_axis_angle"]


def rodrigues_entries(kx, ky, kz, s, c):
    """Row-major entries of Rodrigues' formula, unit axis (kx, ky, kz), s = sin θ, c = cos θ."""
    v = 1.0 - c
    kxv, kyv, kzv = kx * v, ky * v, kz * v
    xy, xz, yz = kxv * ky, kxv * kz, kyv * kz
    sx, sy, sz = kx * s, ky * s, kz * s
    return [kxv * kx + c, xy - sz, xz + sy,
            xy + sz, kyv * ky + c, yz - sx,
            xz - sy, yz + sx, kzv * kz + c]


def _axis_angle_kernel(backend, comps, degrees):
    """Rodrigues' entries for the axis divided by its norm, then that norm."""
    kx, ky, kz, theta = comps
    # Within atol of unit length (or normalize=True): divide by the norm so the
    # result is orthogonal to rounding error, not to atol.
    norm = backend.norm(kx, ky, kz)
    s, c = backend.sincos(theta, degrees)
    return rodrigues_entries(kx / norm, ky / norm, kz / norm, s, c) + [norm]


def axis_angle_to_matrix(axis, angle, degrees=False, normalize=False, atol=None):
    r"""Rotation by ``angle`` about the unit vector ``axis`` (Rodrigues' formula).

    Craig (2.80), with :math:`c\theta = \cos\theta`, :math:`s\theta = \sin\theta`,
    :math:`v\theta = 1 - \cos\theta`:

    .. math::

        R_K(\theta) = \begin{bmatrix}
        k_x k_x v\theta + c\theta & k_x k_y v\theta - k_z s\theta & k_x k_z v\theta + k_y s\theta \\
        k_x k_y v\theta + k_z s\theta & k_y k_y v\theta + c\theta & k_y k_z v\theta - k_x s\theta \\
        k_x k_z v\theta - k_y s\theta & k_y k_z v\theta + k_x s\theta & k_z k_z v\theta + c\theta
        \end{bmatrix}

    the same matrix as Lynch & Park's :math:`\mathrm{Rot}(\hat\omega, \theta)`
    (§3.2.3).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Unit rotation axis.
    angle : float or array_like, shape (...)
        Rotation angle, radians (degrees if ``degrees=True``); broadcasts
        against ``axis``.
    degrees : bool, optional
    normalize : bool, optional
        Accept any nonzero axis and use ``axis / |axis|``.  By default an axis
        whose norm differs from 1 by more than ``atol`` is an error.
    atol : float or None, optional
        Tolerance on ``|axis| - 1``.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If ``axis`` is zero, or not of unit length (unless ``normalize``).

    Examples
    --------
    >>> axis_angle_to_matrix([0, 0, 1], 90, degrees=True)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    k, _, eps = as_float_items(axis, "axis", (3,))
    theta = as_float_array(angle, "angle")
    if k.shape[:-1] != theta.shape:
        try:
            batch = np.broadcast_shapes(k.shape[:-1], theta.shape)
        except ValueError:
            raise ValueError(f"axis (batch shape {k.shape[:-1]}) and angle (shape {theta.shape}) "
                             "do not broadcast together") from None
        k, theta = np.broadcast_to(k, batch + (3,)), np.broadcast_to(theta, batch)
    checks = ("axis", "a unit vector", "a rotation axis must have a direction",
              check_flag(normalize, "normalize"), check_tolerance(atol, eps=eps))
    return evaluate_on_unit_vectors(_axis_angle_kernel, [(k, (3,)), (theta, ())], (3, 3),
                                    (check_flag(degrees, "degrees"),), checks)


def axis_angle_kernel(backend, r):
    """(kx, ky, kz, θ) from row-major rotation entries; θ in [0, π], axis ẑ at θ = 0."""
    w, x, y, z = quat_from_matrix_kernel(backend, r)
    n = backend.norm(x, y, z)
    theta = 2.0 * backend.atan2(n, w)
    nonzero = n > 0.0
    safe = backend.where(nonzero, n, 1.0)
    kx = backend.where(nonzero, x / safe, 0.0)
    ky = backend.where(nonzero, y / safe, 0.0)
    kz = backend.where(nonzero, z / safe, 1.0)  # the identity: axis ẑ by convention
    return [kx + 0.0, ky + 0.0, kz + 0.0, theta]


def matrix_to_axis_angle(R, degrees=False, atol=None):
    r"""Axis and angle of a rotation matrix, the inverse of :func:`axis_angle_to_matrix`.

    With the unit quaternion :math:`(w, \mathbf v)` of ``R``
    (:func:`rotlib.matrix_to_quat`, ``w ≥ 0``),

    .. math::

        \theta = 2\,\operatorname{atan2}(\|\mathbf v\|, w) \in [0, \pi], \qquad
        \hat k = \mathbf v / \|\mathbf v\|.

    At θ = 0 the axis is ẑ = (0, 0, 1) by convention; at θ = π the axis has
    its largest-magnitude component positive.  The formula in Craig's §2.8,
    :math:`\theta = \arccos((r_{11} + r_{22} + r_{33} - 1)/2)`, gives the same
    angle but loses accuracy near 0 and π.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    degrees : bool, optional
        Return the angle in degrees.
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axis.
    angle : float or ndarray, shape (...)
        In [0, π] (or [0, 180]).

    Examples
    --------
    >>> axis, angle = matrix_to_axis_angle(axis_angle_to_matrix([0, -1, 0], 30, degrees=True),
    ...                                    degrees=True)
    >>> axis, round(float(angle), 12)
    (array([ 0., -1.,  0.]), 30.0)
    """
    out = evaluate_on_rotations(axis_angle_kernel, R, atol, (4,))
    axis, angle = out[..., :3], out[..., 3]
    return axis, (np.rad2deg(angle) if check_flag(degrees, "degrees") else angle)
