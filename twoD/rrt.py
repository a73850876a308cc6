"""A goal-biased RRT over any planning space (the planar arm, the UR5e).

The planner knows the robot only through ``twoD.planning.PlanningSpace``. Algorithm (LaValle,
"Rapidly-exploring random trees", 1998): draw a sample (the goal with probability p_bias, else
uniform within the space's limits), find the nearest tree vertex, step from it towards the sample
by at most ``max_step`` in the space's metric, keep the new configuration when the straight
segment to it is valid, and stop as soon as the goal joins the tree.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from RRTTree import RRTTree
from twoD import checks
from twoD.planning import PlanningSpace, PlanResult
from twoD.sampling import Sampler, goal_biased_sampler

# Samples between two calls of the progress callback of RRTPlanner.plan.
PROGRESS_EVERY = 1000


class RRTPlanner:
    """Goal-biased RRT from ``start`` to ``goal`` in the planning space ``bb``.

    Parameters
    ----------
    bb : PlanningSpace
        The robot and its environment (``twoD.planning.PlanningSpace``).
    start, goal : (dof,) array
        Configurations, radians; both must be valid.
    max_step : float
        Largest distance, in the space's metric, that one extension moves.
    sampler : callable or None
        None (how the package plans): the planner's own sampler,
        ``twoD.sampling.goal_biased_sampler(bb.limits, p_bias, seed)``. Otherwise a custom
        ``sampler(goal_conf) -> (dof,)`` configuration, drawn once per iteration; ``p_bias`` and
        ``seed`` are then not used.
    p_bias : float
        Goal bias, the probability in [0, 1] that a sample is the goal.
    max_iterations : int
        Number of samples after which the planner gives up.
    seed : None, int >= 0 or numpy.random.Generator
        Source of the samples (``twoD.sampling.make_rng``): None follows numpy's global state.
        With the same p_bias and seed, the draws are those of ``BuildingBlocks3D(p_bias=p_bias,
        seed=seed).sample``, which uses the same sampler.
    """

    def __init__(
        self,
        bb: PlanningSpace,
        start,
        goal,
        max_step: float = 0.5,
        sampler: Sampler | None = None,
        p_bias: float = 0.05,
        max_iterations: int = 20000,
        seed=None,
    ):
        self.bb = bb
        self.start = self._check_conf(start, "start")
        self.goal = self._check_conf(goal, "goal")
        self.max_step = checks.positive(max_step, "max_step")
        self.max_iterations = checks.positive_int(max_iterations, "max_iterations")
        self.sampler = goal_biased_sampler(bb.limits, p_bias, seed) if sampler is None else sampler
        # With p_bias = 1 every sample is the goal: once an extension towards it is blocked, every
        # later sample repeats that extension, so the search stops there.
        self.goal_only = sampler is None and p_bias == 1

    def _check_conf(self, conf, name: str) -> np.ndarray:
        q = np.asarray(conf, dtype=float)
        if q.shape != (self.bb.dof,) or not np.all(np.isfinite(q)):
            raise ValueError(
                f"{name} must be {self.bb.dof} finite joint angles, got {checks.shown(conf)}"
            )
        if not self.bb.config_validity_checker(q):
            raise ValueError(f"{name} configuration {q.tolist()} is not valid (collides)")
        return q

    def extend(self, near: np.ndarray, target: np.ndarray, distance: float) -> np.ndarray:
        """The configuration ``max_step`` from ``near`` towards ``target``, or ``target`` itself
        when it is at most ``max_step`` away (``distance`` = metric distance near -> target)."""
        if distance <= self.max_step:
            return np.array(target, dtype=float)
        # The metric is a weighted norm, so scaling the joint-space step scales its length.
        return near + (target - near) * (self.max_step / distance)

    def _join_goal(self, tree: RRTTree, vid: int) -> int | None:
        """Add the goal as a child of vertex ``vid`` when it is at most ``max_step`` away and the
        segment to it is valid; return the goal's id, or None."""
        near = tree.configs[vid]
        to_goal = float(self.bb.compute_distance(near, self.goal))
        if to_goal <= self.max_step and self.bb.edge_validity_checker(near, self.goal):
            return tree.add_vertex(self.goal, parent_id=vid, edge_cost=to_goal)
        return None

    def plan(self, progress: Callable[[int, int], None] | None = None) -> PlanResult:
        """Grow the tree until the goal joins it or ``max_iterations`` samples are drawn (with
        ``p_bias`` = 1, until the first blocked extension towards the goal: all later ones repeat
        it).

        ``progress(iterations, nodes)``, when given, is called every ``PROGRESS_EVERY`` samples.
        The result has the tree (``tree``, nodes - 1 edges) and the samples drawn
        (``iterations``).
        """
        t0 = time.perf_counter()
        goal = self.goal
        tree = RRTTree(self.bb)
        goal_id = self._join_goal(tree, tree.add_vertex(self.start))
        iterations = 0
        while goal_id is None and iterations < self.max_iterations:
            iterations += 1
            if progress is not None and iterations % PROGRESS_EVERY == 0:
                progress(iterations, len(tree))
            target = np.asarray(self.sampler(goal), dtype=float)
            near_id, near, dist = tree.nearest(target)
            if dist == 0:
                continue
            new = self.extend(near, target, dist)
            if not self.bb.edge_validity_checker(near, new):
                if self.goal_only:
                    break
                continue
            new_id = tree.add_vertex(
                new, parent_id=near_id, edge_cost=float(self.bb.compute_distance(near, new))
            )
            goal_id = new_id if np.array_equal(new, goal) else self._join_goal(tree, new_id)
        path = cost = None
        if goal_id is not None:
            path = tree.path_to(goal_id)
            cost = float(tree.costs[goal_id])
        return PlanResult(
            path=path,
            cost=cost,
            nodes=len(tree),
            edges=len(tree) - 1,
            runtime_s=time.perf_counter() - t0,
            iterations=iterations,
            tree=tree,
        )
