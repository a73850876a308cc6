"""Tethered point robot: the homotopy-augmented visibility graph G_h and shortest queries.

A point robot moves in the plane among pairwise disjoint polygonal obstacles; a taut elastic cable
of length at most ``L`` joins it to a fixed base ``p_b``. Obstacle boundaries are free (the robot
and the cable may graze them); obstacle interiors are not. All lengths are in map units.

1. Structure of a path. A placement is (robot position, homotopy class of the cable); the cable
   is the shortest curve from ``p_b`` to the robot in its class, so its length is a function of the
   placement. A motion from (p_s, w_s) is a polyline of the robot that bends only at obstacle
   vertices; its class evolves continuously and the target placement is (p_t, w_t) for some w_t.
   The optimal motion first retracts along the start cable from p_s back to one of its vertices
   (possibly p_s itself, a zero retraction), then follows the taut path from there to p_t in the
   class of ``reverse(start cable) + target cable``. Why: the free space with its path metric is
   locally CAT(0) (near a boundary point it is a convex set, or at a convex obstacle corner a
   Euclidean sector wider than pi), so by Cartan-Hadamard its universal cover is CAT(0). There the
   cable length is the distance to the lifted base, convex along every straight move, and the
   ball "cable <= L" is geodesically convex. Hence the constraint never binds between bends: the
   optimum is the cover's geodesic from the start lift to the nearest target lift whose cable is
   <= L, and checking the constraint at the bend points suffices. The geodesic shares its first
   part with the start cable (the retraction, ``TetherQuery.retract`` segments) up to the cable
   vertex where the two part. The robot may drive over its cable: only placements matter.
2. Encoding (the h-signature). Each obstacle ``i`` gets a reference point inside it (distinct x
   coordinates, none equal to a vertex x) and a ray straight up. A curve's word lists, in the order
   it meets them, the rays it crosses: letter ``+(i + 1)`` when crossing ray i from left to right,
   ``-(i + 1)`` from right to left (1-based so that the sign is never lost). Adjacent inverse pairs
   cancel (free-group reduction); equal neighbours do not merge (``(1, 1)`` circles twice). Two
   curves with the same end points are homotopic exactly when their reduced words are equal, so
   a class is a tuple of signed obstacle numbers. A point on a ray's line counts as left of it,
   so a base or query point on a ray needs no nudging (conventions and code: `twoD.homotopy`).
   Cost: O(n) per straight segment for n obstacles.
3. G_h, the homotopy-augmented visibility graph. G is the visibility graph of the obstacle
   vertices plus ``p_b``; c(u, v) is the word of edge u -> v (c(v, u) is its inverse). A node of
   G_h is (vertex, reduced word). Dijkstra from (p_b, ()) with priority g = cable length: pop
   (v, w), settle it once, push (u, reduce(w + c(v, u))) with g + |vu| for every neighbour u,
   dropping pushes with g > L. A shortest curve in a class bends only at obstacle vertices, so the
   settled g is the taut cable's length and the parent chain is the cable. The search stops when
   the heap is empty; it is finite because a disc of radius L in the cover holds finitely many
   lifts of each vertex. Edges of G_h join (v, w) and (u, reduce(w + c(v, u))) when both are
   nodes. Cost: O(|E_h| log |E_h|) with |E_h| <= |V_h| * max degree of G (O(n^2) edges in G for
   n obstacle vertices). |V_h| grows with L: linearly around a single obstacle (one more class
   each way per loop that fits), exponentially with several (as reduced words of a length do).
4. Queries (p_s, p_t, w_s). New vertices: the start placement (p_s, w_s), and one target
   placement (p_t, w) for every class w whose cable at p_t is <= L (``classes_at``). New edges:
   from (p_s, w_s) to (u, reduce(w_s + c(p_s, u))) for every vertex u that p_s sees, when that
   node is in G_h; from every G_h node (v, w) with v seeing p_t to (p_t, reduce(w + c(v, p_t))) when
   that target placement is admissible; and p_s -> p_t directly when they see each other. The
   start cable is the best (u, w) in G_h with reduce(w + c(u, p_s)) = w_s (rejected when none has
   length <= L). A Dijkstra from (p_s, w_s) over G_h and these new parts, edge cost = robot
   travel, stops at the first target placement popped: that is the optimal motion (by point 1 it
   needs no check between nodes), its word the final class. Cost: O(n m) visibility for the two
   points (n vertices, m obstacle edges), O(|V_h|) for the classes at p_t, plus
   O(|E_h| log |E_h|) for the search, usually far less as it stops at the first target.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from twoD.environment import (
    HERE,
    MapEnvironment,
    as_number,
    as_points,
    as_polygon,
    as_vector,
)
from twoD.homotopy import (
    Word,
    as_word,
    concat,
    invert,
    reference_points,
    segment_free,
    segment_word,
    segment_words,
    segments_free,
)

Key = tuple[int, Word]  # a placement: (vertex id, reduced word of the cable)


# --- search --------------------------------------------------------------------------------------


def _dijkstra(source: Key, edges, stop=None):
    """Dijkstra over placements from ``source``.

    ``edges(key, d)`` yields (next key, edge length) for a key settled at distance ``d`` (so it
    can drop edges past a bound before building their keys). The search ends when ``stop(key)``
    is True for a settled key, or when the heap is empty. Returns (distance, parent) of the
    settled keys and the key that stopped it (None if none did). Ties pop in push order.
    """
    dist: dict[Key, float] = {}
    parent: dict[Key, Key | None] = {}
    tie = itertools.count()
    heap = [(0.0, next(tie), source, None)]
    while heap:
        d, _, key, par = heapq.heappop(heap)
        if key in dist:
            continue
        dist[key], parent[key] = d, par
        if stop is not None and stop(key):
            return dist, parent, key
        for nk, length in edges(key, d):
            if nk not in dist:
                heapq.heappush(heap, (d + length, next(tie), nk, key))
    return dist, parent, None


def _chain(parent: dict[Key, Key | None], key: Key) -> list[Key]:
    """The keys from the search's source to ``key``, following ``parent``."""
    keys = []
    while key is not None:
        keys.append(key)
        key = parent[key]
    return keys[::-1]


