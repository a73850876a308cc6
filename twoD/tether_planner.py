"""The tethered point robot's planner: the homotopy-augmented visibility graph G_h, the
admissible cable classes at a point, and shortest queries.

Why it is correct and what it costs (points 1 to 4 of section 3) is in the docstring of
`twoD.tether`; the words (h-signatures) are those of `twoD.homotopy`, the searches the one
Dijkstra of `twoD.graph`. All lengths are in map units.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass

import numpy as np
import shapely

from twoD import checks
from twoD.environment import as_number, as_points, as_polygon, as_vector
from twoD.graph import TooManyNodes, path_to, shortest_paths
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
# The default bound on G_h's size: at most a few seconds and some 100 MB on this project's machine
# (the default maps need at most 17,472 nodes; G_h grows about exponentially with L).
GH_MAX_NODES = 100_000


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
    max_nodes : int or None
        Largest G_h to build (default ``GH_MAX_NODES``; None: no bound). G_h grows about
        exponentially with L, so a long cable can ask for more than a machine holds; the
        build stops with a ValueError naming the cable length reached.
    """

    def __init__(self, obstacles, base, L: float, refs=None, max_nodes: int | None = GH_MAX_NODES):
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
        self.max_nodes = (
            max_nodes if max_nodes is None else checks.positive_int(max_nodes, "max_nodes")
        )
        self.g, self.parent = self._build_gh(self.L)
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

    def timed_visibility_graph(self) -> tuple[int, float]:
        """The visibility graph built again on the planner's obstacles (their tree and
        reference points kept): its number of edges and the seconds it took."""
        started = time.perf_counter()
        adjacency = self._visibility_graph()
        seconds = time.perf_counter() - started
        return sum(map(len, adjacency)) // 2, seconds

    def timed_gh(self, L: float | None = None) -> tuple[int, float]:
        """G_h built again on the planner's visibility graph for cable length ``L`` (default
        the planner's own), G_h alone: its number of nodes and the seconds it took."""
        L = self.L if L is None else as_number(L, "L", positive=True)
        started = time.perf_counter()
        g, _ = self._build_gh(L)
        return len(g), time.perf_counter() - started

    def _build_gh(self, L: float):
        """Dijkstra over (vertex, reduced word) from (base, ()), priority cable length, cut at L."""

        def edges(key, d):
            v, w = key
            return (((u, concat(w, c)), n) for u, n, c in self.adjacency[v] if d + n <= L)

        try:
            g, parent, _ = shortest_paths((self.base_index, ()), edges, max_nodes=self.max_nodes)
        except TooManyNodes as exc:
            raise ValueError(
                f"G_h for L = {L:g} would exceed {exc.max_nodes:,} nodes (reached at cable "
                f"length {exc.distance:.4g}); ask for a shorter cable, or lift the bound "
                "(max_nodes=None; --force on the command line)"
            ) from None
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
        return np.vstack([self.vertices[[v for v, _ in path_to(self.parent, key)]], point])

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

        dist, parent, end = shortest_paths((S, result.start.word), edges, stop=lambda k: k[0] == T)
        if end is None:
            return
        keys = path_to(parent, end)
        points = {S: result.p_s, T: result.p_t}
        result.path = np.array([points[v] if v in points else self.vertices[v] for v, _ in keys])
        result.length, result.reachable = dist[end], True
        result.target = targets[end[1]]
        # the motion retracts the cable while it walks the start cable's vertices backwards
        _, last = self._last_contact(result.p_s, result.start.word)
        cable_back = [(S, result.start.word), *path_to(self.parent, last)[::-1]]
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
        if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
            raise ValueError(f"path must be (m, 2) points, m >= 2, got shape {path.shape}")
        if not np.all(np.isfinite(path)):
            raise ValueError("path must be finite points")
        samples = checks.positive_int(samples, "samples")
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
