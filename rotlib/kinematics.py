r"""Angular velocity: Euler-angle rates, and integrating ω over a step.

Both :math:`\dot R R^T` and :math:`R^T \dot R` are skew-symmetric (Lynch & Park
§3.2.2):

.. math:: \dot R = [\omega_s]\, R = R\, [\omega_b], \qquad \omega_s = R\, \omega_b,

with ``ω_s`` the angular velocity in space (fixed) coordinates, ``ω_b`` in
body coordinates and ``[·]`` the hat map :func:`rotlib.skew`.

Euler-angle rates
-----------------
For an intrinsic sequence ``"IJK"``, :math:`R = R_I(a_1) R_J(a_2) R_K(a_3)`,
each rate turns the frame about its own axis as it stands after the rotations
before it, so

.. math::

    \omega_s &= \dot a_1\, \hat e_I + \dot a_2\, R_I(a_1)\, \hat e_J
               + \dot a_3\, R_I(a_1) R_J(a_2)\, \hat e_K, \\
    \omega_b &= R^T \omega_s = \dot a_1\, R_K(a_3)^T R_J(a_2)^T \hat e_I
               + \dot a_2\, R_K(a_3)^T \hat e_J + \dot a_3\, \hat e_K,

that is :math:`\omega = E(a)\, \dot a` with a 3x3 matrix ``E`` whose columns
are those three axes (Lynch & Park §3.2.2 for ω; the derivation is the
chain rule on the product, as in Diebel, *Representing Attitude*, 2006).  An
extrinsic sequence ``"ijk"`` is the intrinsic ``"KJI"`` with the angles
reversed (Craig (2.64)), so the same formula serves all 24 conventions.

``det E = ±cos a_2`` (Tait-Bryan) or ``±sin a_2`` (proper Euler): ``E`` loses
rank exactly at gimbal lock, where the first and third axes line up.  There
no rates produce an ω along the missing direction, and a finite ω needs
unbounded rates; :func:`angular_velocity_to_euler_rates` refuses within
``tol`` of the lock instead of returning huge numbers.

Internally each sequence is reduced to ``X-Y-Z`` or ``X-Y-X`` by the signed
axis permutation of :mod:`rotlib.euler`, so four closed forms (space and body
for each) cover every convention, forward and inverse.

Integration
-----------
For ω constant over a step Δt (in either frame: constant ω_s keeps ω_b
constant too, since :math:`\exp([\omega]t)\,\omega = \omega`),
:math:`R(t + Δt) = \exp([\omega_s] Δt)\, R(t) = R(t) \exp([\omega_b] Δt)`
exactly (MR (3.51) and MR Prop. 3.11), the update
:func:`integrate_angular_velocity` performs with :func:`rotlib.rotvec_to_matrix`.
Unlike Euler's step ``R + \dot R Δt``, it stays on SO(3) to rounding.
"""

import functools

import numpy as np

from ._backend import broadcast_batches, evaluate
from ._validate import any_true, as_float_array, at_first, first_value
from .euler import _sequence, lock_limit
from .exponential import rotvec_to_matrix
from .matrix import check_rotation_matrix

__all__ = ["euler_rate_matrix", "euler_rates_to_angular_velocity",
           "angular_velocity_to_euler_rates", "integrate_angular_velocity"]

_FRAMES = ("space", "body")


def _frame(frame):
    if not isinstance(frame, str) or frame not in _FRAMES:
        raise ValueError(f"frame must be 'space' (ω in fixed coordinates, ω_s) or 'body' "
                         f"(ω in the moving frame's coordinates, ω_b); got {frame!r}")
    return frame == "body"


