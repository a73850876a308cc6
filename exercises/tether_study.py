"""The tethered robot's evidence (section 3): G_h and a query on two maps, G_h's growth with L.

The example map (twoD/map_tether.json) is solved at its own cable length L or a given one; the
second map (twoD/map_tether_many.json, 12 obstacles) gives the graph sizes and times of a
larger scene, and its G_h is rebuilt for L = 0.5, 0.625, ..., 1.125 times its L (``SWEEP``) to
show how the graph grows with the cable: by a nearly constant factor per step of L, i.e.
exponentially (``growth``). ``twoD.tether.solve_map`` does the solving and holds what the JSON
quotes of each map. Lengths are in map units, times in seconds.

Timing. Each time is a timed unit of ``exercises.timing``, one quantity each: the visibility
graph alone (built again on the map's obstacles), G_h alone (built again on that visibility
graph, ``TetherPlanner.timed_gh``), and the query (asked again of that G_h); the sweep's G_h
at the second map's own L is the same unit as that map's G_h. All units of the study run in
one interleaved ``repeat_each``. The summaries' ``*_time_s`` are medians, ``timing`` holds each
unit's ``timing.summary``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import cli
from exercises import timing
from exercises.bounds import CEILING
from exercises.fits import line_fit
from outputs import write_json
from twoD import tether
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
    """The example map, the second map, G_h's growth on it (``_timed``'s rows) and
    ``timing.design`` of the repeats."""

    example: SolvedMap
    many: SolvedMap
    gh_nodes_by_L: list[dict]
    timing: dict | None = None


def solve(map_path, L: float | None = None, progress=None, max_nodes=GH_MAX_NODES) -> SolvedMap:
    """Load ``map_path``, build G_h at ``L`` (default the map's; at most ``max_nodes`` nodes, None
    for no bound) and answer the map's query (times of this one run; ``compute`` repeats them)."""
    tmap = tether.load_tether_map(map_path)
    name = Path(map_path).name
    say = progress or (lambda line: None)
    say(f"{name}: building G_h, L = {tmap.L if L is None else L:g} ...")
    planner, result, summary = tether.solve_map(tmap, L, max_nodes)
    say(
        f"{name}: visibility graph {planner.n_visibility_vertices} vertices, "
        f"{planner.n_visibility_edges} edges; G_h {planner.n_gh_nodes} nodes"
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


# Seed of the order in which each round of the timing runs the units.
ORDER_SEED = 0
TIMING_INCLUDES = (
    "visibility_time_s = building the visibility graph of a map's obstacle vertices and base "
    "(its obstacle tree and reference points built before); gh_time_s = building G_h alone "
    "on that visibility graph (Dijkstra over (vertex, word) up to L); query_time_s = one "
    "query on that G_h (start placement, targets, the search); each the median of its repeats"
)


def _timed(maps: list[SolvedMap], lengths: list[float]) -> tuple[list[dict], list[dict], dict]:
    """Every time of the study in one interleaved ``repeat_each``: per map the visibility graph,
    G_h and the query, and G_h of the last map at each of ``lengths`` (one unit with the map's
    own G_h where L is its own). Returns per map its times (the summary's three medians and
    ``timing``), the growth rows (L, nodes, gh_time_s, gh_time) and ``timing.design``."""
    units = []
    for m in maps:
        tmap, planner = m.tmap, m.planner
        units += [
            planner.timed_visibility_graph,
            planner.timed_gh,
            lambda t=tmap, p=planner: (None, p.query(t.p_s, t.p_t, t.w_s).seconds),
        ]
    last, own = maps[-1].planner, len(units) - 2  # the last map's G_h unit
    sweep_units = []
    for L in lengths:
        if np.isclose(L, last.L, rtol=1e-12):
            sweep_units.append(own)
        else:
            sweep_units.append(len(units))
            units.append(lambda L=L: last.timed_gh(L))
    timed = timing.repeat_each(units, seconds=lambda out: out[1], seed=ORDER_SEED)
    per_map = []
    for i in range(len(maps)):
        names = ("visibility", "gh", "query")
        stats = {name: timed[3 * i + j].summary() for j, name in enumerate(names)}
        per_map.append(
            {f"{name}_time_s": stats[name]["median_s"] for name in names} | {"timing": stats}
        )
    rows = [
        {
            "L": float(L),
            "gh_nodes": int(timed[u].answer[0]),
            "gh_time_s": timed[u].median,
            "gh_time": timed[u].summary(),
        }
        for L, u in zip(lengths, sweep_units, strict=True)
    ]
    return per_map, rows, timing.design(timed, timing.RULE, TIMING_INCLUDES, ORDER_SEED)


def growth_summary(rows: list[dict]) -> dict:
    """How G_h grows along the sweep: the ratio of node counts between successive cable lengths,
    their geometric mean per step, the step of L, and the least-squares slope of ln(nodes)
    against L with its coefficient of determination (a constant ratio, R^2 near 1: exponential
    growth) and the increase of L that doubles G_h at that slope (``doubling_L``); with the rows'
    ``gh_time_s``, the time of G_h alone per node [s] at the first and the last L, and whether
    each step of L made G_h's time grow by more than its repeats' spread (``time_grows``: the
    fastest repeat at the larger L above the slowest at the smaller)."""
    L = np.array([r["L"] for r in rows], dtype=float)
    nodes = np.array([r["gh_nodes"] for r in rows], dtype=float)
    fit = line_fit(L, np.log(nodes)) if len(rows) >= 2 else None
    if fit is None:  # fewer than two cable lengths: no growth to state
        return {"ratios": [], "ratio_geomean": None, "step_L": None, "log_slope": None, "r2": None}
    ratios = nodes[1:] / nodes[:-1]
    slope, r2 = fit["slope"], fit["r2"]
    per_node = [r["gh_time_s"] / r["gh_nodes"] for r in rows if "gh_time_s" in r]
    spread = [r["gh_time"] for r in rows if "gh_time" in r]
    grows = [b["min_s"] > a["max_s"] for a, b in itertools.pairwise(spread)]
    return {
        "time_grows": grows if len(spread) == len(rows) else None,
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
    """Solve the example map at ``L`` and the second map at its own L, sweep the second map's
    G_h over ``sweep`` (fractions of its L), then time it all (``_timed``); ``progress`` is
    called with a line per step. ``max_nodes`` bounds every G_h (``TetherPlanner``; None: no
    bound)."""
    example = solve(map_path, L, progress, max_nodes)
    many = solve(many_path, None, progress, max_nodes)
    lengths = [f * many.tmap.L for f in sweep]
    if progress:
        shown = ", ".join(f"{x:g}" for x in lengths)
        progress(
            f"timing the visibility graphs, G_h (also for L = {shown}) and the queries in "
            "interleaved rounds ..."
        )
    per_map, rows, design = _timed([example, many], lengths)
    for solved, times in zip((example, many), per_map, strict=True):
        solved.summary.update(times)
    if progress:
        for solved in (example, many):
            t = solved.summary
            progress(
                f"{solved.tmap.path.name}: visibility graph {t['visibility_time_s'] * 1e3:.1f} ms, "
                f"G_h {t['gh_time_s'] * 1e3:.1f} ms, query {t['query_time_s'] * 1e3:.2f} ms"
            )
    return TetherStudy(example, many, rows, design)


def to_json(study: TetherStudy) -> dict:
    """Content of ``tether.json``: the summary of each map, the second with the growth rows and
    their ``growth_summary`` (``gh_growth``), and the timing (``timing.design``)."""
    return {
        "example": study.example.summary,
        "many": {
            **study.many.summary,
            "gh_growth": growth_summary(study.gh_nodes_by_L),
            "gh_nodes_by_L": study.gh_nodes_by_L,
        },
        "timing": study.timing,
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


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py tether``."""
    cli.map_option(parser, EXAMPLE_MAP, "tether map JSON")
    cli.option(parser, "--L", float, None, "cable length (default: the map's L)")
    text = "second map, for sizes and times (default: 12 obstacles)"
    cli.option(parser, "--many", cli.file_path, MANY_MAP, text)


BOUNDS: dict = {}
WHILE_RUNNING = {"tether": f"G_h nodes <= {GH_MAX_NODES:,} (checked while G_h is built)"}


def main(args) -> int:
    """Tethered robot: G_h and a query on a map (PNG, GIF), sizes and times on a second map."""
    say = cli.progress("tether")
    max_nodes = GH_MAX_NODES * (CEILING if args.force else 1)
    study = compute(args.map, args.L, args.many, say, max_nodes)
    cli.done(*save(study, args.out, progress=say))
    return 0
