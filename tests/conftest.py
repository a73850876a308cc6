"""The test suite's one fake planning space: a point robot among boxes and balls, exact geometry.

Test modules import it as ``from tests.conftest import PointSpace``.
"""

from __future__ import annotations

import numpy as np


class PointSpace:
    """A point robot in the box ``limits`` of R^dof among closed obstacles, with a weighted metric.

    Implements ``twoD.planning.PlanningSpace`` with exact geometry: a configuration is valid when
    it lies in the closed box ``limits`` and in no obstacle; a straight segment is valid when both
    ends are and it meets no obstacle (touching counts as meeting). The obstacles are closed
    axis-aligned boxes (the segment's parameter interval inside each slab, intersected) and
    closed balls (the distance from the centre to the segment's closest point); both tests are
    exact up to one rounding per operation.

    Parameters
    ----------
    limits : (dof, 2) array_like
        [low, high] of every coordinate.
    boxes : sequence of 2 dof numbers
        Box obstacles as (low_1, ..., low_dof, high_1, ..., high_dof), in the plane
        (xmin, ymin, xmax, ymax) as shapely writes them.
    centres, radii : (M, dof) and (M,) array_like
        Ball obstacles.
    weights : (dof,) array_like, optional
        Metric weights w: distance(a, b) = sqrt(sum_i w_i (a_i - b_i)^2); all ones by default.
    """

    def __init__(self, limits, boxes=(), centres=(), radii=(), weights=None):
        self.limits = np.asarray(limits, dtype=float)
        self.dof = len(self.limits)
        boxes = np.asarray(boxes, dtype=float).reshape(-1, 2 * self.dof)
        self.box_low, self.box_high = boxes[:, : self.dof], boxes[:, self.dof :]
        self.centres = np.asarray(centres, dtype=float).reshape(-1, self.dof)
        self.radii = np.asarray(radii, dtype=float).reshape(len(self.centres))
        weights = np.ones(self.dof) if weights is None else weights
        self.metric_weights = np.asarray(weights, dtype=float)

    @classmethod
    def square(cls, boxes=(), weights=(1.0, 1.0)):
        """The square [0, 10]^2 among box obstacles."""
        return cls([[0.0, 10.0], [0.0, 10.0]], boxes=boxes, weights=weights)

    @classmethod
    def unit_cube(cls, centres, radii, weights):
        """The unit cube [0, 1]^dof among ball obstacles, dof = the centres' dimension."""
        dof = np.shape(centres)[1]
        return cls(np.tile([0.0, 1.0], (dof, 1)), centres=centres, radii=radii, weights=weights)

    def config_validity_checker(self, q):
        q = np.asarray(q, dtype=float)
        inside = np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=-1)
        p = q[..., None, :]
        in_box = np.all((p >= self.box_low) & (p <= self.box_high), axis=-1).any(axis=-1)
        in_ball = np.any(np.linalg.norm(p - self.centres, axis=-1) <= self.radii, axis=-1)
        return inside & ~in_box & ~in_ball

    def edge_validity_checker(self, q1, q2):
        q1, q2 = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float)
        a, u = q1[..., None, :], (q2 - q1)[..., None, :]
        # Boxes: the parameters t in [0, 1] with a + t u inside the slab of every axis.
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (self.box_low - a) / u, (self.box_high - a) / u
        moving = u != 0
        within = (a >= self.box_low) & (a <= self.box_high)  # for the axes the segment keeps
        enter = np.where(moving, np.minimum(t1, t2), np.where(within, 0.0, np.inf))
        leave = np.where(moving, np.maximum(t1, t2), np.where(within, 1.0, -np.inf))
        t_in = np.maximum(enter.max(axis=-1, initial=-np.inf), 0.0)
        t_out = np.minimum(leave.min(axis=-1, initial=np.inf), 1.0)
        hits_box = (t_in <= t_out).any(axis=-1)
        # Balls: the closest point of the segment to each centre, projection clamped to [0, 1].
        w = self.centres - a
        t = np.clip(np.sum(w * u, -1) / np.maximum(np.sum(u * u, -1), 1e-300), 0, 1)
        closest = a + t[..., None] * u
        hits_ball = np.any(np.linalg.norm(closest - self.centres, axis=-1) <= self.radii, axis=-1)
        ends = self.config_validity_checker(q1) & self.config_validity_checker(q2)
        return ends & ~hits_box & ~hits_ball

    def compute_distance(self, a, b):
        diff = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        return np.sqrt(np.sum(self.metric_weights * diff**2, axis=-1))

    def compute_path_cost(self, path):
        path = np.asarray(path, dtype=float)
        return float(np.sum(self.compute_distance(path[:-1], path[1:])))