@functools.lru_cache(maxsize=None)
def _axes(conv):
    """P of :mod:`rotlib.euler` as (perm, signs): row m is signs[m] e_perm[m]."""
    perm = tuple(conv.dest[4 * m] // 4 for m in range(3))
    return perm, (1.0, 1.0, conv.sign)


def _sincos3(backend, a1, a2, a3, degrees):
    return (*backend.sincos(a1, degrees), *backend.sincos(a2, degrees),
            *backend.sincos(a3, degrees))


def _rates_to_omega_kernel(backend, comps, conv, body, degrees):
    a1, a2, a3, r1, r2, r3 = comps
    if conv.extrinsic:  # "ijk" (a1, a2, a3) is the intrinsic "KJI" (a3, a2, a1)
        a1, a3, r1, r3 = a3, a1, r3, r1
    sa, ca, sb, cb, sc, cc = _sincos3(backend, a1, a2, a3, degrees)
    s = conv.sign
    # ω in the canonical axes, E's columns as in the module notes for
    # R_X(a) R_Y(b) R_Z(s c) (Tait-Bryan) or R_X(a) R_Y(b) R_X(c) (proper).
    if conv.proper and body:
        w = [cb * r1 + r3, sc * sb * r1 + cc * r2, cc * sb * r1 - sc * r2]
    elif conv.proper:
        w = [r1 + cb * r3, ca * r2 + sa * sb * r3, sa * r2 - ca * sb * r3]
    elif body:
        w = [cc * cb * r1 + s * sc * r2, cc * r2 - s * sc * cb * r1, sb * r1 + s * r3]
    else:
        w = [r1 + s * sb * r3, ca * r2 - s * sa * cb * r3, sa * r2 + s * ca * cb * r3]
    perm, signs = _axes(conv)
    out = [None] * 3
    for m in range(3):  # back to the sequence's own axes: ω = P^T ω_canonical
        out[perm[m]] = signs[m] * w[m]
    return out


def _rate_matrix_kernel(backend, comps, conv, body, degrees):
    columns = [_rates_to_omega_kernel(backend, list(comps) + unit, conv, body, degrees)
               for unit in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])]
    return [columns[j][i] for i in range(3) for j in range(3)]


def _omega_to_rates_kernel(backend, comps, conv, body, degrees):
    a1, a2, a3, *omega = comps
    if conv.extrinsic:
        a1, a3 = a3, a1
    perm, signs = _axes(conv)
    w0, w1, w2 = (signs[m] * omega[perm[m]] for m in range(3))
    sa, ca, sb, cb, sc, cc = _sincos3(backend, a1, a2, a3, degrees)
    s = conv.sign
    # E's inverse in closed form; the lock measure |det E| = |cos b| or |sin b|
    # is returned too, and any item within tol of 0 is rejected by the caller
    # (the division by a safe 1 there only keeps the scalar backend from raising).
    if conv.proper:
        lock = abs(sb)
        d = backend.where(sb == 0.0, 1.0, sb)
        if body:
            r1 = (sc * w1 + cc * w2) / d
            r2, r3 = cc * w1 - sc * w2, w0 - cb * r1
        else:
            r3 = (sa * w1 - ca * w2) / d
            r1, r2 = w0 - cb * r3, ca * w1 + sa * w2
    else:
        lock = abs(cb)
        d = backend.where(cb == 0.0, 1.0, cb)
        if body:
            r1 = (cc * w0 - s * sc * w1) / d
            r2, r3 = s * sc * w0 + cc * w1, s * (w2 - sb * r1)
        else:
            r3 = s * (ca * w2 - sa * w1) / d
            r1, r2 = w0 - s * sb * r3, ca * w1 + sa * w2
    rates = [r3, r2, r1] if conv.extrinsic else [r1, r2, r3]
    return rates + [lock]


def _angles_and(angles, other, other_name):
    a = as_float_array(angles, "angles", (3,))
    b = as_float_array(other, other_name, (3,))
    return broadcast_batches([("angles", a, (3,)), (other_name, b, (3,))])


