"""Tethered-robot maps: the map file (obstacles, base, L and an example query), its planner,
the answer to its query with the numbers a writeup quotes, and the growth of G_h with L.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from twoD.environment import HERE, MapEnvironment, as_number, as_points, as_vector
from twoD.homotopy import Word, as_word
from twoD.tether_planner import GH_MAX_NODES, TetherPlanner


@dataclass
class TetherMap:
    """A tethered-robot map: obstacles, ``base`` (2,), ``L`` and one example query."""

    path: Path
    env: MapEnvironment
    base: np.ndarray
    L: float
    p_s: np.ndarray
    p_t: np.ndarray
    w_s: Word


def load_tether_map(path: str | Path = HERE / "map_tether.json") -> TetherMap:
    """Read a map with the keys of `twoD.environment` plus BASE, L and QUERY.

    ``QUERY`` is an object with START and TARGET ([x, y]) and START_WORD (the class w_s of the
    start cable, a list of signed obstacle numbers, 1-based).
    """
    env = MapEnvironment(path, dof=2)
    where, data = str(env.path), env.data
    for key in ("BASE", "L", "QUERY"):
        if key not in data:
            raise ValueError(f"{where}: missing key {key}")
    base = as_vector(data["BASE"], f"{where}: BASE", 2)
    L = as_number(data["L"], f"{where}: L", positive=True)
    query = data["QUERY"]
    if not isinstance(query, dict) or any(k not in query for k in ("START", "TARGET")):
        raise ValueError(f"{where}: QUERY must be an object with START, TARGET, START_WORD")
    p_s, p_t = as_points([query["START"], query["TARGET"]], f"{where}: QUERY.START/TARGET")
    w_s = as_word(
        query.get("START_WORD", []), f"{where}: QUERY.START_WORD", len(env.obstacle_vertices)
    )
    for name, p in (("BASE", base), ("QUERY.START", p_s), ("QUERY.TARGET", p_t)):
        if not env.contains_points(p):
            raise ValueError(
                f"{where}: {name} ({p[0]:g}, {p[1]:g}) is outside the map "
                f"[0, {env.xlimit[1]:g}] x [0, {env.ylimit[1]:g}]"
            )
    return TetherMap(env.path, env, base, L, p_s, p_t, w_s)


def planner_for(tmap: TetherMap, L: float | None = None, max_nodes=GH_MAX_NODES) -> TetherPlanner:
    """The planner of a loaded map, with its own L unless ``L`` is given (``max_nodes``: the
    bound on G_h, see ``TetherPlanner``)."""
    L = tmap.L if L is None else L
    return TetherPlanner(tmap.env.obstacle_vertices, tmap.base, L, max_nodes=max_nodes)


def solve_map(tmap: TetherMap, L: float | None = None, max_nodes=GH_MAX_NODES):
    """Build the planner of ``tmap``, answer its query; return (planner, result, summary dict).

    The summary holds what a writeup quotes: graph sizes, build and query times in seconds, the
    query and its answer (lengths in map units, words as lists).
    """
    planner = planner_for(tmap, L, max_nodes)
    result = planner.query(tmap.p_s, tmap.p_t, tmap.w_s)
    classes = planner.classes_at(tmap.p_t)
    summary = {
        "map": tmap.path.name,
        "obstacles": len(planner.obstacles),
        "L": planner.L,
        "visibility_vertices": planner.n_visibility_vertices,
        "visibility_edges": planner.n_visibility_edges,
        "gh_nodes": planner.n_gh_nodes,
        "visibility_time_s": planner.visibility_seconds,
        "build_time_s": planner.build_seconds,
        "query_time_s": result.seconds,
        "query": {"p_s": tmap.p_s.tolist(), "p_t": tmap.p_t.tolist(), "w_s": list(tmap.w_s)},
        "start_cable_length": result.start.length,
        "classes_at_target": len(classes),
        "target_class_lengths": [k.length for k in classes],
        "reachable": result.reachable,
        "reason": result.reason,
        "answer_length": result.length if result.reachable else None,
        "target_word": None if result.target is None else list(result.target.word),
        "target_cable_length": None if result.target is None else result.target.length,
        "retract_vertices": result.retract,
        "path": None if result.path is None else result.path.tolist(),
    }
    return planner, result, summary
