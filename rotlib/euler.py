"""Euler angles and fixed angles: all 24 conventions, forward and inverse.

Naming a convention
-------------------
A sequence is three axis letters, with no two neighbours equal: six
Tait-Bryan sequences (three different axes, e.g. ``"ZYX"``) and six proper
Euler sequences (first and last equal, e.g. ``"ZYZ"``).  The case says which
axes the rotations are about, the rule scipy uses:

* UPPERCASE is **intrinsic**: about the current (body, moving) axes, so the
  matrices post-multiply.  ``"ZYX"`` with angles ``(α, β, γ)`` is Craig's
  Z-Y-X Euler angles, :math:`R_{Z'Y'X'}(α, β, γ) = R_Z(α) R_Y(β) R_X(γ)`.
* lowercase is **extrinsic**: about the fixed (space) axes, so the matrices
  pre-multiply.  ``"xyz"`` with angles ``(γ, β, α)`` is Craig's X-Y-Z fixed
  angles, :math:`R_{XYZ}(γ, β, α) = R_Z(α) R_Y(β) R_X(γ)` (Craig (2.63)).

The angles are always given in the order of the letters.  The two examples
above are the same matrix, Craig (2.64): a sequence about fixed axes
equals the reversed sequence about current axes.  Twelve sequences, each
intrinsic or extrinsic, make the 24 conventions.

The inverse
-----------
:func:`matrix_to_euler` returns the middle angle in [-π/2, π/2] (Tait-Bryan)
or [0, π] (proper Euler) and the other two in (-π, π].

Naive inverses (Craig's atan2 formulas, §2.8) take both outer angles from
entries that carry a factor cos β.  Near gimbal lock those entries are tiny and
dominated by rounding, so each outer angle is wrong by O(ε / cos β) and the
rebuilt matrix can be wrong by O(1).  rotlib takes only the *first* angle
from those entries and then solves for the last one from entries of size
O(1), with the first angle's rotation removed (the method of Mike Day,
"Extracting Euler Angles from a Rotation Matrix", Insomniac Games, 2012,
which Eigen's ``eulerAngles`` also uses; Shoemake's ``Eul_FromHMatrix`` in
*Graphics Gems IV* is the plain atan2 formula with a threshold).  Whatever
error the first angle has, the last one compensates it, so the matrix rebuilt
from the angles
matches the input to a few ulps at, near and far from the lock
(``‖R(angles(R)) − R‖_F ≤ 1e-14``, tested).

At the singularity (cos β = 0 for Tait-Bryan, sin β = 0 for proper Euler, to
within a few ulps) only the sum or difference of the outer angles is
determined (Craig §2.8).  rotlib then sets the first angle of the intrinsic
sequence to 0, Craig's choice, so ``"ZYX"`` gives α = 0, γ = γ − α at
β = +90°; for an extrinsic sequence that is its *last* angle.
:func:`is_gimbal_locked` tells callers how close to the lock they are.

How every sequence reduces to two
---------------------------------
For an intrinsic sequence on axes (i, j, k) (k = i for proper Euler), let P be
the signed permutation that maps axis i to x, j to y and the remaining axis to
±z, the sign chosen so that det P = +1.  Conjugating by a rotation maps
rotations to rotations about the mapped axes, so :math:`P R P^T` is
:math:`R_X(a) R_Y(b) R_Z(\\pm c)` or :math:`R_X(a) R_Y(b) R_X(c)`: two
kernels, written out once each, serve all 24 conventions.
"""

import functools
import math
from typing import NamedTuple

import numpy as np

from ._backend import evaluate
from ._validate import as_float_array, check_flag
from .matrix import evaluate_on_rotations

__all__ = ["euler_to_matrix", "matrix_to_euler", "is_gimbal_locked", "EULER_SEQUENCES"]

#: All 24 conventions: 12 intrinsic (uppercase) and 12 extrinsic (lowercase).
EULER_SEQUENCES = tuple(
    s for case in (str.upper, str.lower)
    for s in map(case, ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
                        "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"))
)

