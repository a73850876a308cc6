"""BuildingBlocks2D: kinematics and collision checking of the planar 4-link arm, batch first.

The arm's base is fixed at the map origin (0, 0). Joint angles are relative: the absolute angle of
link i is q_1 + ... + q_i (radians). Every function takes one configuration, shape (4,), or a batch,
shape (N, 4), and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import numpy as np

from twoD.environment import MapEnvironment

LINK_LENGTHS = np.array([80.0, 70.0, 40.0, 40.0])  # map units
EE_FOV = np.pi / 3  # end-effector field of view, radians (+-pi/6 around the last link)
VIS_DIST = 60.0  # end-effector visibility distance, map units

# Non-adjacent link pairs (0-based link indices): these may never touch.
SELF_PAIRS = ((0, 2), (0, 3), (1, 3))

# Batches are processed in chunks so that the (N, links, edges) work arrays stay small.
CHUNK = 16384


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """z component of the 2-D cross product over the last axis (size 2)."""
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1]


def segments_intersect(a, b, c, d, tol: float) -> np.ndarray:
    """True where closed segments ab and cd share a point, touching included (broadcasts).

    Parameters
    ----------
    a, b, c, d : arrays (..., 2), segment end points in map units; they broadcast together.
    tol : distance in map units under which a point counts as lying on a line. It only turns
        near-touching into touching (a false positive of at most ``tol``), never the reverse.

    Notes
    -----
    With orientations o1 = (b - a) x (c - a), o2 = (b - a) x (d - a), o3 = (d - c) x (a - c),
    o4 = (d - c) x (b - c): segments that meet cannot have c and d strictly on one side of line
    ab, nor a and b strictly on one side of line cd. "Strictly" means beyond ``tol`` (|o| is the
    segment length times the distance to the line), so rounding errors, which are far below
    ``tol``, can only add hits. When all four points are within ``tol`` of the other segment's
    line the segments are collinear: that side test says nothing, and the segments meet exactly
    when their projections onto ab overlap. This is what keeps the spec's start configuration,
    whose links 2, 3 and 4 are collinear, free of self-collision.
    """
    ab = b - a
    cd = d - c
    o1 = _cross(ab, c - a)
    o2 = _cross(ab, d - a)
    o3 = _cross(cd, a - c)
    o4 = _cross(cd, b - c)
    len_ab = np.hypot(ab[..., 0], ab[..., 1])
    e1 = tol * len_ab
    e2 = tol * np.hypot(cd[..., 0], cd[..., 1])
    apart = ((o1 > e1) & (o2 > e1)) | ((o1 < -e1) & (o2 < -e1))
    apart |= ((o3 > e2) & (o4 > e2)) | ((o3 < -e2) & (o4 < -e2))
    collinear = (np.abs(o1) <= e1) & (np.abs(o2) <= e1) & (np.abs(o3) <= e2) & (np.abs(o4) <= e2)
    tc = _dot(c - a, ab)
    td = _dot(d - a, ab)
    overlap = (np.maximum(tc, td) >= -e1) & (np.minimum(tc, td) <= len_ab**2 + e1)
    return np.where(collinear, overlap, ~apart)


def point_segment_distance(p, a, b) -> np.ndarray:
    """Euclidean distance from points p to closed segments ab, arrays (..., 2) that broadcast."""
    ab = b - a
    ap = p - a
    t = np.clip(_dot(ap, ab) / np.maximum(_dot(ab, ab), 1e-300), 0.0, 1.0)
    diff = ap - t[..., None] * ab
    return np.hypot(diff[..., 0], diff[..., 1])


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

        # Obstacle boundary edges (M, 2) -> (M, 2) and vertices (V, 2), all polygons together.
        starts = [p for p in env.obstacles]
        ends = [np.roll(p, -1, axis=0) for p in env.obstacles]
        self._edge_a = np.concatenate(starts) if starts else np.zeros((0, 2))
        self._edge_b = np.concatenate(ends) if ends else np.zeros((0, 2))
        self._vertices = self._edge_a
        # The arm is connected and contains the fixed base, so an arm that crosses no obstacle
        # edge lies inside an obstacle exactly when the base does: one point-in-polygon test,
        # done here once, replaces a per-configuration test.
        base = np.zeros((1, 2))
        self._base_in_obstacle = bool(any(_points_in_polygon(base, p)[0] for p in env.obstacles))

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
        """Euclidean joint-space distance, radians: (4,), (4,) -> float; (N, 4) -> (N,) (broadcasts)."""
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
        pos = self._joints(batch)[:, 1:]
        return pos[0] if single else pos

    def _joints(self, q: np.ndarray) -> np.ndarray:
        """(N, 4) configurations -> (N, 5, 2) joint positions, base (origin) first."""
        theta = np.cumsum(q, axis=1)
        steps = np.stack([np.cos(theta), np.sin(theta)], axis=-1) * self.links[:, None]
        out = np.zeros((len(q), self.dof + 1, 2))
        np.cumsum(steps, axis=1, out=out[:, 1:])
        return out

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
        folded = (np.abs(_cross(prev, nxt)) <= self.tol * len_prev) & (_dot(prev, nxt) < 0)
        hit = folded.any(axis=1)
        a_idx = [a for a, _ in SELF_PAIRS]
        c_idx = [c for _, c in SELF_PAIRS]
        cross = segments_intersect(
            pos[:, a_idx], pos[:, [i + 1 for i in a_idx]],
            pos[:, c_idx], pos[:, [i + 1 for i in c_idx]],
            self.tol,
        )  # fmt: skip
        return hit | cross.any(axis=1)

    def _hits_obstacles(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joint positions -> (N,) True where a link touches or crosses an obstacle."""
        if self._base_in_obstacle:
            return np.ones(len(pos), dtype=bool)
        if len(self._edge_a) == 0:
            return np.zeros(len(pos), dtype=bool)
        a = pos[:, :-1, None, :]
        b = pos[:, 1:, None, :]
        hit = segments_intersect(a, b, self._edge_a, self._edge_b, self.tol)
        return hit.any(axis=(1, 2))

    def _within_limits(self, q: np.ndarray) -> np.ndarray:
        return np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=1)

    def _valid_mask(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 4) -> (valid (N,), joint positions (N, 5, 2)); cheap tests first, in chunks."""
        valid = self._within_limits(q)
        pos = self._joints(q)
        valid &= np.all(self.env.contains_points(pos[:, 1:]), axis=1)
        for lo in range(0, len(q), CHUNK):
            idx = lo + np.flatnonzero(valid[lo : lo + CHUNK])
            if len(idx):
                bad = self._hits_obstacles(pos[idx])
                valid[idx[bad]] = False
                idx = idx[~bad]
            if len(idx):
                valid[idx[self._self_collides(pos[idx])]] = False
        return valid, pos

    def config_validity_checker(self, q):
        """True where a configuration is valid: (4,) -> bool; (N, 4) -> (N,) bool.

        Valid means: every joint angle within ``limits``; every joint, base included, inside the
        map (0 <= x <= WIDTH-1, 0 <= y <= HEIGHT-1; the map is convex, so the links are inside
        too); no link touching or crossing an obstacle; no self-collision (``validate_robot``).
        """
        batch, single = _as_batch(q, self.dof)
        valid, _ = self._valid_mask(batch)
        return bool(valid[0]) if single else valid

    def invalidity_reasons(self, q) -> list[str]:
        """Why one (4,) configuration is invalid: a list drawn from 'joint limits',
        'out of bounds', 'obstacle', 'self-collision' (empty when valid)."""
        batch, _ = _as_batch(q, self.dof)
        pos = self._joints(batch[:1])
        reasons = []
        if not self._within_limits(batch[:1])[0]:
            reasons.append("joint limits")
        if not np.all(self.env.contains_points(pos[0, 1:])):
            reasons.append("out of bounds")
        if self._hits_obstacles(pos)[0]:
            reasons.append("obstacle")
        if self._self_collides(pos)[0]:
            reasons.append("self-collision")
        return reasons

    # --- validity of edges ---------------------------------------------------------------------

    def _clearances(self, pos: np.ndarray) -> np.ndarray:
        """Clearances of valid configurations, map units: (N, 5, 2) -> (N, 4 + 4 + 3).

        Columns: distance of each link to the obstacles; distance of each moving joint to the
        map border; distance between the links of each non-adjacent pair. Computed as minima of
        point-to-segment distances, which equal segment distances because, at a valid
        configuration, no two of these segments intersect.
        """
        n = len(pos)
        links_a, links_b = pos[:, :-1], pos[:, 1:]
        if len(self._edge_a):
            joint_edge = point_segment_distance(pos[:, :, None], self._edge_a, self._edge_b)
            jd = joint_edge.min(axis=2)  # (N, 5)
            vert_link = point_segment_distance(
                self._vertices, links_a[:, :, None], links_b[:, :, None]
            ).min(axis=2)  # (N, 4)
            obs = np.minimum(np.minimum(jd[:, :-1], jd[:, 1:]), vert_link)
        else:
            obs = np.full((n, self.dof), np.inf)
        x, y = pos[:, 1:, 0], pos[:, 1:, 1]
        xl, yl = self.env.xlimit, self.env.ylimit
        border = np.minimum(np.minimum(x - xl[0], xl[1] - x), np.minimum(y - yl[0], yl[1] - y))
        pair = []
        for a, c in SELF_PAIRS:
            pa, pb, pc, pd = pos[:, a], pos[:, a + 1], pos[:, c], pos[:, c + 1]
            pair.append(
                np.minimum(
                    np.minimum(point_segment_distance(pa, pc, pd), point_segment_distance(pb, pc, pd)),
                    np.minimum(point_segment_distance(pc, pa, pb), point_segment_distance(pd, pa, pb)),
                )
            )  # fmt: skip
        return np.concatenate([obs, border, np.stack(pair, axis=1)], axis=1)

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
        a, single = _as_batch(q1, self.dof, "q1")
        b, single_b = _as_batch(q2, self.dof, "q2")
        if a.shape != b.shape:
            raise ValueError(f"q1 and q2 must have the same shape, got {a.shape} and {b.shape}")
        ok = np.zeros(len(a), dtype=bool)
        for lo in range(0, len(a), CHUNK):
            sl = slice(lo, lo + CHUNK)
            ok[sl] = self._edges_valid(a[sl], b[sl])
        return bool(ok[0]) if single and single_b else ok

    def _edges_valid(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        va, pa = self._valid_mask(a)
        vb, pb = self._valid_mask(b)
        ok = va & vb
        eid = np.flatnonzero(ok)
        qa, qb = a[eid], b[eid]
        ca, cb = self._clearances(pa[eid]), self._clearances(pb[eid])
        for _ in range(self.max_depth + 1):
            if len(eid) == 0:
                break
            open_ = ~self._certified(ca, cb, self._motion_bounds(qb - qa))
            eid, qa, qb, ca, cb = eid[open_], qa[open_], qb[open_], ca[open_], cb[open_]
            live = ok[eid]  # drop steps of edges already rejected
            eid, qa, qb, ca, cb = eid[live], qa[live], qb[live], ca[live], cb[live]
            if len(eid) == 0:
                break
            qm = 0.5 * (qa + qb)
            vm, pm = self._valid_mask(qm)
            ok[eid[~vm]] = False
            keep = ok[eid]
            eid, qa, qb, ca, cb, qm = eid[keep], qa[keep], qb[keep], ca[keep], cb[keep], qm[keep]
            cm = self._clearances(pm[keep])
            eid = np.concatenate([eid, eid])
            qa, qb = np.concatenate([qa, qm]), np.concatenate([qm, qb])
            ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])
        ok[eid] = False  # steps still open after max_depth halvings: not certified
        return ok


def _points_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd rule: (P, 2) points, (V, 2) polygon -> (P,) True strictly inside (boundary: any)."""
    x, y = points[:, 0:1], points[:, 1:2]
    xa, ya = poly[:, 0], poly[:, 1]
    xb, yb = np.roll(xa, -1), np.roll(ya, -1)
    crosses = (ya > y) != (yb > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = xa + (y - ya) * (xb - xa) / (yb - ya)
    return np.count_nonzero(crosses & (x < x_at), axis=1) % 2 == 1