def euler_rate_matrix(angles, seq, frame="space", degrees=False):
    r"""The matrix ``E(angles)`` with :math:`\omega = E\,\dot a`, any of the 24 conventions.

    Its columns are the unit axes about which the three rates turn the frame,
    in space or body coordinates (module notes).  For Craig's Z-Y-X angles
    ``(α, β, γ)`` (``seq="ZYX"``):

    .. math::

        E_s = \begin{bmatrix} 0 & -s\alpha & c\alpha c\beta \\ 0 & c\alpha & s\alpha c\beta \\
                              1 & 0 & -s\beta \end{bmatrix}, \qquad
        E_b = \begin{bmatrix} -s\beta & 0 & 1 \\ c\beta s\gamma & c\gamma & 0 \\
                              c\beta c\gamma & -s\gamma & 0 \end{bmatrix},

    the second being the aerospace kinematic equation for 3-2-1 angles
    (yaw, pitch, roll: :math:`(p, q, r) = E_b (\dot\psi, \dot\theta, \dot\phi)`).
    Both lose rank at β = ±90°.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in the order of the letters of ``seq``.
    seq : str
        The convention, as in :func:`rotlib.euler_to_matrix`.
    frame : {'space', 'body'}, optional
        ω in fixed coordinates (``ω_s``) or in the rotated frame's (``ω_b``).
    degrees : bool, optional
        Angles in degrees.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> euler_rate_matrix([0, 90, 0], "ZYX", frame="body", degrees=True)   # rank 2
    array([[-1.,  0.,  1.],
           [ 0.,  1.,  0.],
           [ 0.,  0.,  0.]])
    """
    conv, body = _sequence(seq), _frame(frame)
    a = as_float_array(angles, "angles", (3,))
    return evaluate(_rate_matrix_kernel, [(a, (3,))], (3, 3), args=(conv, body, degrees))


def euler_rates_to_angular_velocity(angles, rates, seq, frame="space", degrees=False):
    r"""Angular velocity :math:`\omega = E(a)\,\dot a` from Euler-angle rates, any convention.

    ``E`` is :func:`euler_rate_matrix` (its formula and sources there):
    ``ω_s`` satisfies :math:`\dot R R^T = [\omega_s]`, ``ω_b``
    :math:`R^T \dot R = [\omega_b]` (Lynch & Park §3.2.2), for
    ``R = euler_to_matrix(angles, seq)``.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in the order of the letters of ``seq``.
    rates : array_like, shape (..., 3)
        Their time derivatives, in the same order; batch shapes broadcast.
    seq : str
        The convention, as in :func:`rotlib.euler_to_matrix`.
    frame : {'space', 'body'}, optional
    degrees : bool, optional
        Angles in degrees.  ``E`` is dimensionless, so ω comes out in the
        unit of the rates (degrees per second in, degrees per second out).

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    Yaw and pitch rates of 3-2-1 angles, seen in the body frame (p, q, r):

    >>> euler_rates_to_angular_velocity([0, 30, 0], [10, 5, 0], "ZYX", frame="body",
    ...                                 degrees=True).round(6)
    array([-5.      ,  5.      ,  8.660254])
    """
    conv, body = _sequence(seq), _frame(frame)
    a, r = _angles_and(angles, rates, "rates")
    return evaluate(_rates_to_omega_kernel, [(a, (3,)), (r, (3,))], (3,),
                    args=(conv, body, degrees))


def _lock_name(conv):
    if conv.proper:
        return "0 or 180° (0 or π): sin of the middle angle vanishes"
    return "±90° (±π/2): cos of the middle angle vanishes"


