"""Certified path shortcutting for any planning space (the planar arm, the UR5e).

``shortcut(path, bb, ...)`` shortens a path (m, dof) in the space's metric
(``bb.compute_distance``) with straight joint-space edges that ``bb.edge_validity_checker``
accepts. Both arms' checkers certify whole edges, so the shorter path is collision free all along,
as the input was. Every candidate of a round is checked in one batch call of the checker.

1. Shortcuts (after Geraerts and Overmars, "Creating high-quality paths for motion planning",
   IJRR 26(8), 2007): the path's vertices and about ``points`` more on its segments (at least
   one on each, at random in equal parts of it) are candidate corners; every edge between two of
   them shorter than the part of the path it would replace is checked at once, and the shortest
   path through the accepted ones and the path's own pieces replaces the path (the candidates are
   ordered along the path, so one sweep of dynamic programming finds it). A last round, after
   step 2, uses the vertices alone.
2. Corner relaxation: the path is cut into pieces of at most 1 / ``pieces`` of its length, then
   each round moves every other interior vertex v_i (even ones, then odd ones) towards the
   midpoint m of its neighbours, in all joints by 1, 1/2, 1/4 or 1/8 of the way, or all the way
   in some of the joints only (every proper subset of the planar arm's four joints; for more
   joints each joint alone and random subsets, 14 in all), whichever accepted move shortens
   |v_{i-1} v_i| + |v_i v_{i+1}| most. Moves in a few joints slide a corner along an obstacle
   that blocks the others; this tautens the path where no shortcut between its points is free.

Straight pieces of a segment of the path (where a shortcut leaves a segment, and the cuts of
step 2) are not checked again: their configurations are the segment's, accepted already (up to
the rounding of the interpolation, about 1e-16 rad, far inside the checkers' margins). A change
is kept only when strictly shorter, so the path never lengthens; its end points never change. It
stops where every corner presses against an obstacle: a shortcut across it collides and moving it
inward collides, and only a path in another homotopy class, which no local change reaches, could
be shorter.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass

import numpy as np

from twoD import checks
from twoD.sampling import make_rng

# Moves of a corner towards the midpoint of its neighbours in all joints, as fractions of the
# way; moves in fewer joints go all the way.
RELAX_FRACTIONS = (1.0, 0.5, 0.25, 0.125)
# Joint subsets moved per round: all of them for up to 4 joints, else a random draw of this many.
MAX_SUBSETS = 15
# Candidate edges of one shortcut round at most (all pairs of up to ~100 corners).
MAX_PAIRS = 5000


@dataclass
class ShortcutResult:
    """What ``shortcut`` did.

    Attributes
    ----------
    cost_before, cost_after : float
        Path cost before and after, the sum of ``bb.compute_distance`` along it.
    iterations : int
        Rounds of corner relaxation run.
    seconds : float
        Wall-clock time of the call.
    edges_checked : int
        Edges given to ``bb.edge_validity_checker`` in all.
    vertices_before, vertices_after : int
        Number of configurations of the input and of the returned path.
    """

    cost_before: float
    cost_after: float
    iterations: int
    seconds: float
    edges_checked: int
    vertices_before: int
    vertices_after: int

    @property
    def gain(self) -> float:
        """cost_before - cost_after, >= 0."""
        return self.cost_before - self.cost_after


def shortcut(
    path,
    bb,
    seed=None,
    iterations: int = 10,
    time_budget_s: float | None = None,
    points: int = 24,
    pieces: int = 8,
) -> tuple[np.ndarray, ShortcutResult]:
    """Shorten ``path`` by certified straight edges (module docstring).

    Parameters
    ----------
    path : array_like, shape (m, dof)
        Configurations from start to goal, each segment valid for ``bb``.
    bb : PlanningSpace
        Supplies ``edge_validity_checker`` (batches of edges), ``compute_distance`` and ``dof``.
    seed : None, int or numpy.random.Generator
        Source of the random points (``twoD.sampling.make_rng``; None follows numpy's global
        state).
    iterations : int
        Most rounds of corner relaxation (0: shortcuts only); they stop early after two rounds
        in a row that move nothing.
    time_budget_s : float or None
        No new round starts after this many seconds (None: no limit; a budget makes the result
        depend on the machine's speed).
    points, pieces : int
        Points added on the segments for the shortcut round, and pieces of the relaxation.

    Returns
    -------
    path : ndarray, shape (m', dof)
        The shortened path: the same end points, never longer than the input.
    result : ShortcutResult
    """
    t0 = time.perf_counter()
    path = np.array(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != bb.dof or len(path) < 2:
        raise ValueError(
            f"path must have shape (m, {bb.dof}) with m >= 2 configurations, got {path.shape}"
        )
    iterations = checks.integer(iterations, "iterations", 0)
    points = checks.integer(points, "points", 0)
    pieces = checks.integer(pieces, "pieces", 1)
    if time_budget_s is not None:
        time_budget_s = checks.positive(time_budget_s, "time_budget_s", "a positive number")
    rng = make_rng(seed)
    work = _Work(bb)
    vertices, before = len(path), work.cost(path)

    def in_time() -> bool:
        return time_budget_s is None or time.perf_counter() - t0 < time_budget_s

    path = work.shortcut_round(path, points, rng)
    rounds = idle = 0
    if iterations and in_time():
        path, origin = work.cut(path, pieces)
        still = np.ones(len(path), dtype=bool)
        while rounds < iterations and idle < 2 and in_time():
            moved = work.relax_round(path, rounds % 2, rng)
            idle = 0 if moved is not None else idle + 1
            if moved is not None:
                path, which = moved
                still[which] = False
            rounds += 1
        path = work.shortcut_round(_drop_cuts(path, origin, still), 0, rng)
    seconds = time.perf_counter() - t0
    after = work.cost(path)
    return path, ShortcutResult(before, after, rounds, seconds, work.checked, vertices, len(path))


class _Work:
    """The rounds of ``shortcut`` over one space, counting the edges checked."""

    def __init__(self, bb) -> None:
        self.bb = bb
        self.checked = 0

    def lengths(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(E,) ``compute_distance`` of edges a -> b, (E, dof) each."""
        return np.atleast_1d(np.asarray(self.bb.compute_distance(a, b), dtype=float))

    def cost(self, path: np.ndarray) -> float:
        """Sum of ``compute_distance`` along ``path`` (m, dof)."""
        return float(np.sum(self.lengths(path[:-1], path[1:])))

    def valid(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(E,) ``edge_validity_checker`` of edges a -> b, one batch call."""
        if not len(a):
            return np.zeros(0, dtype=bool)
        self.checked += len(a)
        return np.atleast_1d(np.asarray(self.bb.edge_validity_checker(a, b), dtype=bool))

    def shortcut_round(self, path: np.ndarray, points: int, rng) -> np.ndarray:
        """Step 1: the shortest path through the accepted edges between the vertices and
        ``points`` random points on the segments; ``path`` itself when nothing is shorter."""
        step = self.lengths(path[:-1], path[1:])
        total = float(step.sum())
        corners = [path[:1]]
        for s in range(len(path) - 1):
            k = max(1, round(points * step[s] / total)) if points and total > 0 else 0
            f = (np.arange(k) + rng.random(k)) / k  # one point in each k-th of the segment
            corners += [(1 - f)[:, None] * path[s] + f[:, None] * path[s + 1], path[s + 1 : s + 2]]
        corners = np.concatenate(corners)
        along = np.concatenate([[0.0], np.cumsum(self.lengths(corners[:-1], corners[1:]))])
        i, j = np.triu_indices(len(corners), 2)
        if len(i) > MAX_PAIRS:
            keep = np.sort(np.argsort(rng.random(len(i)))[:MAX_PAIRS])
            i, j = i[keep], j[keep]
        direct = self.lengths(corners[i], corners[j])
        # Only an edge shorter than the part of the path it replaces is worth a check.
        worth = direct < (along[j] - along[i]) * (1 - 1e-12)
        i, j, direct = i[worth], j[worth], direct[worth]
        ok = self.valid(corners[i], corners[j])
        best, prev = _shortest_ordered(np.diff(along), i[ok], j[ok], direct[ok])
        if not best < along[-1]:
            return path
        keep, b = [], len(corners) - 1
        while b >= 0:
            keep.append(b)
            b = prev[b]
        shorter = corners[keep[::-1]]
        return shorter if self.cost(shorter) < self.cost(path) else path

    def cut(self, path: np.ndarray, pieces: int) -> tuple[np.ndarray, np.ndarray]:
        """``path`` with each segment cut into pieces of at most 1 / ``pieces`` of its length,
        and the segment each new vertex was cut from (-1 for the path's own vertices)."""
        step = self.lengths(path[:-1], path[1:])
        total = float(step.sum())
        out, origin = [path[:1]], [[-1]]
        for s in range(len(path) - 1):
            n = max(1, math.ceil(pieces * step[s] / total)) if total > 0 else 1
            f = np.arange(1, n + 1) / n
            out.append((1 - f)[:, None] * path[s] + f[:, None] * path[s + 1])
            origin.append([s] * (n - 1) + [-1])
        return np.concatenate(out), np.concatenate(origin)

    def relax_round(self, path: np.ndarray, parity: int, rng):
        """Step 2 on the interior vertices of one parity: the moved path and the indices of the
        vertices moved, or None when none moved."""
        idx = np.arange(1 + parity, len(path) - 1, 2)
        if not len(idx):
            return None
        a, v, b = path[idx - 1], path[idx], path[idx + 1]
        mid = 0.5 * (a + b)
        moves = [v + f * (mid - v) for f in RELAX_FRACTIONS]
        for joints in _joint_subsets(path.shape[1], rng):
            moves.append(v.copy())
            moves[-1][:, joints] = mid[:, joints]
        cand = np.stack(moves, axis=1)  # (n, K, dof)
        n, k, dof = cand.shape
        flat = cand.reshape(-1, dof)
        a_k, b_k = np.repeat(a, k, axis=0), np.repeat(b, k, axis=0)
        old = self.lengths(a, v) + self.lengths(v, b)
        gain = np.repeat(old, k) - (self.lengths(a_k, flat) + self.lengths(flat, b_k))
        rows = np.flatnonzero(gain > 1e-12 * max(old.max(), 1.0))
        if not len(rows):
            return None
        ok = self.valid(
            np.concatenate([a_k[rows], flat[rows]]), np.concatenate([flat[rows], b_k[rows]])
        )
        rows = rows[ok[: len(rows)] & ok[len(rows) :]]
        if not len(rows):
            return None
        # The best accepted move of each vertex: rows sorted by gain, first of each vertex kept.
        rows = rows[np.argsort(-gain[rows], kind="stable")]
        vertex, first = np.unique(rows // k, return_index=True)
        moved = path.copy()
        moved[idx[vertex]] = flat[rows[first]]
        return moved, idx[vertex]


def _drop_cuts(path: np.ndarray, origin: np.ndarray, still: np.ndarray) -> np.ndarray:
    """``path`` without the cut vertices that relaxation left where they were cut and whose
    neighbours stayed on the same segment: the edge that replaces them is a piece of it."""
    keep = np.ones(len(path), dtype=bool)
    on = still & (origin >= 0)
    for i in range(1, len(path) - 1):
        if on[i] and all(still[j] and origin[j] in (origin[i], -1) for j in (i - 1, i + 1)):
            keep[i] = False
    return path[keep]


def _joint_subsets(dof: int, rng) -> list[np.ndarray]:
    """The proper non-empty subsets of the joints that relaxation moves alone: all of them for
    up to 4 joints (14), else MAX_SUBSETS - 1 drawn at random (each joint's singleton first)."""
    every = [np.array(c) for r in range(1, dof) for c in itertools.combinations(range(dof), r)]
    if len(every) <= MAX_SUBSETS - 1:
        return every
    rest = every[dof:]
    pick = np.argsort(rng.random(len(rest)))[: MAX_SUBSETS - 1 - dof]
    return every[:dof] + [rest[i] for i in np.sort(pick)]


def _shortest_ordered(step, i, j, direct) -> tuple[float, np.ndarray]:
    """Shortest path from corner 0 to the last over the steps between neighbours (``step``,
    (n - 1,)) and the edges i -> j (i < j) of lengths ``direct``: its length, and each
    corner's predecessor on it (-1 for corner 0)."""
    n = len(step) + 1
    into: dict[int, list[tuple[int, float]]] = {}
    for a, b, d in zip(i.tolist(), j.tolist(), direct.tolist(), strict=True):
        into.setdefault(b, []).append((a, d))
    best = np.empty(n)
    prev = np.arange(n) - 1
    best[0] = 0.0
    for b in range(1, n):
        best[b] = best[b - 1] + step[b - 1]
        for a, d in into.get(b, ()):
            if best[a] + d < best[b]:
                best[b], prev[b] = best[a] + d, a
    return float(best[-1]), prev


def densely_valid(path, bb, step: float) -> bool:
    """Whether every configuration of ``path`` (m, dof), sampled along each straight segment at
    most ``step`` radians apart (joint-space norm) and at its vertices, is valid for
    ``bb.config_validity_checker``: an independent re-check of a path, finer than any checker's
    own spacing."""
    path = np.asarray(path, dtype=float)
    step = checks.positive(step, "step", "a positive joint-space step in radians")
    for a, b in itertools.pairwise(path):
        m = max(2, math.ceil(float(np.linalg.norm(b - a)) / step) + 1)
        t = np.linspace(0.0, 1.0, m)[:, None]
        if not np.all(bb.config_validity_checker((1 - t) * a + t * b)):
            return False
    return True
