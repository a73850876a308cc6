"""RRTTree: the vertices, parent links and costs of a rapidly-exploring random tree.

The tree knows the robot only through the metric of its planning space
(``twoD.planning.PlanningSpace``): ``bb.metric_weights`` (w, shape (dof,)) with distance(a, b) =
sqrt(sum_i w_i (a_i - b_i)^2), the same metric as ``bb.compute_distance``. Vertices live in one
growing (capacity, dof) array, so a nearest-vertex query is a single vectorised pass over the tree
instead of a Python loop over its vertices. Building blocks with ``compute_distance`` only (the
next homework's point robot has no ``dof`` or ``metric_weights``) are asked for the distance to
each vertex in turn, as the course's tree does, and the dimension is that of the first vertex.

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
        self._tree._costs[self._id] = checks.non_negative(cost, "cost")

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
        self._tree._set_parent(parent, child)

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
    bb : PlanningSpace, or any building blocks with ``compute_distance(config1, config2)``
        The tree reads ``dof`` (number of coordinates) and ``metric_weights`` ((dof,) weights of
        the configuration metric) when ``bb`` has them; without ``metric_weights`` it measures
        with ``bb.compute_distance`` vertex by vertex, without ``dof`` it takes the length of
        the first configuration added. Task "ip" also needs ``bb.compute_coverage``.
    task : {"mp", "ip"}
        The course's task name: motion planning, or inspection planning, whose vertices carry
        ``inspected_points`` and whose tree keeps the best coverage (``max_coverage``).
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
    max_coverage, max_coverage_id : float and int, task "ip": the largest
        ``bb.compute_coverage(inspected_points)`` of a vertex added with its inspected points,
        and the first vertex that has it (0 and 0 while none has more than 0).

    Raises
    ------
    ValueError
        For a ``bb`` without ``compute_distance`` (or, in task "ip", ``compute_coverage``), an
        unknown task, or ``metric_weights`` that are not ``dof`` positive numbers.
    """

    def __init__(self, bb: PlanningSpace, task: str = "mp", capacity: int = 1024):
        if task not in ("mp", "ip"):
            raise ValueError(
                f"task must be 'mp' (motion planning) or 'ip' (inspection), got {task!r}"
            )
        needs = ("compute_distance", "compute_coverage") if task == "ip" else ("compute_distance",)
        for name in needs:
            if not callable(getattr(bb, name, None)):
                raise ValueError(
                    f"bb must be building blocks with {name}(...) (a planning space such as "
                    f"BuildingBlocks2D) for task {task!r}, got {type(bb).__name__}"
                )
        self.bb = bb
        self.task = task
        dof = getattr(bb, "dof", None)
        weights = getattr(bb, "metric_weights", None)
        if weights is not None:
            weights = np.asarray(weights, dtype=float)
            dof = len(weights) if dof is None and weights.ndim == 1 else dof
            if dof is None or weights.shape != (int(dof),) or not np.all(weights > 0):
                raise ValueError(
                    f"bb.metric_weights must be {dof} positive numbers, got {weights!r}"
                )
        self.weights = weights
        self.dof = None if dof is None else checks.positive_int(dof, "bb.dof")
        self._capacity = max(int(capacity), 1)
        self._configs = np.empty((0, 0))
        self._parents = np.empty(0, dtype=int)
        self._costs = np.empty(0)
        if self.dof is not None:
            self._allocate(self.dof)
        self._inspected: dict[int, object] = {}
        self._n = 0
        self.max_coverage = 0.0
        self.max_coverage_id = 0
        self.vertices = _Vertices(self)
        self.edges = _Edges(self)

    def _allocate(self, dof: int) -> None:
        self.dof = dof
        self._configs = np.empty((self._capacity, dof))
        self._parents = np.empty(self._capacity, dtype=int)
        self._costs = np.empty(self._capacity)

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
        """``config`` as a finite float (dof,) vector: (dof,), or a (dof, 1) or (1, dof) array
        of numbers (strings, bools and non-finite values are refused)."""
        numeric = isinstance(config, np.ndarray) and config.dtype.kind in "iuf"
        shaped = numeric and config.shape == (self.dof or max(config.size, 1),)
        if shaped and np.all(np.isfinite(config)):  # the planners' case: no item checks
            return config.astype(float)
        try:
            items = np.asarray(config, dtype=object)
        except (TypeError, ValueError):
            items = np.empty(0, dtype=object)
        flat = items.ndim == 1 or (items.ndim == 2 and 1 in items.shape)
        want = self.dof if self.dof is not None else "dof"
        if not flat or items.size == 0 or items.size != (self.dof or items.size):
            raise ValueError(f"expected a configuration of shape ({want},), got {config!r}")
        values = items.reshape(-1)
        if not all(checks.is_real(v) for v in values):
            raise ValueError(
                f"expected a finite configuration of {len(values)} numbers, got {config!r}"
            )
        return values.astype(float)

    # --- building the tree ----------------------------------------------------------------------

    def get_root_id(self) -> int:
        """Id of the root, the first vertex added."""
        return 0

    def add_vertex(
        self, config, inspected_points=None, *, parent_id: int | None = None, edge_cost=0.0
    ) -> int:
        """Add ``config`` ((dof,), radians) as a vertex; return its id (0 for the root).

        ``inspected_points`` (task "ip": the points seen from ``config``, as
        ``bb.get_inspected_points`` gives them) is kept as the vertex's ``inspected_points``; in
        task "ip" its ``bb.compute_coverage`` updates ``max_coverage`` and ``max_coverage_id``
        when it is larger. With ``parent_id`` (an existing vertex) the vertex is attached at
        once, as by ``add_edge(parent_id, id, edge_cost)``; without, it has no parent and cost 0
        until ``add_edge`` attaches it (the course's two-step form). A refused vertex is not
        added.
        """
        q = self._as_config(config)
        coverage = None
        if self.task == "ip" and inspected_points is not None:
            coverage = float(self.bb.compute_coverage(inspected_points=inspected_points))
        if self.dof is None:
            self._allocate(len(q))
        if self._n == len(self._configs):
            self._grow()
        vid = self._n
        self._configs[vid] = q
        self._parents[vid] = NO_PARENT
        self._costs[vid] = 0.0
        self._n += 1
        if parent_id is not None:
            try:
                self.add_edge(parent_id, vid, edge_cost)
            except ValueError:
                self._n -= 1  # nothing is added when the parent is refused
                raise
        if inspected_points is not None:
            self._inspected[vid] = inspected_points
        if coverage is not None and coverage > self.max_coverage:
            self.max_coverage, self.max_coverage_id = coverage, vid
        return vid

    def add_edge(self, sid: int, eid: int, edge_cost: float = 0) -> None:
        """Make vertex ``sid`` the parent of vertex ``eid``; eid's cost becomes sid's cost plus
        ``edge_cost`` (non-negative, the space's metric). Refused (ValueError): ids that are not
        existing vertices, and a parent link that would close a cycle (``eid`` an ancestor of
        ``sid``, or ``sid`` itself)."""
        edge_cost = checks.non_negative(edge_cost, "edge_cost")
        sid, eid = self._set_parent(sid, eid)
        self._costs[eid] = self._costs[sid] + edge_cost

    def _set_parent(self, sid, eid) -> tuple[int, int]:
        """Link eid to its parent sid (ids checked, cycles refused); returns both as ints."""
        sid, eid = self._check_id(sid), self._check_id(eid)
        if sid == eid:
            raise ValueError(f"a vertex cannot be its own parent, got sid = eid = {sid}")
        vid = sid
        while vid != NO_PARENT:  # a tree has no cycle, so this walk ends at the root
            if vid == eid:
                raise ValueError(
                    f"vertex {eid} is an ancestor of vertex {sid}: making {sid} its parent "
                    "would close a cycle"
                )
            vid = int(self._parents[vid])
        self._parents[eid] = sid
        return sid, eid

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
        q = self._as_config(config)
        if self.weights is None:  # the space's own metric, vertex by vertex
            dist = [self.bb.compute_distance(q, v) for v in self._configs[: self._n]]
            return np.array(dist, dtype=float).reshape(self._n)
        diff = self._configs[: self._n] - q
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
        if self._n == 0:
            return None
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