def angular_velocity_to_euler_rates(angles, omega, seq, frame="space", degrees=False, tol=1e-6):
    r"""Euler-angle rates :math:`\dot a = E(a)^{-1} \omega` that produce the angular velocity ω.

    The inverse of :func:`euler_rates_to_angular_velocity`, in closed form
    (``det E = ±cos a_2`` for Tait-Bryan, ``±sin a_2`` for proper Euler
    sequences).  For Craig's Z-Y-X angles in the body frame, the aerospace
    kinematic equation for 3-2-1 angles:

    .. math::

        \begin{bmatrix}\dot\alpha \\ \dot\beta \\ \dot\gamma\end{bmatrix}
        = \frac{1}{c\beta}\begin{bmatrix} 0 & s\gamma & c\gamma \\
                                          0 & c\gamma c\beta & -s\gamma c\beta \\
                                          c\beta & s\gamma s\beta & c\gamma s\beta
        \end{bmatrix} \omega_b.

    Near the rate singularity (gimbal lock) the rates grow like 1/d at a
    distance d from it, and at it most ω cannot be produced at all.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in the order of the letters of ``seq``.
    omega : array_like, shape (..., 3)
        Angular velocity, in space or body coordinates; batch shapes broadcast.
    seq : str
        The convention, as in :func:`rotlib.euler_to_matrix`.
    frame : {'space', 'body'}, optional
        The coordinates ``omega`` is given in.
    degrees : bool, optional
        Angles (and ``tol``) in degrees; the rates come out in ω's unit.
    tol : float, optional
        Refuse middle angles within ``tol`` of the lock (radians, or degrees
        with ``degrees=True``); the rates there exceed about ``|ω| / tol``.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If the middle angle is within ``tol`` of the lock (±90° for a
        Tait-Bryan sequence, 0 or 180° for a proper Euler sequence); the
        message names the lock, the angle and, for a batch, its index.

    Examples
    --------
    A yaw rate of 1 in the body frame, 0.1° from the lock, takes rates of
    about 1 / sin 0.1° = 573 on both outer angles:

    >>> angular_velocity_to_euler_rates([0, 89.9, 0], [0, 0, 1], "ZYX", frame="body",
    ...                                 degrees=True).round(6)
    array([572.958086,   0.      , 572.957213])
    """
    conv, body = _sequence(seq), _frame(frame)
    limit = lock_limit(tol, degrees)
    a, w = _angles_and(angles, omega, "omega")
    rates, lock = evaluate(_omega_to_rates_kernel, [(a, (3,)), (w, (3,))], (3,),
                           args=(conv, body, degrees), extra=[((), np.float64)])
    locked = lock <= limit
    if any_true(locked):
        middle = first_value(a[..., 1], locked)
        unit = "°" if degrees else " rad"
        raise ValueError(
            f"angles{at_first(locked)} are at the rate singularity of {seq!r} (gimbal lock: the "
            f"first and third axes line up): the middle angle {middle:.12g}{unit} is within "
            f"tol={tol:g}{unit} of {_lock_name(conv)}, so E(angles) is (nearly) singular and "
            "the rates grow like |ω| / (distance to the lock); use another sequence or a "
            "quaternion there, or, near but not at the lock, a smaller tol")
    return rates


def integrate_angular_velocity(R, omega, dt, frame="space", degrees=False, atol=None):
    r"""The rotation after turning at constant angular velocity ω for a time ``dt``, exactly.

    .. math::

        R(t + \Delta t) = \exp([\omega_s]\,\Delta t)\, R(t) \quad\text{(space)}, \qquad
        R(t + \Delta t) = R(t)\, \exp([\omega_b]\,\Delta t) \quad\text{(body)},

    the solution of :math:`\dot R = [\omega_s] R = R [\omega_b]` (Lynch & Park
    §3.2.2 and MR (3.51)), with the exponential by Rodrigues' formula
    (:func:`rotlib.rotvec_to_matrix`).  The result is a rotation to rounding,
    whatever the step; the naive update ``R + [ω_s] R Δt`` is not.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation at the start of the step.
    omega : array_like, shape (..., 3)
        Angular velocity, in space or body coordinates (see ``frame``).
    dt : float or array_like, shape (...)
        The step; batch shapes of ``R``, ``omega`` and ``dt`` broadcast.
    frame : {'space', 'body'}, optional
    degrees : bool, optional
        ω in degrees per unit time.
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype, as in :func:`rotlib.is_rotation_matrix`.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    NotARotationError
        If ``R`` is not a rotation matrix.
    ValueError
        If ``omega`` or ``dt`` is not finite, of the wrong shape, or the batch
        shapes do not broadcast.

    Examples
    --------
    A quarter turn about space z, in one step:

    >>> integrate_angular_velocity(np.eye(3), [0, 0, 90], 1.0, degrees=True)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    body = _frame(frame)
    R = check_rotation_matrix(R, atol)
    w = as_float_array(omega, "omega", (3,))
    t = as_float_array(dt, "dt")
    R, w, t = broadcast_batches([("R", R, (3, 3)), ("omega", w, (3,)), ("dt", t, ())])
    step = rotvec_to_matrix(w * t[..., None], degrees=degrees)
    return np.matmul(R, step) if body else np.matmul(step, R)
