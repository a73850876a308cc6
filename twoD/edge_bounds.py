"""Certified planar edges: the motion bound of a straight joint-space step of the 4-link arm, the
clearances it is compared with, and the adaptive bisection of
``BuildingBlocks2D.edge_validity_checker``.

The motion bound. Along a step q(t) = a + t dq, dq = b - a, t in [0, 1] (joint angles relative,
radians; lengths in map units), link l turns at the constant absolute rate
w_l = dq_1 + ... + dq_l, and a point p of link j, seen in the frame of link a (a = 0: the map's
frame, w_0 = 0), moves with velocity v = sum_{a < i <= j} dq_i perp(p - J_i): turning joint i
moves p on a circle about the joint's pivot J_i. Writing p - J_i = l_i + ... + l_{m-1} + (p - J_m)
for i < m, with the link vectors l_i of length L_i, gives for every split joint m, a < m <= j,

    v = perp(sum_{a<i<m} (w_i - w_a) l_i + (w_m - w_a) (p - J_m) + sum_{m<i<=j} dq_i (p - J_i)),
    |v| <= sum_{a<i<m} |w_i - w_a| L_i + |w_m - w_a| |p - J_m| + sum_{m<i<=j} |dq_i| |p - J_i|,

and the bound is the least of these over m (m = a + 1 turns each joint about its own pivot, m = j
turns the links before link j rigidly): ``split_joint_terms`` and ``least_split``. The radii:
|p - J_i| <= rho_ij, the distance from pivot i to the farthest point of link j
(``EdgeBounds.reaches``). It changes only through the motion of link j in the frame of link i,
at a rate S_ij bounded as above with the reaches L_i + ... + L_j as radii; so along the step

    rho_ij(t) <= min(rho_ij(0) + S_ij t, rho_ij(1) + S_ij (1 - t), L_i + ... + L_j)
              <= min((rho_ij(0) + rho_ij(1) + S_ij) / 2, L_i + ... + L_j) =: r_ij,

and r_jj = L_j. With these radii the speed bound is a constant over the step: every point of
link j travels (path length) at most D_j in the map's frame, its end joint likewise, and every
point of link c at most the pair bound in the frame of link a (``EdgeBounds.motion``, 4 + 4 + 3
columns).

The clearances they are compared with, per valid configuration (map units; the rows that
``BuildingBlocks2D`` computes with its validity test, ``COLUMNS`` wide): columns 0-3 a lower bound
of each link's distance to the obstacles (exact for arms reaching into the obstacles' bounding
box, the distance to that box otherwise), 4-7 each moving joint's distance to the map border,
8-10 the distance between the links of each non-adjacent pair (1-3, 1-4, 2-4), then the six
reaches rho_ij (i < j) for the radii above.

Why a True answer is a proof. A point that travels at most D over the step lies within D t of
its place at a and within D (1 - t) of its place at b. If its clearance is c(a) at a and c(b) at
b and c(a) + c(b) > D, every t has D t < c(a) or D (1 - t) < c(b): it stays clear at every t, not
merely at checked configurations and not merely along the joints' traces (``EdgeBounds.certified``;
obstacles and links must stay strictly apart, touching being a collision, while joints may reach
the closed, convex map border). The links against the obstacles, the joints against the border
and the non-adjacent link pairs (whose relative motion only the joints between them cause) cover
obstacles, bounds and self-collision; adjacent links would have to fold to an angle of pi, which
a segment between valid end points (|q_i| < pi) never reaches, and the joint limits hold all
along, the joint box being convex.

The bisection (``bisect_edges``). Both end points are checked exactly, with their clearances. A
step that is not certified is split at its midpoint, which is checked exactly too; an invalid
midpoint rejects its edge, and an edge still not certified after ``max_depth`` halvings is
rejected as well. All pending steps of all edges are processed together, one batch per level.
Nothing slips between checks, so a False answer is a false positive only for an edge that passes
within about D / 2**max_depth of a collision, or for an edge leaving a configuration with a joint
exactly on the map border (clearance 0 there, so no step from it is ever certified; random
samples hit the border with probability zero).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np

from twoD.segments import dot2


def split_joint_terms(links, rates, radii, targets, reach=None):
    """Coefficients of the split-joint speed bounds of the module docstring.

    For each target (a, j), the points of link j seen in the frame of link a (a = -1: the map's
    frame), and each split joint m, a < m <= j, one bound
    sum_{a < l < m} |w_l - w_a| L_l + |w_m - w_a| r_mj + sum_{m < i <= j} |dq_i| r_ij (r_jj = L_j),
    a linear form in the rates |w_l - w_a| (``rates``: their (a, l), where (i - 1, i) is |dq_i|)
    and in products of a rate with a radius r_ij (``radii``: their (i, j), i < j). With ``reach``
    given, the radii are the constants reach[i, j] and the forms are linear.

    Returns
    -------
    linear : (F, B * T) coefficients of the F rates in the bounds, T = len(targets): column
        b * T + t is split number b of target t; targets with fewer than B splits repeat their
        first one, so that the least bound of target t is the minimum over b.
    prod_rate, prod_radius : (P,) rate and radius of each product needed.
    prod : (P, B * T) coefficients of the products.
    """
    rate_index = {r: f for f, r in enumerate(rates)}
    radius_index = {r: g for g, r in enumerate(radii)}
    splits = max(j - a for a, j in targets)
    linear = np.zeros((len(rates), splits, len(targets)))
    prod = {}  # (rate, radius) -> (splits, T) coefficients
    for t, (a, j) in enumerate(targets):
        for b in range(splits):
            m = a + 1 + b if a + 1 + b <= j else a + 1  # padding repeats the first split
            for i in range(a + 1, m):  # links before the split turn rigidly
                linear[rate_index[(a, i)], b, t] += links[i]
            for rate, i in [((a, m), m)] + [((i - 1, i), i) for i in range(m + 1, j + 1)]:
                if i == j or reach is not None:
                    linear[rate_index[rate], b, t] += links[j] if i == j else reach[i, j]
                else:
                    key = (rate_index[rate], radius_index[(i, j)])
                    prod.setdefault(key, np.zeros((splits, len(targets))))[b, t] += 1.0
    keys = sorted(prod)
    return (
        linear.reshape(len(rates), -1),
        np.array([f for f, _ in keys], dtype=int),
        np.array([g for _, g in keys], dtype=int),
        np.array([prod[key].ravel() for key in keys]).reshape(len(keys), linear[0].size),
    )


def least_split(terms: np.ndarray, targets: int) -> np.ndarray:
    """(S, B * T) split bounds (``split_joint_terms`` layout) -> (S, T) least over the splits."""
    least = terms[:, :targets].copy()
    for b in range(targets, terms.shape[1], targets):
        np.minimum(least, terms[:, b : b + targets], out=least)
    return least


class EdgeBounds:
    """The motion bound of the module docstring and its comparison with the clearances.

    Parameters
    ----------
    links : (n,) link lengths, map units.
    self_pairs : the non-adjacent link pairs (a, c) (0-based) whose distance is a clearance.
    tol : the contact tolerance of ``twoD.segments``, map units.

    Attributes
    ----------
    clearances : number of clearance columns compared with the bound (n + n + len(self_pairs)).
    columns : width of a clearance row, the reaches rho_ij included.
    """

    def __init__(self, links, self_pairs, tol: float) -> None:
        self.links = np.asarray(links, dtype=float)
        self.tol = float(tol)
        n = len(self.links)
        self.dof = n
        # reach[i, j]: largest distance from joint i (the pivot of link i) to a point of link j
        # over all configurations, L_i + ... + L_j (0 when i > j).
        reach = np.array(
            [[self.links[i : j + 1].sum() if i <= j else 0.0 for j in range(n)] for i in range(n)]
        )
        # Pivot-link pairs (i, j), i < j, whose actual reach rho_ij each configuration records.
        pairs = [(i, j) for j in range(n) for i in range(j)]
        self._rho_pivot = np.array([i for i, _ in pairs])
        self._rho_link = np.array([j for _, j in pairs])
        self._rho_max = reach[self._rho_pivot, self._rho_link]
        # Angular rates |w_c - w_a| of link c in the frame of link a (a = -1: the map's frame).
        rates = [(a, c) for a in range(-1, n - 1) for c in range(a + 1, n)]
        # w_c - w_a = dq_{a+1} + ... + dq_c: (S, n) steps @ (n, F) -> (S, F) rates.
        self._rate_matrix = np.array([[a < i <= c for a, c in rates] for i in range(n)], float)
        # The speed bounds: of rho_ij, j in frame i, with reaches as radii; then of the links and
        # of the link pairs, with the radii r_ij from the reaches at the step's ends.
        self._rho_terms = split_joint_terms(self.links, rates, pairs, pairs, reach)
        self._move_terms = split_joint_terms(
            self.links, rates, pairs, [(-1, j) for j in range(n)] + list(self_pairs), None
        )
        self._targets = n + len(self_pairs)
        self.clearances = 2 * n + len(self_pairs)
        self.columns = self.clearances + len(pairs)

    def reaches(self, pos: np.ndarray) -> np.ndarray:
        """(N, n + 1, 2) joint positions, base first -> (N, 6) rho_ij =
        max(|J_j - J_i|, |J_{j+1} - J_i|), the distance from pivot i to the farthest point of
        link j, for the pairs i < j (the last columns of a clearance row)."""
        piv = pos[:, self._rho_pivot]
        near = pos[:, self._rho_link] - piv
        far = pos[:, self._rho_link + 1] - piv
        return np.sqrt(np.maximum(dot2(near, near), dot2(far, far)))

    def motion(self, dq: np.ndarray, rho_a: np.ndarray, rho_b: np.ndarray) -> np.ndarray:
        """Motion bounds (S, 4 + 4 + 3), map units, of steps dq (S, 4) [rad] between
        configurations with reaches rho_a, rho_b (S, 6): of each link and each moving joint in
        the map's frame, and of each non-adjacent pair, matching the clearance columns."""
        n = self.dof
        rate = np.abs(dq @ self._rate_matrix)  # (S, F)
        speed = least_split(rate @ self._rho_terms[0], len(self._rho_max))
        rho = np.minimum(self._rho_max, 0.5 * (rho_a + rho_b + speed))
        linear, prod_rate, prod_radius, prod = self._move_terms
        terms = rate @ linear + (rate[:, prod_rate] * rho[:, prod_radius]) @ prod
        bound = least_split(terms, self._targets)
        return np.concatenate([bound[:, :n], bound], axis=1)

    # A step's bound holds its speed, not only its path length: half a step moves at most half.
    speed_bound = True

    def step_motion(self, qa, qb, ca, cb) -> np.ndarray:
        """(S, clearances) ``motion`` of the steps qa -> qb (S, 4) [rad] whose end rows ca, cb
        (S, columns) hold the reaches."""
        k = self.clearances
        return self.motion(qb - qa, ca[:, k:], cb[:, k:])

    def covers(self, ca, cb, motion) -> np.ndarray:
        """(S, clearances) True where the clearances at both ends of a step, ca and cb (S,
        columns), cover its motion bound (S, clearances), column by column: a link against the
        obstacles, a joint against the border, a pair of links. NaN (a column not computed at an
        end, an earlier step having proven it) covers nothing."""
        n, k = self.dof, self.clearances
        slack = ca[:, :k] + cb[:, :k] - motion * (1 + 1e-9)
        # Obstacles and links must stay strictly apart (touching is a collision), with a margin
        # far above the rounding error of the distances; joints may reach the border (the
        # bounds are closed), so a joint that does not move passes.
        out = slack > 1e-3 * self.tol
        out[:, n : 2 * n] = slack[:, n : 2 * n] >= 0
        return out

    def certified(self, qa, qb, ca, cb) -> np.ndarray:
        """(S,) True where one step's ends alone prove it free (``covers`` of its own
        ``step_motion``, every column)."""
        return self.covers(ca, cb, self.step_motion(qa, qb, ca, cb)).all(axis=1)


