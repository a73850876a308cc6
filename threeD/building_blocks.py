"""BuildingBlocks3D: sampling, sphere collision checking, local planner and distance for the UR5e.

Every geometric routine takes one configuration (6,) (or a (6, 1) column) or a batch (N, 6) of
joint angles in radians and answers in kind; the single-configuration call is the batch call on
one row. The course's names (``sample``, ``is_in_collision``, ``local_planner``, ``edge_cost``,
and the next homework's ``sample_random_config``, ``config_validity_checker``,
``edge_validity_checker``, ``compute_distance``) are thin calls of the same code.
"""

from __future__ import annotations

if not __package__:  # imported as a plain module from inside threeD/, as the course's templates do
    import _flat

    _flat.adopt(__name__)


import numpy as np

from threeD.collision import SphereCollisionChecker, collision_report
from threeD.edge_checks import CertifiedEdges, LocalPlannerEdges, edge_configs
from threeD.environment import ENV_IDS, Environment
from threeD.kinematics import (
    COST_WEIGHTS,
    SELF_COLLISION_PAIRS,
    Transform,
    UR5e_PARAMS,
    as_conf_batch,
)
from twoD import checks
from twoD.sampling import goal_biased_sample, make_rng


def _check_same_arm(params: UR5e_PARAMS, transform: Transform) -> None:
    """ValueError unless ``params`` and ``transform.ur`` have the same sphere model and table."""
    other = transform.ur
    same = {
        "sphere_radius": params.sphere_radius == other.sphere_radius,
        "ur_geometry": len(params.ur_geometry) == len(other.ur_geometry)
        and all(
            a[0] == b[0] and a[2] == b[2] and np.array_equal(a[1], b[1])
            for a, b in zip(params.ur_geometry, other.ur_geometry, strict=False)
        ),
        "ur_DH": params.ur_DH == other.ur_DH,
    }
    for what, agree in same.items():
        if not agree:
            raise ValueError(
                f"ur_params and transform must describe the same arm: {what} "
                f"{getattr(params, what)} (ur_params) vs {getattr(other, what)} (transform.ur)"
            )


