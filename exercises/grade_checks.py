"""What a check of ``run.py grade`` is, and how a submission's answers are judged.

A ``Check`` pairs the ``Task`` that the submission's child runs (``exercises.grade_sandbox``)
with a judge: a function of the child's result that returns (passed, figure), the figure being
the one line behind the verdict ("false negatives 6,808 of 100,000 colliding, ..."). The
helpers here read a result's answers and compare verdicts: a collision checker may call no
invalid input valid (a false negative), and at most ``FP_SHARE`` of the free inputs invalid.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from exercises.grade_sandbox import Task

FP_SHARE = 0.01  # false positives allowed, as a share of the free inputs
TOL = 1e-6  # answers equal to the reference within this (map units, metres or radians)


@dataclass
class Check:
    """One line of the grade: its section of the homework, its name, the child's task, and the
    judge of the task's result."""

    section: str
    name: str
    task: Task
    judge: Callable[[dict], tuple[bool, str]]


def answers(result: dict, shape: tuple = (), dtype=float) -> np.ndarray:
    """The answers the child gave, (done, *shape).

    Raises
    ------
    ValueError
        When they do not have that shape (an answer of the wrong kind), naming both shapes.
    """
    values = result["values"]
    try:
        got = np.asarray(values, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError("answers of the wrong kind (not numbers of one shape)") from None
    if got.shape != (result["done"], *shape):
        raise ValueError(f"answers of shape {got.shape[1:]}, expected {tuple(shape)}")
    return got


def budget_note(result: dict, asked: int) -> str:
    """'' when every input was answered, else '; N of M in the time budget'."""
    done = result["done"]
    return "" if done >= asked else f"; {done:,} of {asked:,} answered in the time budget"


def verdicts(
    ref_free: np.ndarray, result: dict, invalid: str, free: str, says_collides: bool = False
) -> tuple[bool, str]:
    """The child's verdicts (True = free / valid, or True = colliding when ``says_collides``)
    against the exact ones ``ref_free`` (N,, True = free): passed when no invalid input is
    called valid and at most FP_SHARE of the free ones invalid."""
    got = answers(result, (), bool)
    if says_collides:
        got = ~got
    ref = np.asarray(ref_free, dtype=bool)[: len(got)]
    fn = int(np.sum(~ref & got))
    fp = int(np.sum(ref & ~got))
    passed = fn == 0 and fp <= FP_SHARE * max(int(ref.sum()), 1)
    figure = (
        f"false negatives {fn:,} of {int((~ref).sum()):,} {invalid}, "
        f"false positives {fp:,} of {int(ref.sum()):,} {free}"
    )
    return passed, figure + budget_note(result, len(ref_free))


def numbers(result: dict, ref: np.ndarray, what: str, unit: str) -> tuple[bool, str]:
    """The child's numbers (done, ...) against ``ref`` (N, ...): passed when all are within
    TOL."""
    got = answers(result, ref.shape[1:])
    n = len(got)
    err = np.abs(got - ref[:n]).reshape(n, -1).max(axis=1, initial=0.0)
    bad = ~(err <= TOL)
    worst = float(np.max(np.where(np.isnan(err), np.inf, err), initial=0.0))
    figure = f"max error {worst:.2g} {unit} over {n:,} {what}"
    if bad.any():
        figure = f"wrong on {int(bad.sum()):,} of {n:,} {what} (max error {worst:.3g} {unit})"
    return not bad.any(), figure + budget_note(result, len(ref))
