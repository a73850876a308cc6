"""The tethered robot's evidence (section 3): G_h and a query on two maps, G_h's growth with L.

The example map (twoD/map_tether.json) is solved at its own cable length L or a given one; the
second map (twoD/map_tether_many.json, 12 obstacles) gives the graph sizes and times of a
larger scene, and its G_h is rebuilt for L = 0.5, 0.625, ..., 1.125 times its L (``SWEEP``) to
show how the graph grows with the cable: by a nearly constant factor per step of L, i.e.
exponentially (``growth``). ``twoD.tether.solve_map`` does the solving and holds what the JSON
quotes of each map. Every time is a timed unit of ``exercises.timing`` (the visibility graph and
G_h built again, the query asked again): the summary's ``*_time_s`` are medians, ``timing``
holds the statistics and all repeats. Lengths are in map units, times in seconds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from exercises import timing
from outputs import write_json
from twoD import tether
from twoD.tether_map import planner_for
from twoD.tether_planner import GH_MAX_NODES

EXAMPLE_MAP = tether.HERE / "map_tether.json"
MANY_MAP = tether.HERE / "map_tether_many.json"
SWEEP = (0.5, 0.625, 0.75, 0.875, 1.0, 1.125)  # cable lengths of the growth sweep, units of L


@dataclass
class SolvedMap:
    """One map, its planner, the answer to its query and ``tether.solve_map``'s summary."""

    tmap: tether.TetherMap
    planner: tether.TetherPlanner
    result: tether.TetherQuery
    summary: dict

    @property
    def bounds(self) -> tuple:
        """((xmin, xmax), (ymin, ymax)) of the map, map units."""
        return (self.tmap.env.xlimit, self.tmap.env.ylimit)


@dataclass
class TetherStudy:
    """The example map, the second map and G_h's growth on it (``growth`` rows)."""

    example: SolvedMap
    many: SolvedMap
    gh_nodes_by_L: list[dict]


def solve(map_path, L: float | None = None, progress=None, max_nodes=GH_MAX_NODES) -> SolvedMap:
    """Load ``map_path``, build G_h at ``L`` (default the map's; at most ``max_nodes`` nodes, None
    for no bound) and answer the map's query."""
    tmap = tether.load_tether_map(map_path)
    name = Path(map_path).name
    say = progress or (lambda line: None)
    say(f"{name}: building G_h, L = {tmap.L if L is None else L:g} ...")
    planner, result, summary = tether.solve_map(tmap, L, max_nodes)
    summary = {**summary, **_timed(tmap, planner, L, max_nodes)}
    say(
        f"{name}: visibility graph {planner.n_visibility_vertices} vertices, "
        f"{planner.n_visibility_edges} edges; G_h {planner.n_gh_nodes} nodes in "
        f"{planner.build_seconds:.3f} s; query {result.seconds * 1e3:.1f} ms"
    )
    say(f"{name}: {summary['classes_at_target']} classes at the target")
    if result.reachable:
        say(
            f"{name}: answer {result.length:.3f} through {len(result.path)} points, target word "
            f"{list(result.target_word)}, cable {result.target.length:.3f}, retracting "
            f"{result.retract} cable segments"
        )
    else:
        say(f"{name}: {result.reason}")
    return SolvedMap(tmap, planner, result, summary)


def _timed(tmap, planner, L, max_nodes) -> dict:
    """The repeated times of one map: the visibility graph, the visibility graph with G_h, the
    query. Returns the summary's three median times and ``timing`` (statistics and repeats)."""
    visibility = []

    def build():
        built = planner_for(tmap, L, max_nodes)
        visibility.append(built.visibility_seconds)
        return built

    _, builds = timing.repeat(build, seconds=lambda built: built.build_seconds)
    _, query = timing.repeat(
        lambda: planner.query(tmap.p_s, tmap.p_t, tmap.w_s), seconds=lambda r: r.seconds
    )
    stats = {
        name: {**timing.stats(t), "repeats_s": t}
        for name, t in (("visibility", visibility), ("build", builds), ("query", query))
    }
    return {
        "visibility_time_s": stats["visibility"]["median_s"],
        "build_time_s": stats["build"]["median_s"],
        "query_time_s": stats["query"]["median_s"],
        "timing": stats,
    }


def growth(tmap, lengths, max_nodes=GH_MAX_NODES) -> list[dict]:
    """G_h of ``tmap`` at each cable length of ``lengths``: nodes and the repeated build time
    (the visibility graph with G_h; median, range and all repeats, seconds), builds in rounds;
    ``gh_time_s`` is the median time of G_h alone (the visibility graph's time taken off)."""
    gh_only: list[list[float]] = [[] for _ in lengths]

    def build(i: int, L: float):
        planner = planner_for(tmap, L, max_nodes)
        gh_only[i].append(planner.build_seconds - planner.visibility_seconds)
        return planner

    timed = timing.repeat_each(
        [lambda i=i, L=L: build(i, L) for i, L in enumerate(lengths)],
        seconds=lambda p: p.build_seconds,
    )
    return [
        {
            "L": planner.L,
            "gh_nodes": planner.n_gh_nodes,
            "build_time_s": float(np.median(times)),
            "build_time_min_s": float(min(times)),
            "build_time_max_s": float(max(times)),
            "build_time_s_repeats": times,
            "gh_time_s": float(np.median(gh)),
        }
        for (planner, times), gh in zip(timed, gh_only, strict=True)
    ]