# Midpoints the store of points makes room for per edge before it grows.
MIDPOINTS_PER_EDGE = 12


class Points:
    """The configurations the bisection has checked, with their rows of ``evaluate``: a store
    that grows (amortised doubling), so that steps refer to their ends by index.

    Attributes
    ----------
    q : (P, dof) configurations, radians; rows : (P, width) their first ``width`` columns.
    """

    def __init__(self, q: np.ndarray, rows: np.ndarray, room: int = 0) -> None:
        """Start with ``q`` (P, dof) and their ``rows`` (P, width), with room for ``room``
        more points before the store grows (room not written costs no memory)."""
        self.size = len(q)
        self._q = np.empty((self.size + room, q.shape[1]))
        self._rows = np.empty((self.size + room, rows.shape[1]), dtype=rows.dtype)
        self._q[: self.size], self._rows[: self.size] = q, rows

    @property
    def q(self) -> np.ndarray:
        return self._q[: self.size]

    @property
    def rows(self) -> np.ndarray:
        return self._rows[: self.size]

    def add(self, q: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """Store ``q`` (M, dof) with ``rows`` (M, width); returns their indices (M,)."""
        need = self.size + len(q)
        if need > len(self._q):
            grow = max(need, 2 * len(self._q))
            for name in ("_q", "_rows"):
                old = getattr(self, name)
                new = np.empty((grow, old.shape[1]), dtype=old.dtype)
                new[: self.size] = old[: self.size]
                setattr(self, name, new)
        self._q[self.size : need], self._rows[self.size : need] = q, rows
        index = np.arange(self.size, need)
        self.size = need
        return index


@dataclass
class Steps:
    """The pending steps of the bisection, one row each.

    Attributes
    ----------
    edge : (S,) int index of the edge.
    ia, ib : (S,) int indices of the step's start and end in the bisection's ``Points``.
    motion : (S, clearances) the step's motion bound, column by column.
    done : (S, clearances) bool, True for the clearance columns proven free all along the step:
        by this step's own ends, or by a longer step it is part of (a proof for every t of that
        step holds for every t of a part of it).
    """

    edge: np.ndarray
    ia: np.ndarray
    ib: np.ndarray
    motion: np.ndarray
    done: np.ndarray

    def __len__(self) -> int:
        return len(self.edge)

    def take(self, rows: np.ndarray) -> Steps:
        """The steps selected by ``rows`` (an (S,) bool mask or an index array), all fields
        alike."""
        return Steps(*(getattr(self, f.name)[rows] for f in fields(self)))

    def halves(self, im: np.ndarray) -> Steps:
        """Each step split at its midpoint, the point of index im (S,): the first halves
        a -> m of all steps, then the second halves m -> b. Both keep their step's proven
        columns and its motion bound, which bounds a part of the step as well (the bisection
        tightens it)."""
        return Steps(
            np.concatenate([self.edge, self.edge]),
            np.concatenate([self.ia, im]),
            np.concatenate([im, self.ib]),
            np.concatenate([self.motion, self.motion]),
            np.concatenate([self.done, self.done]),
        )


def bisect_edges(
    bounds,
    evaluate: Callable[[np.ndarray, np.ndarray | None], tuple[np.ndarray, np.ndarray]],
    a: np.ndarray,
    b: np.ndarray,
    max_depth: int,
    ends: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The bisection of the module docstring on edges a -> b, (E, dof) each, radians.

    Parameters
    ----------
    bounds : the motion bound (``EdgeBounds``, or the UR5e's ``threeD.edge_checks.MotionBound``):
        ``clearances`` (the number of clearance columns), ``step_motion(qa, qb, ca, cb)`` and
        ``covers(ca, cb, motion)``, both (S, clearances), and ``speed_bound``: whether half a
        step moves at most half of the step's bound (then the halves take half of it, and the
        midpoints need no geometry for bounds of their own).
    evaluate : ``evaluate(q, need)`` maps (N, dof) configurations to their exact validity (N,)
        and rows (N, columns), filled for valid rows. ``need`` (N, clearances) bool names the
        clearance columns wanted at each row, or None for all (the edges' ends): with ``need``
        the configurations are midpoints of steps between valid ones (within the joint box), a
        column not wanted has been proven free there by a longer step, so its tests may be
        skipped, its value left NaN, and the validity judged on the wanted columns only. With
        ``need`` given and ``bounds.speed_bound``, the columns after the clearances are not
        read.
    a, b : (E, dof) the edges' end configurations.
    max_depth : the most halvings of an edge.
    ends : optional (ca, cb), the (E, columns) rows of ``evaluate(.., None)`` at a and b, which
        the caller then vouches are valid (a roadmap's nodes, checked once when added).

    Returns
    -------
    valid : (E,) bool
    steps : (E,) int, 2**d for the deepest level d bisected on each edge.
    """
    if ends is None:
        # Roadmap edges share their end points: evaluate each distinct configuration once.
        configs, inverse = np.unique(np.vstack([a, b]), axis=0, return_inverse=True)
        inverse = inverse.ravel()
        v_end, c_end = evaluate(configs, None)
        ia, ib = inverse[: len(a)], inverse[len(a) :]
        ok = v_end[ia] & v_end[ib]
        ca, cb = c_end[ia], c_end[ib]
    else:
        ca, cb = ends
        ok = np.ones(len(a), dtype=bool)
    depth = np.zeros(len(a), dtype=np.int64)
    eid = np.flatnonzero(ok)
    # With a speed bound the halves halve their step's bound: the clearances are all they need.
    width = bounds.clearances if bounds.speed_bound else ca.shape[1]
    ends = np.vstack([ca[eid], cb[eid]])[:, :width]
    # Room for about as many midpoints as a roadmap's edges need (some 6 to 7 each).
    points = Points(np.vstack([a[eid], b[eid]]), ends, room=MIDPOINTS_PER_EDGE * len(eid))
    ia, ib = np.arange(len(eid)), np.arange(len(eid), 2 * len(eid))
    motion = bounds.step_motion(a[eid], b[eid], ca[eid], cb[eid])
    steps = Steps(eid, ia, ib, motion, np.zeros(motion.shape, dtype=bool))
    for level in range(1, max_depth + 2):
        rows = points.rows
        steps.done |= bounds.covers(rows[steps.ia], rows[steps.ib], steps.motion)
        steps = steps.take(~steps.done.all(axis=1))
        if len(steps) == 0:
            break
        if level > max_depth:  # not certified after max_depth halvings
            ok[steps.edge] = False
            break
        depth[steps.edge] = level
        qm = 0.5 * (points.q[steps.ia] + points.q[steps.ib])
        vm, cm = evaluate(qm, ~steps.done)
        ok[steps.edge[~vm]] = False
        keep = ok[steps.edge]  # drop every step of an edge just rejected
        steps = steps.take(keep).halves(points.add(qm[keep], cm[keep, :width]))
        if bounds.speed_bound:
            steps.motion *= 0.5
        else:  # a bound of the path length only: each half gets its own, where it is less
            q, rows = points.q, points.rows
            own = bounds.step_motion(q[steps.ia], q[steps.ib], rows[steps.ia], rows[steps.ib])
            np.minimum(steps.motion, own, out=steps.motion)
    return ok, 2**depth
