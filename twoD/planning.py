"""The planning interface: what a planner may ask of a robot (``PlanningSpace``), and what it
answers (``PlanResult``).

The PRM (`twoD.prm`), the RRT (`twoD.rrt`) and the RRT's tree (`RRTTree`) know a robot only
through ``PlanningSpace``; ``BuildingBlocks2D`` (the planar arm) and ``BuildingBlocks3D`` (the
UR5e) both provide it, and so does the test suite's point robot (``tests/conftest.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from RRTTree import RRTTree


@runtime_checkable
class PlanningSpace(Protocol):
    """A robot in its environment, as the planners see it: a box of configurations, validity of
    configurations and of straight edges, and a weighted Euclidean metric.

    Configurations are joint vectors (radians for the arms). Every routine takes one
    configuration (dof,) or a batch (N, dof) and answers in kind (a bool or a float for one, an
    (N,) array for a batch).

    Attributes
    ----------
    dof : int
        Dimension d of the configuration space (4 for the planar arm, 6 for the UR5e).
    limits : (dof, 2) array
        [low, high] of every joint (radians). The planners sample uniformly within this box:
        the PRM's ``gen_coords`` in batches, the RRT one configuration at a time with its goal
        bias (``twoD.sampling.goal_biased_sampler(limits, p_bias, seed)``, the one goal-biased
        sampler, which ``BuildingBlocks3D.sample`` uses too), each from its own generator
        (``twoD.sampling.make_rng``). A space therefore needs no sampler of its own.
    metric_weights : (dof,) array
        Positive weights w of the metric, distance(a, b) = sqrt(sum_i w_i (a_i - b_i)^2); the
        PRM's KD-tree works on q * sqrt(w), the RRT's tree scans with the same weights.
    """

    dof: int
    limits: np.ndarray
    metric_weights: np.ndarray

    def config_validity_checker(self, config):
        """True where a configuration (dof,) or (N, dof) is valid: within ``limits`` and free of
        collision; a bool, or an (N,) bool array."""
        ...

    def edge_validity_checker(self, config1, config2):
        """True where the straight joint-space segment config1[e] -> config2[e] is valid all
        along; two (dof,) configurations give a bool, two (E, dof) batches an (E,) bool array."""
        ...

    def compute_distance(self, conf1, conf2):
        """The weighted distance sqrt(sum_i w_i (conf1_i - conf2_i)^2), w = ``metric_weights``,
        row by row: a float for two (dof,) configurations, an (N,) array for two (N, dof)."""
        ...


@dataclass
class PlanResult:
    """Outcome of one planning run (PRM or RRT).

    Attributes
    ----------
    path : (m, dof) array or None
        Configurations from start to goal (radians for the arms), or None when there is none.
    cost : float or None
        Path cost, the sum of ``space.compute_distance`` along the path (None without a path).
    nodes, edges : int
        Size of the roadmap (or tree) built; a tree has nodes - 1 edges.
    runtime_s : float
        Wall-clock seconds of the run.
    iterations : int or None
        Samples drawn (the RRT); None for the PRM, which draws exactly its n milestones.
    tree : RRTTree or None
        The grown tree (the RRT); None for the PRM, whose roadmap is ``PRMController.graph``.
    """

    path: np.ndarray | None
    cost: float | None
    nodes: int
    edges: int
    runtime_s: float
    iterations: int | None = None
    tree: RRTTree | None = None

    @property
    def success(self) -> bool:
        """Whether a path was found."""
        return self.path is not None
