"""Planning for the UR5e with the generic PRM and goal-biased RRT: JSON, key frames, GIF.

The query is the example of the environment (``threeD.environment.query``: conf1 -> conf2 of
section 5.2.4 in environments 0 and 1) unless a start or goal is given in degrees. Edges are
checked as ``BuildingBlocks3D`` is told: "certified" (whole edges proven collision free) or
"local-planner" (configurations ``resolution`` radians apart, section 5.2.4). Costs are in the
weighted joint-space metric of ``BuildingBlocks3D.compute_distance``, times in seconds. A
planning run is a timed unit of ``exercises.timing``: a fresh planner with the same seed plans
the same path again; ``runtime_s`` is the median of the repeats, ``runtime_s_repeats`` keeps all.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from exercises import shortcutting, timing
from exercises.prm_analysis import rule_labels
from outputs import write_json
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import query
from twoD import checks
from twoD.prm import PRMController, resolve_k
from twoD.rrt import RRTPlanner

# About how many frames a path GIF has (rendering sets its run time), and the key frames its PNG
# shows.
GIF_FRAMES = 24
KEY_FRAMES = 4
EDGE_CHECKS = ("certified", "local-planner")


@dataclass(frozen=True)
class Query:
    """Where and how to plan, for either planner.

    Attributes
    ----------
    env : int
        Environment index, 0..3.
    start_deg, goal_deg : sequence of 6 floats or None
        Start and goal in degrees; None: the environment's example (``threeD.environment.query``).
    seed : int
        Seed of the planner's random choices.
    edge_check : str
        One of ``EDGE_CHECKS``.
    resolution : float
        Local-planner step, radians (used by local-planner edges only).
    """

    env: int = 1
    start_deg: Sequence[float] | None = None
    goal_deg: Sequence[float] | None = None
    seed: int = 0
    edge_check: str = "certified"
    resolution: float = 0.1

    def configurations(self) -> tuple[np.ndarray, np.ndarray]:
        """Start and goal (6,), radians."""
        start, goal = query(self.env)
        if self.start_deg is not None:
            start = np.deg2rad(self.start_deg)
        if self.goal_deg is not None:
            goal = np.deg2rad(self.goal_deg)
        return start, goal

    def blocks(self, **kwargs) -> BuildingBlocks3D:
        """The UR5e's building blocks in ``env`` with this edge check; ``kwargs`` go to them."""
        if self.edge_check not in EDGE_CHECKS:
            given = checks.shown(self.edge_check)
            raise ValueError(f"edge_check must be one of {list(EDGE_CHECKS)}, got {given}")
        return BuildingBlocks3D.for_env(
            self.env,
            resolution=self.resolution,
            certify_edges=self.edge_check == "certified",
            **kwargs,
        )


@dataclass
class UR5ePlan:
    """One planning run and the path it found.

    Attributes
    ----------
    command : str
        "ur5e-prm" or "ur5e-rrt", also the stem of the files (with "_").
    query : Query
        Where and how it planned.
    start, goal : ndarray (6,)
        The query's configurations, radians.
    settings : dict
        The planner's own settings as the JSON lists them (PRM: n, k_rule, k; RRT: p_bias,
        max_step, max_iterations).
    path : ndarray (m, 6) or None
        Configurations from start to goal, radians; None when no path was found.
    cost, runtime_s, nodes, edges : float or None, float, int, int
        Path cost (None without a path), wall-clock seconds (the median of the repeats), size of
        the roadmap or tree.
    iterations : int or None
        Samples the RRT drew (None for the PRM).
    bb : BuildingBlocks3D
        The building blocks planned with (for the pictures).
    shortcut : ShortcutRun or None
        The path shortened by ``exercises.shortcutting`` when asked for.
    runtime_s_repeats : list of float or None
        The seconds of every repeat of the run (None: the one ``runtime_s``).
    path_certified : bool or None
        Whether every edge of the path is certified collision free (``certified_blocks``): True
        by construction with certified edges; with local-planner edges, checked after planning
        (a local-planner edge is blind between its configurations). None without a path.
    """

    command: str
    query: Query
    start: np.ndarray
    goal: np.ndarray
    settings: dict
    path: np.ndarray | None
    cost: float | None
    runtime_s: float
    nodes: int
    edges: int
    iterations: int | None = None
    bb: BuildingBlocks3D | None = field(default=None, repr=False, compare=False)
    shortcut: shortcutting.ShortcutRun | None = None
    runtime_s_repeats: list | None = None
    path_certified: bool | None = None

    def shortened(self, progress: Callable[[str], None] | None = None) -> UR5ePlan:
        """This plan with its path shortened (``exercises.shortcutting``) by certified edges, if
        it has one."""
        if self.path is not None:
            bb = certified_blocks(self.query, self.bb)
            self.shortcut = shortcutting.run(self.path, bb, self.query.seed)
            if progress:
                progress(shortcutting.summary_line(self.shortcut))
        return self

    @property
    def success(self) -> bool:
        return self.path is not None

    @property
    def stem(self) -> str:
        return self.command.replace("-", "_")


