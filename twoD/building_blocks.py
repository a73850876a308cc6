"""BuildingBlocks2D: kinematics and collision checking of the planar 4-link arm, batch first.

The arm's base is fixed at the map origin (0, 0). Joint angles are relative: the absolute angle of
link i is q_1 + ... + q_i (radians). Every function takes one configuration, shape (4,), or a batch,
shape (N, 4), and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import numpy as np

from twoD.environment import MapEnvironment
from twoD.segments import (
    EdgeSet,
    cross2,
    dot2,
    points_in_polygon,
    segment_distance,
    segments_intersect,
)

LINK_LENGTHS = np.array([80.0, 70.0, 40.0, 40.0])  # map units
EE_FOV = np.pi / 3  # end-effector field of view, radians (+-pi/6 around the last link)
VIS_DIST = 60.0  # end-effector visibility distance, map units

# Non-adjacent link pairs (0-based link indices): these may never touch.
SELF_PAIRS = ((0, 2), (0, 3), (1, 3))

# Batches are processed in chunks so that the work arrays stay in cache: FK and bounds over
# FK_CHUNK configurations at a time, the (N, links, edges) obstacle tests over CHUNK.
FK_CHUNK = 8192
CHUNK = 1024


def _as_batch(q, dof: int, name: str = "q") -> tuple[np.ndarray, bool]:
    """``q`` as a float (N, dof) array and whether it was a single (dof,) configuration."""
    arr = np.asarray(q, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == dof:
        return arr[None, :], True
    if arr.ndim == 2 and arr.shape[1] == dof:
        return arr, False
    raise ValueError(f"{name} must have shape ({dof},) or (N, {dof}), got {arr.shape}")


class BuildingBlocks2D:
    """Distance, forward kinematics and validity of configurations and edges of the planar arm.

    Parameters
    ----------
    env : MapEnvironment, the map (bounds and obstacle polygons, map units).
    link_lengths : (4,) link lengths in map units.
    max_depth : maximum number of bisection levels of ``edge_validity_checker``; an edge not
        certified by then is reported invalid (a false positive, never a false negative).

    Attributes
    ----------
    dof : int, number of joints (4).
    limits : (4, 2) joint bounds [low, high] in radians, [-pi, pi] for every joint.
    metric_weights : (4,) weights of ``compute_distance``, all ones (plain Euclidean norm).
    links : (4,) link lengths in map units.
    ee_fov, vis_dist : end-effector field of view (radians) and visibility distance (map units).
    """

    def __init__(self, env: MapEnvironment, link_lengths=LINK_LENGTHS, max_depth: int = 24) -> None:
        self.env = env
        self.links = np.asarray(link_lengths, dtype=float)
        self.dof = len(self.links)
        self.limits = np.tile([-np.pi, np.pi], (self.dof, 1))
        self.metric_weights = np.ones(self.dof)
        self.ee_fov = EE_FOV
        self.vis_dist = VIS_DIST
        self.max_depth = int(max_depth)
        scale = max(env.xlimit[1], env.ylimit[1], self.links.sum())
        self.tol = 1e-9 * scale  # map units; see segments_intersect

        self.edges = EdgeSet(env.obstacles, self.tol)
        # The arm is connected and contains the fixed base, so an arm that crosses no obstacle
        # edge lies inside an obstacle exactly when the base does: one point-in-polygon test,
        # done here once, replaces a per-configuration test.
        base = np.zeros((1, 2))
        self._base_in_obstacle = any(points_in_polygon(base, p)[0] for p in env.obstacles)

        # reach[i, j]: largest distance from joint i (the pivot of link i) to a point of link j,
        # sum of link lengths i..j (0 when i > j). See edge_validity_checker.
        n = self.dof
        self._reach = np.array(
            [[self.links[i : j + 1].sum() if i <= j else 0.0 for j in range(n)] for i in range(n)]
        )
        # Relative-motion bound of each non-adjacent pair (a, c): only joints a+1..c move link c
        # relative to link a.
        self._pair_reach = np.zeros((n, len(SELF_PAIRS)))
        for k, (a, c) in enumerate(SELF_PAIRS):
            self._pair_reach[a + 1 : c + 1, k] = self._reach[a + 1 : c + 1, c]

    # --- distance ------------------------------------------------------------------------------

    def compute_distance(self, a, b):
        """Joint-space Euclidean distance, radians: (4,), (4,) -> float; (N, 4) -> (N,)."""
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        d = np.sqrt(np.sum(self.metric_weights * (a - b) ** 2, axis=-1))
        return float(d) if np.ndim(d) == 0 else d

    def compute_path_cost(self, path) -> float:
        """Sum of ``compute_distance`` over consecutive rows of a (m, 4) path, radians."""
        path, _ = _as_batch(path, self.dof, "path")
        if len(path) < 2:
            return 0.0
        return float(np.sum(self.compute_distance(path[1:], path[:-1])))

    # --- kinematics ----------------------------------------------------------------------------

    def compute_forward_kinematics(self, q) -> np.ndarray:
        """Link end positions in map units, base excluded: (4,) -> (4, 2); (N, 4) -> (N, 4, 2).

        Row i is the end of link i, sum over k <= i of L_k (cos t_k, sin t_k) with absolute
        angle t_k = q_1 + ... + q_k; the last row is the end effector.
        """
        batch, single = _as_batch(q, self.dof)
        pos = self._joints(batch)[0][:, 1:]
        return pos[0] if single else pos

    def _joints(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 4) configurations -> joint positions (N, 5, 2), base (origin) first, and unit
        direction of each link (N, 4, 2)."""
        theta = np.cumsum(q, axis=1)
        unit = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        pos = np.zeros((len(q), self.dof + 1, 2))
        np.cumsum(unit * self.links[:, None], axis=1, out=pos[:, 1:])
        return pos, unit

    # --- validity of configurations ------------------------------------------------------------

    def validate_robot(self, positions) -> np.ndarray | bool:
        """True where the arm does not collide with itself: (5, 2) -> bool; (N, 5, 2) -> (N,).

        ``positions`` are the joint positions including the base, map units. Non-adjacent links
        (1-3, 1-4, 2-4) may not share any point (``segments_intersect``, collinear case exact).
        Adjacent links always share their joint and overlap elsewhere only when folded back
        (relative angle pi): the next link points back along the previous one, i.e. its end lies
        within ``tol`` of the previous link's line and on the joint's near side.
        """
        pos = np.asarray(positions, dtype=float)
        single = pos.ndim == 2
        if single:
            pos = pos[None]
        if pos.ndim != 3 or pos.shape[1:] != (self.dof + 1, 2):
            raise ValueError(
                f"positions must have shape ({self.dof + 1}, 2) or (N, {self.dof + 1}, 2), "
                f"got {np.shape(positions)}"
            )
        ok = ~self._self_collides(pos)
        return bool(ok[0]) if single else ok

    def _self_collides(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joint positions -> (N,) True where some pair of links collides."""
        prev = pos[:, 1:-1] - pos[:, :-2]  # link i, i = 0..2
        nxt = pos[:, 2:] - pos[:, 1:-1]  # link i + 1
        len_prev = np.hypot(prev[..., 0], prev[..., 1])
        folded = (np.abs(cross2(prev, nxt)) <= self.tol * len_prev) & (dot2(prev, nxt) < 0)
        hit = folded.any(axis=1)
        a_idx = [a for a, _ in SELF_PAIRS]
        c_idx = [c for _, c in SELF_PAIRS]
        cross = segments_intersect(
            pos[:, a_idx], pos[:, [i + 1 for i in a_idx]],
            pos[:, c_idx], pos[:, [i + 1 for i in c_idx]],
            self.tol,
        )  # fmt: skip
        return hit | cross.any(axis=1)

    def _within_limits(self, q: np.ndarray) -> np.ndarray:
        return np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=1)

    def _evaluate(self, q: np.ndarray, clearance: bool = False):
        """Validity of (N, 4) configurations, cheapest tests first, in chunks.

        Returns valid (N,) and, if asked, clearances (N, 11) in map units, filled for valid rows
        only: columns 0-3 distance of each link to the obstacles, 4-7 distance of each moving
        joint to the map border, 8-10 distance between the links of each non-adjacent pair.
        """
        valid = self._within_limits(q)
        clear = np.full((len(q), 2 * self.dof + len(SELF_PAIRS)), np.nan) if clearance else None
        for lo in range(0, len(q), FK_CHUNK):
            pos, unit = self._joints(q[lo : lo + FK_CHUNK])
            ok = valid[lo : lo + FK_CHUNK]  # a view: updated in place
            ok &= np.all(self.env.contains_points(pos[:, 1:]), axis=1)
            if self._base_in_obstacle:
                ok[:] = False
            inside = np.flatnonzero(ok)
            for start in range(0, len(inside), CHUNK):
                idx = inside[start : start + CHUNK]
                if len(self.edges):
                    hits, obs = self.edges.chain_tests(pos[idx], unit[idx], self.links, clearance)
                else:
                    hits = np.zeros(len(idx), dtype=bool)
                    obs = np.full((len(idx), self.dof), np.inf)
                bad = hits | self._self_collides(pos[idx])
                ok[idx[bad]] = False
                if clearance:
                    good = idx[~bad]
                    clear[lo + good, : self.dof] = obs[~bad]
                    clear[lo + good, self.dof :] = self._free_clearances(pos[good])
        return (valid, clear) if clearance else valid

    def _free_clearances(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) valid joint positions -> (N, 4 + 3) distances of the moving joints to the
        map border and between the links of each non-adjacent pair (they do not intersect, so
        ``segment_distance`` applies)."""
        x, y = pos[:, 1:, 0], pos[:, 1:, 1]
        xl, yl = self.env.xlimit, self.env.ylimit
        border = np.minimum(np.minimum(x - xl[0], xl[1] - x), np.minimum(y - yl[0], yl[1] - y))
        a_idx = [a for a, _ in SELF_PAIRS]
        c_idx = [c for _, c in SELF_PAIRS]
        pair = segment_distance(
            pos[:, a_idx], pos[:, [i + 1 for i in a_idx]],
            pos[:, c_idx], pos[:, [i + 1 for i in c_idx]],
        )  # fmt: skip
        return np.concatenate([border, pair], axis=1)

    def config_validity_checker(self, q):
        """True where a configuration is valid: (4,) -> bool; (N, 4) -> (N,) bool.

        Valid means: every joint angle within ``limits``; every joint, base included, inside the
        map (0 <= x <= WIDTH-1, 0 <= y <= HEIGHT-1; the map is convex, so the links are inside
        too); no link touching or crossing an obstacle; no self-collision (``validate_robot``).
        """
        batch, single = _as_batch(q, self.dof)
        valid = self._evaluate(batch)
        return bool(valid[0]) if single else valid

    def invalidity_reasons(self, q) -> list[str]:
        """Why one (4,) configuration is invalid: a list drawn from 'joint limits',
        'out of bounds', 'obstacle', 'self-collision' (empty when valid)."""
        batch, _ = _as_batch(q, self.dof)
        q1 = batch[:1]
        pos, unit = self._joints(q1)
        reasons = []
        if not self._within_limits(q1)[0]:
            reasons.append("joint limits")
        if not np.all(self.env.contains_points(pos[0, 1:])):
            reasons.append("out of bounds")
        if self._base_in_obstacle or (
            len(self.edges) and self.edges.chain_tests(pos, unit, self.links, False)[0][0]
        ):
            reasons.append("obstacle")
        if self._self_collides(pos)[0]:
            reasons.append("self-collision")
        return reasons

    # --- validity of edges ---------------------------------------------------------------------

    def _motion_bounds(self, dq: np.ndarray) -> np.ndarray:
        """Motion bounds for joint steps dq (N, 4): (N, 4 + 4 + 3), matching ``_clearances``.

        Along a straight joint-space step, a point of link j moves (path length) at most
        sum_{i <= j} |dq_i| * reach[i, j]; the end of link j (a moving joint) likewise; link c
        moves relative to link a by at most sum_{a < i <= c} |dq_i| * reach[i, c].
        """
        adq = np.abs(dq)
        link = adq @ self._reach
        return np.concatenate([link, link, adq @ self._pair_reach], axis=1)

    def _certified(self, ca, cb, bound) -> np.ndarray:
        """(S,) True where clearances at both ends of a step cover its motion bound."""
        n = self.dof
        slack = ca + cb - bound * (1 + 1e-9)
        # Obstacles and links must stay strictly apart (touching is a collision); joints may
        # reach the border (the bounds are closed), so a joint that does not move passes.
        strict = np.concatenate([slack[:, :n], slack[:, 2 * n :]], axis=1)
        return np.all(strict > 0, axis=1) & np.all(slack[:, n : 2 * n] >= 0, axis=1)

    def edge_validity_checker(self, q1, q2):
        """True where the whole straight joint-space segment q1 -> q2 is valid.

        (4,), (4,) -> bool; (E, 4), (E, 4) -> (E,) bool. Both end points must be valid
        (``config_validity_checker``); joint limits then hold all along, the box being convex.

        Step rule (adaptive bisection with a certified motion bound). Along the segment
        q(t) = a + t (b - a), t in [0, 1], a point p of link j moves with speed
        |dp/dt| <= sum_{i <= j} |b_i - a_i| |p - J_i| <= sum_{i <= j} |b_i - a_i| R_ij =: D_j,
        where J_i is the pivot of joint i and R_ij = L_i + ... + L_j bounds |p - J_i| (rotating
        joint i moves p on a circle of radius |p - J_i|). So p(t) lies within D_j t of p(0) and
        within D_j (1 - t) of p(1). If link j's clearance from the obstacles is c(a) at a and c(b)
        at b, and c(a) + c(b) > D_j, every t has D_j t < c(a) or D_j (1 - t) < c(b): no point of
        the link reaches an obstacle anywhere on the step, not merely at sampled configurations
        and not merely along the joints' traces. The same argument with the joints' distances to
        the (closed) map border and with the distances between non-adjacent links (whose
        relative motion only joints between them cause) covers bounds and self-collision;
        adjacent links would have to fold to an angle of pi, which a segment between valid end
        points (|q_i| < pi) never reaches. A step that is not certified is split at its midpoint,
        which is checked exactly; any invalid midpoint rejects the edge, and an edge still not
        certified after ``max_depth`` halvings is rejected as well. Hence nothing slips between
        checks: a True answer is a proof, a False answer may be a false positive only for edges
        that pass within about D / 2**max_depth of a collision.
        """
        valid, _ = self.edge_check_steps(q1, q2)
        return bool(valid[0]) if np.ndim(q1) == 1 and np.ndim(q2) == 1 else valid

    def edge_check_steps(self, q1, q2) -> tuple[np.ndarray, np.ndarray]:
        """``edge_validity_checker`` on (E, 4) batches, with the resolution it reached.

        Returns valid (E,) bool and steps (E,) int: 2**d for the deepest bisection level d used
        on each edge, so 1 / steps is the finest fraction of the edge between two checked
        configurations.
        """
        a, _ = _as_batch(q1, self.dof, "q1")
        b, _ = _as_batch(q2, self.dof, "q2")
        if a.shape != b.shape:
            raise ValueError(f"q1 and q2 must have the same shape, got {a.shape} and {b.shape}")
        ok = np.zeros(len(a), dtype=bool)
        steps = np.ones(len(a), dtype=np.int64)
        for lo in range(0, len(a), CHUNK):
            sl = slice(lo, lo + CHUNK)  # bisection work grows with the number of edges
            ok[sl], steps[sl] = self._edges_valid(a[sl], b[sl])
        return ok, steps

    def _edges_valid(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        va, ca = self._evaluate(a, clearance=True)
        vb, cb = self._evaluate(b, clearance=True)
        ok = va & vb
        depth = np.zeros(len(a), dtype=np.int64)
        eid = np.flatnonzero(ok)
        qa, qb, ca, cb = a[eid], b[eid], ca[eid], cb[eid]
        for level in range(1, self.max_depth + 1):
            open_ = ~self._certified(ca, cb, self._motion_bounds(qb - qa)) & ok[eid]
            eid, qa, qb, ca, cb = eid[open_], qa[open_], qb[open_], ca[open_], cb[open_]
            if len(eid) == 0:
                break
            depth[eid] = level
            qm = 0.5 * (qa + qb)
            vm, cm = self._evaluate(qm, clearance=True)
            ok[eid[~vm]] = False
            keep = ok[eid]  # drop every step of an edge just rejected
            eid, qa, qb, ca, cb = eid[keep], qa[keep], qb[keep], ca[keep], cb[keep]
            qm, cm = qm[keep], cm[keep]
            eid = np.concatenate([eid, eid])
            qa, qb = np.concatenate([qa, qm]), np.concatenate([qm, qb])
            ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])
        else:
            open_ = ~self._certified(ca, cb, self._motion_bounds(qb - qa))
            ok[eid[open_]] = False  # still not certified after max_depth halvings
        return ok, 2**depth
