"""RRTTree: the vertices, parent links and costs of a rapidly-exploring random tree.

The tree knows the robot only through the metric of its planning space
(``twoD.planning.PlanningSpace``): ``bb.metric_weights`` (w, shape (dof,)) with distance(a, b) =
sqrt(sum_i w_i (a_i - b_i)^2), the same metric as ``bb.compute_distance``. Vertices live in one
growing (capacity, dof) array, so a nearest-vertex query is a single vectorised pass over the tree
instead of a Python loop over its vertices.

The course's interface (``vertices`` and ``edges`` as mappings, ``add_vertex`` / ``add_edge``,
``get_nearest_config`` -> (id, config), ``get_k_nearest_neighbors``, ...) reads and writes the same
arrays: ``vertices[i]`` is a small view of row i, ``edges`` maps each attached vertex to its parent.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, MutableMapping
from typing import TYPE_CHECKING

import numpy as np

from twoD import checks

if TYPE_CHECKING:
    from twoD.planning import PlanningSpace

NO_PARENT = -1


class RRTVertex:
    """A view of one vertex of an ``RRTTree``: ``config`` ((dof,) array, the tree's own row, as
    the course's vertex holds its array), ``cost`` (the cost of the tree path from the root, in
    the space's metric) and, for the inspection task, ``inspected_points``; ``config``
    and ``cost`` may be read and assigned."""

    __slots__ = ("_tree", "_id")

    def __init__(self, tree: RRTTree, vid: int):
        self._tree, self._id = tree, vid

    @property
    def config(self) -> np.ndarray:
        return self._tree._configs[self._id]

    @config.setter
    def config(self, value) -> None:
        self._tree._configs[self._id] = self._tree._as_config(value)

    @property
    def cost(self) -> float:
        return float(self._tree._costs[self._id])

    @cost.setter
    def cost(self, value: float) -> None:
        self.set_cost(value)

    def set_cost(self, cost: float) -> None:
        """Set the vertex's cost (for planners that rewire the tree, as RRT* does)."""
        if not cost >= 0:
            raise ValueError(f"cost must be a non-negative number, got {cost!r}")
        self._tree._costs[self._id] = float(cost)

    @property
    def inspected_points(self):
        return self._tree._inspected.get(self._id)

    def __repr__(self) -> str:
        return f"RRTVertex(id={self._id}, config={self.config.tolist()}, cost={self.cost:g})"


class _Vertices(Mapping):
    """``RRTTree.vertices``: vertex id -> ``RRTVertex``, ids 0 .. n - 1."""

    def __init__(self, tree: RRTTree):
        self._tree = tree

    def __getitem__(self, vid) -> RRTVertex:
        return RRTVertex(self._tree, self._tree._check_id(vid, KeyError))

    def __iter__(self) -> Iterator[int]:
        return iter(range(len(self._tree)))

    def __len__(self) -> int:
        return len(self._tree)

    def copy(self) -> dict:
        """A plain dict id -> vertex, as ``dict.copy`` gives."""
        return dict(self)


class _Edges(MutableMapping):
    """``RRTTree.edges``: child id -> parent id, for every vertex with a parent. Assigning
    ``edges[child] = parent`` rewires the child (its cost is not changed: ``add_edge`` sets it)."""

    def __init__(self, tree: RRTTree):
        self._tree = tree

    def __getitem__(self, child) -> int:
        parent = int(self._tree._parents[self._tree._check_id(child, KeyError)])
        if parent == NO_PARENT:
            raise KeyError(child)
        return parent

    def __setitem__(self, child, parent) -> None:
        tree = self._tree
        tree._parents[tree._check_id(child)] = tree._check_id(parent)

    def __delitem__(self, child) -> None:
        self[child]  # KeyError when it has no parent
        self._tree._parents[child] = NO_PARENT

    def __iter__(self) -> Iterator[int]:
        return iter(np.flatnonzero(self._tree.parents != NO_PARENT).tolist())

    def __len__(self) -> int:
        return int(np.count_nonzero(self._tree.parents != NO_PARENT))

    def copy(self) -> dict:
        """A plain dict child id -> parent id, as ``dict.copy`` gives."""
        return dict(self)


class RRTTree:
    """A tree of configurations rooted at vertex 0.

    Parameters
    ----------
    bb : PlanningSpace
        The tree reads only its ``dof`` (number of joints) and ``metric_weights`` ((dof,)
        weights of the configuration metric).
    task : {"mp", "ip"}
        The course's task name: motion planning, or inspection planning (whose vertices may
        carry ``inspected_points``).
    capacity : int
        Initial number of vertex slots; the storage doubles when full.

    Attributes
    ----------
    vertices : mapping id -> RRTVertex (``.config``, ``.cost``), the course's view.
    edges : mapping child id -> parent id, the course's view.
    configs : (n, dof) array, read-only: the vertices' configurations by id (radians).
    parents : (n,) int array, read-only: parent id of every vertex; -1 for the root and for
        vertices not attached yet.
    costs : (n,) float array, read-only: cost of the tree path from the root to every vertex,
        in the space's metric (radians, weighted).
    """

    def __init__(self, bb: PlanningSpace, task: str = "mp", capacity: int = 1024):
        if task not in ("mp", "ip"):
            raise ValueError(
                f"task must be 'mp' (motion planning) or 'ip' (inspection), got {task!r}"
            )
        self.bb = bb
        self.task = task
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
        self._inspected: dict[int, object] = {}
        self._n = 0
        self.vertices = _Vertices(self)
        self.edges = _Edges(self)

    def __len__(self) -> int:
        return self._n

    def _view(self, array: np.ndarray) -> np.ndarray:
        view = array[: self._n]
        view.flags.writeable = False
        return view

    @property
    def configs(self) -> np.ndarray:
        """(n, dof) configurations of the vertices, by id (a read-only view)."""
        return self._view(self._configs)

    @property
    def parents(self) -> np.ndarray:
        return self._view(self._parents)

    @property
    def costs(self) -> np.ndarray:
        return self._view(self._costs)

    def _check_id(self, vid, error=ValueError) -> int:
        if isinstance(vid, (bool, np.bool_)) or not isinstance(vid, (int, np.integer)):
            raise error(f"vertex id must be an integer in [0, {self._n}), got {vid!r}")
        if not 0 <= vid < self._n:
            raise error(f"vertex id must be an existing vertex id in [0, {self._n}), got {vid}")
        return int(vid)

    def _as_config(self, config) -> np.ndarray:
        q = np.asarray(config, dtype=float).reshape(-1) if np.size(config) == self.dof else None
        if q is None or not np.all(np.isfinite(q)):
            raise ValueError(
                f"expected a finite configuration of shape ({self.dof},), got {config!r}"
            )
        return q

    # --- building the tree ----------------------------------------------------------------------

    def get_root_id(self) -> int:
        """Id of the root, the first vertex added."""
        return 0

    def add_vertex(
        self, config, parent_id: int | None = None, edge_cost: float = 0.0, inspected_points=None
    ) -> int:
        """Add ``config`` ((dof,), radians) as a vertex; return its id (0 for the root).

        With ``parent_id`` (an existing vertex) it is attached at once, as by
        ``add_edge(parent_id, id, edge_cost)``; without, it has no parent and cost 0 until
        ``add_edge`` attaches it (the course's two-step form).
        """
        q = self._as_config(config)
        if self._n == len(self._configs):
            self._grow()
        vid = self._n
        self._configs[vid] = q
        self._parents[vid] = NO_PARENT
        self._costs[vid] = 0.0
        self._n += 1
        if inspected_points is not None:
            self._inspected[vid] = inspected_points
        if parent_id is not None:
            try:
                self.add_edge(parent_id, vid, edge_cost)
            except ValueError:
                self._n -= 1  # nothing is added when the parent is refused
                raise
        return vid

    def add_edge(self, sid: int, eid: int, edge_cost: float = 0) -> None:
        """Make vertex ``sid`` the parent of vertex ``eid``; eid's cost becomes sid's cost plus
        ``edge_cost`` (non-negative, the space's metric)."""
        sid, eid = self._check_id(sid), self._check_id(eid)
        if sid == eid:
            raise ValueError(f"a vertex cannot be its own parent, got sid = eid = {sid}")
        if not edge_cost >= 0:
            raise ValueError(f"edge_cost must be a non-negative number, got {edge_cost!r}")
        self._parents[eid] = sid
        self._costs[eid] = self._costs[sid] + float(edge_cost)

    def _grow(self) -> None:
        size = 2 * len(self._configs)
        for name in ("_configs", "_parents", "_costs"):
            old = getattr(self, name)
            new = np.empty((size, *old.shape[1:]), dtype=old.dtype)
            new[: len(old)] = old
            setattr(self, name, new)

    # --- queries --------------------------------------------------------------------------------

    def _distances(self, config) -> np.ndarray:
        if self._n == 0:
            raise ValueError("the tree is empty: add the root vertex first")
        diff = self._configs[: self._n] - self._as_config(config)
        return np.sqrt((diff * diff) @ self.weights)

    def nearest(self, config) -> tuple[int, np.ndarray, float]:
        """The vertex nearest to ``config`` ((dof,), radians) in the space's metric.

        Returns
        -------
        vid : int
            Its id (ties: the lowest id).
        conf : ndarray, shape (dof,)
            A copy of its configuration, radians.
        distance : float
            Its distance to ``config``, weighted radians.
        """
        dist = self._distances(config)
        vid = int(np.argmin(dist))
        return vid, self._configs[vid].copy(), float(dist[vid])

    def get_nearest_config(self, config) -> tuple[int, np.ndarray]:
        """The course's nearest-vertex query: (id, configuration) of ``nearest``."""
        vid, conf, _ = self.nearest(config)
        return vid, conf

    def get_k_nearest_neighbors(self, config, k) -> tuple[list[int], list[np.ndarray]]:
        """The ``k`` vertices nearest to ``config`` (all of them when the tree has fewer), nearest
        first (ties: the lower id): (ids, configurations)."""
        k = checks.positive_int(k, "k")
        dist = self._distances(config)
        ids = np.argsort(dist, kind="stable")[: int(k)].tolist()
        return ids, [self._configs[i].copy() for i in ids]

    def get_idx_for_config(self, config) -> int | None:
        """Id of the first vertex whose configuration equals ``config`` exactly, or None."""
        q = self._as_config(config)
        hits = np.flatnonzero(np.all(self._configs[: self._n] == q, axis=1))
        return int(hits[0]) if len(hits) else None

    def get_vertex_for_config(self, config) -> RRTVertex | None:
        """The vertex (``vertices[id]``) at exactly ``config``, or None."""
        vid = self.get_idx_for_config(config)
        return None if vid is None else self.vertices[vid]

    def is_goal_exists(self, config) -> bool:
        """Whether some vertex is exactly at ``config`` (the goal, for the course's planners)."""
        return self.get_idx_for_config(config) is not None

    def get_edges_as_states(self) -> list[list[np.ndarray]]:
        """Every edge as [parent configuration, child configuration] (copies, radians)."""
        return [
            [self._configs[parent].copy(), self._configs[child].copy()]
            for child, parent in self.edges.items()
        ]

    def path_to(self, vid: int) -> np.ndarray:
        """(m, dof) configurations along the tree from the root to vertex ``vid``."""
        vid = self._check_id(vid)
        ids = []
        while vid != NO_PARENT:
            ids.append(vid)
            vid = int(self._parents[vid])
            if len(ids) > self._n:
                raise ValueError("the parent links form a cycle")
        return self._configs[ids[::-1]].copy()
