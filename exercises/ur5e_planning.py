"""Planning for the UR5e with the generic PRM and goal-biased RRT: JSON, key frames, GIF.

The query is the example of the environment (``threeD.environment.query``: conf1 -> conf2 of
section 5.2.4 in environments 0 and 1) unless a start or goal is given in degrees. Edges are
checked as ``BuildingBlocks3D`` is told: "certified" (whole edges proven collision free) or
"local-planner" (configurations ``resolution`` radians apart, section 5.2.4). Costs are in the
weighted joint-space metric of ``BuildingBlocks3D.compute_distance``, times in seconds. Each
planner's settings are ``twoD.planning.UR5E_PRM`` and ``UR5E_RRT`` unless given, and each run is a
planning run of ``exercises.planning_run`` (timed by the timing rule, shortened on request).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

import cli
from exercises import planning_run
from exercises.bounds import Bound
from exercises.prm_analysis import rule_labels
from outputs import write_json
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import query
from twoD import checks
from twoD.planning import UR5E_PRM, UR5E_RRT, PRMSettings, RRTSettings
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
    edge_check : str
        One of ``EDGE_CHECKS``.
    resolution : float
        Local-planner step, radians (used by local-planner edges only).
    """

    env: int = 1
    start_deg: Sequence[float] | None = None
    goal_deg: Sequence[float] | None = None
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
    """One planning run of the UR5e and the path it found.

    Attributes
    ----------
    command : str
        "ur5e-prm" or "ur5e-rrt", also the stem of the files (with "_").
    query : Query
        Where and how it planned.
    settings : PRMSettings or RRTSettings
        The planner's settings (``twoD.planning``).
    start, goal : ndarray (6,)
        The query's configurations, radians.
    run : PlanningRun
        The run (``exercises.planning_run``): its result, repeated times and shortcut.
    k : int or None
        The PRM's number of neighbours (from its k rule); None for the RRT.
    bb : BuildingBlocks3D
        The building blocks planned with (for the pictures).
    path_certified : bool or None
        Whether every edge of the path is certified collision free (``certified_blocks``): True
        by construction with certified edges; with local-planner edges, checked after planning
        (a local-planner edge is blind between its configurations). None without a path.
    """

    command: str
    query: Query
    settings: PRMSettings | RRTSettings
    start: np.ndarray
    goal: np.ndarray
    run: planning_run.PlanningRun
    k: int | None = None
    bb: BuildingBlocks3D | None = field(default=None, repr=False, compare=False)
    path_certified: bool | None = None

    @property
    def success(self) -> bool:
        return self.run.success

    @property
    def path(self) -> np.ndarray | None:
        return self.run.result.path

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


def _planned(command, query, settings, bb, run, progress, shortcut, k=None) -> UR5ePlan:
    """The UR5ePlan of ``run``, its path certified (or checked) and shortened when asked for."""
    start, goal = query.configurations()
    if shortcut:
        run.shorten(certified_blocks(query, bb), settings.seed, progress)
    path = run.result.path
    return UR5ePlan(
        command, query, settings, start, goal, run, k, bb, path_certified(query, path, bb)
    )


def compute_prm(
    query: Query = Query(),
    settings: PRMSettings = UR5E_PRM,
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
) -> UR5ePlan:
    """A fresh PRM of ``settings.n`` milestones, k from its rule (``twoD.prm.resolve_k``), for
    ``query``, its path shortened too when ``shortcut``; ``progress`` is called with a line
    before the work."""
    start, goal = query.configurations()
    bb = query.blocks()
    n, seed = settings.n, settings.seed
    k = resolve_k(settings.k, n, bb.dof)
    if progress:
        progress(f"env {query.env}, n = {n}, k = {k} (rule {settings.k}), seed {seed} ...")
    run = planning_run.timed(lambda: PRMController(start, goal, bb, seed=seed).plan(n, k))
    return _planned("ur5e-prm", query, settings, bb, run, progress, shortcut, k)


