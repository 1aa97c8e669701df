"""Shared inputs for the rotlib tests: random rotations, the accuracy sets, helpers."""

import numpy as np
from hypothesis import strategies as st

import rotlib as rl

#: The accuracy bar of the library: ‖R(params(R)) − R‖_F for every input set.
BACKWARD_TOL = 1e-14

#: Distances from a singularity: 1e-1, 1e-2, ..., 1e-15 and 0.
DISTANCES = [10.0 ** -k for k in range(1, 16)] + [0.0]


def frobenius(a, b):
    """‖a − b‖_F over the last two axes."""
    return np.linalg.norm(np.asarray(a) - np.asarray(b), axis=(-2, -1))


def random_rotations(rng, n):
    """n rotations, uniformly distributed (from normalised Gaussian quaternions)."""
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return rl.quat_to_matrix(q)


def with_noise(R, rng, eps=1e-14):
    """R with entries perturbed by ~eps and projected back onto SO(3)."""
    return rl.nearest_rotation(R + eps * rng.standard_normal(R.shape))


def is_proper(seq):
    return seq[0].lower() == seq[2].lower()


def lock_angles(seq, rng, n, d, lock):
    """n angle triples for ``seq`` whose middle angle is at distance d from a lock.

    ``lock`` is +1 or -1: β = ±90° (Tait-Bryan) or β = 0 / π (proper Euler).
    """
    angles = rng.uniform(-np.pi, np.pi, (n, 3))
    if is_proper(seq):
        angles[:, 1] = d if lock > 0 else np.pi - d
    else:
        angles[:, 1] = lock * (np.pi / 2 - d)
    return angles


@st.composite
def rotations(draw):
    """A hypothesis strategy for one rotation matrix (any, incl. near-degenerate axes)."""
    q = np.array(draw(st.lists(st.floats(-1, 1, allow_nan=False), min_size=4, max_size=4)))
    if np.linalg.norm(q) < 1e-3:
        q = np.array([1.0, 0.0, 0.0, 0.0])
    return rl.quat_to_matrix(q / np.linalg.norm(q))


angles_rad = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)


def near_zero_or_pi(rng, target, noise, n=50):
    """Batches of rotations at angle d or π − d (``target`` "zero" or "pi") for every d
    in :data:`DISTANCES`, about random axes, optionally with projected noise."""
    for d in DISTANCES:
        k = rng.standard_normal((n, 3))
        k /= np.linalg.norm(k, axis=1, keepdims=True)
        R = rl.axis_angle_to_matrix(k, d if target == "zero" else np.pi - d)
        yield with_noise(R, rng) if noise else R
