"""Tethered point robot: h-signatures, the homotopy-augmented visibility graph, shortest queries.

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
   a class is a tuple of signed obstacle numbers. A point on a ray's line counts as left of it
   (``x <= X``), the same as moving the ray right by an infinitesimal, so a base or query point
   on a ray needs no nudging. Cost: O(n) per straight segment for n obstacles.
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

Word = tuple[int, ...]


# --- words ---------------------------------------------------------------------------------------


def reduce_word(word) -> Word:
    """Free-group reduction of ``word`` (signed obstacle numbers): cancel adjacent ``x, -x``."""
    out: list[int] = []
    for letter in word:
        if out and out[-1] == -letter:
            out.pop()
        else:
            out.append(letter)
    return tuple(out)


def concat(w: Word, c: Word) -> Word:
    """Reduced product ``w + c`` of two reduced words (only the seam can cancel)."""
    k, n = 0, min(len(w), len(c))
    while k < n and w[-1 - k] == -c[k]:
        k += 1
    return w[: len(w) - k] + c[k:]


def invert(w: Word) -> Word:
    """The inverse word: the same curve walked backwards."""
    return tuple(-x for x in reversed(w))


def as_word(value, name: str, n_obstacles: int) -> Word:
    """``value`` as a reduced word over obstacles ``1..n_obstacles``; ValueError naming ``name``."""
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"{name} must be a list of signed obstacle numbers, got {value!r}")
    for x in value:
        if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x == 0:
            raise ValueError(f"{name} must hold nonzero integers, got {value!r}")
        if abs(x) > n_obstacles:
            raise ValueError(
                f"{name} has letter {x}; expected +-1..+-{n_obstacles} (one per obstacle)"
            )
    return reduce_word(int(x) for x in value)


# --- geometry ------------------------------------------------------------------------------------


def reference_points(obstacles: list[np.ndarray], avoid_x=()) -> np.ndarray:
    """One point inside each obstacle, shape (n, 2), whose upward rays define the h-signature.

    Each x is the middle of the widest gap between the x coordinates of all vertices, the
    ``avoid_x`` values and the references already chosen, within the obstacle's x range; y is the
    middle of the longest piece of that vertical line inside the obstacle. So no two rays share
    an x and no ray passes through a vertex.
    """
    taken = np.concatenate([p[:, 0] for p in obstacles] + [np.asarray(avoid_x, float)])
    refs = []
    for pts in obstacles:
        lo, hi = pts[:, 0].min(), pts[:, 0].max()
        xs = np.unique(np.concatenate([taken[(taken >= lo) & (taken <= hi)], [lo, hi]]))
        k = int(np.argmax(np.diff(xs)))
        x = 0.5 * (xs[k] + xs[k + 1])
        y0, y1 = pts[:, 1].min() - 1.0, pts[:, 1].max() + 1.0
        cut = shapely.intersection(shapely.Polygon(pts), shapely.LineString([(x, y0), (x, y1)]))
        piece = max(shapely.get_parts(cut), key=lambda g: g.length)
        ys = shapely.get_coordinates(piece)[:, 1]
        refs.append((x, 0.5 * (ys.min() + ys.max())))
        taken = np.append(taken, x)
    return np.array(refs, dtype=float).reshape(-1, 2)


def segment_words(a: np.ndarray, b: np.ndarray, refs: np.ndarray) -> list[Word]:
    """Crossing words of the straight segments a -> b, shape (M, 2) each, with the upward rays.

    Letters are ordered along each segment. A point with x <= X lies left of the ray at X.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    X, Y = refs[:, 0][None], refs[:, 1][None]
    right_a, right_b = a[:, :1] > X, b[:, :1] > X
    cross = right_a != right_b
    dx = b[:, :1] - a[:, :1]  # nonzero wherever a segment crosses a ray's line
    t = np.where(cross, (X - a[:, :1]) / np.where(dx == 0, 1.0, dx), 0.0)
    y = a[:, 1:] + t * (b[:, 1:] - a[:, 1:])
    cross &= y > Y
    letters = np.where(right_b, 1, -1) * np.arange(1, refs.shape[0] + 1)[None]
    order = np.argsort(np.where(cross, t, np.inf), axis=1, kind="stable")
    letters = np.take_along_axis(letters, order, axis=1)
    counts = cross.sum(axis=1)
    return [tuple(row[:k].tolist()) for row, k in zip(letters, counts, strict=True)]


