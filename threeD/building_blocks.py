"""BuildingBlocks3D: sampling, sphere collision checking, local planner and distance for the UR5e.

Every geometric routine takes one configuration (6,) or a batch (N, 6) of joint angles in radians
and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
from scipy.spatial import cKDTree

from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch


def spheres_overlap(a, radius_a, b, radius_b) -> np.ndarray:
    """Whether spheres intersect: centre distance strictly below the sum of the radii.

    Parameters
    ----------
    a, b : array_like, shape (..., 3)
        Sphere centres, metres; broadcast against each other.
    radius_a, radius_b : array_like
        Radii, metres; broadcast against the centres' leading shape.

    Returns
    -------
    ndarray of bool, the broadcast leading shape
        True where the spheres intersect. Spheres that only touch (distance equal to the sum of
        radii) do not intersect. Squared distances are compared, so no square root is taken.
    """
    diff = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    reach = np.asarray(radius_a, dtype=float) + np.asarray(radius_b, dtype=float)
    return squared_norm(diff, axis=-1) < reach * reach


def squared_norm(v: np.ndarray, axis: int) -> np.ndarray:
    """x^2 + y^2 + z^2 of 3-vectors along ``axis``, summed in that order everywhere."""
    x, y, z = np.moveaxis(v, axis, 0)
    return x * x + y * y + z * z


def dot3(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Dot product of 3-vectors on the last axis, summed x, y, z in that order."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1] + u[..., 2] * v[..., 2]


def segment_distance2(p1, d1, p2, d2) -> np.ndarray:
    """Squared distance between segments p1 + s d1 and p2 + t d2, s, t in [0, 1].

    Closest points of two segments after Ericson, *Real-Time Collision Detection* (2005),
    section 5.1.9, vectorised; both segments must have positive length.

    Parameters
    ----------
    p1, d1, p2, d2 : ndarray, shape (..., 3)
        Start points and direction vectors (end - start), metres.

    Returns
    -------
    ndarray, shape (...)
        Squared distance, square metres.
    """
    r = p1 - p2
    a, e, b = dot3(d1, d1), dot3(d2, d2), dot3(d1, d2)
    c, f = dot3(d1, r), dot3(d2, r)
    denom = a * e - b * b
    # Parallel segments (denom ~ 0): every s has a closest t on the lines; start from s = 0.
    parallel = denom <= 1e-12 * a * e
    s = np.where(parallel, 0.0, np.clip((b * f - c * e) / np.where(parallel, 1.0, denom), 0, 1))
    t = (b * s + f) / e
    below, above = t < 0.0, t > 1.0
    s = np.where(below, np.clip(-c / a, 0.0, 1.0), s)
    s = np.where(above, np.clip((b - c) / a, 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    gap = r + s[..., None] * d1 - t[..., None] * d2
    return dot3(gap, gap)


class BuildingBlocks3D:
    """Sampling, collision checking, local planning and distances for the UR5e.

    Parameters
    ----------
    transform : Transform
        Link transforms and sphere centres of the arm.
    ur_params : UR5e_PARAMS
        Geometry: sphere radii, link pairs that can collide, limits, metric weights.
    env : Environment
        Obstacle spheres.
    resolution : float
        Largest joint-space step of the local planner, radians (positive, default 0.1).
    p_bias : float
        Goal-bias probability of ``sample``, in [0, 1] (default 0.05).
    seed : int or numpy.random.Generator, optional
        Source of the object's own random numbers.
    min_configs : int
        Least number of configurations the local planner checks, at least 2 (default 3: the two
        end points and the midpoint).
    chunk_size : int
        Configurations processed at once by the batch collision checker; bounds memory.
    certify_margin : float
        Largest margin [m] by which ``certified_edge_validity_checker`` grows every arm sphere
        at the configurations it checks, spaced so that no sphere centre moves more than the
        margin in between; edges it cannot certify are retried at a quarter and a sixteenth
        (default 0.01).
    certify_edges : bool
        Whether ``edge_validity_checker`` certifies whole edges (default False: it checks the
        local planner's configurations, as section 5.2.4 describes).

    Attributes
    ----------
    dof : int
        6 joints.
    limits : ndarray, shape (6, 2)
        Mechanical limits [low, high] per joint, radians.
    metric_weights : ndarray, shape (6,)
        w of ``compute_distance``.
    """

    dof = 6

    def __init__(
        self,
        transform: Transform,
        ur_params: UR5e_PARAMS,
        env: Environment,
        resolution: float = 0.1,
        p_bias: float = 0.05,
        seed=None,
        min_configs: int = 3,
        chunk_size: int = 16384,
        certify_margin: float = 0.01,
        certify_edges: bool = False,
    ):
        self.transform = transform
        self.ur_params = ur_params
        self.env = env
        self.resolution = resolution
        self.p_bias = p_bias
        self.min_configs = min_configs
        if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
            raise ValueError(f"chunk_size must be a positive integer, got {chunk_size!r}")
        self.chunk_size = chunk_size
        self.rng = np.random.default_rng(seed)
        self.limits = np.asarray(ur_params.mechanical_limits, dtype=float)
        self.metric_weights = np.asarray(ur_params.metric_weights, dtype=float)
        if isinstance(certify_margin, bool) or not isinstance(certify_margin, (int, float)):
            raise ValueError(
                f"certify_margin must be a positive number of metres, got {certify_margin!r}"
            )
        if not (math.isfinite(certify_margin) and certify_margin > 0):
            raise ValueError(
                f"certify_margin must be a positive number of metres, got {certify_margin!r}"
            )
        self.certify_margin = float(certify_margin)
        self.certify_edges = bool(certify_edges)
        self._prepare_collision_model()
        # Finer margins (with denser configurations) retry the edges a coarser one cannot
        # certify, so that near-contact edges are not rejected for the margin alone.
        self._margin_models = [self._sphere_model(self.certify_margin / 4**k) for k in range(3)]

    # --- parameters -----------------------------------------------------------------------------

    @property
    def resolution(self) -> float:
        """Largest joint-space step (Euclidean norm, radians) between checked configurations."""
        return self._resolution

    @resolution.setter
    def resolution(self, value: float) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"resolution must be a positive number of radians, got {value!r}")
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"resolution must be a positive number of radians, got {value!r}")
        self._resolution = float(value)

    @property
    def p_bias(self) -> float:
        """Probability that ``sample`` returns the goal configuration."""
        return self._p_bias

    @p_bias.setter
    def p_bias(self, value: float) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"p_bias must be a probability in [0, 1], got {value!r}")
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"p_bias must be a probability in [0, 1], got {value!r}")
        self._p_bias = float(value)

    @property
    def min_configs(self) -> int:
        """Least number of configurations the local planner checks (2: only the end points)."""
        return self._min_configs

    @min_configs.setter
    def min_configs(self, value: int) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 2:
            raise ValueError(f"min_configs must be an integer >= 2, got {value!r}")
        self._min_configs = int(value)

    # --- sampling and distance ------------------------------------------------------------------

    def sample(self, goal_conf) -> np.ndarray:
        """A random configuration: ``goal_conf`` with probability p_bias, else uniform in limits.

        Parameters
        ----------
        goal_conf : array_like, shape (6,)
            Goal joint angles, radians.

        Returns
        -------
        ndarray, shape (6,)
            A copy of the goal, or a uniform sample within the mechanical limits, radians.
        """
        goal, single = as_conf_batch(goal_conf, name="goal_conf")
        if not single:
            raise ValueError(f"goal_conf must have shape (6,), got {np.shape(goal_conf)}")
        if self.rng.random() < self.p_bias:
            return goal[0].copy()
        return self.rng.uniform(self.limits[:, 0], self.limits[:, 1])

    def compute_distance(self, conf1, conf2):
        """Weighted joint-space distance sqrt(sum_i w_i (conf1_i - conf2_i)^2).

        Parameters
        ----------
        conf1, conf2 : array_like, shape (6,) or (N, 6)
            Joint angles, radians; broadcast against each other.

        Returns
        -------
        float or ndarray, shape (N,)
            Distance in weighted radians.
        """
        a, single_a = as_conf_batch(conf1, name="conf1")
        b, single_b = as_conf_batch(conf2, name="conf2")
        d = np.sqrt(((a - b) ** 2) @ self.metric_weights)
        return float(d[0]) if single_a and single_b else d

    def compute_path_cost(self, path) -> float:
        """Sum of ``compute_distance`` over consecutive rows of ``path`` (m, 6), radians."""
        q, _ = as_conf_batch(path, name="path")
        if len(q) < 2:
            return 0.0
        return float(np.sum(self.compute_distance(q[:-1], q[1:])))

    # --- collision checking ---------------------------------------------------------------------

    def _prepare_collision_model(self) -> None:
        """Index arrays of the segments and segment pairs to test, built once per robot and env."""
        t, p = self.transform, self.ur_params
        shoulder = p.ur_links.index("shoulder_link")
        # The shoulder stands on the floor; every other link's spheres must stay above it.
        self._floor_segments = np.flatnonzero(t.segment_link != shoulder)
        link_of = {link: i for i, link in enumerate(p.ur_links)}
        pairs = [
            (ga, gb)
            for link_a, link_b in p.self_collision_pairs
            for ga in np.flatnonzero(t.segment_link == link_of[link_a])
            for gb in np.flatnonzero(t.segment_link == link_of[link_b])
        ]
        self._pair_a = np.array([ga for ga, _ in pairs])
        self._pair_b = np.array([gb for _, gb in pairs])
        self._obstacles = np.asarray(self.env.obstacles, dtype=float).reshape(-1, 3)
        self._obstacle_radius = float(self.env.radius)
        if len(self._obstacles):
            self._obstacle_tree = cKDTree(self._obstacles)
            self._obstacle_lo = self._obstacles.min(axis=0)[:, None] - self._obstacle_radius
            self._obstacle_hi = self._obstacles.max(axis=0)[:, None] + self._obstacle_radius
        else:
            self._obstacle_tree = None
        self._model = self._sphere_model(0.0)

    def _sphere_model(self, margin: float) -> SimpleNamespace:
        """Radius-dependent thresholds of the collision rules, every arm sphere grown by margin [m].

        ``radius`` (G,) per segment; ``floor`` (F, 1) for the segments that must clear the floor;
        ``reach2`` (P,) squared sum of radii and ``bound2`` (P,) squared sum of bounding radii
        (midpoint to farthest sphere surface) of each checked segment pair.
        """
        t = self.transform
        radius = t.segment_radius + margin
        reach = radius[self._pair_a] + radius[self._pair_b]
        # A segment's spheres lie within half its length plus their radius of its midpoint.
        length = (t.segment_count - 1) * np.linalg.norm(t.segment_step_local, axis=1)
        bound = 0.5 * length + radius
        return SimpleNamespace(
            margin=margin,
            radius=radius,
            floor=radius[self._floor_segments][:, None],
            reach2=reach * reach,
            bound2=(bound[self._pair_a] + bound[self._pair_b]) ** 2,
        )

    def _segment_centres(self, start, step, g: int, cols) -> np.ndarray:
        """Centres (n_g, 3, c) of segment g's spheres in the configurations ``cols``."""
        k = np.arange(self.transform.segment_count[g])[:, None, None]
        return start[g][None, :, cols] + k * step[g][None, :, cols]

    def _self_collision(self, model, start, step, end) -> np.ndarray:
        """Self-collision verdicts (n,) from segment starts, steps and ends (G, 3, n).

        Three exact filters, each on what the previous one kept: the bounding spheres of two
        segments (midpoint, half length + radius) overlap; the segments themselves come closer
        than the sum of radii; some pair of their spheres does. A small relative margin keeps
        rounding in the two bounds from ruling out a pair that collides.
        """
        pa, pb = self._pair_a, self._pair_b
        mid = 0.5 * (start + end)
        gap = mid[pa] - mid[pb]  # (P, 3, n)
        pair, col = np.nonzero(squared_norm(gap, axis=1) < model.bound2[:, None] * (1 + 1e-9))
        hit = np.zeros(start.shape[2], dtype=bool)
        if not len(pair):
            return hit
        n = start.shape[2]
        # Rows (segment, configuration) of 3-vectors, gathered with one flat index each.
        start_rows = start.transpose(0, 2, 1).reshape(-1, 3)
        delta_rows = (end - start).transpose(0, 2, 1).reshape(-1, 3)
        ia, ib = pa[pair] * n + col, pb[pair] * n + col
        p1, p2 = start_rows[ia], start_rows[ib]  # (K, 3)
        bound = segment_distance2(p1, delta_rows[ia], p2, delta_rows[ib])
        keep = bound < model.reach2[pair] * (1 + 1e-9) + 1e-12
        pair, col = pair[keep], col[keep]
        for i in np.unique(pair):
            cols = col[pair == i]
            cols = cols[~hit[cols]]
            if not len(cols):
                continue
            ca = self._segment_centres(start, step, pa[i], cols)[:, None]
            cb = self._segment_centres(start, step, pb[i], cols)[None, :]
            d2 = squared_norm(ca - cb, axis=2)  # (n_a, n_b, c)
            hit[cols[np.any(d2 < model.reach2[i], axis=(0, 1))]] = True
        return hit

    def _collide_chunk(self, q: np.ndarray, model) -> np.ndarray:
        """Collision verdicts of a batch (n, 6) of configurations under ``model``; True = colliding.

        Cheap exact bounds decide most configurations; sphere pairs are compared one by one only
        where a bound cannot rule a collision out: a segment's spheres all lie on the segment,
        so they stay apart from another segment's spheres when the segments are further apart
        than the sum of radii, and from the obstacles when the segment's box, grown by its
        radius, misses the obstacles' box. Configurations already found colliding are skipped.
        """
        t = self.transform
        start, step = t.segment_points(q)  # (G, 3, n)
        end = start + (t.segment_count - 1)[:, None, None] * step
        fl = self._floor_segments
        # Centre heights along a segment are linear in k: the lowest is at one of its ends.
        low = np.minimum(start[fl, 2], end[fl, 2])
        hit = np.any(low < model.floor, axis=0)

        for check in (self._self_collision, self._obstacle_collision):
            alive = np.flatnonzero(~hit)
            if len(alive):
                sub = start[:, :, alive], step[:, :, alive], end[:, :, alive]
                hit[alive[check(model, *sub)]] = True
        return hit

    def _obstacle_collision(self, model, start, step, end) -> np.ndarray:
        """Obstacle collision verdicts (n,) from segment starts, steps and ends (G, 3, n).

        A segment's spheres can reach an obstacle only if the segment's box, grown by its radius,
        meets the obstacles' box grown by theirs; for those, each sphere's nearest obstacle
        (KD-tree) decides with the same squared-distance rule as everywhere else.
        """
        hit = np.zeros(start.shape[2], dtype=bool)
        if self._obstacle_tree is None:
            return hit
        r = model.radius[:, None, None]
        lo, hi = np.minimum(start, end) - r, np.maximum(start, end) + r
        near = np.all((lo < self._obstacle_hi) & (hi > self._obstacle_lo), axis=1)  # (G, n)
        for g in np.flatnonzero(near.any(axis=1)):
            cols = np.flatnonzero(near[g] & ~hit)
            if not len(cols):
                continue
            centres = self._segment_centres(start, step, g, cols)  # (n_g, 3, c)
            flat = centres.transpose(0, 2, 1).reshape(-1, 3)  # row k c + j: sphere k, cols[j]
            reach = model.radius[g] + self._obstacle_radius
            # Widened a little so that rounding in the tree cannot drop a colliding obstacle.
            dist, idx = self._obstacle_tree.query(flat, distance_upper_bound=reach * (1 + 1e-9))
            found = np.flatnonzero(np.isfinite(dist))
            d2 = squared_norm(flat[found] - self._obstacles[idx[found]], axis=-1)
            hit[cols[found[d2 < reach * reach] % len(cols)]] = True
        return hit

    def is_in_collision(self, conf):
        """Whether configurations collide with the arm itself, the floor or an obstacle.

        The arm is its spheres (``Transform``); two spheres collide when their centres are
        closer than the sum of their radii. Checked: the nine link pairs that can touch, every
        link but the shoulder against the floor z = 0, and every link against every obstacle.

        Parameters
        ----------
        conf : array_like, shape (6,) or (N, 6)
            Joint angles, radians.

        Returns
        -------
        bool or ndarray of bool, shape (N,)
            True where the configuration is in collision.
        """
        q, single = as_conf_batch(conf)
        out = self._collide(q, self._model)
        return bool(out[0]) if single else out

    def _collide(self, q: np.ndarray, model) -> np.ndarray:
        """Verdicts (N,) of configurations q (N, 6) under ``model``, chunk by chunk."""
        out = np.empty(len(q), dtype=bool)
        for start in range(0, len(q), self.chunk_size):
            stop = start + self.chunk_size
            out[start:stop] = self._collide_chunk(q[start:stop], model)
        return out

    def config_validity_checker(self, conf):
        """``~is_in_collision(conf)``: True where a configuration (6,) or (N, 6) is valid."""
        hit = self.is_in_collision(conf)
        return not hit if isinstance(hit, bool) else ~hit

    def collision_report(self, conf) -> dict:
        """What one configuration collides with: link pairs, links on the floor, obstacles.

        Every sphere pair is compared (no pruning), so this is also an independent statement of
        the rules that ``is_in_collision`` applies.

        Parameters
        ----------
        conf : array_like, shape (6,)
            Joint angles, radians.

        Returns
        -------
        dict
            ``self``: list of [link_a, link_b] that intersect; ``floor``: links below z = 0 by
            less than their radius; ``obstacles``: list of {"link", "obstacle"} (index into
            ``env.obstacles``), one entry per link and obstacle that intersect.
        """
        q, single = as_conf_batch(conf)
        if not single:
            raise ValueError(f"conf must have shape (6,), got {np.shape(conf)}")
        t, p = self.transform, self.ur_params
        centres = t.sphere_centres(q[0])
        radius = t.sphere_radius
        report = {"self": [], "floor": [], "obstacles": []}
        for link_a, link_b in p.self_collision_pairs:
            sa, sb = t.link_slices[link_a], t.link_slices[link_b]
            hits = spheres_overlap(
                centres[sa, None], radius[sa, None], centres[None, sb], radius[None, sb]
            )
            if hits.any():
                report["self"].append([link_a, link_b])
        for link in p.ur_links:
            sl = t.link_slices[link]
            if link != "shoulder_link" and np.any(centres[sl, 2] < radius[sl]):
                report["floor"].append(link)
            if len(self._obstacles):
                obstacles, obstacle_radius = self._obstacles[None], self._obstacle_radius
                hits = spheres_overlap(
                    centres[sl, None], radius[sl, None], obstacles, obstacle_radius
                )
                for obstacle in np.flatnonzero(hits.any(axis=0)):
                    report["obstacles"].append({"link": link, "obstacle": int(obstacle)})
        return report

    # --- local planner --------------------------------------------------------------------------

    def _local_planner_counts(self, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
        """m_e = max(min_configs, ceil(||q2[e] - q1[e]|| / resolution) + 1) for edges (E, 6).

        Euclidean norm in joint space, radians: neighbouring checked configurations are at most
        ``resolution`` apart.
        """
        length = np.linalg.norm(q2 - q1, axis=1)
        # Rounding keeps an exact multiple of the resolution from gaining a configuration.
        steps = np.ceil(np.round(length / self.resolution, 9)).astype(int)
        return np.maximum(self.min_configs, steps + 1)

    def _certified_counts(self, q1: np.ndarray, q2: np.ndarray, margin: float) -> np.ndarray:
        """Configurations per edge so that no sphere centre moves over certify_margin between.

        Along an edge a sphere centre moves at most sum_i reach_i |q2_i - q1_i| (see
        ``Transform.sphere_joint_reach``); with m evenly spaced configurations every point of
        the edge is within half a step of one of them, so m = ceil(motion / (2 margin)) + 1.
        """
        motion = (np.abs(q2 - q1) @ self.transform.sphere_joint_reach.T).max(axis=1)
        steps = np.ceil(np.round(motion / (2 * margin), 9)).astype(int)
        return np.maximum(2, steps + 1)

    @staticmethod
    def _edge_configs(q1: np.ndarray, q2: np.ndarray, m: np.ndarray) -> tuple:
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

    def local_planner_configs(self, prev_conf, current_conf) -> np.ndarray:
        """The (m, 6) configurations ``local_planner`` checks from prev_conf to current_conf.

        m = max(min_configs, ceil(||current_conf - prev_conf|| / resolution) + 1), evenly spaced,
        both ends included; radians.
        """
        q1, single1 = as_conf_batch(prev_conf, name="prev_conf")
        q2, single2 = as_conf_batch(current_conf, name="current_conf")
        if not (single1 and single2):
            raise ValueError("prev_conf and current_conf must each have shape (6,)")
        return self._edge_configs(q1, q2, self._local_planner_counts(q1, q2))[0]

    def edge_validity_checker(self, q1, q2, max_configs: int = 1 << 18):
        """Whether straight joint-space edges are collision free, for a batch of edges.

        By default each edge is checked at the configurations of ``local_planner_configs`` (the
        section 5.2.4 rule at the planner's resolution), all edges at once: the same verdicts
        as ``local_planner`` edge by edge, but collisions between two checked configurations
        go unseen. With ``certify_edges`` the answer is ``certified_edge_validity_checker``,
        which holds for every configuration of the edge.

        Parameters
        ----------
        q1, q2 : array_like, shape (6,) or (E, 6)
            Edge end points, radians. Angles are not wrapped: the edge is the straight segment.
        max_configs : int
            Configurations checked at once; edges are taken in groups to bound memory.

        Returns
        -------
        bool or ndarray of bool, shape (E,)
            True where the edge is valid.
        """
        if self.certify_edges:
            return self.certified_edge_validity_checker(q1, q2, max_configs)
        a, b, single = self._edge_batch(q1, q2)
        counts = self._local_planner_counts(a, b)
        valid = np.empty(len(a), dtype=bool)
        for start, stop in self._edge_groups(counts, max_configs):
            configs, edge = self._edge_configs(a[start:stop], b[start:stop], counts[start:stop])
            hit = self._collide(configs, self._model)
            valid[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
        return bool(valid[0]) if single else valid

    @staticmethod
    def _edge_batch(q1, q2) -> tuple[np.ndarray, np.ndarray, bool]:
        a, single_a = as_conf_batch(q1, name="q1")
        b, single_b = as_conf_batch(q2, name="q2")
        if a.shape != b.shape:
            raise ValueError(f"q1 and q2 must have the same shape, got {a.shape} and {b.shape}")
        return a, b, single_a and single_b

    @staticmethod
    def _edge_groups(counts: np.ndarray, max_configs: int):
        """(start, stop) of runs of edges whose configurations fit in max_configs (>= 1 edge)."""
        start = 0
        while start < len(counts):
            stop = start + max(1, int(np.searchsorted(np.cumsum(counts[start:]), max_configs)))
            yield start, stop
            start = stop

    def certified_edge_validity_checker(self, q1, q2, max_configs: int = 1 << 18):
        """Whether whole straight joint-space edges are collision free (certified).

        Every arm sphere is grown by a margin and checked at configurations spaced so that no
        sphere centre moves more than that margin in between (``_certified_counts``): then every
        configuration of the edge, not only the checked ones, is collision free with the true
        radii. Edges not certified with ``certify_margin`` are retried with a quarter and a
        sixteenth of it, unless a checked configuration already collides with the true radii.
        The answer may be a false "invalid" within the last margin, never a false "valid".

        Parameters
        ----------
        q1, q2 : array_like, shape (6,) or (E, 6)
            Edge end points, radians. Angles are not wrapped: the edge is the straight segment.
        max_configs : int
            Configurations checked at once; edges are taken in groups to bound memory.

        Returns
        -------
        bool or ndarray of bool, shape (E,)
            True where the whole edge is valid.
        """
        a, b, single = self._edge_batch(q1, q2)
        valid = np.zeros(len(a), dtype=bool)
        todo = np.arange(len(a))
        for model in self._margin_models:
            if not len(todo):
                break
            certified, colliding = self._certify_edges(a[todo], b[todo], model, max_configs)
            valid[todo[certified]] = True
            todo = todo[~certified & ~colliding]
        return bool(valid[0]) if single else valid

    def _certify_edges(self, a, b, model, max_configs: int) -> tuple[np.ndarray, np.ndarray]:
        """Edges (E, 6) certified free under ``model``'s margin, and edges seen to collide.

        Returns
        -------
        certified, colliding : ndarray of bool, shape (E,)
            ``colliding``: some checked configuration collides with the true radii.
        """
        counts = self._certified_counts(a, b, model.margin)
        certified = np.empty(len(a), dtype=bool)
        colliding = np.zeros(len(a), dtype=bool)
        for start, stop in self._edge_groups(counts, max_configs):
            configs, edge = self._edge_configs(a[start:stop], b[start:stop], counts[start:stop])
            hit = self._collide(configs, model)
            certified[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
            # Only configurations flagged with the margin can collide with the true radii.
            flagged = np.flatnonzero(hit)
            truly = flagged[self._collide(configs[flagged], self._model)]
            colliding[start + edge[truly]] = True
        return certified, colliding

    def local_planner(self, prev_conf, current_conf) -> bool:
        """True when the transition prev_conf -> current_conf (each (6,), radians) is valid.

        Checks the configurations of ``local_planner_configs``: with min_configs = 2 and a coarse
        resolution only the two given configurations, else evenly spaced intermediate ones too.
        """
        configs = self.local_planner_configs(prev_conf, current_conf)
        return not bool(np.any(self.is_in_collision(configs)))