def compute_rrt(
    query: Query = Query(),
    settings: RRTSettings = UR5E_RRT,
    progress: Callable[[str], None] | None = None,
    shortcut: bool = False,
) -> UR5ePlan:
    """A goal-biased RRT (``settings``: goal bias, extensions up to ``max_step`` in the UR5e's
    weighted metric, at most ``max_iterations`` samples) for ``query``, its path shortened too
    when ``shortcut``; ``progress`` is called with a line before the work and with the tree's
    growth."""
    start, goal = query.configurations()
    bb = query.blocks()
    s = settings
    if progress:
        progress(
            f"env {query.env}, p_bias {s.p_bias:g}, max step {s.max_step:g}, seed {s.seed} ..."
        )
    grown = (lambda it, nodes: progress(f"{it} samples, {nodes} nodes")) if progress else None
    runs = []

    def plan_once():
        # The RRT owns its goal bias and generator (the same draws as BuildingBlocks3D.sample);
        # only the first run reports its growth.
        planner = RRTPlanner(
            bb, start, goal, s.max_step, p_bias=s.p_bias, seed=s.seed,
            max_iterations=s.max_iterations,
        )  # fmt: skip
        runs.append(None)
        return planner.plan(grown if len(runs) == 1 else None)

    run = planning_run.timed(plan_once)
    return _planned("ur5e-rrt", query, settings, bb, run, progress, shortcut)


def to_json(plan: UR5ePlan) -> dict:
    """Content of ``ur5e_prm.json`` / ``ur5e_rrt.json``: the query (``resolution`` None with
    certified edges, which do not use it), the settings, ``path_certified``, the run
    (``planning_run.to_json``), then what the writeup derives: for the PRM the k rule's TeX
    label (``k_rule_tex``); the straight motion's cost start -> goal in the planner's metric
    (``straight_cost``, ``BuildingBlocks3D.compute_distance``) and the path's cost over it
    (``detour_ratio``, None without a path)."""
    s = plan.settings
    if isinstance(s, PRMSettings):
        settings = {"n": s.n, "k_rule": s.k, "k": plan.k}
    else:
        settings = {"p_bias": s.p_bias, "max_step": s.max_step, "max_iterations": s.max_iterations}
    cost = plan.run.result.cost
    bb = plan.bb if plan.bb is not None else plan.query.blocks()
    straight = float(bb.compute_distance(plan.start, plan.goal))
    return {
        "command": plan.command,
        "env": plan.query.env,
        "start": plan.start.tolist(),
        "goal": plan.goal.tolist(),
        **settings,
        "seed": s.seed,
        "edge_check": plan.query.edge_check,
        "resolution": plan.query.resolution if plan.query.edge_check == "local-planner" else None,
        "path_certified": plan.path_certified,
        **planning_run.to_json(plan.run),
        **({"k_rule_tex": rule_labels(s.k)["tex"]} if isinstance(s, PRMSettings) else {}),
        "straight_cost": straight,
        "detour_ratio": None if cost is None or straight == 0 else cost / straight,
    }


def summary_line(plan: UR5ePlan) -> str:
    """One line on the path found: cost, length, roadmap or tree size, time."""
    return planning_run.summary_line(plan.run)