def growth_summary(rows: list[dict]) -> dict:
    """How G_h grows along the sweep: the ratio of node counts between successive cable lengths,
    their geometric mean per step, the step of L, and the least-squares slope of ln(nodes)
    against L with its coefficient of determination (a constant ratio, R^2 near 1: exponential
    growth) and the increase of L that doubles G_h at that slope (``doubling_L``); with the rows'
    ``gh_time_s``, the time of G_h alone per node [s] at the first and the last L."""
    L = np.array([r["L"] for r in rows], dtype=float)
    nodes = np.array([r["gh_nodes"] for r in rows], dtype=float)
    if len(rows) < 2:
        return {"ratios": [], "ratio_geomean": None, "step_L": None, "log_slope": None, "r2": None}
    ratios = nodes[1:] / nodes[:-1]
    slope, intercept = np.polyfit(L, np.log(nodes), 1)
    fit = intercept + slope * L
    ss = float(np.sum((np.log(nodes) - np.log(nodes).mean()) ** 2))
    r2 = 1.0 - float(np.sum((np.log(nodes) - fit) ** 2)) / ss if ss > 0 else 1.0
    per_node = [r["gh_time_s"] / r["gh_nodes"] for r in rows if "gh_time_s" in r]
    return {
        "gh_time_per_node_first_s": per_node[0] if per_node else None,
        "gh_time_per_node_last_s": per_node[-1] if per_node else None,
        "doubling_L": float(np.log(2) / slope) if slope > 0 else None,
        "ratios": ratios.tolist(),
        "ratio_min": float(ratios.min()),
        "ratio_max": float(ratios.max()),
        "ratio_geomean": float(np.exp(np.mean(np.log(ratios)))),
        "step_L": float(np.mean(np.diff(L))),
        "log_slope": float(slope),
        "r2": r2,
    }


def compute(
    map_path=EXAMPLE_MAP,
    L: float | None = None,
    many_path=MANY_MAP,
    progress: Callable[[str], None] | None = None,
    max_nodes=GH_MAX_NODES,
    sweep=SWEEP,
) -> TetherStudy:
    """Solve the example map at ``L`` and the second map at its own L, then sweep the second
    map's G_h over ``sweep`` (fractions of its L); ``progress`` is called with a line per step.
    ``max_nodes`` bounds every G_h (``TetherPlanner``; None: no bound)."""
    example = solve(map_path, L, progress, max_nodes)
    many = solve(many_path, None, progress, max_nodes)
    lengths = [f * many.tmap.L for f in sweep]
    if progress:
        progress(f"{many.tmap.path.name}: G_h for L = {lengths} ...")
    return TetherStudy(example, many, growth(many.tmap, lengths, max_nodes))


def to_json(study: TetherStudy) -> dict:
    """Content of ``tether.json``: the summary of each map, the second with the growth rows and
    their ``growth_summary`` (``gh_growth``), and the timing rule."""
    return {
        "example": study.example.summary,
        "many": {
            **study.many.summary,
            "gh_growth": growth_summary(study.gh_nodes_by_L),
            "gh_nodes_by_L": study.gh_nodes_by_L,
        },
        "timing_rule": timing.RULE.to_json(),
    }


def draw(study: TetherStudy, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """tether.png and tether_many.png (each map's query: cables and motion) and, when the
    example's target is reachable, tether.gif (its motion) in ``out_dir``."""
    from twoD import tether_visualizer

    out_dir = Path(out_dir)
    written = [
        tether_visualizer.draw_tether_query(s.planner, s.result, out_dir / f"{stem}.png", s.bounds)
        for s, stem in ((study.example, "tether"), (study.many, "tether_many"))
    ]
    example = study.example
    if example.result.reachable:
        if progress:
            progress("animating the motion ...")
        gif = out_dir / "tether.gif"
        written.append(
            tether_visualizer.animate_tether_query(
                example.planner, example.result, gif, bounds=example.bounds
            )
        )
    return written


def save(study: TetherStudy, out_dir, progress: Callable[[str], None] | None = None) -> list[Path]:
    """The figures of :func:`draw`, then tether.json (:func:`to_json`), in ``out_dir``."""
    figures = draw(study, out_dir, progress)
    return [*figures, write_json(Path(out_dir) / "tether.json", to_json(study))]
