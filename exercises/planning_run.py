"""One planning run as the studies report it: a planner's run repeated by the timing rule, the
path it found, and that path shortened by certified shortcuts when asked for.

The planar PRM of 4.3 (``exercises.planar_prm``) and the UR5e's PRM and RRT
(``exercises.ur5e_planning``) are each one ``PlanningRun``, written by one ``to_json``: every
repeat of a run is a fresh planner with the same seed, which finds the same path again, so the
first run's result stands for all and the repeats give its time (``exercises.timing``). A run
that found no path is timed once, since no result reports its time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from exercises import shortcutting, timing
from twoD.planning import PlanResult


@dataclass
class PlanningRun:
    """The first run's result, the seconds of every repeat (run order), and the shortcut.

    Attributes
    ----------
    result : PlanResult
        Path (radians; None without one), cost, roadmap or tree size, samples (the RRT).
    times : list of float
        Seconds of each repeat, each measured inside the planner (``PlanResult.runtime_s``).
    shortcut : ShortcutRun or None
        The path shortened (``exercises.shortcutting``), when asked for and found.
    """

    result: PlanResult
    times: list[float]
    shortcut: shortcutting.ShortcutRun | None = None

    @property
    def success(self) -> bool:
        return self.result.success

    @property
    def runtime_s(self) -> float:
        """The run's time: the median of its repeats, seconds."""
        return float(np.median(self.times))

    def shorten(self, bb, seed: int, progress: Callable[[str], None] | None = None) -> None:
        """Shorten the path (if any) with certified edges of ``bb``, seeded by ``seed``."""
        if self.result.path is not None:
            self.shortcut = shortcutting.run(self.result.path, bb, seed)
            if progress:
                progress(shortcutting.summary_line(self.shortcut))


def timed(plan: Callable[[], PlanResult], rule: timing.Rule = timing.RULE) -> PlanningRun:
    """``plan`` (a fresh run each call) repeated by ``rule``; a run without a path runs once."""
    run = timing.repeat(
        plan, seconds=lambda r: r.runtime_s, rule=rule, again=lambda r: r.path is not None
    )
    return PlanningRun(run.answer, list(run.times))


def to_json(run: PlanningRun) -> dict:
    """The run as every planning result file holds it: success, cost, sizes (nodes, edges of
    the roadmap or tree; samples drawn, for the RRT), runtime_s (median), runtime
    (``timing.summary`` of the repeats), the path (radians, None without one) and, when
    computed, the shortcut (``shortcutting.to_json``)."""
    result = run.result
    data = {
        "success": result.success,
        "cost": result.cost,
        "nodes": result.nodes,
        "edges": result.edges,
        **({} if result.iterations is None else {"iterations": result.iterations}),
        "runtime_s": run.runtime_s,
        "runtime": timing.summary(run.times),
        "path": None if result.path is None else np.asarray(result.path).tolist(),
    }
    if run.shortcut is not None:
        data["shortcut"] = shortcutting.to_json(run.shortcut)
    return data


def summary_line(run: PlanningRun) -> str:
    """One line on the path found: cost, length, roadmap or tree size, time."""
    r = run.result
    return (
        f"path cost {r.cost:.4f} through {len(r.path)} configurations, {r.nodes} nodes, "
        f"{r.edges} edges, {run.runtime_s:.2f} s (median of {len(run.times)})"
    )