# --- results -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TetherClass:
    """A placement's cable: reduced ``word``, ``length``, polyline ``cable`` (K, 2) from p_b."""

    word: Word
    length: float
    cable: np.ndarray


@dataclass
class TetherQuery:
    """Answer of `TetherPlanner.query`.

    ``path`` (m, 2) is the robot's optimal motion, ``length`` its length (inf when unreachable,
    with ``reason`` saying why). ``path[: retract + 1]`` runs back along the start cable.
    """

    p_s: np.ndarray
    p_t: np.ndarray
    start: TetherClass
    reachable: bool
    reason: str = ""
    path: np.ndarray | None = None
    length: float = math.inf
    target: TetherClass | None = None
    retract: int = 0
    seconds: float = 0.0

    @property
    def start_cable(self) -> np.ndarray:
        return self.start.cable

    @property
    def target_cable(self) -> np.ndarray | None:
        return None if self.target is None else self.target.cable

    @property
    def target_word(self) -> Word | None:
        return None if self.target is None else self.target.word


# --- planner -------------------------------------------------------------------------------------


class TetherPlanner:
    """Homotopy-augmented visibility graph of a tethered point robot, and its queries.

    Parameters
    ----------
    obstacles : list of (V_i, 2) arrays, pairwise disjoint simple polygons, map units.
    base : (2,) the base point p_b, outside every obstacle interior.
    L : positive cable length, map units.
    refs : optional (n, 2) reference points, one strictly inside each obstacle with distinct x;
        by default `reference_points`. Any valid choice gives the same classes (other words).
    """

    def __init__(self, obstacles, base, L: float, refs=None):
        started = time.perf_counter()
        self.obstacles = [
            as_polygon(np.asarray(p, dtype=float).tolist(), f"obstacle {i}")
            for i, p in enumerate(obstacles)
        ]
        self.polygons = np.array([shapely.Polygon(p) for p in self.obstacles], dtype=object)
        self.tree = shapely.STRtree(self.polygons)
        self._trees = {0.0: self.tree}  # obstacle trees by shrink tolerance, see `_sight`
        self.L = as_number(L, "L", positive=True)
        self.base = as_vector(base, "base", 2)
        self._check_disjoint()
        self._check_free(self.base, "base")
        self.vertices = np.vstack([*self.obstacles, self.base[None]])
        self.base_index = len(self.vertices) - 1
        if refs is None:
            self.refs = reference_points(self.obstacles, avoid_x=[self.base[0]])
        else:
            self.refs = self._check_refs(refs)
        self.adjacency = self._visibility_graph()
        self.visibility_seconds = time.perf_counter() - started
        self.g, self.parent = self._build_gh()
        self.by_vertex: dict[int, list[tuple[Word, float]]] = {}
        for (v, w), g in self.g.items():
            self.by_vertex.setdefault(v, []).append((w, g))
        self.build_seconds = time.perf_counter() - started

    # sizes, for reports
    @property
    def n_visibility_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_visibility_edges(self) -> int:
        return sum(len(a) for a in self.adjacency) // 2

    @property
    def n_gh_nodes(self) -> int:
        return len(self.g)

    def _check_disjoint(self) -> None:
        left, right = self.tree.query(self.polygons, predicate="intersects")
        pairs = left < right
        if pairs.any():
            i, j = int(left[pairs][0]), int(right[pairs][0])
            raise ValueError(f"obstacles {i} and {j} intersect; expected disjoint obstacles")

    def _check_refs(self, refs) -> np.ndarray:
        refs = as_points(np.asarray(refs, dtype=float).tolist(), "refs")
        if len(refs) != len(self.obstacles):
            raise ValueError(f"refs has {len(refs)} points; expected {len(self.obstacles)}")
        for i, (poly, ref) in enumerate(zip(self.polygons, refs, strict=True)):
            if not shapely.contains_xy(poly, *ref):
                raise ValueError(f"refs[{i}] = {tuple(ref)} is not inside obstacle {i}")
        if len(np.unique(refs[:, 0])) != len(refs):
            raise ValueError("refs must have distinct x coordinates (parallel rays)")
        return refs

    def _check_free(self, point: np.ndarray, name: str) -> None:
        inside = np.flatnonzero(shapely.contains_xy(self.polygons, point[0], point[1]))
        if inside.size:
            raise ValueError(
                f"{name} = ({point[0]:g}, {point[1]:g}) lies inside obstacle {inside[0]}; "
                "expected a point in free space"
            )

    def _visibility_graph(self) -> list[list[tuple[int, float, Word]]]:
        n = len(self.vertices)
        i, j = np.triu_indices(n, k=1)
        a, b = self.vertices[i], self.vertices[j]
        free = segments_free(a, b, self.tree)
        i, j, a, b = i[free], j[free], a[free], b[free]
        lengths = np.linalg.norm(b - a, axis=1).tolist()
        words = segment_words(a, b, self.refs)
        adjacency: list[list[tuple[int, float, Word]]] = [[] for _ in range(n)]
        for u, v, d, c in zip(i.tolist(), j.tolist(), lengths, words, strict=True):
            adjacency[u].append((v, d, c))
            adjacency[v].append((u, d, invert(c)))
        return adjacency

    def _build_gh(self):
        """Dijkstra over (vertex, reduced word) from (base, ()), priority cable length, cut at L."""

        def edges(key, d):
            v, w = key
            return (((u, concat(w, c)), n) for u, n, c in self.adjacency[v] if d + n <= self.L)

        g, parent, _ = _dijkstra((self.base_index, ()), edges)
        return g, parent

    def _sight(self, point: np.ndarray, tolerance: float = 0.0):
        """Vertices seen from ``point``: indices, distances and words of the segments u -> point.

        ``tolerance`` > 0 shrinks the obstacles by that much: used only for points sampled on a
        path that grazes a boundary, where rounding may put the point a hair inside.
        """
        if tolerance not in self._trees:
            shrunk = shapely.buffer(self.polygons, -tolerance, join_style="mitre")
            self._trees[tolerance] = shapely.STRtree(shrunk)
        ends = np.broadcast_to(point, self.vertices.shape)
        seen = np.flatnonzero(segments_free(self.vertices, ends, self._trees[tolerance]))
        dist = np.linalg.norm(self.vertices[seen] - point, axis=1)
        words = segment_words(self.vertices[seen], ends[seen], self.refs)
        return seen.tolist(), dist.tolist(), words

    def _cable_points(self, key: Key, point: np.ndarray) -> np.ndarray:
        """The cable (K, 2): p_b, the vertices of the G_h chain to ``key``, then ``point``."""
        return np.vstack([self.vertices[[v for v, _ in _chain(self.parent, key)]], point])

    def _last_contact(self, point, word: Word, tolerance: float = 0.0):
        """(cable length, G_h node of the cable's last vertex) at ``point`` in class ``word``."""
        best, best_key = math.inf, None
        for u, d, c in zip(*self._sight(point, tolerance), strict=True):
            key = (u, concat(word, invert(c)))
            g = self.g.get(key)
            if g is not None and g + d < best:
                best, best_key = g + d, key
        return best, best_key

    def cable(self, point, word, tolerance: float = 0.0) -> TetherClass | None:
        """The taut cable ending at ``point`` (2,) in class ``word``, or None if longer than L.

        ``word`` must be reduced. ``tolerance`` (map units) is for points sampled on a path.
        """
        point = as_vector(point, "point", 2)
        best, key = self._last_contact(point, tuple(word), tolerance)
        if best > self.L:
            return None
        return TetherClass(tuple(word), best, self._cable_points(key, point))

    def classes_at(self, point) -> list[TetherClass]:
        """Every admissible placement at ``point``: (word, cable length <= L, cable), by length."""
        point = as_vector(point, "point", 2)
        self._check_free(point, "point")
        best: dict[Word, tuple[float, Key]] = {}
        for u, d, c in zip(*self._sight(point), strict=True):
            for w, g in self.by_vertex.get(u, ()):
                total = g + d
                if total <= self.L:
                    word = concat(w, c)
                    if word not in best or total < best[word][0]:
                        best[word] = (total, (u, w))
        out = [
            TetherClass(word, total, self._cable_points(key, point))
            for word, (total, key) in best.items()
        ]
        return sorted(out, key=lambda k: (k.length, len(k.word), k.word))

    def query(self, p_s, p_t, w_s) -> TetherQuery:
        """Shortest robot motion from placement (p_s, w_s) to p_t with the cable always <= L.

        Parameters
        ----------
        p_s, p_t : (2,) start and target points, map units, outside every obstacle interior.
        w_s : the start cable's class, signed obstacle numbers (1-based); reduced if it is not.

        Returns
        -------
        TetherQuery with the path, its length and the start and target cables; when no class
        at p_t has a cable <= L, ``reachable`` is False and ``reason`` says so.

        Raises
        ------
        ValueError when p_s or p_t is inside an obstacle, or w_s names no obstacle or needs a
        cable longer than L at p_s.
        """
        started = time.perf_counter()
        p_s, p_t = as_vector(p_s, "p_s", 2), as_vector(p_t, "p_t", 2)
        self._check_free(p_s, "p_s")
        self._check_free(p_t, "p_t")
        w_s = as_word(w_s, "w_s", len(self.obstacles))
        start = self.cable(p_s, w_s)
        if start is None:
            raise ValueError(
                f"w_s = {list(w_s)} is not admissible at p_s = ({p_s[0]:g}, {p_s[1]:g}): "
                f"its shortest cable is longer than L = {self.L:g}"
            )
        targets = {k.word: k for k in self.classes_at(p_t)}
        result = TetherQuery(p_s, p_t, start, reachable=False)
        if np.array_equal(p_s, p_t):
            result.reachable, result.path, result.length = True, np.array([p_s, p_t]), 0.0
            result.target = start
        elif targets:
            self._search(result, targets)
        if not result.reachable:
            result.reason = (
                f"unreachable with L = {self.L:g}: no cable of length <= L reaches "
                f"p_t = ({p_t[0]:g}, {p_t[1]:g}) in any homotopy class"
            )
        result.seconds = time.perf_counter() - started
        return result

    def _search(self, result: TetherQuery, targets: dict[Word, TetherClass]) -> None:
        """Dijkstra over placements from (p_s, w_s), cost = robot travel, until p_t pops."""
        S, T = -1, -2  # vertex ids of p_s and p_t, outside the graph's range
        from_s = [(u, d, invert(c)) for u, d, c in zip(*self._sight(result.p_s), strict=True)]
        if segment_free(result.p_s, result.p_t, self.tree):
            from_s.append(
                (T, float(np.linalg.norm(result.p_t - result.p_s)),
                 segment_word(result.p_s, result.p_t, self.refs))
            )  # fmt: skip
        into_t = {u: (T, d, c) for u, d, c in zip(*self._sight(result.p_t), strict=True)}

        def edges(key, _):
            v, w = key
            out = from_s if v == S else self.adjacency[v]
            if v in into_t:
                out = [*out, into_t[v]]
            for u, length, c in out:
                nk = (u, concat(w, c))
                if nk[1] in targets if u == T else nk in self.g:  # admissible placements only
                    yield nk, length

        dist, parent, end = _dijkstra((S, result.start.word), edges, stop=lambda k: k[0] == T)
        if end is None:
            return
        keys = _chain(parent, end)
        points = {S: result.p_s, T: result.p_t}
        result.path = np.array([points[v] if v in points else self.vertices[v] for v, _ in keys])
        result.length, result.reachable = dist[end], True
        result.target = targets[end[1]]
        # the motion retracts the cable while it walks the start cable's vertices backwards
        _, last = self._last_contact(result.p_s, result.start.word)
        cable_back = [(S, result.start.word), *_chain(self.parent, last)[::-1]]
        for here, back in zip(keys[1:], cable_back[1:], strict=False):
            if here != back:
                break
            result.retract += 1

    def cables_along(self, path, start_word, samples: int = 100):
        """Taut cables at points along a robot ``path`` (m, 2) that starts in class ``start_word``.

        Returns a list of (point (2,), word, TetherClass or None), at the path's vertices and at
        ``samples`` points evenly spaced by arc length, in path order.
        """
        path = np.asarray(path, dtype=float)
        seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.union1d(np.linspace(0.0, cum[-1], samples), cum)
        k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
        frac = np.where(seg[k] > 0, (s - cum[k]) / np.where(seg[k] > 0, seg[k], 1.0), 0.0)
        points = path[k] + frac[:, None] * (path[k + 1] - path[k])
        vertex_words = list(
            itertools.accumulate(
                segment_words(path[:-1], path[1:], self.refs), concat, initial=tuple(start_word)
            )
        )
        partial = segment_words(path[k], points, self.refs)
        tolerance = 1e-9 * max(1.0, float(np.abs(self.vertices).max()))
        out = []
        for point, kk, c in zip(points, k.tolist(), partial, strict=True):
            word = concat(vertex_words[kk], c)
            out.append((point, word, self.cable(point, word, tolerance)))
        return out


# --- maps ----------------------------------------------------------------------------------------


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


def planner_for(tmap: TetherMap, L: float | None = None) -> TetherPlanner:
    """The planner of a loaded map, with its own L unless ``L`` is given."""
    return TetherPlanner(tmap.env.obstacle_vertices, tmap.base, tmap.L if L is None else L)


def solve_map(tmap: TetherMap, L: float | None = None):
    """Build the planner of ``tmap``, answer its query; return (planner, result, summary dict).

    The summary holds what a writeup quotes: graph sizes, build and query times in seconds, the
    query and its answer (lengths in map units, words as lists).
    """
    planner = planner_for(tmap, L)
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


def gh_growth(tmap: TetherMap, lengths) -> list[dict]:
    """G_h node count and build time (seconds) of ``tmap`` for each cable length in ``lengths``."""
    out = []
    for L in lengths:
        planner = planner_for(tmap, L)
        out.append({"L": planner.L, "gh_nodes": planner.n_gh_nodes,
                    "build_time_s": planner.build_seconds})  # fmt: skip
    return out
