"""Tethered robot: visibility-graph and G_h sizes, G_h build time and query time per map and L."""

from __future__ import annotations

import statistics
import time

import numpy as np
import shapely

from twoD.tether import HERE, TetherPlanner, load_tether_map

MAPS = ("map_tether.json", "map_tether_many.json")
REPEATS = 3
QUERIES = 20


def measure(name: str, L: float | None = None) -> dict:
    """Sizes and median times (seconds) of one map, with its own L unless ``L`` is given."""
    tmap = load_tether_map(HERE / name)
    L = tmap.L if L is None else L
    builds = []
    for _ in range(REPEATS):
        started = time.perf_counter()
        planner = TetherPlanner(tmap.env.obstacle_vertices, tmap.base, L)
        builds.append(time.perf_counter() - started)
    queries = [planner.query(tmap.p_s, tmap.p_t, tmap.w_s).seconds for _ in range(REPEATS)]
    rng = np.random.default_rng(0)
    random_times = []
    while len(random_times) < QUERIES:
        ends = rng.uniform(0, [tmap.env.xlimit[1], tmap.env.ylimit[1]], (2, 2))
        if shapely.contains_xy(planner.polygons[:, None], ends[:, 0], ends[:, 1]).any():
            continue
        p_s, p_t = ends
        classes = planner.classes_at(p_s)
        if classes:
            random_times.append(planner.query(p_s, p_t, classes[0].word).seconds)
    return {
        "map": name,
        "obstacles": len(planner.obstacles),
        "L": L,
        "V": planner.n_visibility_vertices,
        "E": planner.n_visibility_edges,
        "G_h": planner.n_gh_nodes,
        "build": statistics.median(builds),
        "query": statistics.median(queries),
        "random_query": statistics.median(random_times),
    }


def main() -> None:
    print(f"median of {REPEATS} builds; query = the map's query; random = median of {QUERIES}")
    print(f"{'map':<22} {'obst':>4} {'L':>5} {'V':>4} {'E':>5} {'G_h':>7} "
          f"{'build s':>8} {'query ms':>9} {'random ms':>10}")  # fmt: skip
    rows = [measure(name) for name in MAPS]
    rows += [measure("map_tether_many.json", L) for L in (90.0, 105.0, 135.0)]
    for r in rows:
        print(
            f"{r['map']:<22} {r['obstacles']:>4} {r['L']:>5g} {r['V']:>4} {r['E']:>5} "
            f"{r['G_h']:>7} {r['build']:>8.3f} {r['query'] * 1e3:>9.1f} "
            f"{r['random_query'] * 1e3:>10.1f}"
        )
