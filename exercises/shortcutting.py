"""Certified shortcutting of a planned path, as the planning studies report it.

``run`` shortens a path with ``twoD.shortcut.shortcut`` (seeded, so every repeat gives the same
path), times it by the timing rule of ``exercises.timing`` (median and spread), and re-checks the
result densely (``twoD.shortcut.densely_valid`` at ``DENSE_STEP`` radians).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exercises import timing
from twoD.shortcut import densely_valid, shortcut

DENSE_STEP = 0.002  # radians: far below the local planner's 0.1 and the arms' sphere radii


@dataclass
class ShortcutRun:
    """A shortened path, its cost before and after, its repeated times (seconds) and the
    outcome of the dense re-check of the input and of the output."""

    path: np.ndarray
    cost_before: float
    cost_after: float
    seconds: list[float]
    vertices_before: int
    vertices_after: int
    dense_step: float
    dense_valid_before: bool
    dense_valid_after: bool


def run(path, bb, seed: int = 0, rule: timing.Rule = timing.RULE) -> ShortcutRun:
    """Shorten ``path`` (m, dof) for ``bb`` with ``seed``; time it by ``rule``."""
    timed = timing.repeat(lambda: shortcut(path, bb, seed=seed), rule=rule)
    (shortened, result), times = timed.answer, list(timed.times)
    return ShortcutRun(
        path=shortened,
        cost_before=result.cost_before,
        cost_after=result.cost_after,
        seconds=times,
        vertices_before=result.vertices_before,
        vertices_after=result.vertices_after,
        dense_step=DENSE_STEP,
        dense_valid_before=densely_valid(path, bb, DENSE_STEP),
        dense_valid_after=densely_valid(shortened, bb, DENSE_STEP),
    )


def to_json(run: ShortcutRun) -> dict:
    """The run as the planning JSON files hold it (key ``shortcut``)."""
    return {
        "cost_before": run.cost_before,
        "cost_after": run.cost_after,
        "gain": run.cost_before - run.cost_after,
        "time_s": float(np.median(run.seconds)),
        "time": timing.summary(run.seconds),
        "vertices_before": run.vertices_before,
        "vertices_after": run.vertices_after,
        "dense_step_rad": run.dense_step,
        "dense_valid_before": run.dense_valid_before,
        "dense_valid_after": run.dense_valid_after,
        "path": run.path.tolist(),
    }


def summary_line(run: ShortcutRun) -> str:
    """One line for the command line's progress."""
    return (
        f"shortcut: cost {run.cost_before:.4f} -> {run.cost_after:.4f}, "
        f"{run.vertices_before} -> {run.vertices_after} configurations, median "
        f"{np.median(run.seconds):.3f} s of {len(run.seconds)}, dense re-check at "
        f"{run.dense_step:g} rad: {'passed' if run.dense_valid_after else 'FAILED'}"
    )
