"""Edge checks of the UR5e: the spec's local planner, and whole edges certified by clearance.

An edge is the straight joint-space segment q1 -> q2 (radians, angles not wrapped). Both checks
test evenly spaced configurations of the edge with a batch collision checker
(``threeD.collision.SphereCollisionChecker``), many edges at once, and both are strategy objects
with one method ``valid(checker, q1, q2, max_configs) -> (E,) bool`` (``BuildingBlocks3D`` holds
one of each and uses one of them as its ``edge_check``):

- ``LocalPlannerEdges``, the local planner (section 5.2.4): m = max(min_configs,
  ceil(||q2 - q1|| / resolution) + 1) configurations, so neighbouring ones are at most
  ``resolution`` apart; a collision between two of them goes unseen;
- ``CertifiedEdges``: every arm sphere grown by a margin, configurations spaced so that no sphere
  centre moves more than the margin between neighbours, so that every configuration of the edge
  is collision free with the true radii when the checked ones are with the grown radii.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np


@dataclass
class LocalPlannerEdges:
    """The spec's local planner on batches of edges: ``local_planner_counts`` configurations.

    Attributes
    ----------
    resolution : float
        Largest joint-space step (Euclidean norm, radians) between checked configurations.
    min_configs : int
        Least number of configurations checked per edge, at least 2 (the end points).
    """

    resolution: float = 0.1
    min_configs: int = 3

    def counts(self, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
        """(E,) configurations checked on edges q1 -> q2, (E, 6) each [rad]."""
        return local_planner_counts(q1, q2, self.resolution, self.min_configs)

    def valid(self, checker, q1: np.ndarray, q2: np.ndarray, max_configs: int) -> np.ndarray:
        """True (E,) where no checked configuration of edge q1[e] -> q2[e] collides; at most
        ``max_configs`` configurations are checked at once."""
        counts = self.counts(q1, q2)
        valid = np.empty(len(q1), dtype=bool)
        for start, stop in edge_groups(counts, max_configs):
            configs, edge = edge_configs(q1[start:stop], q2[start:stop], counts[start:stop])
            hit = checker.collide(configs)
            valid[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
        return valid


class CertifiedEdges:
    """Whole edges certified collision free by growing the arm's spheres (module docstring).

    Parameters
    ----------
    margins : sequence of float
        Sphere margins [m], coarsest first: edges not certified with one are retried with the
        next (denser configurations), unless a checked configuration already collides with the
        true radii. The answer may be a false "invalid" within the last margin, never a false
        "valid".
    """

    def __init__(self, margins) -> None:
        self.margins = tuple(float(m) for m in margins)
        self._models = None  # (checker, its margin models), built on first use

    @classmethod
    def retrying(cls, margin: float, retries: int = 2) -> CertifiedEdges:
        """``margin`` [m], then a quarter of it, a sixteenth, ... (``retries`` retries)."""
        return cls([margin / 4**k for k in range(retries + 1)])

    def models(self, checker) -> list:
        """``checker.model(margin)`` for each margin, kept while the checker is the same."""
        if self._models is None or self._models[0] is not checker:
            self._models = (checker, [checker.model(m) for m in self.margins])
        return self._models[1]

    def valid(self, checker, q1: np.ndarray, q2: np.ndarray, max_configs: int) -> np.ndarray:
        """True (E,) where the whole edge q1[e] -> q2[e] is certified collision free; at most
        ``max_configs`` configurations are checked at once."""
        reach = checker.transform.sphere_joint_reach
        valid = np.zeros(len(q1), dtype=bool)
        todo = np.arange(len(q1))
        for model in self.models(checker):
            if not len(todo):
                break
            a, b = q1[todo], q2[todo]
            counts = certified_counts(a, b, reach, model.margin)
            certified, colliding = _certify(checker, a, b, counts, model, max_configs)
            valid[todo[certified]] = True
            todo = todo[~certified & ~colliding]
        return valid


def local_planner_counts(
    q1: np.ndarray, q2: np.ndarray, resolution: float, min_configs: int
) -> np.ndarray:
    """m_e = max(min_configs, ceil(||q2[e] - q1[e]|| / resolution) + 1) for edges (E, 6).

    Euclidean norm in joint space, radians: neighbouring checked configurations are at most
    ``resolution`` apart.
    """
    length = np.linalg.norm(q2 - q1, axis=1)
    # Rounding keeps an exact multiple of the resolution from gaining a configuration.
    steps = np.ceil(np.round(length / resolution, 9)).astype(int)
    return np.maximum(min_configs, steps + 1)


def certified_counts(
    q1: np.ndarray, q2: np.ndarray, joint_reach: np.ndarray, margin: float
) -> np.ndarray:
    """Configurations per edge (E,) so that no sphere centre moves over ``margin`` [m] between.

    Along an edge a sphere centre moves at most sum_i reach_i |q2_i - q1_i| (``joint_reach``
    (S, 6), ``Transform.sphere_joint_reach``); with m evenly spaced configurations every point of
    the edge is within half a step of one of them, so m = ceil(motion / (2 margin)) + 1.
    """
    motion = (np.abs(q2 - q1) @ joint_reach.T).max(axis=1)
    steps = np.ceil(np.round(motion / (2 * margin), 9)).astype(int)
    return np.maximum(2, steps + 1)


def edge_configs(q1: np.ndarray, q2: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def edge_groups(counts: np.ndarray, max_configs: int) -> Iterator[tuple[int, int]]:
    """(start, stop) of runs of edges whose configurations fit in max_configs (>= 1 edge)."""
    start = 0
    while start < len(counts):
        stop = start + max(1, int(np.searchsorted(np.cumsum(counts[start:]), max_configs)))
        yield start, stop
        start = stop


def _certify(checker, a, b, counts, model, max_configs: int) -> tuple[np.ndarray, np.ndarray]:
    """Edges (E, 6) certified free under ``model``'s margin, and edges seen to collide.

    Returns
    -------
    certified, colliding : ndarray of bool, shape (E,)
        ``colliding``: some checked configuration collides with the true radii.
    """
    certified = np.empty(len(a), dtype=bool)
    colliding = np.zeros(len(a), dtype=bool)
    for start, stop in edge_groups(counts, max_configs):
        configs, edge = edge_configs(a[start:stop], b[start:stop], counts[start:stop])
        hit = checker.collide(configs, model)
        certified[start:stop] = np.bincount(edge, weights=hit, minlength=stop - start) == 0
        # Only configurations flagged with the margin can collide with the true radii.
        flagged = np.flatnonzero(hit)
        truly = flagged[checker.collide(configs[flagged])]
        colliding[start + edge[truly]] = True
    return certified, colliding
