"""PRM of the planar arm between the map's START and GOAL (spec 4.3): JSON, PNG and GIF.

One ``PRMController.plan`` of n milestones with k neighbours (a number or a rule of
``twoD.prm.resolve_k``) on twoD/map_mp.json by default, its settings ``twoD.planning.PLANAR_PRM``
unless given: a planning run of ``exercises.planning_run`` (the cost is the joint-space length
of the path in radians, the time in seconds the median of the run's repeats). With
``reference_n`` a denser roadmap of the same query and seed is planned too, for comparison.
The JSON also states the share of the joint box that is valid (``valid_share``): the reason the
milestones are drawn in batches several times the number still needed.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import cli
from exercises import planning_run, shortcutting
from exercises.bounds import Bound
from exercises.prm_analysis import rule_labels
from outputs import write_json
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment
from twoD.planning import PLANAR_PRM, PRMSettings
from twoD.prm import PRMController, resolve_k

MAP = HERE / "map_mp.json"
# The milestones of the reference roadmap ``--reference`` plans: eight times the example's 700,
# the same k rule and seed; how close a shortened sparse path comes to a dense one.
REFERENCE_N = 5600
# Uniform configurations of the joint box whose share of valid ones the JSON states, and their
# seed (a stream of their own: the PRM's milestones are not touched).
VALID_SAMPLES = 100_000
VALID_SEED = 0


@dataclass
class PlanarPlan:
    """One PRM run: its map, settings and the k they give, and the run
    (``exercises.planning_run.PlanningRun``)."""

    map_path: Path
    settings: PRMSettings
    k: int
    run: planning_run.PlanningRun
    bb: BuildingBlocks2D | None = field(default=None, repr=False, compare=False)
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
    settings: PRMSettings = PLANAR_PRM,
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
    reference_n: int | None = None,
) -> PlanarPlan:
    """A fresh PRM of ``settings.n`` milestones from the map's START to its GOAL, its path
    shortened too when ``shortcut`` (``exercises.shortcutting``), and with ``reference_n`` a
    denser roadmap's path to compare with (``reference_plan``); ``progress`` is called with a
    line before the work and one after each step."""
    env = MapEnvironment(map_path)
    if env.start is None or env.goal is None:
        raise ValueError(f"{map_path}: the map needs START and GOAL for the PRM")
    bb = BuildingBlocks2D(env)
    n, seed = settings.n, settings.seed
    k = resolve_k(settings.k, n, bb.dof)
    if progress:
        progress(f"n = {n}, k = {k} (rule {settings.k}), seed {seed} ...")
    run = planning_run.timed(lambda: PRMController(env.start, env.goal, bb, seed=seed).plan(n, k))
    if progress:
        result = run.result
        progress(
            f"{result.nodes} nodes, {result.edges} edges, {run.runtime_s:.2f} s "
            f"(median of {len(run.times)})"
        )
    if shortcut:
        run.shorten(bb, seed, progress)
    reference = None
    if reference_n is not None:
        if progress:
            progress(f"reference: n = {reference_n}, the same rule and seed ...")
        reference = reference_plan(bb, reference_n, settings.k, seed)
        if progress:
            progress(
                f"reference: k = {reference['k']}, cost {reference['cost']}, shortened "
                f"{reference['shortcut_cost']}"
            )
    return PlanarPlan(Path(map_path), settings, k, run, bb, reference, valid_share(bb))


def to_json(plan: PlanarPlan) -> dict:
    """Content of ``prm.json``: the map and settings, the run (``planning_run.to_json``), the
    k rule's label in the writeup (``k_rule_tex``), the valid share of the joint box
    (``valid_share``), and when computed the reference."""
    return {
        "map": str(plan.map_path),
        "n": plan.settings.n,
        "k_rule": plan.settings.k,
        "k": plan.k,
        "seed": plan.settings.seed,
        **planning_run.to_json(plan.run),
        "k_rule_tex": rule_labels(plan.settings.k)["tex"],
        **({} if plan.valid_share is None else {"valid_share": plan.valid_share}),
        **({} if plan.reference is None else {"reference": plan.reference}),
    }


def draw(plan: PlanarPlan, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """prm_path.png (the path's arm snapshots and trace) and prm_path.gif (the arm moving along
    it) in ``out_dir``; nothing without a path."""
    path = plan.run.result.path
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


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py prm``, their defaults those of ``twoD.planning.PLANAR_PRM``."""
    s = PLANAR_PRM
    cli.option(parser, "--n", int, s.n, f"number of milestones (default {s.n})")
    cli.k_option(parser, s.k)
    cli.option(parser, "--seed", int, s.seed, f"seed of the milestones (default {s.seed})")
    cli.shortcut_option(parser)
    text = f"also plan on a denser roadmap of the same query (n = {REFERENCE_N})"
    parser.add_argument("--reference", action="store_true", help=text)
    cli.map_option(parser, MAP)


def _edge_checks(args) -> float:
    return args.n * resolve_k(args.k, max(int(args.n), 1), 4)


BOUNDS = {
    "prm": (
        Bound("milestones n", 2e4, lambda a: a.n),
        Bound("edge checks (n k)", 2e6, _edge_checks),
    )
}


def main(args) -> int:
    """PRM on the planar arm between the map's start and goal; PNG and GIF of the path."""
    say = cli.progress("prm")
    settings = PRMSettings(n=args.n, k=args.k, seed=args.seed)
    reference = REFERENCE_N if args.reference else None
    plan = compute(args.map, settings, say, args.shortcut, reference)
    result = plan.run.result
    if result.success:
        say(f"path cost {result.cost:.4f} rad through {len(result.path)} configurations")
    cli.done(*save(plan, args.out, progress=say))
    if not result.success:
        print("prm: no path found; try a larger --n or --k", file=sys.stderr)
        return 1
    return 0
