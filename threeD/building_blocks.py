"""BuildingBlocks3D: sampling, sphere collision checking, local planner and distance for the UR5e.

Every geometric routine takes one configuration (6,) or a batch (N, 6) of joint angles in radians
and answers in kind; the single-configuration call is the batch call on one row.
"""

from __future__ import annotations

import math

import numpy as np

from threeD.collision import SphereCollisionChecker, spheres_overlap
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch


def _number(value, name: str, expected: str, ok) -> float:
    """``value`` as a float when it is a finite real number with ``ok(value)``; else a ValueError
    saying that ``name`` must be ``expected``."""
    real = not isinstance(value, bool) and isinstance(value, (int, float, np.floating))
    if not (real and math.isfinite(value) and ok(value)):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    return float(value)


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
        Whether ``edge_validity_checker``, the planners' edge test, certifies whole edges
        (default True, so a planned path is collision free along its whole length). False makes
        it check only the local planner's configurations, as section 5.2.4 describes, which is
        faster but can miss a collision between two checked configurations.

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
        certify_edges: bool = True,
    ):
        tp = transform.ur_params
        if (tp.inflation_factor, tp.tool_length) != (
            ur_params.inflation_factor,
            ur_params.tool_length,
        ):
            raise ValueError(
                "ur_params must match transform.ur_params: inflation_factor "
                f"{ur_params.inflation_factor} vs {tp.inflation_factor}, tool_length "
                f"{ur_params.tool_length} vs {tp.tool_length}"
            )
        self.transform = transform
        self.ur_params = ur_params
        self.env = env
        self.resolution = resolution
        self.p_bias = p_bias
        self.min_configs = min_configs
        self.rng = np.random.default_rng(seed)
        self.limits = np.asarray(ur_params.mechanical_limits, dtype=float)
        self.metric_weights = np.asarray(ur_params.metric_weights, dtype=float)
        self.certify_margin = _number(
            certify_margin, "certify_margin", "a positive number of metres", lambda v: v > 0
        )
        self.certify_edges = bool(certify_edges)
        self.checker = SphereCollisionChecker(transform, env, chunk_size)
        # Finer margins (with denser configurations) retry the edges a coarser one cannot
        # certify, so that near-contact edges are not rejected for the margin alone.
        self._margin_models = [self.checker.model(self.certify_margin / 4**k) for k in range(3)]

    @classmethod
    def for_env(
        cls, env_idx: int = 1, inflation_factor: float = 1.0, tool_length: float = 0.135, **kwargs
    ) -> BuildingBlocks3D:
        """The UR5e with its own parameters and transform in ``Environment(env_idx)``.

        ``inflation_factor`` scales the minimum sphere radii, ``tool_length`` [m] is the
        gripper's; other keyword arguments go to the constructor.
        """
        params = UR5e_PARAMS(inflation_factor=inflation_factor, tool_length=tool_length)
        return cls(Transform(params), params, Environment(env_idx), **kwargs)

    # --- parameters -----------------------------------------------------------------------------

    @property
    def resolution(self) -> float:
        """Largest joint-space step (Euclidean norm, radians) between checked configurations."""
        return self._resolution

    @resolution.setter
    def resolution(self, value: float) -> None:
        self._resolution = _number(
            value, "resolution", "a positive number of radians", lambda v: v > 0
        )

    @property
    def p_bias(self) -> float:
        """Probability that ``sample`` returns the goal configuration."""
        return self._p_bias

    @p_bias.setter
    def p_bias(self, value: float) -> None:
        self._p_bias = _number(value, "p_bias", "a probability in [0, 1]", lambda v: 0 <= v <= 1)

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
        out = self.checker.collide(q)
        return bool(out[0]) if single else out

    def within_limits(self, conf):
        """True where every joint of a configuration (6,) or (N, 6) is within ``limits``."""
        q, single = as_conf_batch(conf)
        inside = np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=1)
        return bool(inside[0]) if single else inside

    def config_validity_checker(self, conf):
        """True where a configuration (6,) or (N, 6) is valid: within the mechanical limits and
        not ``is_in_collision``."""
        q, single = as_conf_batch(conf)
        valid = self.within_limits(q)
        valid[valid] = ~self.checker.collide(q[valid])
        return bool(valid[0]) if single else valid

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
            if len(self.checker.obstacles):
                obstacles = self.checker.obstacles[None]
                obstacle_radius = self.checker.obstacle_radius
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

        With ``certify_edges`` (the default) the answer is ``certified_edge_validity_checker``,
        which holds for every configuration of the edge. Without it each edge is checked at the
        configurations of ``local_planner_configs`` (the section 5.2.4 rule at the planner's
        resolution), all edges at once: the same verdicts as ``local_planner`` edge by edge, but
        collisions between two checked configurations go unseen.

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
            hit = self.checker.collide(configs)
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
            hit = self.checker.collide(configs, model)
            certified[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
            # Only configurations flagged with the margin can collide with the true radii.
            flagged = np.flatnonzero(hit)
            truly = flagged[self.checker.collide(configs[flagged])]
            colliding[start + edge[truly]] = True
        return certified, colliding

    def local_planner(self, prev_conf, current_conf) -> bool:
        """True when the transition prev_conf -> current_conf (each (6,), radians) is valid.

        Checks the configurations of ``local_planner_configs``: with min_configs = 2 and a coarse
        resolution only the two given configurations, else evenly spaced intermediate ones too.
        """
        configs = self.local_planner_configs(prev_conf, current_conf)
        return not bool(np.any(self.is_in_collision(configs)))
