"""RRTTree: the vertices, parent links and costs of a rapidly-exploring random tree.

The tree knows the robot only through the building blocks' metric: ``bb.metric_weights`` (w, shape
(dof,)) with distance(a, b) = sqrt(sum_i w_i (a_i - b_i)^2), the same metric as
``bb.compute_distance``. Vertices live in one growing (capacity, dof) array, so a nearest-vertex
query is a single vectorised pass over the tree instead of a Python loop over its vertices.
"""

from __future__ import annotations

import numpy as np


class RRTTree:
    """A tree of configurations rooted at vertex 0.

    Parameters
    ----------
    bb : building blocks
        Supplies ``dof`` (number of joints) and ``metric_weights`` ((dof,) weights of the
        configuration metric).
    capacity : int
        Initial number of vertex slots; the storage doubles when full.

    Attributes
    ----------
    parents : (n,) int array
        Parent id of every vertex; -1 for the root.
    costs : (n,) float array
        Cost of the tree path from the root to every vertex, in the building blocks' metric
        (radians, weighted).
    """

    def __init__(self, bb, capacity: int = 1024):
        self.dof = int(bb.dof)
        weights = np.asarray(bb.metric_weights, dtype=float)
        if weights.shape != (self.dof,) or not np.all(weights > 0):
            raise ValueError(
                f"bb.metric_weights must be {self.dof} positive numbers, got {weights!r}"
            )
        self.weights = weights
        capacity = max(int(capacity), 1)
        self._configs = np.empty((capacity, self.dof))
        self._parents = np.empty(capacity, dtype=int)
        self._costs = np.empty(capacity)
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def _view(self, array: np.ndarray) -> np.ndarray:
        view = array[: self._n]
        view.flags.writeable = False
        return view

    @property
    def vertices(self) -> np.ndarray:
        """(n, dof) configurations of the vertices, by id (a read-only view)."""
        return self._view(self._configs)

    @property
    def parents(self) -> np.ndarray:
        return self._view(self._parents)

    @property
    def costs(self) -> np.ndarray:
        return self._view(self._costs)

    def _as_config(self, config) -> np.ndarray:
        q = np.asarray(config, dtype=float)
        if q.shape != (self.dof,) or not np.all(np.isfinite(q)):
            raise ValueError(f"expected a finite configuration of shape ({self.dof},), got {q!r}")
        return q

    def add_vertex(self, config, parent_id: int | None = None, edge_cost: float = 0.0) -> int:
        """Add ``config`` ((dof,), radians) as a vertex; return its id.

        The first vertex is the root and takes no parent. Every later vertex needs ``parent_id``,
        an existing vertex; its cost is the parent's cost plus ``edge_cost``.
        """
        q = self._as_config(config)
        if self._n == 0:
            if parent_id is not None:
                raise ValueError(f"the root vertex has no parent, got parent_id={parent_id}")
            parent, cost = -1, 0.0
        else:
            if parent_id is None or not 0 <= parent_id < self._n:
                raise ValueError(
                    f"parent_id must be an existing vertex id in [0, {self._n}), got {parent_id}"
                )
            if not edge_cost >= 0:
                raise ValueError(f"edge_cost must be a non-negative number, got {edge_cost!r}")
            parent, cost = int(parent_id), float(self._costs[parent_id] + edge_cost)
        if self._n == len(self._configs):
            self._grow()
        vid = self._n
        self._configs[vid] = q
        self._parents[vid] = parent
        self._costs[vid] = cost
        self._n += 1
        return vid

    def _grow(self) -> None:
        size = 2 * len(self._configs)
        for name in ("_configs", "_parents", "_costs"):
            old = getattr(self, name)
            new = np.empty((size, *old.shape[1:]), dtype=old.dtype)
            new[: len(old)] = old
            setattr(self, name, new)

    def get_nearest_config(self, config) -> tuple[int, np.ndarray, float]:
        """The vertex nearest to ``config`` ((dof,), radians) in the building blocks' metric.

        Returns
        -------
        vid : int
            Its id (ties: the lowest id).
        conf : ndarray, shape (dof,)
            A copy of its configuration, radians.
        distance : float
            Its distance to ``config``, weighted radians.
        """
        if self._n == 0:
            raise ValueError("the tree is empty: add the root vertex first")
        diff = self._configs[: self._n] - self._as_config(config)
        dist = np.sqrt((diff * diff) @ self.weights)
        vid = int(np.argmin(dist))
        return vid, self._configs[vid].copy(), float(dist[vid])

    def path_to(self, vid: int) -> np.ndarray:
        """(m, dof) configurations along the tree from the root to vertex ``vid``."""
        if not 0 <= vid < self._n:
            raise ValueError(f"vid must be an existing vertex id in [0, {self._n}), got {vid}")
        ids = []
        while vid != -1:
            ids.append(vid)
            vid = int(self._parents[vid])
        return self._configs[ids[::-1]].copy()