def segment_word(a, b, refs: np.ndarray) -> Word:
    """Crossing word of one segment a -> b; see `segment_words`."""
    return segment_words(np.reshape(a, (1, 2)), np.reshape(b, (1, 2)), refs)[0]


def polyline_word(points: np.ndarray, refs: np.ndarray, start: Word = ()) -> Word:
    """Reduced word of the polyline ``points`` (K, 2), appended to the reduced word ``start``."""
    points = np.asarray(points, dtype=float)
    word = start
    for c in segment_words(points[:-1], points[1:], refs):
        word = concat(word, c)
    return word


def segments_free(a: np.ndarray, b: np.ndarray, polygons, tree=None) -> np.ndarray:
    """True where the segment a -> b (M, 2 each) misses the interior of every polygon.

    Grazing a boundary (along an edge or through a vertex) is free. A zero-length segment is free
    when its point is not inside a polygon.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    tree = shapely.STRtree(polygons) if tree is None else tree
    polygons = tree.geometries
    free = np.ones(len(a), dtype=bool)
    point = np.all(a == b, axis=1)
    if point.any():
        hit, _ = tree.query(shapely.points(a[point]), predicate="within")
        free[np.flatnonzero(point)[np.unique(hit)]] = False
    idx = np.flatnonzero(~point)
    if idx.size:
        lines = shapely.linestrings(np.stack([a[idx], b[idx]], axis=1))
        li, pi = tree.query(lines, predicate="intersects")
        blocked = ~shapely.touches(lines[li], polygons[pi])
        free[idx[np.unique(li[blocked])]] = False
    return free


def segment_free(a, b, polygons) -> bool:
    """True when one segment a -> b misses every polygon interior; see `segments_free`."""
    return bool(segments_free(np.reshape(a, (1, 2)), np.reshape(b, (1, 2)), polygons)[0])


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
        free = segments_free(a, b, self.polygons, self.tree)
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
        g: dict[tuple[int, Word], float] = {}
        parent: dict[tuple[int, Word], tuple[int, Word] | None] = {}
        tie = itertools.count()
        heap = [(0.0, next(tie), (self.base_index, ()), None)]
        while heap:
            d, _, key, par = heapq.heappop(heap)
            if key in g:
                continue
            g[key], parent[key] = d, par
            v, w = key
            for u, length, c in self.adjacency[v]:
                nd = d + length
                if nd <= self.L:
                    nk = (u, concat(w, c))
                    if nk not in g:
                        heapq.heappush(heap, (nd, next(tie), nk, key))
        return g, parent

    def _chain(self, key) -> list[tuple[int, Word]]:
        keys = []
        while key is not None:
            keys.append(key)
            key = self.parent[key]
        return keys[::-1]

    def _sight(self, point: np.ndarray, tolerance: float = 0.0):
        """Vertices seen from ``point``: indices, distances and words of the segments u -> point.

        ``tolerance`` > 0 shrinks the obstacles by that much: used only for points sampled on a
        path that grazes a boundary, where rounding may put the point a hair inside.
        """
        tree = self.tree
        if tolerance > 0:
            if getattr(self, "_shrunk", (None,))[0] != tolerance:
                shrunk = shapely.buffer(self.polygons, -tolerance, join_style="mitre")
                self._shrunk = (tolerance, shapely.STRtree(shrunk))
            tree = self._shrunk[1]
        ends = np.broadcast_to(point, self.vertices.shape)
        seen = np.flatnonzero(segments_free(self.vertices, ends, None, tree))
        dist = np.linalg.norm(self.vertices[seen] - point, axis=1)
        words = segment_words(self.vertices[seen], ends[seen], self.refs)
        return seen.tolist(), dist.tolist(), words

    def _polyline(self, keys, point=None) -> np.ndarray:
        pts = self.vertices[[v for v, _ in keys]]
        return pts if point is None else np.vstack([pts, point])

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
        return TetherClass(tuple(word), best, self._polyline(self._chain(key), point))

    def classes_at(self, point) -> list[TetherClass]:
        """Every admissible placement at ``point``: (word, cable length <= L, cable), by length."""
        point = as_vector(point, "point", 2)
        self._check_free(point, "point")
        best: dict[Word, tuple[float, tuple[int, Word]]] = {}
        for u, d, c in zip(*self._sight(point), strict=True):
            for w, g in self.by_vertex.get(u, ()):
                total = g + d
                if total <= self.L:
                    word = concat(w, c)
                    if word not in best or total < best[word][0]:
                        best[word] = (total, (u, w))
        out = [
            TetherClass(word, total, self._polyline(self._chain(key), point))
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
        if segment_free(result.p_s, result.p_t, self.polygons):
            from_s.append(
                (T, float(np.linalg.norm(result.p_t - result.p_s)),
                 segment_word(result.p_s, result.p_t, self.refs))
            )  # fmt: skip
        into_t = {u: (T, d, c) for u, d, c in zip(*self._sight(result.p_t), strict=True)}
        done: dict[tuple[int, Word], tuple[int, Word] | None] = {}
        tie = itertools.count()
        heap = [(0.0, next(tie), (S, result.start.word), None)]
        while heap:
            d, _, key, par = heapq.heappop(heap)
            if key in done:
                continue
            done[key] = par
            v, w = key
            if v == T:
                break
            edges = from_s if v == S else self.adjacency[v]
            if v in into_t:
                edges = [*edges, into_t[v]]
            for u, length, c in edges:
                nk = (u, concat(w, c))
                if nk not in done and (nk in self.g if u != T else nk[1] in targets):
                    heapq.heappush(heap, (d + length, next(tie), nk, key))
        else:
            return
        keys = []
        while key is not None:
            keys.append(key)
            key = done[key]
        keys.reverse()
        points = {S: result.p_s, T: result.p_t}
        result.path = np.array([points.get(v, self.vertices[v]) for v, _ in keys])
        result.length, result.reachable = d, True
        result.target = targets[keys[-1][1]]
        _, last = self._last_contact(result.p_s, result.start.word)
        cable_back = [(S, result.start.word), *self._chain(last)[::-1]]
        while (
            result.retract + 1 < min(len(keys), len(cable_back))
            and keys[result.retract + 1] == cable_back[result.retract + 1]
        ):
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
        vertex_words = [tuple(start_word)]
        for c in segment_words(path[:-1], path[1:], self.refs):
            vertex_words.append(concat(vertex_words[-1], c))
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
    w_s = as_word(query.get("START_WORD", []), f"{where}: QUERY.START_WORD", len(env.obstacles))
    for name, p in (("BASE", base), ("QUERY.START", p_s), ("QUERY.TARGET", p_t)):
        if not env.contains_points(p):
            raise ValueError(
                f"{where}: {name} ({p[0]:g}, {p[1]:g}) is outside the map "
                f"[0, {env.xlimit[1]:g}] x [0, {env.ylimit[1]:g}]"
            )
    return TetherMap(env.path, env, base, L, p_s, p_t, w_s)


def planner_for(tmap: TetherMap, L: float | None = None) -> TetherPlanner:
    """The planner of a loaded map, with its own L unless ``L`` is given."""
    return TetherPlanner(tmap.env.obstacles, tmap.base, tmap.L if L is None else L)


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