# cos β (Tait-Bryan) or sin β (proper) at or below this counts as exactly
# locked: ~8 ulps, so euler_to_matrix at β = 90° (cos = 6e-17 in radians)
# inverts to Craig's form, while snapping the first angle to 0 moves the
# rebuilt matrix by at most this much.
_LOCK_EPS = 8.0 * np.finfo(np.float64).eps


class _Convention(NamedTuple):
    extrinsic: bool
    proper: bool
    sign: float          # det of the plain axis permutation, ±1
    dest: tuple          # flat index in R of each flat entry of P R P^T
    flip: tuple          # True where that entry changes sign


def _sequence(seq, name="seq"):
    """Validate ``seq`` and return its (cached) :class:`_Convention`."""
    if not isinstance(seq, str):
        raise ValueError(f"{name} must be a string of three axis letters such as 'ZYX' "
                         f"(intrinsic) or 'xyz' (extrinsic); got {seq!r}")
    return _parse_sequence(seq, name)


@functools.lru_cache(maxsize=None)
def _parse_sequence(seq, name):
    hint = "such as 'ZYX' (intrinsic, body axes) or 'xyz' (extrinsic, fixed axes)"
    if len(seq) != 3 or any(ch not in "xyzXYZ" for ch in seq):
        raise ValueError(f"{name} must be three of the letters x, y, z, {hint}; got {seq!r}")
    if not (seq.isupper() or seq.islower()):
        raise ValueError(f"{name} mixes cases in {seq!r}: use all uppercase for intrinsic "
                         "(current-axis) rotations or all lowercase for extrinsic "
                         "(fixed-axis) rotations")
    if seq[0].lower() == seq[1].lower() or seq[1].lower() == seq[2].lower():
        raise ValueError(f"{name} {seq!r} has two consecutive rotations about the same axis, "
                         "which merge into one: neighbouring letters must differ")
    extrinsic = seq.islower()
    axes = ["xyz".index(ch) for ch in seq.lower()]
    if extrinsic:  # about fixed axes = the reversed sequence about current axes
        axes.reverse()
    i, j = axes[0], axes[1]
    k = 3 - i - j
    sign = 1.0 if j == (i + 1) % 3 else -1.0
    perm, signs = (i, j, k), (1.0, 1.0, sign)
    dest = tuple(3 * perm[m] + perm[n] for m in range(3) for n in range(3))
    flip = tuple(signs[m] * signs[n] < 0 for m in range(3) for n in range(3))
    return _Convention(extrinsic, axes[2] == axes[0], sign, dest, flip)


def _tait_bryan_xyz(sa, ca, sb, cb, sc, cc):
    """Row-major entries of R_X(a) R_Y(b) R_Z(c)."""
    return [cb * cc, -cb * sc, sb,
            sa * sb * cc + ca * sc, ca * cc - sa * sb * sc, -sa * cb,
            sa * sc - ca * sb * cc, ca * sb * sc + sa * cc, ca * cb]


def _proper_xyx(sa, ca, sb, cb, sc, cc):
    """Row-major entries of R_X(a) R_Y(b) R_X(c)."""
    return [cb, sb * sc, sb * cc,
            sa * sb, ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc,
            -ca * sb, sa * cc + ca * cb * sc, ca * cb * cc - sa * sc]


def _forward_kernel(backend, angles, conv, degrees):
    a1, a2, a3 = angles
    if conv.extrinsic:
        a1, a3 = a3, a1
    sa, ca = backend.sincos(a1, degrees)
    sb, cb = backend.sincos(a2, degrees)
    sc, cc = backend.sincos(a3, degrees)
    if conv.proper:
        m = _proper_xyx(sa, ca, sb, cb, sc, cc)
    else:
        m = _tait_bryan_xyz(sa, ca, sb, cb, conv.sign * sc, cc)
    entries = [None] * 9
    for src, (dst, flip) in enumerate(zip(conv.dest, conv.flip)):
        entries[dst] = -m[src] if flip else m[src]
    return entries


