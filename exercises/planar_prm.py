"""PRM of the planar arm between the map's START and GOAL (spec 4.3): JSON, PNG and GIF.

One ``PRMController.plan`` of n milestones with k neighbours (a number or a rule of
``twoD.prm.resolve_k``) on twoD/map_mp.json by default; the cost is the joint-space length of
the path in radians, the run time in seconds: the median of the run's repeats (a fresh
controller with the same seed, ``exercises.timing``), all of which ``runtime_s_repeats`` keeps.
The JSON also states the share of the joint box that is valid (``valid_share``): the reason the
milestones are drawn in batches several times the number still needed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from exercises import shortcutting, timing
from exercises.prm_analysis import rule_labels
from outputs import write_json
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment
from twoD.prm import PlanResult, PRMController, resolve_k

MAP = HERE / "map_mp.json"
# The milestones of the reference roadmap that ``--shortcut`` compares with: eight times the
# example's 700, the same k rule and seed; how close a shortened sparse path comes to a dense one.
REFERENCE_N = 5600
# Uniform configurations of the joint box whose share of valid ones the JSON states, and their
# seed (a stream of their own: the PRM's milestones are not touched).
VALID_SAMPLES = 100_000
VALID_SEED = 0


@dataclass
class PlanarPlan:
    """One PRM run: its settings (n, the k rule and the k it gives, seed), its result (of the
    first repeat) and the seconds of every repeat."""

    map_path: Path
    n: int
    k_rule: str
    k: int
    seed: int
    result: PlanResult
    bb: BuildingBlocks2D | None = field(default=None, repr=False, compare=False)
    shortcut: shortcutting.ShortcutRun | None = None
    runtime_s_repeats: list | None = None
    reference: dict | None = None
    valid_share: dict | None = None


def valid_share(bb: BuildingBlocks2D, samples: int = VALID_SAMPLES, seed: int = VALID_SEED):
    """The share of the joint box ``bb.limits`` that is valid (``config_validity_checker``),
    estimated from ``samples`` uniform configurations of generator ``seed``: the count, the
    share and its standard error sqrt(p (1 - p) / samples).

    Raises
    ------
    ValueError
        When ``samples`` is not a positive whole number.
    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise ValueError(f"samples must be a positive whole number, got {samples!r}")
    limits = np.asarray(bb.limits, dtype=float)
    configs = np.random.default_rng(seed).uniform(
        limits[:, 0], limits[:, 1], size=(int(samples), len(limits))
    )
    valid = int(np.count_nonzero(bb.config_validity_checker(configs)))
    share = valid / samples
    return {
        "samples": int(samples),
        "seed": int(seed),
        "valid": valid,
        "share": share,
        "stderr": float(np.sqrt(share * (1 - share) / samples)),
    }


def reference_plan(bb: BuildingBlocks2D, n: int, k_rule, seed: int) -> dict:
    """A denser roadmap for the same query (one run, not timed): its n, k and cost, and the
    cost of its path shortened (``exercises.shortcutting``); costs None without a path."""
    env = bb.env
    k = resolve_k(k_rule, n, bb.dof)
    result = PRMController(env.start, env.goal, bb, seed=seed).plan(n, k)
    short = shortcutting.run(result.path, bb, seed) if result.success else None
    return {
        "n": n,
        "k": k,
        "cost": result.cost,
        "shortcut_cost": None if short is None else short.cost_after,
        "shortcut_dense_valid": None if short is None else short.dense_valid_after,
    }


def compute(
    map_path=MAP,
    n: int = 700,
    k_rule="10logn",
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
    reference_n: int | None = None,
) -> PlanarPlan:
    """A fresh PRM of ``n`` milestones from the map's START to its GOAL, its path shortened too
    when ``shortcut`` (``exercises.shortcutting``), and with ``reference_n`` a denser roadmap's
    path to compare with (``reference_plan``); ``progress`` is called with a line before the
    work and one after each step."""
    env = MapEnvironment(map_path)
    if env.start is None or env.goal is None:
        raise ValueError(f"{map_path}: the map needs START and GOAL for the PRM")
    bb = BuildingBlocks2D(env)
    k = resolve_k(k_rule, n, bb.dof)
    if progress:
        progress(f"n = {n}, k = {k} (rule {k_rule}), seed {seed} ...")
    timed = timing.repeat(
        lambda: PRMController(env.start, env.goal, bb, seed=seed).plan(n, k),
        seconds=lambda plan: plan.runtime_s,
        again=lambda plan: plan.path is not None,  # a run without a path is timed once
    )
    result, times = timed.answer, list(timed.times)
    if progress:
        progress(
            f"{result.nodes} nodes, {result.edges} edges, {float(np.median(times)):.2f} s "
            f"(median of {len(times)})"
        )
    short = None
    if shortcut and result.success:
        short = shortcutting.run(result.path, bb, seed)
        if progress:
            progress(shortcutting.summary_line(short))
    reference = None
    if reference_n is not None:
        if progress:
            progress(f"reference: n = {reference_n}, the same rule and seed ...")
        reference = reference_plan(bb, reference_n, k_rule, seed)
        if progress:
            progress(
                f"reference: k = {reference['k']}, cost {reference['cost']}, shortened "
                f"{reference['shortcut_cost']}"
            )
    return PlanarPlan(
        Path(map_path),
        n,
        str(k_rule),
        k,
        seed,
        result,
        bb,
        short,
        list(times),
        reference,
        valid_share(bb),
    )


def to_json(plan: PlanarPlan) -> dict:
    """Content of ``prm.json``: the settings, the outcome, the path (radians), the k rule's
    label in the writeup (``k_rule_tex``), the valid share of the joint box (``valid_share``),
    and when computed the shortcut and the reference."""
    result = plan.result
    times = plan.runtime_s_repeats or [result.runtime_s]
    return {
        "map": str(plan.map_path),
        "n": plan.n,
        "k_rule": plan.k_rule,
        "k": plan.k,
        "seed": plan.seed,
        "success": result.success,
        "cost": result.cost,
        "nodes": result.nodes,
        "edges": result.edges,
        "runtime_s": float(np.median(times)),
        "runtime": timing.summary(times),
        "path": None if result.path is None else result.path.tolist(),
        "k_rule_tex": rule_labels(plan.k_rule)["tex"],
        **({} if plan.valid_share is None else {"valid_share": plan.valid_share}),
        **({} if plan.shortcut is None else {"shortcut": shortcutting.to_json(plan.shortcut)}),
        **({} if plan.reference is None else {"reference": plan.reference}),
    }


def draw(plan: PlanarPlan, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """prm_path.png (the path's arm snapshots and trace) and prm_path.gif (the arm moving along
    it) in ``out_dir``; nothing without a path."""
    path = plan.result.path
    if path is None:
        return []
    from twoD import visualizer

    bb = plan.bb
    png, gif = Path(out_dir) / "prm_path.png", Path(out_dir) / "prm_path.gif"
    visualizer.plot_path(bb.env, bb, path, png)
    if progress:
        progress("animating the path ...")
    visualizer.animate_path(bb.env, bb, path, gif)
    return [png, gif]


def save(plan: PlanarPlan, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """The figures of :func:`draw`, then prm.json (:func:`to_json`), in ``out_dir``."""
    figures = draw(plan, out_dir, progress)
    return [*figures, write_json(Path(out_dir) / "prm.json", to_json(plan))]
