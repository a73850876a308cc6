"""Argument checks shared by the package: one way to say what a value must be.

Every function returns the value in its canonical type, or raises ValueError naming the argument,
the value given (``shown``: cut to about 80 characters) and what was expected. A number is a
Python or numpy int or float (a bool is not, nor a string, a complex number, None, a dict or a
one-element array); a number must be finite. Arrays of numbers (``reals``, ``vector``,
``configurations``) follow the same rule entry by entry: nothing is converted from text.
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Callable

import numpy as np

_REAL = (int, float, np.integer, np.floating)
_BOOL = (bool, np.bool_)

# Values in messages: nested lists, strings and other objects cut short.
_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 3, 6, 6, 4
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 60, 60, 40
SHOWN = 80  # characters of a value shown in a message


def shown(value, limit: int = SHOWN) -> str:
    """``repr(value)`` for a message, cut to at most ``limit`` characters with an ellipsis (a
    100,000-letter argument must not make a 600 KB error line)."""
    if isinstance(value, np.ndarray):
        text = np.array2string(value, threshold=8, edgeitems=2, separator=", ")
    else:
        text = _REPR.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def is_real(value) -> bool:
    """Whether ``value`` is a finite real number (not a bool; an int too large for a float is
    not finite)."""
    if not isinstance(value, _REAL) or isinstance(value, _BOOL):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def number(
    value, name: str, expected: str = "a finite number", ok: Callable[[float], bool] | None = None
) -> float:
    """``value`` as a float when it is a finite real number and ``ok(value)`` holds; else
    ValueError '{name} must be {expected}, got {value}'."""
    if not is_real(value) or (ok is not None and not ok(float(value))):
        raise ValueError(f"{name} must be {expected}, got {shown(value)}")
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
        raise ValueError(f"{name} must be {expected}, got {shown(value)}")
    return int(value)


def positive_int(value, name: str) -> int:
    """``value`` as an int >= 1 (``integer``)."""
    return integer(value, name, 1, "a positive integer")


def _holds_bool(value) -> bool:
    """Whether a (nested) list or tuple holds a bool (numpy would read True as 1)."""
    if isinstance(value, (list, tuple)):
        return any(_holds_bool(v) for v in value)
    return isinstance(value, _BOOL)


def _numeric(value) -> np.ndarray | None:
    """``value`` as a numpy array of real numbers, or None when it holds anything else (text,
    bools, complex numbers, None, dicts, iterators, ragged lists)."""
    if isinstance(value, (str, bytes, dict)):
        return None
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        return None
    if arr.dtype.kind not in "iuf" or _holds_bool(value):
        return None
    return arr


def reals(value, name: str, expected: str = "numbers") -> np.ndarray:
    """``value``, a number or a (nested) list or array of numbers, as a finite float array of its
    shape.

    Raises ValueError '{name} must be {expected}, got {value}' for anything that is not real
    numbers (text is refused, not converted), and '{name} must be finite {expected}, got ...'
    for NaN or infinity.
    """
    arr = _numeric(value)
    if arr is None:
        raise ValueError(f"{name} must be {expected}, got {shown(value)}")
    with np.errstate(over="ignore"):
        out = arr.astype(float)
    if not np.all(np.isfinite(out)):
        bad = out[~np.isfinite(out)].flat[0]
        raise ValueError(f"{name} must be finite {expected}, got {bad}")
    return out


def vector(value, name: str, length: int | None = None) -> np.ndarray:
    """``value`` as a finite float vector (of ``length`` entries when given).

    Its entries must be numbers: strings, bools and complex values are refused, not converted.
    """
    arr = _numeric(value)
    if arr is None:
        raise ValueError(f"{name} must be a list of numbers, got {shown(value)}")
    if arr.ndim != 1 or (length is not None and arr.shape[0] != length):
        want = f"{length} numbers" if length is not None else "a flat list of numbers"
        raise ValueError(f"{name} must be {want}, got {shown(value)}")
    with np.errstate(over="ignore"):
        vec = arr.astype(float)
    if not np.all(np.isfinite(vec)):
        raise ValueError(f"{name} must be finite, got {shown(value)}")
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
    arr = _numeric(q)
    if arr is None:
        raise ValueError(
            f"{name} must be real joint angles (numbers) of shape ({dof},) or (N, {dof}), got "
            f"{shown(q)}"
        )
    with np.errstate(over="ignore"):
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


# What a planner asks of a robot (``twoD.planning.PlanningSpace``).
SPACE_FIELDS = (
    "dof",
    "limits",
    "metric_weights",
    "config_validity_checker",
    "edge_validity_checker",
    "compute_distance",
)


def planning_space(space, name: str = "bb"):
    """``space`` when it carries what a planner uses (``SPACE_FIELDS``) and its ``dof`` is a
    positive integer; else ValueError naming ``name``, the value and what it lacks."""
    missing = [field for field in SPACE_FIELDS if not hasattr(space, field)]
    if missing:
        raise ValueError(
            f"{name} must be a planning space (building blocks such as BuildingBlocks2D or "
            f"BuildingBlocks3D), got {shown(space)}, which lacks {', '.join(missing)}"
        )
    integer(space.dof, f"{name}.dof", 1)
    return space