def euler_to_matrix(angles, seq, degrees=False):
    r"""Rotation matrix from Euler or fixed angles, any of the 24 conventions.

    For an intrinsic sequence ``"IJK"`` and angles ``(a1, a2, a3)``,

    .. math:: R = R_I(a_1)\, R_J(a_2)\, R_K(a_3)

    (rotations about current axes post-multiply); for an extrinsic sequence
    ``"ijk"``, :math:`R = R_k(a_3) R_j(a_2) R_i(a_1)` (about fixed axes,
    pre-multiply).  Craig's Z-Y-X Euler angles ``euler_to_matrix([α, β, γ],
    "ZYX")`` and X-Y-Z fixed angles ``euler_to_matrix([γ, β, α], "xyz")``
    both give Craig (2.64):

    .. math::

        \begin{bmatrix}
        c\alpha c\beta & c\alpha s\beta s\gamma - s\alpha c\gamma & c\alpha s\beta c\gamma + s\alpha s\gamma \\
        s\alpha c\beta & s\alpha s\beta s\gamma + c\alpha c\gamma & s\alpha s\beta c\gamma - c\alpha s\gamma \\
        -s\beta & c\beta s\gamma & c\beta c\gamma
        \end{bmatrix}

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles, in the order of the letters of ``seq``.
    seq : str
        Three axis letters; uppercase = intrinsic, lowercase = extrinsic
        (see the module notes).  Neighbouring letters must differ.
    degrees : bool, optional
        Angles in degrees (multiples of 90° then give exact 0 and ±1).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        If ``seq`` is not a valid sequence or ``angles`` is not (..., 3) and finite.

    Examples
    --------
    >>> euler_to_matrix([90, 0, 0], "ZYX", degrees=True)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    conv = _sequence(seq)
    a = as_float_array(angles, "angles", (3,))
    return evaluate(_forward_kernel, [(a, (3,))], (3, 3), args=(conv, check_flag(degrees, "degrees")))


def _canonical(r, conv):
    """Row-major entries of P R P^T (module notes) from those of R."""
    return [-r[dst] if flip else r[dst] for dst, flip in zip(conv.dest, conv.flip)]


def _first_angle_pair(m, proper):
    """(sin-like, cos-like) entries that fix the first angle: cβ (sin a, cos a) or sβ (...)."""
    return (m[3], -m[6]) if proper else (-m[5], m[8])


def _lock_measure(backend, m, proper):
    """cos β (Tait-Bryan) or sin β (proper), computed from the canonical entries.

    A plain square root, not hypot (5x slower): entries small enough to
    underflow when squared (< 1e-154) are far inside the lock band anyway.
    """
    y, x = _first_angle_pair(m, proper)
    return backend.sqrt(y * y + x * x)


def _inverse_kernel(backend, r, conv):
    m = _canonical(r, conv)
    y, x = _first_angle_pair(m, conv.proper)
    h = _lock_measure(backend, m, conv.proper)
    locked = h <= _LOCK_EPS
    # The first angle a = atan2(y, x), and its sine and cosine without trig.
    safe = backend.where(locked, 1.0, h)
    sa = backend.where(locked, 0.0, y / safe)
    ca = backend.where(locked, 1.0, x / safe)
    a = backend.where(locked, 0.0, backend.atan2(y, x))
    if conv.proper:
        b = backend.atan2(h, m[0])
        c = backend.atan2(-(ca * m[5] + sa * m[8]), ca * m[4] + sa * m[7])
    else:
        b = backend.atan2(m[2], h)
        c = conv.sign * backend.atan2(ca * m[3] + sa * m[6], ca * m[4] + sa * m[7])
    # atan2 can return -π (for a -0.0 argument, or after the sign above);
    # the documented range is (-π, π].
    a = backend.where(a == -math.pi, math.pi, a) + 0.0
    c = backend.where(c == -math.pi, math.pi, c) + 0.0
    return [c, b, a] if conv.extrinsic else [a, b, c]


def lock_limit(tol, degrees):
    """sin(``tol``), the largest cos β (Tait-Bryan) or sin β (proper) within ``tol`` of the lock."""
    tol = float(as_float_array(tol, "tol"))
    if tol < 0:
        raise ValueError(f"tol must be >= 0; got {tol}")
    return math.sin(min(math.radians(tol) if check_flag(degrees, "degrees") else tol, math.pi / 2))


def _lock_kernel(backend, r, conv, limit):
    return [_lock_measure(backend, _canonical(r, conv), conv.proper) <= limit]


def matrix_to_euler(R, seq, degrees=False, atol=None):
    r"""Euler or fixed angles of a rotation matrix, any of the 24 conventions.

    The inverse of :func:`euler_to_matrix`.  For Craig's Z-Y-X Euler angles
    (§2.8) the textbook formulas are

    .. math::

        \beta = \operatorname{atan2}\!\left(-r_{31}, \sqrt{r_{11}^2 + r_{21}^2}\right),\quad
        \alpha = \operatorname{atan2}(r_{21}/c\beta,\ r_{11}/c\beta),\quad
        \gamma = \operatorname{atan2}(r_{32}/c\beta,\ r_{33}/c\beta).

    rotlib computes β and α this way (without the needless division) but
    then takes γ from entries of size O(1) with α's rotation removed, which is
    what keeps the result exact near β = ±90° (module notes).  atan2, not
    atan, because it sees the signs of both arguments and so the quadrant.

    At gimbal lock, where only γ − α (β = +90°) or γ + α (β = −90°) is
    determined, the first angle of the intrinsic sequence is set to 0.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    seq : str
        The convention, as in :func:`euler_to_matrix`.
    degrees : bool, optional
        Return degrees instead of radians.
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    ndarray, shape (..., 3)
        Angles in the order of ``seq``: the middle one in [-π/2, π/2]
        (Tait-Bryan) or [0, π] (proper Euler), the others in (-π, π].

    Raises
    ------
    NotARotationError
        If ``R`` is not a rotation matrix (the message says why).
    ValueError
        If ``seq`` is invalid.

    Examples
    --------
    >>> R = euler_to_matrix([30, 90, 50], "ZYX", degrees=True)   # gimbal lock
    >>> matrix_to_euler(R, "ZYX", degrees=True)
    array([ 0., 90., 20.])
    """
    conv = _sequence(seq)
    angles = evaluate_on_rotations(_inverse_kernel, R, atol, (3,), args=(conv,))
    return np.rad2deg(angles) if check_flag(degrees, "degrees") else angles


def is_gimbal_locked(R, seq, tol=1e-6, degrees=False, atol=None):
    r"""Whether ``R`` is within ``tol`` of gimbal lock for the convention ``seq``.

    The lock is where the first and third rotation axes line up: the middle
    angle β is ±90° for a Tait-Bryan sequence, 0 or 180° for a proper Euler
    sequence.  There only their sum or difference is determined (Craig §2.8),
    and near it an error ε in ``R`` moves each of them by about ε / d, where
    d is the distance from the lock.  :func:`matrix_to_euler` stays exact
    either way; use this to decide whether the individual outer angles mean
    anything.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    seq : str
        The convention, as in :func:`euler_to_matrix`.
    tol : float, optional
        Distance of β from the singular value, radians (degrees if
        ``degrees=True``).
    degrees : bool, optional
    atol : float or None, optional
        Tolerance for checking that ``R`` is a rotation.
        None (the default) follows the dtype: 1e-6 for float64 and float32.

    Returns
    -------
    bool or ndarray of bool, shape (...)

    Examples
    --------
    >>> is_gimbal_locked(euler_to_matrix([10, 89.9, 20], "ZYX", degrees=True), "ZYX",
    ...                  tol=0.5, degrees=True)
    True
    """
    conv = _sequence(seq)
    limit = lock_limit(tol, degrees)
    return evaluate_on_rotations(_lock_kernel, R, atol, (), args=(conv, limit), dtype=bool)
