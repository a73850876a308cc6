"""Edge checks of the UR5e: the spec's local planner, and whole edges certified by clearance.

An edge is the straight joint-space segment q(t) = a + t dq, dq = b - a, t in [0, 1] (radians,
angles not wrapped). Both checks are strategy objects with one method
``valid(checker, q1, q2, max_configs) -> (E,) bool`` over a batch collision checker
(``threeD.collision.SphereCollisionChecker``), many edges at once; ``BuildingBlocks3D`` holds one
of each and uses one of them as its ``edge_check``:

- ``LocalPlannerEdges``, the local planner (section 5.2.4): m = max(min_configs,
  ceil(||dq|| / resolution) + 1) evenly spaced configurations, so neighbouring ones are at most
  ``resolution`` apart; a collision between two of them goes unseen;
- ``CertifiedEdges``: a True answer proves that no configuration of the edge collides.

The certificate. The arm is a chain of sphere segments (``Transform``): segment g belongs to link
l(g), which joints 0 .. l(g) move, and its sphere centres lie on the straight segment between its
two end centres. At a configuration, ``SphereCollisionChecker.clearances`` gives per segment a
lower bound of its gap to the floor (centre height minus radius) and to the obstacles (centre
distance minus the radii), and per checked segment pair a lower bound of the gap between their
spheres. Each gap of one sphere is a 1-Lipschitz function of its centre (for a pair: of the
centre's position relative to the other sphere), so it suffices to bound how far centres travel.

Speed of a point. Turning joint i at rate dq_i moves a point p of link l >= i with velocity
dq_i z_i x (p - o_i), (z_i, o_i) the joint's axis, of size |dq_i| d_i(p), d_i the distance from
p to the axis. So p travels (path length) at most sum_{i <= l} |dq_i| int_0^1 d_i(p, t) dt.

Distance to an axis. Axis i is fixed in the frame of link i - 1 (the modified DH transform turns
frame i about its own z axis, so that axis and its origin do not depend on q_i). The joints
before i move p and the axis rigidly together, and joint i turns p about the axis: d_i(p)
changes only through the joints i < j <= l, which move p relative to link i at a speed of at
most S_i = sum_{i < j <= l} |dq_j| rho_j, rho_j >= d_j the configuration-independent reach
(``Transform.sphere_joint_reach``). Distance to a line is 1-Lipschitz, so
d_i(t) <= min(d_i(0) + S_i t, d_i(1) + S_i (1 - t), rho_i); the integral of this tent over
[0, 1] is at most

    D_i = min(rho_i, (d_i(0) + d_i(1)) / 2 + S_i / 4)

(the tent's area is (d(0) + d(1)) / 2 + S / 4 - (d(1) - d(0))^2 / (4 S)). For a segment, d_i at
a configuration is the larger of its end centres' (distance to a line is convex, so it is
largest at an end), and rho_i, S_i are the largest over its spheres; its own joint gives
D_l = rho_l exactly (a centre keeps its distance to its own joint's axis). A segment's centres
travel at most M(g) = sum_{i <= l(g)} |dq_i| D_i(g).

Relative motion of a pair. For segments g of link A and h of link B >= A, the gap between a
sphere of g and one of h is fixed by the position of the second in the frame of link A, where
the first stands still and the second moves through the joints A < i <= B only:
M(h | A) = sum_{A < i <= B} |dq_i| D_i(h).

Why c(a) + c(b) > M proves a step free. A centre (for a pair: a relative centre) travels L(0, t)
from the step's start to q(t) and L(t, 1) from there to its end, L(0, t) + L(t, 1) <= M. The gap
is 1-Lipschitz: gap(t) >= c(a) - L(0, t) and gap(t) >= c(b) - L(t, 1), so
2 gap(t) >= c(a) + c(b) - M > 0 at every t, not only at checked configurations (touching is not
even reached). The comparison keeps a margin above rounding: M (1 + 1e-9) + 1e-9 m.

The bisection (``twoD.edge_bounds.bisect_edges``, the planar arm's). Both end points are checked
exactly, with their clearances; a step not certified is split at its midpoint, checked exactly
too; an invalid midpoint rejects its edge, and an edge still not certified after ``max_depth``
halvings is rejected as well. All pending steps of all edges form one batch per level. So a
False answer is either a proof of collision (a checked configuration collides) or a false
"invalid" for an edge that comes within about M / 2**(max_depth + 1) of a contact (a step is
certified once its bound is below twice the least clearance along it); never a false "valid".
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from twoD import checks
from twoD.edge_bounds import bisect_edges

# Most configurations the local planner checks on one edge: more is refused up front.
MAX_EDGE_CONFIGS = 10**9


@dataclass
class LocalPlannerEdges:
    """The spec's local planner on batches of edges: ``local_planner_counts`` configurations.

    Attributes
    ----------
    resolution : float
        Largest joint-space step (Euclidean norm, radians) between checked configurations.
    min_configs : int
        Least number of configurations checked per edge, at least 2 (the end points).
    """

    resolution: float = 0.1
    min_configs: int = 3

    def counts(self, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
        """(E,) configurations checked on edges q1 -> q2, (E, 6) each [rad]."""
        return local_planner_counts(q1, q2, self.resolution, self.min_configs)

    def valid(self, checker, q1: np.ndarray, q2: np.ndarray, max_configs: int) -> np.ndarray:
        """True (E,) where no checked configuration of edge q1[e] -> q2[e] collides; at most
        ``max_configs`` configurations are built and checked at once (a longer edge in parts)."""
        counts = self.counts(q1, q2)
        valid = np.empty(len(q1), dtype=bool)
        for start, stop in edge_groups(counts, max_configs):
            if counts[start] > max_configs:  # a single edge, in windows
                valid[start] = not _edge_collides(
                    checker, q1[start], q2[start], int(counts[start]), max_configs
                )
                continue
            configs, edge = edge_configs(q1[start:stop], q2[start:stop], counts[start:stop])
            hit = checker.collide(configs)
            valid[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
        return valid


def local_planner_counts(
    q1: np.ndarray, q2: np.ndarray, resolution: float, min_configs: int
) -> np.ndarray:
    """m_e = max(min_configs, ceil(||q2[e] - q1[e]|| / resolution) + 1) for edges (E, 6).

    Euclidean norm in joint space, radians: neighbouring checked configurations are at most
    ``resolution`` apart. Computed in floating point and checked before any conversion.

    Raises
    ------
    ValueError
        When ``resolution`` is not positive, or an edge would need more than
        ``MAX_EDGE_CONFIGS`` configurations (the message names the resolution, the edge's
        length and the count).
    """
    if not resolution > 0:
        raise ValueError(f"resolution must be a positive number of radians, got {resolution!r}")
    length = np.linalg.norm(q2 - q1, axis=1)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        ratio = length / resolution
        # Rounding keeps an exact multiple of the resolution from gaining a configuration.
        counts = np.maximum(float(min_configs), np.ceil(np.round(ratio, 9)) + 1.0)
    too_many = ~(np.isfinite(ratio) & (counts <= MAX_EDGE_CONFIGS))
    if np.any(too_many):
        e = int(np.flatnonzero(too_many)[0])
        raise ValueError(
            f"the local planner cannot check an edge of length {length[e]:.6g} rad at "
            f"resolution {resolution!r}: it needs {ratio[e] + 1:.6g} configurations "
            f"(min_configs {min_configs}), more than {MAX_EDGE_CONFIGS:.0e}"
        )
    return counts.astype(np.int64)


def edge_configs(q1: np.ndarray, q2: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """m[e] evenly spaced configurations on each edge q1[e] -> q2[e], both ends included.

    Returns
    -------
    configs : ndarray, shape (sum m, 6)
        Edge by edge, from q1[e] to q2[e], radians.
    edge : ndarray of int, shape (sum m,)
        The edge of each row.
    """
    edge = np.repeat(np.arange(len(q1)), m)
    first = np.cumsum(m) - m
    frac = (np.arange(len(edge)) - first[edge]) / (m[edge] - 1)
    # (1 - f) q1 + f q2 gives both end points exactly.
    configs = (1 - frac)[:, None] * q1[edge] + frac[:, None] * q2[edge]
    return configs, edge


def edge_groups(counts: np.ndarray, max_configs: int) -> Iterator[tuple[int, int]]:
    """(start, stop) of runs of edges whose configurations fit in max_configs (>= 1 edge)."""
    total = np.cumsum(counts)
    start = 0
    while start < len(counts):
        before = total[start - 1] if start else 0
        stop = max(start + 1, int(np.searchsorted(total, before + max_configs, side="right")))
        yield start, stop
        start = stop


def _edge_collides(checker, a: np.ndarray, b: np.ndarray, m: int, max_configs: int) -> bool:
    """Whether one of the m configurations of ``edge_configs`` on a -> b (6,) collides, built
    and checked ``max_configs`` at a time (the same configurations, bit for bit)."""
    for lo in range(0, m, max_configs):
        frac = np.arange(lo, min(m, lo + max_configs)) / (m - 1)
        if np.any(checker.collide((1 - frac)[:, None] * a + frac[:, None] * b)):
            return True
    return False


class MotionBound:
    """The motion bounds of the module docstring for one checker's segments and pairs.

    The terms |dq_i| D_i(g), i <= l(g), are laid out segment by segment, each segment's joints
    from its own down to 0: the motion of a row is then the sum of the first terms of its
    segment's block (all of them for the floor and obstacles, those of the joints after the
    lower link for a pair), and the rate S_i of a term is that of the term before it plus one
    joint's share.

    Parameters
    ----------
    checker : SphereCollisionChecker
        Supplies the arm (``transform``) and the rows of its ``clearances``.

    Attributes
    ----------
    clearance_rows : int
        Rows of ``checker.clearances`` (floor, obstacles, pairs), F + G + P.
    axis_segment, axis_joint : ndarray of int, shape (K,)
        The (segment g, joint i < l(g)) of each distance ``axis_distances`` gives, in order.
    columns : int
        Width of a row of ``CertifiedEdges.evaluate``: the clearances, then the K distances.
    """

    def __init__(self, checker) -> None:
        t = checker.transform
        link = t.segment_link
        n_seg, dof = len(link), t.sphere_joint_reach.shape[1]
        reach = t.sphere_joint_reach
        rho = np.array([reach[t.sphere_segment == g].max(axis=0) for g in range(n_seg)])
        term_seg = np.concatenate([np.full(link[g] + 1, g) for g in range(n_seg)])
        term_joint = np.concatenate([np.arange(link[g], -1, -1) for g in range(n_seg)])
        self._term_joint = term_joint
        self._term_rho = rho[term_seg, term_joint]
        level = link[term_seg] - term_joint  # 0: the segment's own joint, D = rho exactly
        self._own = np.flatnonzero(level == 0)
        # Per level m >= 1: its term columns, and their blocks (index into _own); the axis
        # distances come level by level, so that each level's are one slice.
        self._levels = [np.flatnonzero(level == m) for m in range(1, level.max() + 1)]
        self._blocks = [np.searchsorted(self._own, cols) - 1 for cols in self._levels]
        order = np.concatenate(self._levels)
        self.axis_segment, self.axis_joint = term_seg[order], term_joint[order]
        # The computation runs joint by joint: which segments, and where their distances go.
        self._by_joint = []
        for i in range(dof):
            rows = np.flatnonzero(self.axis_joint == i)
            self._by_joint.append((i, self.axis_segment[rows], rows))
        # Each clearance row: the segment that moves, and the last joint that does not count
        # (-1 for the floor and obstacles; the lower link of a pair).
        pa, pb = checker.pair_segments
        high = np.where(link[pb] >= link[pa], pb, pa)
        fl = checker.floor_segments
        mover = np.concatenate([fl, np.arange(n_seg), high])
        base = np.concatenate([np.full(len(fl) + n_seg, -1), np.minimum(link[pa], link[pb])])
        first = np.concatenate([[0], np.cumsum(link + 1)[:-1]])[mover]
        # Sums over [first, first + n) by reduceat on interleaved (start, stop) indices, the
        # terms padded with a zero column so that every stop is an index; n = 0 (a pair on one
        # link) gives no motion.
        self._ranges = np.ravel(np.column_stack([first, first + link[mover] - base]))
        self._still = np.flatnonzero(link[mover] == base)
        self.clearance_rows = len(mover)
        self.columns = self.clearance_rows + len(order)

    def axis_distances(self, frames: np.ndarray, start: np.ndarray, end: np.ndarray):
        """(K, N) d_i(g): the larger distance of segment g's end centres to joint i's axis.

        ``frames`` (6, 4, 3, N) from ``Transform.frames``; ``start``, ``end`` (G, 3, N) the
        segments' end centres, metres. The distance is the norm of the offset's components
        along the frame's x and y axes (no cancellation near the axis).
        """
        out = np.empty((len(self.axis_joint), start.shape[2]))
        for i, segs, rows in self._by_joint:
            if not len(segs):
                continue
            x, y, origin = frames[i, 0], frames[i, 1], frames[i, 3]  # (3, N)
            far = None
            for point in (start[segs], end[segs]):
                rel = point - origin
                u = rel[:, 0] * x[0] + rel[:, 1] * x[1] + rel[:, 2] * x[2]
                v = rel[:, 0] * y[0] + rel[:, 1] * y[1] + rel[:, 2] * y[2]
                d2 = u * u + v * v
                far = d2 if far is None else np.maximum(far, d2)
            out[rows] = np.sqrt(far)
        return out

    def motion(self, dq: np.ndarray, da: np.ndarray, db: np.ndarray) -> np.ndarray:
        """Motion bounds (S, ``clearance_rows``), metres, of steps dq (S, 6) [rad] between
        configurations with axis distances da, db (S, K): M(g) of the floor and obstacle rows,
        M(h | A) of the pair rows (module docstring)."""
        dq = np.abs(dq)
        joint, rho = self._term_joint, self._term_rho
        tent = np.zeros((len(dq), len(rho) + 1))  # D_i per term, a zero column for reduceat
        tent[:, self._own] = rho[self._own]
        rate = np.zeros((len(dq), len(self._own)))  # S_i of each segment's current level
        lo = 0
        for cols, block in zip(self._levels, self._blocks, strict=True):
            # The term before a column in its block is the next joint out: its share of S.
            rate[:, block] += dq[:, joint[cols - 1]] * rho[cols - 1]
            hi = lo + len(cols)
            half = 0.5 * (da[:, lo:hi] + db[:, lo:hi])
            tent[:, cols] = np.minimum(rho[cols], half + 0.25 * rate[:, block])
            lo = hi
        tent[:, :-1] *= dq[:, joint]
        motion = np.add.reduceat(tent, self._ranges, axis=1)[:, ::2]
        motion[:, self._still] = 0.0
        return motion

    # A bound of the path length over the step (a tent's integral), not of the speed: half a
    # step may take more than half of it, so the bisection bounds each half on its own.
    speed_bound = False

    @property
    def clearances(self) -> int:
        """The number of clearance columns of a row (``clearance_rows``), as the bisection
        (``twoD.edge_bounds.bisect_edges``) names them."""
        return self.clearance_rows

    def step_motion(self, qa, qb, ca, cb) -> np.ndarray:
        """(S, ``clearance_rows``) ``motion`` of the steps qa -> qb (S, 6) [rad] whose end rows
        ca, cb (S, ``columns``) hold the axis distances."""
        rows = self.clearance_rows
        return self.motion(qb - qa, ca[:, rows:], cb[:, rows:])

    def covers(self, ca, cb, motion) -> np.ndarray:
        """(S, ``clearance_rows``) True where both ends' clearances cover the step's motion
        bound, row by row of ``checker.clearances`` (floor, obstacles, pairs)."""
        rows = self.clearance_rows
        return ca[:, :rows] + cb[:, :rows] - motion * (1 + 1e-9) > 1e-9

    def certified(self, qa, qb, ca, cb) -> np.ndarray:
        """(S,) True where one step's ends alone prove it free, every row."""
        return self.covers(ca, cb, self.step_motion(qa, qb, ca, cb)).all(axis=1)


