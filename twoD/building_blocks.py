"""BuildingBlocks2D: kinematics and collision checking of the planar 4-link arm, batch first.

The arm's base is fixed at the map origin (0, 0). Joint angles are relative: the absolute angle of
link i is q_1 + ... + q_i (radians). Every function takes one configuration, shape (4,), or a batch,
shape (N, 4), and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import numpy as np

from twoD import checks
from twoD.course_map import as_map
from twoD.edge_bounds import EdgeBounds
from twoD.edge_checks import CertifiedEdges
from twoD.environment import MapEnvironment
from twoD.inspection import InspectionBlocks
from twoD.sampling import make_rng
from twoD.segments import EdgeSet, chain_box_clearance, chain_self_tests, points_in_polygon

LINK_LENGTHS = np.array([80.0, 70.0, 40.0, 40.0])  # map units
EE_FOV = np.pi / 3  # end-effector field of view, radians (+-pi/6 around the last link)
VIS_DIST = 60.0  # end-effector visibility distance, map units

# Non-adjacent link pairs (0-based link indices): these may never touch.
SELF_PAIRS = ((0, 2), (0, 3), (1, 3))

# Batches are processed in chunks so that the work arrays stay in cache: FK and bounds over
# FK_CHUNK configurations at a time, the (edges, N, links) obstacle tests over CHUNK.
FK_CHUNK = 8192
CHUNK = 4096


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Finite angles (float array, radians) wrapped to [-pi, pi]: kept where already there, else
    atan2(sin, cos), whose argument reduction is exact for every float (a turn subtracted in
    floating point is not: at 1e17 rad, 2 pi's rounding error times 1.6e16 turns is 4 rad)."""
    inside = np.abs(angle) <= np.pi
    if np.all(inside):
        return angle
    return np.where(inside, angle, np.arctan2(np.sin(angle), np.cos(angle)))


