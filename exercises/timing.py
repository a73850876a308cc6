"""The timing rule of every study: each time is a repeated measurement, taken in interleaved
rounds, reported as its median and spread.

A timed unit is one call on fixed inputs (one PRM run of given n, k rule and seed, one check of
the 100,000 samples at one inflation factor and environment, one G_h build, one query, ...).
All the units of a study are timed together (``repeat_each``), in rounds: a round runs every
unit that still needs a run once, in an order shuffled anew each round (by the study's seed),
so that a slow spell of a shared machine, which lasts seconds to minutes, falls on units of
every n, rule, seed or factor alike rather than on whole seeds or factors. How often a unit
runs (``Rule``): ``MAX_REPEATS`` times, unless its runs have already used ``BUDGET_S`` seconds,
and never fewer than ``MIN_REPEATS`` times. A unit's time is the median of its runs; its
spread is the ratio of its slowest run to its fastest, and a unit whose runs differ by more
than ``STEADY`` times is reported as unsteady rather than as a clean point. Every run of a unit
computes the same answer; the studies keep the first run's answer and all the times (seconds,
in run order, with their rounds), and ``summary`` is the one form in which a result file states
a time.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

MIN_REPEATS = 2
MAX_REPEATS = 5
BUDGET_S = 0.1  # seconds of runs after which no further run of a unit starts
STEADY = 2.0  # a unit whose slowest run is more than this many times its fastest is unsteady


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
            "steady_ratio": STEADY,
            "order": "interleaved rounds, every pending unit once per round, shuffled each round",
            "statistic": "median, spread max/min (all repeats kept)",
        }


RULE = Rule()


@dataclass(frozen=True)
class Timed:
    """One unit's outcome: the answer of its first run, and the seconds of all its runs in run
    order with the round (0, 1, ...) of each."""

    answer: object
    times: tuple[float, ...]
    rounds: tuple[int, ...]

    @property
    def median(self) -> float:
        """The unit's time: the median of its runs, seconds."""
        return float(np.median(self.times))

    def summary(self) -> dict:
        """``summary`` of the unit's times, with their rounds."""
        return {**summary(self.times), "rounds": list(self.rounds)}


def repeat_each(
    calls: Sequence[Callable[[], object]],
    seconds: Callable[[object], float] | None = None,
    rule: Rule = RULE,
    again: Callable[[object], bool] | None = None,
    seed: int = 0,
) -> list[Timed]:
    """Time every unit of ``calls`` by ``rule``, in interleaved rounds.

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
    seed : int
        Seed of the shuffles: each round runs its units in an order drawn from it.

    Returns
    -------
    list of Timed, one per unit, in the order of ``calls``.
    """
    order_rng = np.random.default_rng(seed)
    answers: list[object] = [None] * len(calls)
    times: list[list[float]] = [[] for _ in calls]
    rounds: list[list[int]] = [[] for _ in calls]
    pending = list(range(len(calls)))
    number = 0
    while pending:
        for i in order_rng.permutation(pending):
            started = time.perf_counter()
            answer = calls[i]()
            took = time.perf_counter() - started
            times[i].append(float(took if seconds is None else seconds(answer)))
            rounds[i].append(number)
            if len(times[i]) == 1:
                answers[i] = answer
        number += 1
        pending = [
            i for i in pending if rule.wants_more(times[i]) and (again is None or again(answers[i]))
        ]
    return [Timed(a, tuple(t), tuple(r)) for a, t, r in zip(answers, times, rounds, strict=True)]


def repeat(
    call: Callable[[], object],
    seconds: Callable[[object], float] | None = None,
    rule: Rule = RULE,
    again: Callable[[object], bool] | None = None,
) -> Timed:
    """``repeat_each`` of one unit."""
    return repeat_each([call], seconds, rule, again)[0]


def summary(times: Sequence[float]) -> dict:
    """The one form of a repeated time in a result file: median, minimum, maximum and
    quartiles (seconds), the number of runs, the spread (slowest / fastest) and whether it is
    steady (spread at most ``STEADY``), and every run's time (``times_s``, run order)."""
    t = np.asarray(times, dtype=float)
    if t.size == 0:
        raise ValueError("no times to summarise")
    q1, median, q3 = np.percentile(t, [25, 50, 75])
    spread = float(t.max() / t.min()) if t.min() > 0 else float("inf")
    return {
        "median_s": float(median),
        "min_s": float(t.min()),
        "max_s": float(t.max()),
        "q1_s": float(q1),
        "q3_s": float(q3),
        "repeats": int(t.size),
        "spread": spread,
        "steady": bool(spread <= STEADY),
        "times_s": [float(x) for x in t],
    }


def design(timed: Sequence[Timed], rule: Rule, includes: str, seed: int = 0) -> dict:
    """What a study's JSON states about its timing, once: the rule, what a time includes, the
    units, rounds and runs, how many units were unsteady, and the seed of the shuffles."""
    return {
        "rule": rule.to_json(),
        "includes": includes,
        "units": len(timed),
        "rounds": 1 + max((max(t.rounds) for t in timed if t.rounds), default=-1),
        "runs": sum(len(t.times) for t in timed),
        "unsteady": sum(not summary(t.times)["steady"] for t in timed if t.times),
        "order_seed": seed,
    }
