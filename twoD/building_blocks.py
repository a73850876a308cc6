"""BuildingBlocks2D: kinematics and collision checking of the planar 4-link arm, batch first.

The arm's base is fixed at the map origin (0, 0). Joint angles are relative: the absolute angle of
link i is q_1 + ... + q_i (radians). Every function takes one configuration, shape (4,), or a batch,
shape (N, 4), and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import numpy as np

from twoD.environment import MapEnvironment
from twoD.segments import EdgeSet, chain_self_tests, dot2, points_in_polygon

LINK_LENGTHS = np.array([80.0, 70.0, 40.0, 40.0])  # map units
EE_FOV = np.pi / 3  # end-effector field of view, radians (+-pi/6 around the last link)
VIS_DIST = 60.0  # end-effector visibility distance, map units

# Non-adjacent link pairs (0-based link indices): these may never touch.
SELF_PAIRS = ((0, 2), (0, 3), (1, 3))

# Batches are processed in chunks so that the work arrays stay in cache: FK and bounds over
# FK_CHUNK configurations at a time, the (edges, N, links) obstacle tests over CHUNK, the
# bisection of edges over EDGE_CHUNK edges together.
FK_CHUNK = 8192
CHUNK = 1024
EDGE_CHUNK = 1024


def _as_batch(q, dof: int, name: str = "q") -> tuple[np.ndarray, bool]:
    """``q`` as a float (N, dof) array and whether it was a single (dof,) configuration."""
    arr = np.asarray(q, dtype=float)
    if arr.ndim == 1 and arr.shape[0] == dof:
        return arr[None, :], True
    if arr.ndim == 2 and arr.shape[1] == dof:
        return arr, False
    raise ValueError(f"{name} must have shape ({dof},) or (N, {dof}), got {arr.shape}")


def _split_joint_terms(links, rates, radii, targets, reach=None):
    """Coefficients of the split-joint speed bounds of ``BuildingBlocks2D._motion_bounds``.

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