def certified_blocks(query: Query, bb: BuildingBlocks3D | None = None) -> BuildingBlocks3D:
    """Building blocks of ``query``'s environment whose edge check is certified: ``bb`` itself
    when its query plans with certified edges, else new ones."""
    if query.edge_check == "certified" and bb is not None:
        return bb
    return replace(query, edge_check="certified").blocks()


def path_certified(query: Query, path: np.ndarray | None, bb=None) -> bool | None:
    """Whether every edge of ``path`` (m, 6) [rad] is certified collision free (None without a
    path): True by construction when ``query`` plans with certified edges, else checked."""
    if path is None:
        return None
    if query.edge_check == "certified" or len(path) < 2:
        return True
    edges = certified_blocks(query, bb).certified_edge_validity_checker(path[:-1], path[1:])
    return bool(np.all(edges))


def _plan(command: str, query: Query, bb, settings: dict, timed, edges, iterations=None):
    """The UR5ePlan of a planner's repeated run ``timed`` (``timing.repeat``: the first run's
    result, with path, cost, runtime_s, nodes, and the seconds of every repeat)."""
    result, times = timed.answer, list(timed.times)
    start, goal = query.configurations()
    path = None if result.path is None else np.asarray(result.path)
    return UR5ePlan(
        command=command,
        query=query,
        start=start,
        goal=goal,
        settings=settings,
        path=result.path,
        cost=result.cost,
        runtime_s=float(np.median(times)),
        nodes=result.nodes,
        edges=edges,
        iterations=iterations,
        bb=bb,
        runtime_s_repeats=list(times),
        path_certified=path_certified(query, path, bb),
    )


def compute_prm(
    query: Query = Query(),
    n: int = 200,
    k_rule="kprm",
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
) -> UR5ePlan:
    """A fresh PRM of ``n`` milestones, k from ``k_rule`` (``twoD.prm.resolve_k``), for
    ``query``, its path shortened too when ``shortcut``; ``progress`` is called with a line
    before the work."""
    start, goal = query.configurations()
    bb = query.blocks()
    k = resolve_k(k_rule, n, bb.dof)
    if progress:
        progress(f"env {query.env}, n = {n}, k = {k} (rule {k_rule}), seed {query.seed} ...")
    timed = timing.repeat(
        lambda: PRMController(start, goal, bb, seed=query.seed).plan(n, k),
        seconds=lambda plan: plan.runtime_s,
        again=lambda plan: plan.path is not None,  # a run without a path is timed once
    )
    settings = {"n": n, "k_rule": str(k_rule), "k": k}
    result = _plan("ur5e-prm", query, bb, settings, timed, edges=timed.answer.edges)
    return result.shortened(progress) if shortcut else result


def compute_rrt(
    query: Query = Query(),
    p_bias: float = 0.05,
    max_step: float = 0.5,
    max_iterations: int = 20000,
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
) -> UR5ePlan:
    """A goal-biased RRT (goal bias ``p_bias``, extensions up to ``max_step`` in the UR5e's
    weighted metric, at most ``max_iterations`` samples) for ``query``, its path shortened too
    when ``shortcut``; ``progress`` is called with a line before the work and with the tree's
    growth."""
    start, goal = query.configurations()
    bb = query.blocks()
    if progress:
        progress(
            f"env {query.env}, p_bias {p_bias:g}, max step {max_step:g}, seed {query.seed} ..."
        )
    grown = (lambda it, nodes: progress(f"{it} samples, {nodes} nodes")) if progress else None
    runs = []

    def plan_once():
        # The RRT owns its goal bias and generator (the same draws as BuildingBlocks3D.sample);
        # only the first run reports its growth.
        planner = RRTPlanner(
            bb, start, goal, max_step, p_bias=p_bias, seed=query.seed, max_iterations=max_iterations
        )
        runs.append(None)
        return planner.plan(grown if len(runs) == 1 else None)

    timed = timing.repeat(
        plan_once, seconds=lambda res: res.runtime_s, again=lambda res: res.path is not None
    )
    res = timed.answer
    settings = {"p_bias": p_bias, "max_step": max_step, "max_iterations": max_iterations}
    # A tree has one edge fewer than nodes.
    result = _plan("ur5e-rrt", query, bb, settings, timed, res.nodes - 1, res.iterations)
    return result.shortened(progress) if shortcut else result


