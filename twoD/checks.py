"""Argument checks shared by the package: one way to say what a value must be.

Every function returns the value in its canonical type, or raises ValueError naming the argument,
the value given and what was expected. A number is a Python or numpy int or float (a bool is not,
nor a string, a complex number or a one-element array); a number must be finite.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

_REAL = (int, float, np.integer, np.floating)
_BOOL = (bool, np.bool_)


def is_real(value) -> bool:
    """Whether ``value`` is a finite real number (not a bool)."""
    return isinstance(value, _REAL) and not isinstance(value, _BOOL) and math.isfinite(float(value))


def number(
    value, name: str, expected: str = "a finite number", ok: Callable[[float], bool] | None = None
) -> float:
    """``value`` as a float when it is a finite real number and ``ok(value)`` holds; else
    ValueError '{name} must be {expected}, got {value!r}'."""
    if not is_real(value) or (ok is not None and not ok(float(value))):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return float(value)


def positive(value, name: str, expected: str = "a positive number") -> float:
    """``value`` as a float > 0 (``number``)."""
    return number(value, name, expected, lambda v: v > 0)


def non_negative(value, name: str, expected: str = "a non-negative number") -> float:
    """``value`` as a float >= 0 (``number``)."""
    return number(value, name, expected, lambda v: v >= 0)


def probability(value, name: str) -> float:
    """``value`` as a float in [0, 1] (``number``)."""
    return number(value, name, "a probability in [0, 1]", lambda v: 0 <= v <= 1)


def integer(value, name: str, minimum: int | None = None, expected: str | None = None) -> int:
    """``value`` as an int when it is a Python or numpy integer (not a bool) >= ``minimum``;
    else ValueError '{name} must be {expected}, got {value!r}'."""
    if expected is None:
        expected = "an integer" if minimum is None else f"an integer >= {minimum}"
    whole = isinstance(value, (int, np.integer)) and not isinstance(value, _BOOL)
    if not whole or (minimum is not None and value < minimum):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return int(value)


def positive_int(value, name: str) -> int:
    """``value`` as an int >= 1 (``integer``)."""
    return integer(value, name, 1, "a positive integer")


def _holds_bool(value) -> bool:
    """Whether a (nested) list or tuple holds a bool (numpy would read True as 1)."""
    if isinstance(value, (list, tuple)):
        return any(_holds_bool(v) for v in value)
    return isinstance(value, _BOOL)


def vector(value, name: str, length: int | None = None) -> np.ndarray:
    """``value`` as a finite float vector (of ``length`` entries when given).

    Its entries must be numbers: strings, bools and complex values are refused, not converted.
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of numbers, got {value!r}") from None
    if arr.dtype.kind not in "iuf" or _holds_bool(value):
        raise ValueError(f"{name} must be a list of numbers, got {value!r}")
    if arr.ndim != 1 or (length is not None and arr.shape[0] != length):
        want = f"{length} numbers" if length is not None else "a flat list of numbers"
        raise ValueError(f"{name} must be {want}, got {value!r}")
    vec = arr.astype(float)
    if not np.all(np.isfinite(vec)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return vec


# Joint angles beyond this many radians are refused: there a float angle keeps too few digits
# for its sine and cosine (at 1e17 rad none), so no answer about it would mean anything.
MAX_ABS_ANGLE = 1e6


def configurations(q, dof: int, name: str = "q") -> tuple[np.ndarray, bool]:
    """``q`` as a finite float (N, dof) batch of joint angles, and whether it was one
    configuration.

    Accepted: one configuration (dof,), a (dof, 1) column (the course's inverse kinematics
    returns its solutions as matrix columns) or a batch (N, dof), N >= 0; of numbers (strings,
    bools and complex values are refused, not converted) that are finite and at most
    ``MAX_ABS_ANGLE`` radians in size.
    """
    try:
        arr = np.asarray(q)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers of shape ({dof},) or (N, {dof})") from None
    if arr.dtype.kind not in "iuf" or _holds_bool(q):
        raise ValueError(f"{name} must be real joint angles (numbers), got {arr.dtype.name} values")
    arr = arr.astype(float)
    if dof > 1 and arr.shape == (dof, 1):
        arr = arr[:, 0]
    single = arr.ndim == 1
    if single:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != dof:
        raise ValueError(
            f"{name} must have shape ({dof},), ({dof}, 1) or (N, {dof}), got shape {np.shape(q)}"
        )
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)][0]
        raise ValueError(f"{name} must be finite joint angles in radians, got {bad}")
    if np.any(np.abs(arr) > MAX_ABS_ANGLE):
        bad = arr[np.abs(arr) > MAX_ABS_ANGLE][0]
        raise ValueError(f"{name} must be joint angles within +-{MAX_ABS_ANGLE:g} rad, got {bad:g}")
    return arr, single


def configuration_pair(a, b, dof: int, names=("a", "b")) -> tuple[np.ndarray, np.ndarray, bool]:
    """Two arguments of ``configurations`` that pair up: batches (N, dof) and (M, dof) with
    N == M or one of them a single configuration, and whether both were single."""
    qa, single_a = configurations(a, dof, names[0])
    qb, single_b = configurations(b, dof, names[1])
    if len(qa) != len(qb) and 1 not in (len(qa), len(qb)):
        raise ValueError(
            f"{names[0]} and {names[1]} must hold as many configurations, or one of them one; "
            f"got {len(qa)} and {len(qb)}"
        )
    return qa, qb, single_a and single_b
