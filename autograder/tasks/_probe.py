"""The probes: the only code of a check that runs beside the student's code.

A probe calls the student's function on each case and turns what comes back
into JSON data.  It judges nothing.  While it runs, the rotlib functions that
do what the task asks the student to write are replaced by *tripwires*: a
student function that calls one gets ``{"forbidden": name}`` for that case,
and the judge gives no points for it (the grader also scans the solution
source and disables those functions in its sandbox; this is the notebook's
own line of defence, so a student learns it before handing in).
"""

import sys
import warnings
from contextlib import contextmanager

import numpy as np

import rotlib

from ..checks import describe_error, to_data

__all__ = ["ForbiddenCall", "tripwires", "call_each", "decode"]


class ForbiddenCall(Exception):
    """Raised by a tripwire: the student's code called a forbidden rotlib function."""


def _tripwire(name, original, calls):
    def tripwire(*args, **kwargs):
        # rotlib's own functions call each other; only a call from outside counts.
        caller = sys._getframe(1).f_globals.get("__name__", "")
        if caller == "rotlib" or caller.startswith("rotlib."):
            return original(*args, **kwargs)
        calls.append(name)
        raise ForbiddenCall(f"rotlib.{name} does what this task asks you to write")
    return tripwire


def _namespaces(functions):
    """The global namespaces the student's functions look names up in."""
    spaces = {}
    for f in functions:
        space = getattr(f, "__globals__", None)
        if isinstance(space, dict):
            spaces[id(space)] = space
    return list(spaces.values())


@contextmanager
def tripwires(names, functions):
    """Replace the rotlib functions ``names`` by tripwires while the block runs.

    They are replaced in :mod:`rotlib`, in the rotlib module that defines
    each, and wherever the student's ``functions`` bound them by name
    (``from rotlib import matrix_to_euler``).  Yields the list the tripwires
    append the names of called functions to.
    """
    calls = []
    patched = []
    spaces = _namespaces(functions)
    try:
        for name in names:
            original = getattr(rotlib, name, None)
            if original is None:  # already taken away (a grader's sandbox may do that)
                continue
            wire = _tripwire(name, original, calls)
            home = sys.modules.get(getattr(original, "__module__", None) or "")
            modules = [rotlib] + ([home] if home is not None and home is not rotlib
                                  and home.__name__.startswith("rotlib.") else [])
            for module in modules:
                patched.append((module, name, original))
                setattr(module, name, wire)
            for space in spaces:
                for key in [k for k, v in space.items() if v is original]:
                    patched.append((space, key, original))
                    space[key] = wire
        yield calls
    finally:
        for home, key, original in reversed(patched):
            if isinstance(home, dict):
                home[key] = original
            else:
                setattr(home, key, original)


def decode(arg):
    """A case argument as the student's function receives it: lists become float arrays."""
    if isinstance(arg, list):
        return np.array(arg, dtype=np.float64)
    return arg


def call_each(function, cases, forbidden=(), functions=()):
    """Call ``function(*case["args"])`` for each case; the answers as JSON data.

    Parameters
    ----------
    function : callable
        The student's function.
    cases : list of dict
        Each with ``"args"``, a list of JSON arguments (see :func:`decode`).
    forbidden : tuple of str
        rotlib functions replaced by tripwires meanwhile.
    functions : tuple of callables
        Further student functions whose globals may bind forbidden names.

    Returns
    -------
    list
        One answer per case: the return value as data, ``{"error": ...}`` if
        the function raised, ``{"forbidden": name}`` if it called a
        forbidden function.
    """
    if not callable(function):
        return [{"error": f"TypeError: expected a function, got a {type(function).__name__}"}
                for _ in cases]
    answers = []
    # Warnings from the student's arithmetic (0/0 at a singularity) would go to
    # stderr, and nbgrader gives 0 to a test cell that writes there.
    with warnings.catch_warnings(), np.errstate(all="ignore"), \
            tripwires(forbidden, (function, *functions)) as calls:
        warnings.simplefilter("ignore")
        for case in cases:
            before = len(calls)
            try:
                answer = to_data(function(*[decode(a) for a in case["args"]]))
            except Exception as exc:  # the student's code may raise anything
                answer = {"error": describe_error(exc)}
            if len(calls) > before:
                answer = {"forbidden": calls[before]}
            answers.append(answer)
    return answers