class BuildingBlocks3D:
    """Sampling, collision checking, local planning and distances for the UR5e.

    Parameters
    ----------
    transform : Transform
        Link transforms and sphere centres of the arm; a Transform (or parameters object) of the
        course's own kinematics module is turned into ours from its fields.
    ur_params : UR5e_PARAMS
        Geometry (sphere radii, joint limits); likewise any object with its fields. It must
        describe the same arm as ``transform``.
    env : Environment
        Obstacle spheres (``obstacles`` (M, 3), ``radius``, metres).
    resolution : float
        Largest joint-space step of the local planner, radians (positive, default 0.1).
    p_bias : float
        Goal-bias probability of ``sample``, in [0, 1] (default 0.05).
    seed : None, int or numpy.random.Generator
        Source of the random numbers (``twoD.sampling.make_rng``): None follows numpy's global
        state, so ``np.random.seed`` makes ``sample`` repeatable; an int or a Generator is the
        object's own source.
    min_configs : int
        Least number of configurations the local planner checks, at least 2 (default 3: the two
        end points and the midpoint).
    chunk_size : int
        Configurations processed at once by the batch collision checker; bounds memory.
    certify_depth : int
        Halvings of an edge before ``certified_edge_validity_checker`` gives up on certifying it
        and answers invalid (default 16; ``edge_checks.CertifiedEdges``).
    certify_edges : bool
        Chooses ``edge_check``, the planners' edge test: True (default) certifies whole edges,
        so a planned path is collision free all along; False checks the local planner's
        configurations only (section 5.2.4): faster, but blind between them.

    Attributes
    ----------
    dof : int
        6 joints.
    limits : ndarray, shape (6, 2)
        Mechanical limits [low, high] per joint, radians (``ur_params.joint_limits``).
    single_mechanical_limit : float
        The last joint's upper limit, pi radians (every joint has [-pi, pi]).
    cost_weights : list of 6 floats
        w of ``compute_distance``, [0.4, 0.3, 0.2, 0.1, 0.07, 0.05] (``metric_weights`` is the
        same numbers as an array).
    possible_link_collisions : list of [str, str]
        The link pairs checked for self-collision; the checker follows this list (assigning or
        changing it changes what is checked).
    local_check, certified_check : edge_checks.LocalPlannerEdges, edge_checks.CertifiedEdges
        The rules of ``local_planner`` (``resolution`` and ``min_configs`` are its fields) and
        of ``certified_edge_validity_checker`` (``certify_depth`` is its ``max_depth``).
    edge_check : the rule of ``edge_validity_checker``, one of the two (``certify_edges``); any
        object with their method ``valid(checker, q1, q2, max_configs)`` may be assigned.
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
        certify_depth: int = 16,
        certify_edges: bool = True,
    ):
        self.transform = Transform.of(transform)
        self.ur_params = UR5e_PARAMS.from_fields(ur_params)
        _check_same_arm(self.ur_params, self.transform)
        if not (hasattr(env, "obstacles") and hasattr(env, "radius")):
            raise ValueError(
                "env must be an Environment (obstacle spheres: obstacles and radius), got "
                f"{type(env).__name__}"
            )
        self.env = env
        self.local_check = LocalPlannerEdges()
        self.resolution = resolution
        self.p_bias = p_bias
        self.min_configs = min_configs
        self.rng = make_rng(seed)
        self.limits = self.ur_params.joint_limits
        self.single_mechanical_limit = float(self.limits[-1, 1])
        self.cost_weights = list(COST_WEIGHTS)
        self.certified_check = CertifiedEdges(max_depth=certify_depth)
        self.certify_edges = certify_edges
        self.possible_link_collisions = [list(pair) for pair in SELF_COLLISION_PAIRS]
        self._chunk_size = chunk_size
        self._built = None
        self.checker  # noqa: B018  built now, so that bad arguments fail here

    @classmethod
    def for_env(
        cls, env_idx: int = 1, inflation_factor: float = 1.0, tool_length: float = 0.135, **kwargs
    ) -> BuildingBlocks3D:
        """The UR5e with its own parameters and transform in one of the homework's environments.

        ``env_idx`` must be one of 0..3 (``Environment`` itself also takes other integers);
        ``inflation_factor`` scales the minimum sphere radii, ``tool_length`` [m] is the
        gripper's; other keyword arguments go to the constructor.
        """
        if isinstance(env_idx, bool) or env_idx not in ENV_IDS:
            raise ValueError(f"env_idx must be one of {list(ENV_IDS)}, got {env_idx!r}")
        params = UR5e_PARAMS(inflation_factor=inflation_factor, tool_length=tool_length)
        return cls(Transform(params), params, Environment(env_idx), **kwargs)

    # --- parameters -----------------------------------------------------------------------------

    @property
    def resolution(self) -> float:
        """Largest joint-space step (Euclidean norm, radians) between checked configurations."""
        return self.local_check.resolution

    @resolution.setter
    def resolution(self, value: float) -> None:
        self.local_check.resolution = checks.positive(
            value, "resolution", "a positive number of radians"
        )

    @property
    def p_bias(self) -> float:
        """Probability that ``sample`` returns the goal configuration."""
        return self._p_bias

    @p_bias.setter
    def p_bias(self, value: float) -> None:
        self._p_bias = checks.probability(value, "p_bias")

    @property
    def min_configs(self) -> int:
        """Least number of configurations the local planner checks (2: only the end points)."""
        return self.local_check.min_configs

    @min_configs.setter
    def min_configs(self, value: int) -> None:
        self.local_check.min_configs = checks.integer(value, "min_configs", 2)

    @property
    def certify_edges(self) -> bool:
        """Whether ``edge_check`` is ``certified_check``; assigning chooses between the two."""
        return self.edge_check is self.certified_check

    @certify_edges.setter
    def certify_edges(self, value: bool) -> None:
        self.edge_check = self.certified_check if value else self.local_check

    @property
    def metric_weights(self) -> np.ndarray:
        """``cost_weights`` as a (6,) array, the name the planners read."""
        return np.asarray(self.cost_weights, dtype=float)

    @property
    def checker(self) -> SphereCollisionChecker:
        """The batch collision checker of the current transform, env and link pairs, rebuilt
        whenever one of them has changed since it was built."""
        pairs = [list(pair) for pair in self.possible_link_collisions]
        built = self._built
        stale = built is None or built[0] is not self.transform or built[1] is not self.env
        if stale or built[2] != pairs:
            checker = SphereCollisionChecker(self.transform, self.env, pairs, self._chunk_size)
            self._built = built = (self.transform, self.env, pairs, checker)
        return built[3]

    # --- sampling and distance ------------------------------------------------------------------

    def sample_random_config(self, goal_prob: float, goal_conf) -> np.ndarray:
        """``goal_conf`` with probability ``goal_prob``, else a uniform sample within the limits.

        Parameters
        ----------
        goal_prob : float
            Probability in [0, 1] of returning the goal.
        goal_conf : array_like, shape (6,) or (6, 1)
            Goal joint angles, radians.

        Returns
        -------
        ndarray, shape (6,)
            A copy of the goal, or uniform within ``limits``, radians (drawn from ``rng``).
        """
        goal_prob = checks.probability(goal_prob, "goal_prob")
        goal, single = as_conf_batch(goal_conf, name="goal_conf")
        if not single:
            raise ValueError(f"goal_conf must have shape (6,), got {np.shape(goal_conf)}")
        return goal_biased_sample(self.rng, self.limits, goal_prob, goal[0])

    def sample(self, goal_conf) -> np.ndarray:
        """A random configuration (6,) [rad]: ``sample_random_config(p_bias, goal_conf)``."""
        return self.sample_random_config(self.p_bias, goal_conf)

    def compute_distance(self, conf1, conf2):
        """Weighted joint-space distance sqrt(sum_i w_i (conf1_i - conf2_i)^2), w = cost_weights.

        Parameters
        ----------
        conf1, conf2 : array_like, shape (6,) or (N, 6)
            Joint angles, radians; broadcast against each other.

        Returns
        -------
        float or ndarray, shape (N,)
            Distance in weighted radians.
        """
        a, b, single = checks.configuration_pair(conf1, conf2, 6, ("conf1", "conf2"))
        d = np.sqrt(((a - b) ** 2) @ self.metric_weights)
        return float(d[0]) if single else d

    def edge_cost(self, conf1, conf2):
        """The cost of the edge conf1 -> conf2: ``compute_distance(conf1, conf2)``."""
        return self.compute_distance(conf1, conf2)

    def compute_path_cost(self, path) -> float:
        """Sum of ``compute_distance`` over consecutive configurations of ``path`` ((m, 6), or a
        list of configurations), radians; 0 for fewer than two, so 0 for []. None, ``run_PRM``'s
        answer when there is no path, has no cost: a ValueError."""
        if isinstance(path, (list, tuple, np.ndarray)) and len(path) == 0:
            return 0.0  # a planner's answer without a path
        q, _ = as_conf_batch(path, name="path")
        if len(q) < 2:
            return 0.0
        return float(np.sum(self.compute_distance(q[:-1], q[1:])))

    # --- collision checking ---------------------------------------------------------------------

    def is_in_collision(self, conf):
        """Whether configurations collide with the arm itself, the floor or an obstacle.

        The arm is its spheres (``Transform``); two spheres collide when their centres are
        closer than the sum of their radii. Checked: the link pairs of
        ``possible_link_collisions``, every link but the shoulder against the floor z = 0, and
        every link against every obstacle. Collisions only, as the course's checker: the joint
        limits are not checked here (``config_validity_checker`` adds them), so a configuration
        outside the limits may be collision free.

        Parameters
        ----------
        conf : array_like, shape (6,), (6, 1) or (N, 6)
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
        """True where a configuration (6,), (6, 1) or (N, 6) is valid; a bool for one.

        Valid means within the mechanical limits (``within_limits``: every joint in
        ``limits``, [-pi, pi]) and collision free, so everywhere
        ``config_validity_checker(q) == within_limits(q) and not is_in_collision(q)``. The
        course's checker tests collisions only; the limit check is kept because a planner must
        not return a configuration the arm cannot reach (every configuration the samplers
        draw is within the limits, where the two checkers agree).
        """
        q, single = as_conf_batch(conf)
        valid = self.within_limits(q)
        valid[valid] = ~self.checker.collide(q[valid])
        return bool(valid[0]) if single else valid

    def collision_report(self, conf) -> dict:
        """What one configuration (6,) [rad] collides with: ``collision.collision_report``
        with this object's transform, obstacles and ``possible_link_collisions``."""
        q, single = as_conf_batch(conf)
        if not single:
            raise ValueError(f"conf must have shape (6,), got {np.shape(conf)}")
        return collision_report(self.transform, self.checker, self.possible_link_collisions, q[0])

    # --- local planner and edges ----------------------------------------------------------------

    def local_planner_configs(self, prev_conf, current_conf) -> np.ndarray:
        """The (m, 6) configurations ``local_planner`` checks from prev_conf to current_conf.

        m = max(min_configs, ceil(||current_conf - prev_conf|| / resolution) + 1), evenly spaced,
        both ends included; radians.
        """
        q1, single1 = as_conf_batch(prev_conf, name="prev_conf")
        q2, single2 = as_conf_batch(current_conf, name="current_conf")
        if not (single1 and single2):
            raise ValueError("prev_conf and current_conf must each have shape (6,)")
        return edge_configs(q1, q2, self.local_check.counts(q1, q2))[0]

    def local_planner(self, prev_conf, current_conf) -> bool:
        """True when the transition prev_conf -> current_conf (each (6,), radians) is valid.

        Checks the configurations of ``local_planner_configs``: with min_configs = 2 and a coarse
        resolution only the two given configurations, else evenly spaced intermediate ones too
        (built and checked in parts of at most 2**18, however many there are).
        """
        q1, single1 = as_conf_batch(prev_conf, name="prev_conf")
        q2, single2 = as_conf_batch(current_conf, name="current_conf")
        if not (single1 and single2):
            raise ValueError("prev_conf and current_conf must each have shape (6,)")
        return bool(self._edges_by(self.local_check, q1, q2, 1 << 18)[0])

    def edge_validity_checker(self, prev_conf, current_conf, max_configs: int = 1 << 18):
        """Whether straight joint-space edges are collision free, by the rule of ``edge_check``.

        ``certified_check`` (the default) answers as ``certified_edge_validity_checker``, for
        every configuration of the edge; ``local_check`` checks the configurations of
        ``local_planner_configs``, all edges at once: the verdicts of ``local_planner`` edge by
        edge, blind between two checked configurations.

        Parameters
        ----------
        prev_conf, current_conf : array_like, shape (6,) or (E, 6)
            Edge end points, radians. Angles are not wrapped: the edge is the straight segment.
        max_configs : int
            Configurations checked at once; edges are taken in groups to bound memory.

        Returns
        -------
        bool or ndarray of bool, shape (E,)
            True where the edge is valid.
        """
        return self._edges_by(self.edge_check, prev_conf, current_conf, max_configs)

    def certified_edge_validity_checker(self, prev_conf, current_conf, max_configs=1 << 18):
        """Whether whole straight joint-space edges are collision free (certified).

        The clearances of the spheres at checked configurations are compared with a bound on
        how far the spheres move in between; where they do not cover it the step is halved, all
        pending steps of all edges together (``edge_checks``, which states the bound and its
        proof). A True answer proves every configuration of the edge collision free; a False
        answer is a collision at a checked configuration, or an edge not certified after
        ``certify_depth`` halvings (one coming within about M / 2**(certify_depth + 1) of a
        contact, M the edge's motion bound): a false "invalid" at worst, never a false
        "valid". Arguments and answer as ``edge_validity_checker``'s.
        """
        return self._edges_by(self.certified_check, prev_conf, current_conf, max_configs)

    # --- the planners' records (``twoD.planning.PlanningSpace``) ---------------------------------

    def check_configs(self, configs) -> tuple[np.ndarray, np.ndarray]:
        """Validity (N,) of configurations (N, 6) [rad] (``config_validity_checker``) and what
        ``check_edges`` reuses at an edge's ends: with certified edges, the rows of
        ``edge_checks.CertifiedEdges.evaluate`` (clearances and axis distances, metres; NaN
        where invalid), otherwise no columns."""
        q, _ = as_conf_batch(configs, name="configs")
        if self.edge_check is not self.certified_check:
            return self.config_validity_checker(q), np.zeros((len(q), 0))
        free, rows = self.certified_check.evaluate(self.checker, q)
        valid = self.within_limits(q) & free
        rows[~valid] = np.nan
        return valid, rows

    def check_edges(self, q1, q2, records1, records2, max_configs: int = 1 << 18):
        """``edge_validity_checker`` of the edges q1[e] -> q2[e], (E, 6) each, between valid
        configurations whose ``check_configs`` rows are records1, records2."""
        a, _ = as_conf_batch(q1, name="q1")
        b, _ = as_conf_batch(q2, name="q2")
        if a.shape != b.shape:
            raise ValueError(f"q1 and q2 must have the same shape, got {a.shape} and {b.shape}")
        if self.edge_check is not self.certified_check:
            return self.edge_check.valid(self.checker, a, b, max_configs)
        ends = (np.asarray(records1, dtype=float), np.asarray(records2, dtype=float))
        return self.certified_check.valid(self.checker, a, b, max_configs, ends)

    def _edges_by(self, check, prev_conf, current_conf, max_configs: int):
        """``check.valid`` on the edges prev_conf -> current_conf, answering in kind."""
        a, single_a = as_conf_batch(prev_conf, name="prev_conf")
        b, single_b = as_conf_batch(current_conf, name="current_conf")
        if a.shape != b.shape:
            raise ValueError(
                f"prev_conf and current_conf must have the same shape, got {a.shape} and {b.shape}"
            )
        max_configs = checks.positive_int(max_configs, "max_configs")
        valid = check.valid(self.checker, a, b, max_configs)
        return bool(valid[0]) if single_a and single_b else valid