def _least_split(terms: np.ndarray, targets: int) -> np.ndarray:
    """(S, B * T) split bounds (``_split_joint_terms`` layout) -> (S, T) least over the splits."""
    least = terms[:, :targets].copy()
    for b in range(targets, terms.shape[1], targets):
        np.minimum(least, terms[:, b : b + targets], out=least)
    return least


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
    env : the map.
    dof, dim : int, number of joints (4); ``dim`` is the course's name.
    limits : (4, 2) joint bounds [low, high] in radians, [-pi, pi] for every joint.
    metric_weights : (4,) weights of ``compute_distance``, all ones (plain Euclidean norm).
    links : (4,) link lengths in map units.
    ee_fov, vis_dist : end-effector field of view (radians) and visibility distance (map units).

    The obstacles are read from ``env`` again whenever ``env.load_obstacles`` has replaced them.
    """

    def __init__(self, env: MapEnvironment, link_lengths=LINK_LENGTHS, max_depth: int = 24) -> None:
        self.env = env
        self.links = np.asarray(link_lengths, dtype=float)
        self.dof = len(self.links)
        self.dim = self.dof
        self.limits = np.tile([-np.pi, np.pi], (self.dof, 1))
        self.metric_weights = np.ones(self.dof)
        self.ee_fov = EE_FOV
        self.vis_dist = VIS_DIST
        self.max_depth = int(max_depth)
        scale = max(env.xlimit[1], env.ylimit[1], self.links.sum())
        self.tol = 1e-9 * scale  # map units; the contact tolerance of twoD.segments
        self._revision = None
        self._sync_obstacles()

        # reach[i, j]: largest distance from joint i (the pivot of link i) to a point of link j
        # over all configurations, L_i + ... + L_j (0 when i > j).
        n = self.dof
        self._reach = np.array(
            [[self.links[i : j + 1].sum() if i <= j else 0.0 for j in range(n)] for i in range(n)]
        )
        # Pivot-link pairs (i, j), i < j, whose actual reach rho_ij each configuration records.
        pairs = [(i, j) for j in range(n) for i in range(j)]
        self._rho_pivot = np.array([i for i, _ in pairs])
        self._rho_link = np.array([j for _, j in pairs])
        self._rho_max = self._reach[self._rho_pivot, self._rho_link]
        # Angular rates |w_c - w_a| of link c in the frame of link a (a = -1: the map's frame).
        rates = [(a, c) for a in range(-1, n - 1) for c in range(a + 1, n)]
        # w_c - w_a = dq_{a+1} + ... + dq_c: (S, 4) steps @ (4, F) -> (S, F) rates.
        self._rate_matrix = np.array([[a < i <= c for a, c in rates] for i in range(n)], float)
        # Speed bounds of the points of link j in the frame of link a (see _motion_bounds): of
        # rho_ij, j in frame i, with reaches as radii; then of the links and of the link pairs,
        # with the radii r_ij from the reaches at the step's ends.
        self._rho_terms = _split_joint_terms(self.links, rates, pairs, pairs, self._reach)
        self._move_terms = _split_joint_terms(
            self.links, rates, pairs, [(-1, j) for j in range(n)] + list(SELF_PAIRS), None
        )
        self._n_clear = 2 * n + len(SELF_PAIRS)  # clearance columns before the reaches

    def _sync_obstacles(self) -> None:
        """(Re)build the obstacle tests from ``env`` when its obstacles changed since last time."""
        if self._revision == self.env.revision:
            return
        self._revision = self.env.revision
        self.edges = EdgeSet(self.env.obstacle_vertices, self.tol)
        if len(self.edges):
            self._obstacle_box = np.array(
                [
                    self.edges.vertices.min(axis=0) - self.tol,
                    self.edges.vertices.max(axis=0) + self.tol,
                ]
            )
            (x0, y0), (x1, y1) = self._obstacle_box
            self._box_edges = EdgeSet(
                [np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])], self.tol
            )
        # The arm is connected and contains the fixed base, so an arm that crosses no obstacle
        # edge lies inside an obstacle exactly when the base does: one point-in-polygon test,
        # done here once, replaces a per-configuration test.
        base = np.zeros((1, 2))
        self._base_in_obstacle = any(
            points_in_polygon(base, p)[0] for p in self.env.obstacle_vertices
        )

    # --- distance ------------------------------------------------------------------------------

    def compute_distance(self, prev_config, next_config):
        """Joint-space Euclidean distance, radians: (4,), (4,) -> float; (N, 4) -> (N,)."""
        a = np.asarray(prev_config, dtype=float)
        b = np.asarray(next_config, dtype=float)
        d = np.sqrt(np.sum(self.metric_weights * (a - b) ** 2, axis=-1))
        return float(d) if np.ndim(d) == 0 else d

    def compute_path_cost(self, path) -> float:
        """Sum of ``compute_distance`` over consecutive configurations of ``path`` (a list of
        (4,) configurations or an (m, 4) array), radians; 0 for fewer than two."""
        if len(path) == 0:
            return 0.0
        path, _ = _as_batch(path, self.dof, "path")
        if len(path) < 2:
            return 0.0
        return float(np.sum(self.compute_distance(path[1:], path[:-1])))

    # --- kinematics ----------------------------------------------------------------------------

    def compute_forward_kinematics(self, given_config) -> np.ndarray:
        """Link end positions in map units, base excluded: (4,) -> (4, 2); (N, 4) -> (N, 4, 2).

        Row i is the end of link i, sum over k <= i of L_k (cos t_k, sin t_k) with absolute
        angle t_k = q_1 + ... + q_k; the last row is the end effector.
        """
        batch, single = _as_batch(given_config, self.dof, "given_config")
        pos = self._joints(batch)[0][:, 1:]
        return pos[0] if single else pos

    def compute_link_angle(self, link_angle, given_angle):
        """The angle link_angle + given_angle wrapped to [-pi, pi], radians (scalars or arrays).

        A sum already in [-pi, pi] is kept (pi stays pi); otherwise whole turns are removed,
        which for two angles of [-pi, pi] is the course's single +-2 pi correction.
        """
        total = np.asarray(link_angle, dtype=float) + np.asarray(given_angle, dtype=float)
        turns = np.where(np.abs(total) > np.pi, np.round(total / (2 * np.pi)), 0.0)
        out = total - 2 * np.pi * turns
        return float(out) if out.ndim == 0 else out

    def compute_ee_angle(self, given_config):
        """Absolute angle of the end effector (last link), wrapped to [-pi, pi], radians.

        (4,) -> float; (N, 4) -> (N,): the joint angles added up one by one with
        ``compute_link_angle``.
        """
        batch, single = _as_batch(given_config, self.dof, "given_config")
        angle = batch[:, 0]
        for i in range(1, self.dof):
            angle = self.compute_link_angle(angle, batch[:, i])
        angle = np.asarray(angle, dtype=float)
        return float(angle[0]) if single else angle

    def _joints(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 4) configurations -> joint positions (N, 5, 2), base (origin) first, and unit
        direction of each link (N, 4, 2)."""
        theta = np.cumsum(q, axis=1)
        unit = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        pos = np.zeros((len(q), self.dof + 1, 2))
        np.cumsum(unit * self.links[:, None], axis=1, out=pos[:, 1:])
        return pos, unit

    # --- validity of configurations ------------------------------------------------------------

    def validate_robot(self, robot_positions) -> np.ndarray | bool:
        """True where the arm does not collide with itself: (5, 2) -> bool; (N, 5, 2) -> (N,).

        ``robot_positions`` are the joint positions including the base, map units; without the
        base row, (4, 2) or (N, 4, 2) as ``compute_forward_kinematics`` returns them, the base
        (0, 0) is implied. Non-adjacent links
        (1-3, 1-4, 2-4) may not share any point: the orientation test of ``twoD.segments``
        (touching counts, collinear links are compared by their projections, so the spec's
        start with links 2-4 on one line is free). Adjacent links always share their joint and
        overlap elsewhere only when folded back (relative angle pi): the next link's end lies
        within ``tol`` of the previous link's line, behind the joint. All pairs of all
        configurations are tested at once (``segments.chain_self_tests``).
        """
        pos = np.asarray(robot_positions, dtype=float)
        single = pos.ndim == 2
        if single:
            pos = pos[None]
        if pos.ndim == 3 and pos.shape[1:] == (self.dof, 2):
            pos = np.concatenate([np.zeros((len(pos), 1, 2)), pos], axis=1)
        if pos.ndim != 3 or pos.shape[1:] != (self.dof + 1, 2):
            raise ValueError(
                f"robot_positions must have shape ({self.dof + 1}, 2) or ({self.dof}, 2) "
                f"(base implied), or a batch of these, got {np.shape(robot_positions)}"
            )
        if not np.all(np.isfinite(pos)):
            raise ValueError("robot_positions must be finite map coordinates")
        vec = np.diff(pos, axis=1)
        lengths = np.hypot(vec[..., 0], vec[..., 1])
        if np.any(lengths == 0):
            raise ValueError("robot_positions must give links of positive length")
        unit = vec / lengths[..., None]
        hits, _ = chain_self_tests(pos, unit, lengths, SELF_PAIRS, self.tol, False)
        return bool(~hits[0]) if single else ~hits

    def _within_limits(self, q: np.ndarray) -> np.ndarray:
        return np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=1)

    def _evaluate(self, q: np.ndarray, clearance: bool = False):
        """Validity of (N, 4) configurations, cheapest tests first, in chunks.

        Returns valid (N,) and, if asked, clearances (N, 17) in map units, filled for valid rows
        only: columns 0-3 distance of each link to the obstacles (to their bounding box, a
        lower bound, for arms wholly outside it; see ``_collisions_and_clearances``), 4-7
        distance of each moving joint to the map border, 8-10 distance between the links of
        each non-adjacent pair, 11-16 the reaches rho_ij of ``_reaches`` (for
        ``_motion_bounds``).
        """
        self._sync_obstacles()
        valid = self._within_limits(q)
        cols = self._n_clear + len(self._rho_max)
        clear = np.full((len(q), cols), np.nan) if clearance else None
        # The first joint's position costs two sines; most uniform samples fail already there
        # (the base sits in a corner), so the full kinematics runs only for the others.
        first = self.links[0] * np.stack([np.cos(q[:, 0]), np.sin(q[:, 0])], axis=-1)
        valid &= self.env.contains_points(first)
        cand = np.flatnonzero(valid)
        for lo in range(0, len(cand), FK_CHUNK):
            rows = cand[lo : lo + FK_CHUNK]
            pos, unit = self._joints(q[rows])
            inb = np.all(self.env.contains_points(pos[:, 1:]), axis=1)
            if self._base_in_obstacle:
                inb[:] = False
            valid[rows[~inb]] = False
            inside, pos, unit = rows[inb], pos[inb], unit[inb]
            for start in range(0, len(inside), CHUNK):
                sl = slice(start, start + CHUNK)
                idx = inside[sl]
                if clearance:
                    bad, found = self._collisions_and_clearances(pos[sl], unit[sl])
                    clear[idx[~bad]] = found
                else:
                    bad = self._collisions(pos[sl], unit[sl])
                valid[idx[bad]] = False
        return (valid, clear) if clearance else valid

    def _collisions(self, pos: np.ndarray, unit: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joints, (N, 4, 2) link directions -> (N,) True where the arm touches an
        obstacle or itself. Cheap filters first: only arms with a link reaching the obstacles'
        bounding box get the obstacle test, only arms clear of the obstacles the self test."""
        hit = np.zeros(len(pos), dtype=bool)
        if len(self.edges):
            near = np.flatnonzero(self._near_obstacles(pos))
            hit[near] = self.edges.chain_tests(pos[near], unit[near], self.links, False)[0]
        rest = np.flatnonzero(~hit)
        hit[rest] = chain_self_tests(
            pos[rest], unit[rest], self.links, SELF_PAIRS, self.tol, False
        )[0]
        return hit

    def _collisions_and_clearances(self, pos: np.ndarray, unit: np.ndarray):
        """Like ``_collisions``, plus the clearance rows (see ``_evaluate``) of the arms that are
        free: returns bad (N,) and rows (number free, 17)."""
        n = len(pos)
        hits, obs = np.zeros(n, dtype=bool), np.full((n, self.dof), np.inf)
        if len(self.edges):
            near = self._near_obstacles(pos)
            rows = np.flatnonzero(near)
            if len(rows):
                hits[rows], obs[rows] = self.edges.chain_tests(
                    pos[rows], unit[rows], self.links, True
                )
            # The obstacles lie inside their bounding box, so an arm wholly outside it touches
            # none and each link's distance to the box is a lower bound of its clearance: three
            # times cheaper with the box's four edges, and equal wherever the box's nearest
            # point is an obstacle's.
            rows = np.flatnonzero(~near)
            if len(rows):
                obs[rows] = self._box_edges.chain_clearance(pos[rows], unit[rows], self.links)
        selfhit, pair = chain_self_tests(pos, unit, self.links, SELF_PAIRS, self.tol, True)
        bad = hits | selfhit
        free = ~bad
        rows = np.concatenate(
            [
                obs[free],
                self._border_clearance(pos[free]),
                pair[free],
                self._reaches(pos[free]),
            ],
            axis=1,
        )
        return bad, rows

    def _near_obstacles(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joint positions -> (N,) False where every link lies wholly on one side of
        the obstacles' bounding box (grown by ``tol``), so that no link can touch them."""
        (x0, y0), (x1, y1) = self._obstacle_box
        x, y = pos[..., 0], pos[..., 1]
        left, right, below, above = x < x0, x > x1, y < y0, y > y1
        apart = (left[:, :-1] & left[:, 1:]) | (right[:, :-1] & right[:, 1:])
        apart |= (below[:, :-1] & below[:, 1:]) | (above[:, :-1] & above[:, 1:])
        return ~apart.all(axis=1)

    def _border_clearance(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joint positions -> (N, 4) distance of each moving joint to the map border."""
        x, y = pos[:, 1:, 0], pos[:, 1:, 1]
        xl, yl = self.env.xlimit, self.env.ylimit
        return np.minimum(np.minimum(x - xl[0], xl[1] - x), np.minimum(y - yl[0], yl[1] - y))

    def config_validity_checker(self, config):
        """True where a configuration is valid: (4,) -> bool; (N, 4) -> (N,) bool.

        Valid means: every joint angle within ``limits``; every joint, base included, inside the
        map (0 <= x <= WIDTH-1, 0 <= y <= HEIGHT-1; the map is convex, so the links are inside
        too); no link touching or crossing an obstacle; no self-collision (``validate_robot``).
        """
        batch, single = _as_batch(config, self.dof, "config")
        valid = self._evaluate(batch)
        return bool(valid[0]) if single else valid

    def invalidity_reasons(self, q) -> list[str]:
        """Why one (4,) configuration is invalid: a list drawn from 'joint limits',
        'out of bounds', 'obstacle', 'self-collision' (empty when valid)."""
        self._sync_obstacles()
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
        if chain_self_tests(pos, unit, self.links, SELF_PAIRS, self.tol, False)[0][0]:
            reasons.append("self-collision")
        return reasons

    # --- validity of edges ---------------------------------------------------------------------

    def _reaches(self, pos: np.ndarray) -> np.ndarray:
        """(N, 5, 2) joint positions -> (N, 6) rho_ij = max(|J_j - J_i|, |J_{j+1} - J_i|), the
        distance from pivot i to the farthest point of link j, for the pairs i < j."""
        piv = pos[:, self._rho_pivot]
        near = pos[:, self._rho_link] - piv
        far = pos[:, self._rho_link + 1] - piv
        return np.sqrt(np.maximum(dot2(near, near), dot2(far, far)))

    def _motion_bounds(self, dq: np.ndarray, rho_a: np.ndarray, rho_b: np.ndarray) -> np.ndarray:
        """Motion bounds of steps dq (S, 4) between configurations with reaches rho_a, rho_b
        (S, 6): (S, 4 + 4 + 3), matching the clearance columns, map units.

        Along the step, link l turns at the constant absolute rate w_l = dq_1 + ... + dq_l, and
        a point p of link j, seen in the frame of link a (a = 0: the map's frame, w_0 = 0), moves
        with velocity v = sum_{a < i <= j} dq_i perp(p - J_i) (joint i turns p about its pivot
        J_i). Writing p - J_i = l_i + ... + l_{m-1} + (p - J_m) for i < m, with the link vectors
        l_i of length L_i, gives v = perp(sum_{a < i < m} (w_i - w_a) l_i + (w_m - w_a) (p - J_m)
        + sum_{m < i <= j} dq_i (p - J_i)) for every split joint m, a < m <= j, hence
        |v| <= sum_{a < i < m} |w_i - w_a| L_i + |w_m - w_a| |p - J_m| + sum_{m < i <= j} |dq_i|
        |p - J_i|; each bound is the least of these over m (m = a + 1 turns each joint about its
        pivot, m = j turns each link rigidly). The radii: |p - J_i| <= rho_ij, which changes only
        through the motion of link j in the frame of link i, at a rate S_ij bounded as above with
        the reaches L_i + ... + L_j as radii; so along the step
        rho_ij(t) <= min(rho_ij(0) + S_ij t, rho_ij(1) + S_ij (1 - t), reach[i, j])
        <= min((rho_ij(0) + rho_ij(1) + S_ij) / 2, reach[i, j]) =: r_ij, and r_jj = L_j. Hence:
        link j moves (path length over the step) at most D_j, the bound in the map's frame; its
        end joint likewise; link c moves relative to link a at most the bound in a's frame.
        """
        n = self.dof
        rate = np.abs(dq @ self._rate_matrix)  # (S, F)
        speed = _least_split(rate @ self._rho_terms[0], len(self._rho_max))
        rho = np.minimum(self._rho_max, 0.5 * (rho_a + rho_b + speed))
        linear, prod_rate, prod_radius, prod = self._move_terms
        terms = rate @ linear + (rate[:, prod_rate] * rho[:, prod_radius]) @ prod
        bound = _least_split(terms, n + len(SELF_PAIRS))
        return np.concatenate([bound[:, :n], bound], axis=1)

    def _bounds(self, qa, qb, ca, cb) -> np.ndarray:
        k = self._n_clear
        return self._motion_bounds(qb - qa, ca[:, k:], cb[:, k:])

    def _certified(self, ca, cb, bound) -> np.ndarray:
        """(S,) True where clearances at both ends of a step cover its motion bound."""
        n = self.dof
        k = self._n_clear
        slack = ca[:, :k] + cb[:, :k] - bound * (1 + 1e-9)
        # Obstacles and links must stay strictly apart (touching is a collision), with a margin
        # far above the rounding error of the distances; joints may reach the border (the
        # bounds are closed), so a joint that does not move passes.
        strict = np.concatenate([slack[:, :n], slack[:, 2 * n :]], axis=1)
        return np.all(strict > 1e-3 * self.tol, axis=1) & np.all(slack[:, n : 2 * n] >= 0, axis=1)

    def edge_validity_checker(self, config1, config2):
        """True where the whole straight joint-space segment config1 -> config2 is valid.

        (4,), (4,) -> bool; (E, 4), (E, 4) -> (E,) bool. Both end points must be valid
        (``config_validity_checker``); joint limits then hold all along, the box being convex.

        Step rule (adaptive bisection with a certified motion bound). Along the segment
        q(t) = a + t (b - a), t in [0, 1], a point p of link j moves with speed
        |dp/dt| <= sum_{i <= j} |b_i - a_i| |p - J_i| (turning joint i moves p on a circle of
        radius |p - J_i| about the joint's pivot J_i), and likewise with the joints before any
        split joint replaced by the rigid turns of their links (``_motion_bounds``, which takes
        the least of these bounds and bounds |p - J_i| along the step by r_ij <= L_i + ... + L_j,
        using the arm's actual reach at both ends). So the speed is at most a constant D_j, and
        p(t) lies within D_j t of p(0) and within D_j (1 - t) of p(1). If link j's clearance
        from the obstacles is at least c(a) at a and at least c(b) at b (``_evaluate``'s lower
        bounds), and c(a) + c(b) > D_j, every t has D_j t < c(a) or D_j (1 - t) < c(b): no
        point of the link reaches an obstacle anywhere on the step, not merely at sampled
        configurations and not merely along the joints' traces. The same argument with the
        joints' distances to the (closed, convex) map border and with the distances between
        non-adjacent links (whose relative motion only the joints between them cause) covers
        bounds and self-collision; adjacent links would have to fold to an angle of pi, which a
        segment between valid end points (|q_i| < pi) never reaches. A step that is not
        certified is split at its midpoint, which is checked exactly (and its clearances
        computed); any invalid midpoint rejects the edge, and an edge still not certified after
        ``max_depth`` halvings is rejected as well. Hence nothing slips between checks: a True
        answer is a proof, and a False answer is a false positive only for an edge that passes
        within about D / 2**max_depth of a collision, or for an edge leaving a configuration
        with a joint exactly on the map border (clearance 0 there, so no step from it is ever
        certified; random samples hit the border with probability zero). All pending steps of
        all edges are processed together, one batch per level.
        """
        valid, _ = self.edge_check_steps(config1, config2)
        return bool(valid[0]) if np.ndim(config1) == 1 and np.ndim(config2) == 1 else valid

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
        for lo in range(0, len(a), EDGE_CHUNK):
            sl = slice(lo, lo + EDGE_CHUNK)  # bisection work grows with the number of edges
            ok[sl], steps[sl] = self._edges_valid(a[sl], b[sl])
        return ok, steps

    def _edges_valid(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # Roadmap edges share their end points: evaluate each distinct configuration once.
        ends, inverse = np.unique(np.vstack([a, b]), axis=0, return_inverse=True)
        inverse = inverse.ravel()
        v_end, c_end = self._evaluate(ends, clearance=True)
        ia, ib = inverse[: len(a)], inverse[len(a) :]
        ok = v_end[ia] & v_end[ib]
        depth = np.zeros(len(a), dtype=np.int64)
        eid = np.flatnonzero(ok)
        qa, qb, ca, cb = a[eid], b[eid], c_end[ia[eid]], c_end[ib[eid]]
        for level in range(1, self.max_depth + 1):
            open_ = ~self._certified(ca, cb, self._bounds(qa, qb, ca, cb)) & ok[eid]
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
            open_ = ~self._certified(ca, cb, self._bounds(qa, qb, ca, cb))
            ok[eid[open_]] = False  # still not certified after max_depth halvings
        return ok, 2**depth