def to_json(plan: UR5ePlan) -> dict:
    """Content of ``ur5e_prm.json`` / ``ur5e_rrt.json``: the query (``resolution`` None with
    certified edges, which do not use it), settings, path, ``path_certified`` and sizes, then
    what the writeup derives: for the PRM the k rule's TeX label (``k_rule_tex``); the
    straight motion's cost start -> goal in the planner's metric (``straight_cost``,
    ``BuildingBlocks3D.compute_distance``) and the path's cost over it (``detour_ratio``, None
    without a path)."""
    data = {
        "command": plan.command,
        "env": plan.query.env,
        "start": plan.start.tolist(),
        "goal": plan.goal.tolist(),
        **plan.settings,
        "seed": plan.query.seed,
        "edge_check": plan.query.edge_check,
        "resolution": plan.query.resolution if plan.query.edge_check == "local-planner" else None,
        "success": plan.success,
        "path_certified": plan.path_certified,
        "path": None if plan.path is None else plan.path.tolist(),
        "cost": plan.cost,
        "runtime_s": plan.runtime_s,
    }
    if plan.runtime_s_repeats is not None:
        data["runtime"] = timing.summary(plan.runtime_s_repeats)
    if plan.iterations is not None:
        data["iterations"] = plan.iterations
    data["nodes"], data["edges"] = plan.nodes, plan.edges
    if "k_rule" in plan.settings:
        data["k_rule_tex"] = rule_labels(plan.settings["k_rule"])["tex"]
    bb = plan.bb if plan.bb is not None else plan.query.blocks()
    straight = float(bb.compute_distance(plan.start, plan.goal))
    data["straight_cost"] = straight
    data["detour_ratio"] = None if plan.cost is None or straight == 0 else plan.cost / straight
    if plan.shortcut is not None:
        data["shortcut"] = shortcutting.to_json(plan.shortcut)
    return data


def summary_line(plan: UR5ePlan) -> str:
    """One line on the path found: cost, length, roadmap or tree size, time."""
    return (
        f"path cost {plan.cost:.4f} through {len(plan.path)} configurations, "
        f"{plan.nodes} nodes, {plan.edges} edges, {plan.runtime_s:.2f} s (median of "
        f"{len(plan.runtime_s_repeats or [plan.runtime_s])})"
    )


def draw(plan: UR5ePlan, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """``<stem>.png`` (``KEY_FRAMES`` key frames along the path) and ``<stem>.gif`` (about
    ``GIF_FRAMES`` frames) in ``out_dir``; nothing without a path."""
    if plan.path is None:
        return []
    from threeD import visualizer

    bb, path = plan.bb, plan.path
    title = f"{plan.command}, env {plan.query.env}: cost {plan.cost:.3f}"
    png, gif = Path(out_dir) / f"{plan.stem}.png", Path(out_dir) / f"{plan.stem}.gif"
    if progress:
        progress("drawing key frames and the GIF ...")
    visualizer.save_key_frames(png, bb.transform, bb.env, path, title, KEY_FRAMES)
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    step = max(0.1, length / GIF_FRAMES)
    visualizer.save_path_gif(gif, bb.transform, bb.env, path, step=step)
    return [png, gif]


def save(
    plan: UR5ePlan,
    out_dir,
    figures: bool = True,
    progress: Callable[[str], None] | None = None,
) -> list[Path]:
    """With ``figures``, the pictures of :func:`draw`; then ``<stem>.json`` (:func:`to_json`)."""
    written = draw(plan, out_dir, progress) if figures else []
    return [*written, write_json(Path(out_dir) / f"{plan.stem}.json", to_json(plan))]