class CertifiedEdges:
    """Whole edges certified collision free by clearance and bisection (module docstring).

    Parameters
    ----------
    max_depth : int
        Halvings of an edge before it is rejected (default 16).
    exact, near : float
        Gaps [m] below which the clearances are exact, and computed from the segments rather
        than from bounding volumes (``SphereCollisionChecker.clearances``).
    edge_chunk : int
        Edges bisected together (the bisection's work arrays grow with it).
    """

    def __init__(
        self, max_depth: int = 16, exact: float = 0.02, near: float = 0.1, edge_chunk: int = 4096
    ) -> None:
        self.max_depth = checks.integer(max_depth, "max_depth", 0)
        self.exact = checks.positive(exact, "exact", "a positive number of metres")
        self.near = checks.positive(near, "near", "a positive number of metres")
        self.edge_chunk = checks.positive_int(edge_chunk, "edge_chunk")
        self._bound = None  # (checker, its MotionBound), built on first use

    def bound(self, checker) -> MotionBound:
        """``MotionBound(checker)``, kept while the checker is the same."""
        if self._bound is None or self._bound[0] is not checker:
            self._bound = (checker, MotionBound(checker))
        return self._bound[1]

    def evaluate(self, checker, q: np.ndarray, need=None) -> tuple[np.ndarray, np.ndarray]:
        """Exact validity (N,) of configurations q (N, 6) [rad] (``checker.collide``'s verdicts)
        and their rows (N, ``MotionBound.columns``): clearances, then axis distances, metres.
        Every row is computed whatever the bisection's ``need`` says."""
        bound, t = self.bound(checker), checker.transform
        valid = np.empty(len(q), dtype=bool)
        rows = np.empty((len(q), bound.columns))
        for lo in range(0, len(q), checker.chunk_size):
            hi = lo + checker.chunk_size
            frames = t.frames(q[lo:hi])
            start, step = t.segment_points_of(frames)
            end = start + (t.segment_count - 1)[:, None, None] * step
            hit, clear = checker.clearances(start, step, end, self.exact, self.near)
            valid[lo:hi] = ~hit
            rows[lo:hi, : bound.clearance_rows] = clear.T
            rows[lo:hi, bound.clearance_rows :] = bound.axis_distances(frames, start, end).T
        return valid, rows

    def valid(
        self, checker, q1: np.ndarray, q2: np.ndarray, max_configs: int, ends=None
    ) -> np.ndarray:
        """True (E,) where the whole edge q1[e] -> q2[e] is certified collision free; edges are
        bisected ``edge_chunk`` (at most ``max_configs``) at a time. ``ends``, optional: the
        (E, ``MotionBound.columns``) rows of ``evaluate`` at q1 and q2, for end points known
        to be free (they are then not checked again)."""
        bound = self.bound(checker)
        ok = np.zeros(len(q1), dtype=bool)
        chunk = max(1, min(self.edge_chunk, max_configs))
        for lo in range(0, len(q1), chunk):
            sl = slice(lo, lo + chunk)
            rows = None if ends is None else (ends[0][sl], ends[1][sl])
            ok[sl], _ = bisect_edges(
                bound, lambda q, need: self.evaluate(checker, q), q1[sl], q2[sl], self.max_depth,
                rows,
            )  # fmt: skip
        return ok
