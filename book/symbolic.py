"""Symbolic elementary rotations, for the derivations in the book (sympy).

The active matrices of Craig (2.63) and Lynch & Park's ``Rot(x̂, θ)``,
``Rot(ŷ, θ)``, ``Rot(ẑ, θ)``, with sympy entries, so a chapter can multiply
a sequence out exactly (Craig (2.64) and Craig (2.80)) and then check the result
numerically against rotlib, which computes the same matrices in floating point.
"""

import sympy as sp

__all__ = ["rot_x", "rot_y", "rot_z", "shorthand"]


def rot_x(t):
    """Active rotation by the sympy expression ``t`` about x, as a ``sympy.Matrix``."""
    return sp.Matrix([[1, 0, 0], [0, sp.cos(t), -sp.sin(t)], [0, sp.sin(t), sp.cos(t)]])


def rot_y(t):
    """Active rotation by the sympy expression ``t`` about y, as a ``sympy.Matrix``."""
    return sp.Matrix([[sp.cos(t), 0, sp.sin(t)], [0, 1, 0], [-sp.sin(t), 0, sp.cos(t)]])


def rot_z(t):
    """Active rotation by the sympy expression ``t`` about z, as a ``sympy.Matrix``."""
    return sp.Matrix([[sp.cos(t), -sp.sin(t), 0], [sp.sin(t), sp.cos(t), 0], [0, 0, 1]])


def shorthand(M):
    """``M`` in Craig's shorthand, for display: cos α becomes c_α, sin α becomes s_α.

    Only sines and cosines of single symbols are replaced, so a result like
    sin(α - γ) stays as it is.
    """
    replacements = {}
    for symbol in M.free_symbols:
        replacements[sp.cos(symbol)] = sp.Symbol(f"c_{symbol.name}")
        replacements[sp.sin(symbol)] = sp.Symbol(f"s_{symbol.name}")
    return M.subs(replacements)
