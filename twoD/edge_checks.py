"""Edge checks of the planar arm, as strategies: whole edges certified, or sampled configurations.

An edge is the straight joint-space segment q(t) = a + t (b - a), t in [0, 1] (radians). Both
checks are objects with one method ``valid(bb, a, b, records=None) -> (valid (E,), steps (E,))``
over the arm's building blocks (``BuildingBlocks2D``), many edges at once, as the UR5e's are
(``threeD.edge_checks``); ``BuildingBlocks2D.edge_check`` holds the one its
``edge_validity_checker`` uses:

- ``CertifiedEdges`` (the default): a True answer proves every configuration of the edge valid,
  by clearances against a motion bound and an adaptive bisection (``twoD.edge_bounds``, which
  states the bound and the proof);
- ``SampledEdges``: the configurations ``resolution`` radians apart along the edge, ends
  included, as the spec's local planner checks them (section 5.2.4): blind between two of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from twoD import checks
from twoD.edge_bounds import bisect_edges


@dataclass
class CertifiedEdges:
    """Whole edges certified valid (module docstring), ``edge_chunk`` edges bisected together.

    Attributes
    ----------
    max_depth : int
        Halvings of an edge before it is rejected: a False answer is a false positive only for
        an edge passing within about D / 2**max_depth of a collision (D its motion bound) or
        leaving a configuration with a joint exactly on the map border.
    edge_chunk : int
        Edges bisected together (the bisection's work arrays grow with it).
    """

    max_depth: int = 24
    edge_chunk: int = 32768

    def __post_init__(self):
        self.max_depth = checks.integer(self.max_depth, "max_depth", 0)
        self.edge_chunk = checks.positive_int(self.edge_chunk, "edge_chunk")

    def valid(self, bb, a: np.ndarray, b: np.ndarray, records=None):
        """Validity (E,) of the edges a[e] -> b[e], (E, 4) each, and steps (E,): 2**d for the
        deepest bisection level d used on each edge, so 1 / steps is the finest fraction of the
        edge between two checked configurations. ``records``, optional: the (E, columns) rows
        of ``bb.check_configs`` at a and at b, for end points known to be valid (they are then
        not checked again)."""
        bounds = bb.edge_bounds
        if records is not None:
            ra, rb = (np.asarray(r, dtype=float) for r in records)
            width = (len(a), bounds.columns)
            if ra.shape != width or rb.shape != width:
                raise ValueError(
                    f"records must be two {width} arrays, got {ra.shape} and {rb.shape}"
                )
        ok = np.zeros(len(a), dtype=bool)
        steps = np.ones(len(a), dtype=np.int64)
        for lo in range(0, len(a), self.edge_chunk):
            sl = slice(lo, lo + self.edge_chunk)
            ends = None if records is None else (ra[sl], rb[sl])
            ok[sl], steps[sl] = bisect_edges(
                bounds, bb.check_configs, a[sl], b[sl], self.max_depth, ends
            )
        return ok, steps


@dataclass
class SampledEdges:
    """Edges checked at configurations at most ``resolution`` radians apart (Euclidean norm of
    the joint-space step), both ends included, at least ``min_configs`` of them: the spec's
    local-planner rule (section 5.2.4), for the planar arm. Blind between checked
    configurations: a True answer is no proof."""

    resolution: float = 0.1
    min_configs: int = 2

    def __post_init__(self):
        self.resolution = checks.positive(self.resolution, "resolution", "a positive number")
        self.min_configs = checks.integer(self.min_configs, "min_configs", 2)

    def counts(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(E,) configurations checked per edge: max(min_configs, ceil(|b - a| / resolution)
        + 1)."""
        length = np.linalg.norm(b - a, axis=1)
        m = np.ceil(length / self.resolution).astype(np.int64) + 1
        return np.maximum(m, self.min_configs)

    def valid(self, bb, a: np.ndarray, b: np.ndarray, records=None):
        """Validity (E,) of the edges a[e] -> b[e] at their sampled configurations, and the
        number of configurations checked on each (E,); ``records`` are not used."""
        m = self.counts(a, b)
        ok = np.ones(len(a), dtype=bool)
        # In groups of at most about a million configurations, to bound memory.
        group = max(1, 2**20 // max(1, int(m.max(initial=1))))
        for lo in range(0, len(a), group):
            sl = slice(lo, lo + group)
            counts = m[sl]
            edge = np.repeat(np.arange(len(counts)), counts)
            i = np.arange(len(edge)) - np.repeat(np.cumsum(counts) - counts, counts)
            t = (i / (counts[edge] - 1))[:, None]
            q = a[sl][edge] + t * (b[sl][edge] - a[sl][edge])
            bad = ~np.asarray(bb.config_validity_checker(q), dtype=bool)
            ok[lo + np.unique(edge[bad])] = False
        return ok, m