class BuildingBlocks2D(InspectionBlocks):
    """Distance, forward kinematics and validity of configurations and edges of the planar arm.

    Parameters
    ----------
    env : MapEnvironment, the map (bounds and obstacle polygons, map units); a map made by the
        course's own ``MapEnvironment`` (``xlimit``, ``ylimit``, ``obstacles``,
        ``obstacles_edges``) is read through ``twoD.course_map.CourseMap``.
    link_lengths : (4,) link lengths in map units.
    max_depth : maximum number of bisection levels of ``edge_validity_checker``; an edge not
        certified by then is reported invalid (a false positive, never a false negative).
    seed : None, int or numpy.random.Generator, the source of ``sample_random_config``
        (``twoD.sampling.make_rng``: None follows numpy's global state).

    Attributes
    ----------
    env : the map (``twoD.course_map.as_map`` of the one given).
    dof, dim : int, number of joints (4); ``dim`` is the course's name.
    limits : (4, 2) joint bounds [low, high] in radians, [-pi, pi] for every joint.
    metric_weights : (4,) weights of ``compute_distance``, all ones (plain Euclidean norm).
    links : (4,) link lengths in map units.
    ee_fov, vis_dist : end-effector field of view (radians) and visibility distance (map units).
    edge_bounds : ``twoD.edge_bounds.EdgeBounds``, the motion bound behind certified edges.
    certified_check : ``twoD.edge_checks.CertifiedEdges``, whole edges proven valid.
    edge_check : the rule of ``edge_validity_checker`` (and so of the planners): by default
        ``certified_check``; any object with its method ``valid(bb, a, b, records)`` may be
        assigned, e.g. ``twoD.edge_checks.SampledEdges``.

    The obstacles are read from ``env`` again whenever ``env.load_obstacles`` has replaced them.
    """

    def __init__(
        self, env: MapEnvironment, link_lengths=LINK_LENGTHS, max_depth: int = 24, seed=None
    ) -> None:
        self.env = as_map(env)
        self.rng = make_rng(seed)
        self.links = checks.vector(link_lengths, "link_lengths", len(LINK_LENGTHS))
        if np.any(self.links <= 0):
            raise ValueError(f"link_lengths must be positive, got {self.links.tolist()}")
        self.dof = len(self.links)
        self.dim = self.dof
        self.limits = np.tile([-np.pi, np.pi], (self.dof, 1))
        self.metric_weights = np.ones(self.dof)
        self.ee_fov = EE_FOV
        self.vis_dist = VIS_DIST
        self.certified_check = CertifiedEdges(max_depth=max_depth)
        self.edge_check = self.certified_check
        scale = max(self.env.xlimit[1], self.env.ylimit[1], self.links.sum())
        self.tol = 1e-9 * scale  # map units; the contact tolerance of twoD.segments
        self._revision = None
        self._sync_obstacles()
        self.edge_bounds = EdgeBounds(self.links, SELF_PAIRS, self.tol)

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
        # The arm is connected and contains the fixed base, so an arm that crosses no obstacle
        # edge lies inside an obstacle exactly when the base does: one point-in-polygon test,
        # done here once, replaces a per-configuration test.
        base = np.zeros((1, 2))
        self._base_in_obstacle = any(
            points_in_polygon(base, p)[0] for p in self.env.obstacle_vertices
        )

    # --- distance ------------------------------------------------------------------------------

    def compute_distance(self, prev_config, next_config):
        """Joint-space Euclidean distance, radians: (4,), (4,) -> float; (N, 4) with (N, 4) or
        (4,) -> (N,)."""
        names = ("prev_config", "next_config")
        a, b, single = checks.configuration_pair(prev_config, next_config, self.dof, names)
        d = np.sqrt(np.sum(self.metric_weights * (a - b) ** 2, axis=-1))
        return float(d[0]) if single else d

    def compute_path_cost(self, path) -> float:
        """Sum of ``compute_distance`` over consecutive configurations of ``path`` (a list of
        (4,) configurations or an (m, 4) array), radians; 0 for fewer than two, so 0 for [].
        None, ``run_PRM``'s answer when there is no path, has no cost: a ValueError."""
        if isinstance(path, (list, tuple, np.ndarray)) and len(path) == 0:
            return 0.0  # an empty list of configurations
        path, _ = checks.configurations(path, self.dof, "path")
        if len(path) < 2:
            return 0.0
        return float(np.sum(self.compute_distance(path[1:], path[:-1])))

    # --- kinematics ----------------------------------------------------------------------------

    def compute_forward_kinematics(self, given_config) -> np.ndarray:
        """Link end positions in map units, base excluded: (4,) -> (4, 2); (N, 4) -> (N, 4, 2).

        Row i is the end of link i, sum over k <= i of L_k (cos t_k, sin t_k) with absolute
        angle t_k = q_1 + ... + q_k; the last row is the end effector.
        """
        batch, single = checks.configurations(given_config, self.dof, "given_config")
        pos = self._joints(batch)[0][:, 1:]
        return pos[0] if single else pos

    def compute_link_angle(self, link_angle, given_angle):
        """The angle link_angle + given_angle wrapped to [-pi, pi], radians (scalars or arrays).

        A sum already in [-pi, pi] is kept (pi stays pi); otherwise whole turns are removed,
        which for two angles of [-pi, pi] is the course's single +-2 pi correction. Angles of
        any finite size are wrapped exactly (``wrap_angle``: 1e17 rad is -2.6585 rad), each
        before they are added, so that a small one is not lost in a huge one's rounding.
        Numbers only: text, bools and complex values are a ValueError.
        """
        a = wrap_angle(checks.reals(link_angle, "link_angle", "angles in radians"))
        b = wrap_angle(checks.reals(given_angle, "given_angle", "angles in radians"))
        total = a + b
        out = np.where(total > np.pi, total - 2 * np.pi, total)
        out = np.where(out < -np.pi, out + 2 * np.pi, out)
        return float(out) if out.ndim == 0 else out

    def compute_ee_angle(self, given_config):
        """Absolute angle of the end effector (last link), wrapped to [-pi, pi], radians.

        (4,) -> float; (N, 4) -> (N,): the joint angles added up one by one with
        ``compute_link_angle``.
        """
        batch, single = checks.configurations(given_config, self.dof, "given_config")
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
        pos = checks.reals(robot_positions, "robot_positions", "joint positions (numbers)")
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
        vec = np.diff(pos, axis=1)
        lengths = np.hypot(vec[..., 0], vec[..., 1])
        if np.any(lengths == 0):
            raise ValueError("robot_positions must give links of positive length")
        unit = vec / lengths[..., None]
        hits, _ = chain_self_tests(pos, unit, lengths, SELF_PAIRS, self.tol, False)
        return bool(~hits[0]) if single else ~hits

    def _within_limits(self, q: np.ndarray) -> np.ndarray:
        return np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=1)

    def _arms_to_test(self, q: np.ndarray, valid: np.ndarray, sampled: bool = True):
        """The cheap filters of the validity test, then the arms left for the collision tests.

        ``valid`` (N,) starts as the joint-limit test of the (N, 4) configurations ``q`` and is
        cleared in place where a joint leaves the map (or the base lies in an obstacle); yields
        (rows, pos, unit) chunks of at most CHUNK arms still valid: their indices, joints
        (n, 5, 2) and link directions (n, 4, 2). Shared by ``_valid`` and
        ``_valid_with_clearances``, which differ only in the collision test of the chunks.
        ``sampled`` False skips the first joint's filter (for points of edges between valid
        configurations, which it would not thin out).
        """
        self._sync_obstacles()
        if sampled:
            # The first joint's position costs two sines; most uniform samples fail already
            # there (the base sits in a corner), so the full kinematics runs only for the rest.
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
                yield inside[sl], pos[sl], unit[sl]

    def _valid(self, q: np.ndarray) -> np.ndarray:
        """(N, 4) configurations -> (N,) True where valid, cheapest tests first, in chunks."""
        valid = self._within_limits(q)
        for rows, pos, unit in self._arms_to_test(q, valid):
            valid[rows[self._collisions(pos, unit)]] = False
        return valid

    def _valid_with_clearances(self, q: np.ndarray, need=None) -> tuple[np.ndarray, np.ndarray]:
        """``_valid`` of (N, 4) configurations and their clearance rows (N, 17), map units,
        filled for valid rows only (NaN elsewhere); the columns are those of
        ``twoD.edge_bounds``.

        ``need`` (N, 11) bool, the clearance columns wanted per row (the bisection's, see
        ``twoD.edge_bounds.bisect_edges``), or None for all: a row that wants no obstacle
        column skips the obstacle test, one that wants no pair column the self-collision test
        (their columns stay NaN); the bounds are always tested, while the joint limits and the
        reaches are only without ``need`` (rows with ``need`` are points of an edge between
        valid configurations, within the limits, and the bisection bounds the halves of a step
        by its own bound).
        """
        # A point of an edge between valid configurations is within the limits (a box).
        valid = self._within_limits(q) if need is None else np.ones(len(q), dtype=bool)
        clear = np.full((len(q), self.edge_bounds.columns), np.nan)
        n = self.dof
        for rows, pos, unit in self._arms_to_test(q, valid, sampled=need is None):
            if need is None:
                obs = pair = None
            else:
                obs, pair = need[rows, :n].any(axis=1), need[rows, 2 * n :].any(axis=1)
            bad, found = self._collisions_and_clearances(pos, unit, obs, pair)
            clear[rows[~bad], : found.shape[1]] = found
            valid[rows[bad]] = False
        return valid, clear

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

    def _collisions_and_clearances(self, pos: np.ndarray, unit: np.ndarray, obs=None, pair=None):
        """Like ``_collisions``, plus the clearance rows (``twoD.edge_bounds``) of the arms that
        are free: returns bad (N,) and rows (number free, 17). Obstacle clearances are exact for
        arms reaching into the obstacles' bounding box, distances to the box otherwise.

        ``obs``, ``pair`` (N,) bool: the arms to test against the obstacles and against
        themselves (default all); the others count as free there, with NaN clearances. Only
        without them are the rows full, the reaches included; otherwise they stop before.
        """
        n = len(pos)
        full = obs is None and pair is None
        obs = np.ones(n, dtype=bool) if obs is None else obs
        pair = np.ones(n, dtype=bool) if pair is None else pair
        hits = np.zeros(n, dtype=bool)
        clear_obs = np.full((n, self.dof), np.nan)
        if not len(self.edges):
            clear_obs[obs] = np.inf
        elif obs.any():
            near = self._near_obstacles(pos) & obs
            rows = np.flatnonzero(near)
            if len(rows):
                hits[rows], clear_obs[rows] = self.edges.chain_tests(
                    pos[rows], unit[rows], self.links, True
                )
            # The obstacles lie inside their bounding box, so an arm wholly outside it touches
            # none and each link's distance to the box is a lower bound of its clearance: far
            # cheaper than the obstacles' edges, and equal wherever the box's nearest point is
            # an obstacle's.
            rows = np.flatnonzero(obs & ~near)
            if len(rows):
                clear_obs[rows] = chain_box_clearance(
                    pos[rows], unit[rows], self.links, self._obstacle_box
                )
        clear_pair = np.full((n, len(SELF_PAIRS)), np.nan)
        rows = np.flatnonzero(pair & ~hits)
        if len(rows):
            selfhit, clear_pair[rows] = chain_self_tests(
                pos[rows], unit[rows], self.links, SELF_PAIRS, self.tol, True
            )
            hits[rows[selfhit]] = True
        free = ~hits
        parts = [clear_obs[free], self._border_clearance(pos[free]), clear_pair[free]]
        if full:  # a full row: the reaches too
            parts.append(self.edge_bounds.reaches(pos[free]))
        return hits, np.concatenate(parts, axis=1)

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
        batch, single = checks.configurations(config, self.dof, "config")
        valid = self._valid(batch)
        return bool(valid[0]) if single else valid

    def invalidity_reasons(self, q) -> list[str]:
        """Why one (4,) configuration is invalid: a list drawn from 'joint limits',
        'out of bounds', 'obstacle', 'self-collision' (empty when valid)."""
        self._sync_obstacles()
        batch, single = checks.configurations(q, self.dof)
        if not single:
            raise ValueError(
                f"q must be one configuration of shape ({self.dof},), got {np.shape(q)}"
            )
        q1 = batch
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

    def edge_validity_checker(self, config1, config2):
        """True where the whole straight joint-space segment config1 -> config2 is valid.

        (4,), (4,) -> bool; (E, 4), (E, 4) -> (E,) bool, by the rule of ``edge_check``: by
        default ``twoD.edge_checks.CertifiedEdges``, where both end points must be valid
        (``config_validity_checker``) and every configuration between them is proven valid by
        an adaptive bisection with a certified motion bound, all edges together
        (``twoD.edge_bounds``, which states the bound, the clearances it is compared with and
        the proof). A True answer is then a proof; a False answer is a false positive only for
        an edge that passes within about D / 2**max_depth of a collision (D: the motion bound
        of the edge) or that leaves a configuration with a joint exactly on the map border.
        """
        valid, _ = self.edge_check_steps(config1, config2)
        return bool(valid[0]) if np.ndim(config1) == 1 and np.ndim(config2) == 1 else valid

    def edge_check_steps(self, q1, q2, records=None) -> tuple[np.ndarray, np.ndarray]:
        """``edge_validity_checker`` on (E, 4) batches, with the resolution it reached: valid
        (E,) bool and the ``edge_check``'s steps (E,) (certified: 2**d for the deepest
        bisection level d used on each edge). ``records``, optional: the rows of
        ``check_configs`` at q1 and at q2, for end points known to be valid."""
        a, _ = checks.configurations(q1, self.dof, "q1")
        b, _ = checks.configurations(q2, self.dof, "q2")
        if a.shape != b.shape:
            raise ValueError(f"q1 and q2 must have the same shape, got {a.shape} and {b.shape}")
        return self.edge_check.valid(self, a, b, records)

    @property
    def max_depth(self) -> int:
        """Halvings of an edge before the certified check rejects it."""
        return self.certified_check.max_depth

    # --- the planners' records (``twoD.planning.PlanningSpace``) ---------------------------------

    def check_configs(self, configs, need=None) -> tuple[np.ndarray, np.ndarray]:
        """Validity (N,) of configurations (N, 4) [rad] and their clearance rows (N, 17), map
        units (NaN where invalid; columns of ``twoD.edge_bounds``): ``config_validity_checker``
        with what ``check_edges`` reuses at an edge's end points. ``need``: the clearance
        columns the bisection asks for at its midpoints (``_valid_with_clearances``)."""
        q, _ = checks.configurations(configs, self.dof, "configs")
        return self._valid_with_clearances(q, need)

    def check_edges(self, q1, q2, records1, records2) -> np.ndarray:
        """``edge_validity_checker`` of the edges q1[e] -> q2[e], (E, 4) each, between valid
        configurations whose ``check_configs`` rows are records1, records2 (E, 17)."""
        return self.edge_check_steps(q1, q2, (records1, records2))[0]