def draw(plan: UR5ePlan, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """``<stem>.png`` (``KEY_FRAMES`` key frames along the path) and ``<stem>.gif`` (about
    ``GIF_FRAMES`` frames) in ``out_dir``; nothing without a path."""
    if plan.path is None:
        return []
    from threeD import visualizer

    bb, path = plan.bb, plan.path
    planner = "PRM" if plan.command == "ur5e-prm" else "RRT"
    title = f"{planner} path, env {plan.query.env}: cost {plan.run.result.cost:.3f}"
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


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py ur5e-prm`` and ``ur5e-rrt``, their defaults those of the query
    (``Query``) and of the planners' settings (``twoD.planning.UR5E_PRM``, ``UR5E_RRT``)."""
    q = Query()
    cli.option(parser, "--env", int, q.env, f"environment 0..3 (default {q.env})")
    settings = UR5E_PRM if command == "ur5e-prm" else UR5E_RRT
    cli.option(parser, "--seed", int, settings.seed, f"random seed (default {settings.seed})")
    for end in ("start", "goal"):
        text = f"{end} joint angles, degrees"
        cli.option(parser, f"--{end}", float, None, text, nargs=6, metavar="DEG")
    text = "certified: whole edges proven collision free (default); local-planner: "
    text += "configurations --resolution apart (section 5.2.4)"
    cli.option(parser, "--edge-check", str, q.edge_check, text, choices=EDGE_CHECKS)
    text = f"local planner step, radians (default {q.resolution:g}; with --edge-check "
    text += "local-planner)"
    cli.option(parser, "--resolution", float, None, text)
    parser.add_argument("--no-gif", action="store_true", help="skip the PNG and the GIF")
    cli.shortcut_option(parser)
    if command == "ur5e-prm":
        s = UR5E_PRM
        cli.option(parser, "--n", int, s.n, f"number of milestones (default {s.n})")
        cli.k_option(parser, s.k)
    else:
        s = UR5E_RRT
        text = f"goal bias of sampling (default {s.p_bias:g})"
        cli.option(parser, "--p-bias", float, s.p_bias, text)
        text = f"largest extension, weighted radians of the UR5e metric (default {s.max_step:g})"
        cli.option(parser, "--max-step", float, s.max_step, text)
        text = f"samples before giving up (default {s.max_iterations:,})"
        cli.option(parser, "--max-iterations", int, s.max_iterations, text)


# The longest UR5e edge within the joint limits [-pi, pi]^6 (radians): a local-planner edge is
# checked at up to LONGEST_EDGE / resolution configurations.
LONGEST_EDGE = 2 * math.pi * math.sqrt(6)


def _edge_configs(args) -> float:
    if args.edge_check != "local-planner":
        return 0.0
    resolution = Query.resolution if args.resolution is None else args.resolution
    return LONGEST_EDGE / resolution if resolution > 0 else 0.0


def _edge_checks(args) -> float:
    return args.n * resolve_k(args.k, max(int(args.n), 1), 6)


EDGE_BOUND = Bound(
    f"configurations per local-planner edge ({LONGEST_EDGE:.1f} rad / --resolution)",
    1e5,
    _edge_configs,
)
BOUNDS = {
    "ur5e-prm": (
        Bound("milestones n", 5e3, lambda a: a.n),
        Bound("edge checks (n k)", 2e5, _edge_checks),
        EDGE_BOUND,
    ),
    "ur5e-rrt": (
        # Up to about 5 ms a sample with certified edges (p_bias near 1, a blocked goal): 4 min.
        Bound("samples (--max-iterations)", 5e4, lambda a: a.max_iterations),
        EDGE_BOUND,
    ),
}


def _query(args) -> Query:
    """The query and edge-check options of the two planners' command lines."""
    from threeD.environment import QUERIES_DEG

    if args.env not in QUERIES_DEG:
        raise ValueError(f"--env must be one of {sorted(QUERIES_DEG)}, got {args.env}")
    if args.resolution is not None and args.edge_check != "local-planner":
        raise ValueError(
            f"--resolution {args.resolution:g} sets the local planner's step: it applies only "
            "with --edge-check local-planner (certified edges check every configuration)"
        )
    options = {"env": args.env, "edge_check": args.edge_check}
    if args.resolution is not None:
        options["resolution"] = args.resolution
    return Query(start_deg=args.start, goal_deg=args.goal, **options)


def main(args) -> int:
    """Plan for the UR5e from start to goal (default: conf1 -> conf2 of 5.2.4 in env 1) with the
    PRM (``ur5e-prm``) or the RRT (``ur5e-rrt``); print the path, write its files (the
    pictures unless --no-gif). Exit 1 without a path, or with a path that certified edges do
    not confirm."""
    say = cli.progress(args.command)
    if args.command == "ur5e-prm":
        settings = PRMSettings(n=args.n, k=args.k, seed=args.seed)
        plan = compute_prm(_query(args), settings, say, args.shortcut)
    else:
        settings = RRTSettings(args.p_bias, args.max_step, args.max_iterations, args.seed)
        plan = compute_rrt(_query(args), settings, say, args.shortcut)
    if plan.success:
        say(summary_line(plan))
    cli.done(*save(plan, args.out, figures=not args.no_gif, progress=say))
    if not plan.success:
        print(f"{plan.command}: no path found", file=sys.stderr)
        return 1
    if not plan.path_certified:
        print(
            f"{plan.command}: the path is not certified collision free (a local-planner edge "
            f"is blind between configurations {plan.query.resolution:g} rad apart); "
            "plan with --edge-check certified",
            file=sys.stderr,
        )
        return 1
    return 0
