"""The planning interface: what a planner may ask of a robot (``PlanningSpace``), what it
answers (``PlanResult``), and the planners' settings (``PRMSettings``, ``RRTSettings``: the one
place of their defaults).

The PRM (`twoD.prm`), the RRT (`twoD.rrt`) and the RRT's tree (`RRTTree`) know a robot only
through ``PlanningSpace``; ``BuildingBlocks2D`` (the planar arm) and ``BuildingBlocks3D`` (the
UR5e) both provide it, and so does the test suite's point robot (``tests/conftest.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from twoD import checks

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


@dataclass(frozen=True)
class PRMSettings:
    """What a PRM run is asked for: n milestones, each joined to its k nearest neighbours.

    Attributes
    ----------
    n : int
        Number of milestones (start and goal come on top), positive.
    k : str
        Neighbours: a k rule of ``twoD.k_rules`` ("5", "10", "logn", "10logn", "n/10", "kprm")
        or a positive number, as text (rules use the natural logarithm and round up).
    seed : int
        Seed of the milestones.
    """

    n: int = 700
    k: str = "10logn"
    seed: int = 0

    def __post_init__(self):
        checks.positive_int(self.n, "n")
        checks.integer(self.seed, "seed", 0)
        if not isinstance(self.k, str) or not self.k:
            raise ValueError(f"k must be a k rule or a number as text, got {checks.shown(self.k)}")


@dataclass(frozen=True)
class RRTSettings:
    """What a goal-biased RRT run is asked for.

    Attributes
    ----------
    p_bias : float
        Goal bias, the probability in [0, 1] that a sample is the goal.
    max_step : float
        Largest extension, in the space's metric (weighted radians for the UR5e), positive.
    max_iterations : int
        Samples before the planner gives up, positive.
    seed : int
        Seed of the samples.
    """

    p_bias: float = 0.05
    max_step: float = 0.5
    max_iterations: int = 20000
    seed: int = 0

    def __post_init__(self):
        checks.probability(self.p_bias, "p_bias")
        checks.positive(self.max_step, "max_step")
        checks.positive_int(self.max_iterations, "max_iterations")
        checks.integer(self.seed, "seed", 0)


# The planners' settings of the studies: the planar arm's example of 4.3 and the UR5e's PRM.
PLANAR_PRM = PRMSettings()
UR5E_PRM = PRMSettings(n=200, k="kprm")
UR5E_RRT = RRTSettings()
