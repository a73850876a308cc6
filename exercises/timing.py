"""The timing rule of every study: each time is a repeated measurement, reported as its median
and range.

A timed unit is one call on fixed inputs (one PRM run on given milestones, one check of the
100,000 samples at one inflation factor, one G_h build, one query, ...). The rule: a unit runs
``MAX_REPEATS`` times, unless its runs have already used ``BUDGET_S`` seconds of wall-clock time,
and never fewer than ``MIN_REPEATS`` times, so every time has a spread. Short units, which a
scheduler hiccup distorts most, get the most runs; a unit of over ``BUDGET_S / MIN_REPEATS`` s
runs twice. Units measured together run in rounds (``repeat_each``): every unit once, then again
each unit the rule still asks for, so a slow spell of a shared machine falls on all of them and
not on one. Every run of a unit computes the same answer; the studies keep the first run's answer
and all the times (seconds, in run order).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

MIN_REPEATS = 2
MAX_REPEATS = 5
BUDGET_S = 0.5  # seconds of runs after which no further run of a unit starts


@dataclass(frozen=True)
class Rule:
    """How often a unit runs: ``max_repeats`` times, or fewer once its runs have taken
    ``budget_s`` seconds, but at least ``min_repeats`` times."""

    min_repeats: int = MIN_REPEATS
    max_repeats: int = MAX_REPEATS
    budget_s: float = BUDGET_S

    def __post_init__(self):
        if not 1 <= self.min_repeats <= self.max_repeats:
            raise ValueError(
                f"repeats must satisfy 1 <= min <= max, got {self.min_repeats}, {self.max_repeats}"
            )
        if not self.budget_s >= 0:
            raise ValueError(f"budget must be >= 0 seconds, got {self.budget_s!r}")

    def wants_more(self, seconds: Sequence[float]) -> bool:
        """True when a unit that took ``seconds`` so far must run again."""
        n = len(seconds)
        return n < self.min_repeats or (n < self.max_repeats and sum(seconds) < self.budget_s)

    def to_json(self) -> dict:
        """The rule as the studies' JSON states it."""
        return {
            "min_repeats": self.min_repeats,
            "max_repeats": self.max_repeats,
            "budget_s": self.budget_s,
            "statistic": "median, spread min-max (all repeats kept)",
        }


RULE = Rule()


def repeat_each(
    calls: Sequence[Callable[[], object]],
    seconds: Callable[[object], float] | None = None,
    rule: Rule = RULE,
    again: Callable[[object], bool] | None = None,
) -> list[tuple[object, list[float]]]:
    """Time every unit of ``calls`` by ``rule``, in rounds.

    Parameters
    ----------
    calls : sequence of callables without arguments
        The units; each returns its answer.
    seconds : callable, optional
        The time of one run from its answer (for units that time themselves, such as a planner
        reporting its run time); default the wall-clock time of the call.
    rule : Rule
    again : callable, optional
        Whether a unit whose first run answered this runs again (default: always); a planner's
        run that found no path is not a time any result reports, so it runs once.

    Returns
    -------
    list of (answer, times)
        Per unit, the answer of its first run and the seconds of all its runs, in order.
    """
    answers: list[object] = [None] * len(calls)
    times: list[list[float]] = [[] for _ in calls]
    pending = list(range(len(calls)))
    while pending:
        for i in pending:
            started = time.perf_counter()
            answer = calls[i]()
            took = time.perf_counter() - started
            times[i].append(float(took if seconds is None else seconds(answer)))
            if len(times[i]) == 1:
                answers[i] = answer
        pending = [
            i for i in pending if rule.wants_more(times[i]) and (again is None or again(answers[i]))
        ]
    return list(zip(answers, times, strict=True))


def repeat(
    call: Callable[[], object],
    seconds: Callable[[object], float] | None = None,
    rule: Rule = RULE,
    again: Callable[[object], bool] | None = None,
) -> tuple[object, list[float]]:
    """``repeat_each`` of one unit: (the first run's answer, the seconds of all runs)."""
    return repeat_each([call], seconds, rule, again)[0]


def stats(times: Sequence[float]) -> dict:
    """Median, minimum, maximum and quartiles (seconds) of a unit's times, and their count."""
    t = np.asarray(times, dtype=float)
    if t.size == 0:
        raise ValueError("no times to summarise")
    q1, median, q3 = np.percentile(t, [25, 50, 75])
    return {
        "median_s": float(median),
        "min_s": float(t.min()),
        "max_s": float(t.max()),
        "q1_s": float(q1),
        "q3_s": float(q3),
        "repeats": int(t.size),
    }


def relative_range(times: Sequence[float]) -> float:
    """(max - min) / median of a unit's times: how far its repeats disagree."""
    t = np.asarray(times, dtype=float)
    median = float(np.median(t))
    return float((t.max() - t.min()) / median) if median > 0 else 0.0
