"""PRMController: a k-nearest-neighbour probabilistic roadmap over any building blocks.

The controller knows the robot only through the building-blocks interface: ``dof``, ``limits``
(dof, 2), ``config_validity_checker``, ``edge_validity_checker``, ``compute_distance`` and
``metric_weights`` (the distance is sqrt(sum_i w_i (a_i - b_i)^2), so nearest neighbours are found
with a KD-tree on q * sqrt(w)). It therefore plans for the planar arm and the UR5e alike.

Two faces, one implementation: the course's methods (``run_PRM``, ``gen_coords``,
``add_to_graph``, ``find_nearest_neighbour``, ``shortest_path``, ``create_graph``, with the
course's keywords and list answers) are thin calls of ``plan`` and ``sweep``, which return arrays
and a ``PlanResult``.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np
from scipy.spatial import cKDTree

from twoD.sampling import make_rng

# Edges are validated in batches of this many, to bound the memory of the batch checker.
EDGE_BATCH = 50_000
# Largest batch of random configurations drawn at once by gen_coords.
SAMPLE_BATCH = 200_000
# Node ids of the query end points; milestones get ids 2, 3, ...
START, GOAL = 0, 1

K_RULES = ("5", "10", "logn", "10logn", "n/10", "kprm")
# The five k rules of the spec's P1/P2 study (K_RULES adds k-PRM*).
SPEC_K_RULES = K_RULES[:5]
K_RULE_DOC = {
    "5": "k = 5",
    "10": "k = 10",
    "logn": "k = ceil(ln n)",
    "10logn": "k = ceil(10 ln n)",
    "n/10": "k = ceil(n / 10)",
    "kprm": "k = ceil(e (1 + 1/d) ln n), the k-PRM* rule, d = dof (an addition to the spec's list)",
}


def _positive_int(value, name: str) -> int:
    """``value`` as a positive int; ValueError naming ``name`` otherwise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if value <= 0:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def as_k(k) -> int:
    """A number of neighbours as a positive int: a positive integer as it is, a positive real
    (the course's drivers pass ``10 * np.log(n)`` and ``n / 10``) rounded up (ceil), so k = 46.05
    means 47 neighbours, the same k as the rule ``"10logn"`` at n = 100.

    Raises
    ------
    ValueError
        For a bool, a non-number, a non-finite number or a k <= 0.
    """
    if isinstance(k, (int, np.integer)) and not isinstance(k, (bool, np.bool_)):
        return _positive_int(k, "k")
    if isinstance(k, (float, np.floating)) and math.isfinite(k) and k > 0:
        return math.ceil(k)
    raise ValueError(f"k must be a positive integer or a positive real (rounded up), got {k!r}")


def resolve_k(rule, n: int, dof: int) -> int:
    """The number of neighbours k for ``n`` milestones under ``rule``.

    Parameters
    ----------
    rule : int, float or str
        A positive integer (or its decimal string), a positive real (rounded up, ``as_k``), or
        one of the rules of ``K_RULES``:
        ``"5"``, ``"10"``, ``"logn"`` = ceil(ln n), ``"10logn"`` = ceil(10 ln n),
        ``"n/10"`` = ceil(n / 10) and ``"kprm"`` = ceil(e (1 + 1/d) ln n), the k-PRM* rule of
        Karaman and Frazzoli (2011). Logarithms are natural; every rule rounds up (ceil), so k >= 1.
    n : int
        Number of milestones (positive).
    dof : int
        Dimension d of the configuration space (used by ``"kprm"``).

    Returns
    -------
    int
        k >= 1.
    """
    n = _positive_int(n, "n")
    if isinstance(rule, (int, float, np.integer, np.floating)) and not isinstance(
        rule, (bool, np.bool_)
    ):
        return as_k(rule)
    text = str(rule).strip().replace(" ", "")
    if text.isdigit():
        return _positive_int(int(text), "k")
    if text == "logn":
        return max(1, math.ceil(math.log(n)))
    if text == "10logn":
        return max(1, math.ceil(10 * math.log(n)))
    if text == "n/10":
        return max(1, math.ceil(n / 10))
    if text == "kprm":
        return max(1, math.ceil(math.e * (1 + 1 / dof) * math.log(n)))
    raise ValueError(f"unknown k rule {rule!r}: expected a positive integer or one of {K_RULES}")


def dijkstra(graph: nx.Graph, source, target, weight: str = "weight"):
    """Shortest path from ``source`` to ``target`` by Dijkstra's algorithm with a binary heap.

    Parameters
    ----------
    graph : nx.Graph
        Undirected graph whose edges carry a non-negative ``weight`` attribute.
    source, target : hashable
        Nodes of ``graph``.

    Returns
    -------
    (float, list or None)
        The path length and the list of nodes from source to target, or (inf, None) when the target
        cannot be reached.
    """
    for name, node in (("source", source), ("target", target)):
        if node not in graph:
            raise ValueError(f"{name} node {node!r} is not in the graph")
    dist = {source: 0.0}
    parent = {}
    done = set()
    tie = itertools.count()  # breaks ties in the heap so nodes are never compared
    heap = [(0.0, next(tie), source)]
    while heap:
        d, _, u = heapq.heappop(heap)
        if u in done:
            continue  # a stale entry: u was already settled at a smaller distance
        if u == target:
            path = [u]
            while path[-1] != source:
                path.append(parent[path[-1]])
            return d, path[::-1]
        done.add(u)
        for v, attrs in graph.adj[u].items():
            w = attrs[weight]
            if w < 0:
                raise ValueError(f"edge ({u!r}, {v!r}) has negative weight {w}; expected >= 0")
            nd = d + w
            if v not in done and nd < dist.get(v, math.inf):
                dist[v] = nd
                parent[v] = u
                heapq.heappush(heap, (nd, next(tie), v))
    return math.inf, None


@dataclass
class PlanResult:
    """Outcome of one planning run.

    Attributes
    ----------
    path : (m, dof) array or None
        Configurations from start to goal (radians for the arms), or None when there is none.
    cost : float or None
        Path cost, the sum of ``bb.compute_distance`` along the path.
    nodes, edges : int
        Size of the roadmap (or tree) built.
    runtime_s : float
        Wall-clock seconds of the run.
    """

    path: np.ndarray | None
    cost: float | None
    nodes: int
    edges: int
    runtime_s: float

    @property
    def success(self) -> bool:
        return self.path is not None


class PRMController:
    """Probabilistic roadmap (k-nearest variant) between a start and a goal configuration.

    Parameters
    ----------
    start, goal : (dof,) array_like
        Query configurations in the building blocks' joint space (radians for the arms).
    bb : building blocks
        Provides ``dof``, ``limits``, ``config_validity_checker``, ``edge_validity_checker``,
        ``compute_distance``, ``metric_weights`` (see the module docstring).
    seed : None, int or np.random.Generator
        Source of the random milestones (``make_rng``): the same seed gives the same roadmap and
        path; None follows numpy's global state, so ``np.random.seed`` repeats a run.

    Attributes
    ----------
    graph : nx.Graph
        The roadmap. Node ids are ints: 0 is the start, 1 the goal, milestones follow in insertion
        order; each node has a ``config`` attribute, a (dof,) array. Edge ``weight`` is
        ``bb.compute_distance`` between the end points.
    bb, start, goal : as given (start and goal as (dof,) float arrays).
    coordinates_history : list of (dof,) arrays
        The milestones added to the roadmap since the last ``reset`` (after ``run_PRM``: the
        run's milestones, in the order drawn).
    nodes, edges : int
        Current number of roadmap nodes (milestones plus start and goal) and edges.
    time : float or None
        Wall-clock seconds of the last ``plan`` / ``run_PRM`` (sampling, connecting and query).
    cost : float or None
        Cost of the last path found by ``shortest_path`` (None when there was none).

    Raises
    ------
    ValueError
        When start or goal has the wrong shape or is not a valid configuration.
    """

    def __init__(self, start, goal, bb, seed=None):
        self.bb = bb
        self.dof = int(bb.dof)
        self.rng = make_rng(seed)
        self.start = self._query_config(start, "start")
        self.goal = self._query_config(goal, "goal")
        weights = np.asarray(bb.metric_weights, dtype=float)
        if weights.shape != (self.dof,) or np.any(weights <= 0):
            raise ValueError(f"metric_weights must be {self.dof} positive numbers, got {weights}")
        self._scale = np.sqrt(weights)
        self.time = None
        self.cost = None
        self.reset()

    def _query_config(self, q, name: str) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.dof,) or not np.all(np.isfinite(q)):
            raise ValueError(f"{name} must be {self.dof} finite joint values, got {q.tolist()}")
        if not bool(self.bb.config_validity_checker(q)):
            raise ValueError(
                f"{name} configuration {q.tolist()} is not valid: it collides or leaves the "
                "robot's workspace or joint limits"
            )
        return q

    def reset(self) -> None:
        """Empty the roadmap down to its two query nodes (start and goal, no edges)."""
        self.graph = nx.Graph()
        self._configs = np.vstack([self.start, self.goal])
        self.graph.add_node(START, config=self.start)
        self.graph.add_node(GOAL, config=self.goal)
        self._tree = cKDTree(self._configs * self._scale)
        self.coordinates_history = []
        # Nodes with ids below this are connected; start and goal wait for the first batch of
        # milestones and are then connected like them.
        self._connected = 0

    @property
    def nodes(self) -> int:
        """Number of roadmap nodes (milestones plus start and goal)."""
        return self.graph.number_of_nodes()

    @property
    def edges(self) -> int:
        """Number of roadmap edges."""
        return self.graph.number_of_edges()

    def gen_coords(self, n=5) -> np.ndarray:
        """Sample ``n`` valid configurations uniformly within ``bb.limits``.

        Configurations are drawn in batches from the controller's generator and filtered with
        ``bb.config_validity_checker``; the batch size follows the acceptance rate seen so far, so a
        map with few valid configurations (about 4% for the planar arm) needs only a few batches.

        Returns
        -------
        (n, dof) array
            The valid configurations in the order they were drawn.

        Raises
        ------
        ValueError
            If n is not a positive integer, or if valid configurations are so rare that fewer than n
            were found among 1000 n + 10**6 samples.
        """
        n = _positive_int(n, "n")
        limits = np.asarray(self.bb.limits, dtype=float)
        if limits.shape != (self.dof, 2) or not np.all(limits[:, 0] <= limits[:, 1]):
            raise ValueError(f"limits must be {self.dof} rows [low, high], got {limits.tolist()}")
        low, high = limits[:, 0], limits[:, 1]
        found, have, drawn = [], 0, 0
        max_draws = 1000 * n + 10**6
        while have < n:
            if drawn >= max_draws:
                raise ValueError(
                    f"only {have} of {n} valid configurations among {drawn} samples: "
                    "the free space is (nearly) empty"
                )
            rate = (have + 1) / (drawn + 1)  # optimistic start, then the observed acceptance
            batch = int(min(max(math.ceil(1.25 * (n - have) / rate), 256), SAMPLE_BATCH))
            q = self.rng.uniform(low, high, size=(batch, self.dof))
            valid = q[np.asarray(self.bb.config_validity_checker(q), dtype=bool)]
            found.append(valid)
            have += len(valid)
            drawn += batch
        return np.concatenate(found)[:n]

    def sample_milestones(self, ns: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
        """Milestones drawn in advance, as the spec's TIP suggests, in timed chunks ending at ns.

        Parameters
        ----------
        ns : increasing positive ints; chunk i holds milestones ns[i-1] .. ns[i] - 1, drawn by
            ``gen_coords(ns[i] - ns[i-1])`` from the controller's generator.

        Returns
        -------
        milestones : (ns[-1], dof) array
            Valid configurations, in the order drawn.
        sample_s : (len(ns), 2) array
            Row i: ns[i] and the seconds taken to sample chunk i; the sampling time of the first
            n milestones is the sum of the rows with ns[i] <= n.
        """
        ns = check_ns(ns)
        chunks, sample_s = [], []
        for lo, hi in zip([0, *ns[:-1]], ns, strict=True):
            t0 = time.perf_counter()
            chunks.append(self.gen_coords(hi - lo))
            sample_s.append((hi, time.perf_counter() - t0))
        return np.concatenate(chunks), np.array(sample_s, dtype=float)

    def find_nearest_neighbour(self, config, k=5) -> np.ndarray:
        """Indices of the k roadmap nodes nearest to ``config`` in the building blocks' metric.

        A node at exactly ``config`` (the configuration itself, when it is a node) is excluded, so a
        node is never its own neighbour.

        Parameters
        ----------
        config : (dof,) or (N, dof) array_like
        k : positive int, or a positive real rounded up (``as_k``)

        Returns
        -------
        (k',) or (N, k') int array
            Node ids, nearest first; k' = min(k, nodes - 1).
        """
        k = as_k(k)
        q = np.asarray(config, dtype=float)
        single = q.ndim == 1
        q = np.atleast_2d(q)
        if q.shape[1] != self.dof:
            raise ValueError(f"config must have {self.dof} columns, got shape {q.shape}")
        kq = min(k + 1, self.nodes)
        dist, idx = self._tree.query(q * self._scale, k=kq)
        dist, idx = dist.reshape(len(q), kq), idx.reshape(len(q), kq)
        # Drop one column per row: the first node at distance 0 (itself) or else the farthest.
        zero = dist == 0
        drop = np.where(zero.any(axis=1), zero.argmax(axis=1), kq - 1)
        keep = np.ones_like(zero)
        keep[np.arange(len(q)), drop] = False
        out = idx[keep].reshape(len(q), kq - 1)
        return out[0] if single else out

    def add_to_graph(self, configs, k) -> None:
        """Add milestones and join each to its k nearest nodes by the valid edges among them.

        Each new node (and, in the first call after ``reset``, the start and the goal) is joined
        to its k nearest nodes among all the nodes present after the addition, old and new,
        whenever the straight segment between them is valid. Nodes added by earlier calls keep
        their edges and are not rewired: adding milestones 100 at a time, as the spec's TIP
        suggests, grows an incremental roadmap in which every milestone found its neighbours when
        it arrived. A single call with all milestones gives the symmetric k-nearest-neighbour
        graph (i and j joined when either is among the k nearest of the other). Each unordered
        pair is checked once, in batches, with ``bb.edge_validity_checker``; edge weights are
        ``bb.compute_distance``.

        Parameters
        ----------
        configs : (M, dof) array_like or list of (dof,) configurations
            New milestones (assumed valid, as from ``gen_coords``); M may be 0.
        k : positive int, or a positive real rounded up (``as_k``)
        """
        k = as_k(k)
        configs = np.asarray(configs, dtype=float).reshape(-1, self.dof)
        first = self.nodes
        ids = range(first, first + len(configs))
        self.graph.add_nodes_from((i, {"config": q}) for i, q in zip(ids, configs, strict=True))
        self.coordinates_history.extend(configs)
        self._configs = np.vstack([self._configs, configs])
        self._tree = cKDTree(self._configs * self._scale)

        new = np.arange(self._connected, self.nodes, dtype=np.int64)
        self._connected = self.nodes
        nbr = self.find_nearest_neighbour(self._configs[new], k)
        rows = np.repeat(new, nbr.shape[1])
        cols = nbr.ravel().astype(np.int64)
        pairs = rows != cols
        lo = np.minimum(rows, cols)[pairs]
        hi = np.maximum(rows, cols)[pairs]
        # Old nodes are never paired with each other here, so no pair was checked before; the
        # unique codes merge the two directions of a pair of new nodes.
        codes = np.unique((lo << 32) | hi)
        a, b = codes >> 32, codes & 0xFFFFFFFF
        ok = self._check_edges(a, b)
        a, b = a[ok], b[ok]
        weights = np.asarray(
            self.bb.compute_distance(self._configs[a], self._configs[b]), dtype=float
        ).reshape(len(a))
        self.graph.add_weighted_edges_from(
            zip(a.tolist(), b.tolist(), weights.tolist(), strict=True)
        )

    def _check_edges(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Validity of the segments between nodes a[i] and b[i], checked in batches."""
        valid = np.empty(len(a), dtype=bool)
        for s in range(0, len(a), EDGE_BATCH):
            qa, qb = self._configs[a[s : s + EDGE_BATCH]], self._configs[b[s : s + EDGE_BATCH]]
            valid[s : s + EDGE_BATCH] = np.asarray(self.bb.edge_validity_checker(qa, qb))
        return valid

    def _query(self) -> np.ndarray | None:
        """The cheapest roadmap path from start to goal (Dijkstra) as (m, dof), or None; sets
        ``self.cost`` to its cost (None if no path)."""
        cost, nodes = dijkstra(self.graph, START, GOAL)
        if nodes is None:
            self.cost = None
            return None
        self.cost = float(cost)
        return self._configs[nodes]

    def shortest_path(self) -> list:
        """The cheapest roadmap path from start to goal (Dijkstra): a list of (dof,)
        configurations from start to goal, [] when the roadmap does not connect them. Sets
        ``self.cost`` (None if no path)."""
        return _as_list(self._query())

    def plan(self, num_coords, k, milestones=None) -> PlanResult:
        """Build a fresh roadmap of ``num_coords`` milestones with k neighbours and query it.

        Any earlier roadmap is discarded. The milestones are ``gen_coords(num_coords)``, or the
        first ``num_coords`` rows of ``milestones`` when given (drawn in advance, as the P1/P2
        study does); they are connected by one ``add_to_graph`` call, the symmetric
        k-nearest-neighbour graph. The wall-clock time of the run (sampling when it samples,
        connecting, query) is ``runtime_s`` and ``self.time`` (seconds).

        Parameters
        ----------
        num_coords : int, positive
            Number of milestones n (start and goal come on top).
        k : positive int, or a positive real rounded up (``as_k``; ``resolve_k`` has the rules)
        milestones : (>= num_coords, dof) array, optional
            Pre-sampled valid configurations.
        """
        num_coords = _positive_int(num_coords, "num_coords")
        k = as_k(k)
        if milestones is not None:
            milestones = np.asarray(milestones, dtype=float)
            if milestones.ndim != 2 or milestones.shape[1] != self.dof:
                raise ValueError(f"milestones must be (N, {self.dof}), got {milestones.shape}")
            if len(milestones) < num_coords:
                raise ValueError(f"{len(milestones)} milestones given, {num_coords} asked for")
        t0 = time.perf_counter()
        self.reset()
        sample = self.gen_coords(num_coords) if milestones is None else milestones[:num_coords]
        self.add_to_graph(sample, k)
        path = self._query()
        self.time = time.perf_counter() - t0
        return PlanResult(path, self.cost, self.nodes, self.edges, self.time)

    def run_PRM(self, num_coords=100, k=5) -> list:
        """The course's PRM run: ``plan(num_coords, k)``, the path as a list of (dof,)
        configurations from start to goal, [] when the roadmap does not connect them.

        k may be real (``10 * np.log(n)``, ``n / 10``): it is rounded up. ``self.cost``,
        ``self.time``, ``self.coordinates_history`` and the roadmap describe the run.
        """
        return _as_list(self.plan(num_coords, k).path)

    def sweep(
        self,
        ns: Sequence[int],
        rules: Sequence = SPEC_K_RULES,
        progress: Callable[[str, list[dict]], None] | None = None,
    ) -> list[dict]:
        """The P1/P2 runs: a fresh ``plan(n, k(n), milestones)`` for every rule and n.

        The milestones are drawn once, in advance, in timed chunks ending at each n
        (``sample_milestones``), and the run at n uses the first n of them, so the runs are
        nested in their milestones (not in their edges: k changes with n for most rules, and
        every run connects from scratch). Each run's ``runtime_s`` is its full cost: the sampling
        time of its n milestones (the sum of the chunks it uses) plus its reset, connection and
        query.

        Parameters
        ----------
        ns : increasing positive ints, the milestone counts
        rules : k rules or numbers understood by ``resolve_k`` (default the spec's five)
        progress : called with (rule, the rule's runs) after each rule

        Returns
        -------
        list of dict
            One per (rule, n), rule-major: n, k_rule, k, cost (None when no path), runtime_s,
            success, edges.
        """
        ns = check_ns(ns)
        for rule in rules:
            resolve_k(rule, ns[0], self.dof)  # reject an unknown rule before any work
        milestones, sample_s = self.sample_milestones(ns)
        runs = []
        for rule in rules:
            rows = []
            for n in ns:
                k = resolve_k(rule, n, self.dof)
                result = self.plan(n, k, milestones)
                rows.append(
                    {
                        "n": int(n),
                        "k_rule": str(rule),
                        "k": k,
                        "cost": result.cost,
                        "runtime_s": float(sample_s[sample_s[:, 0] <= n, 1].sum())
                        + result.runtime_s,
                        "success": result.success,
                        "edges": result.edges,
                    }
                )
            if progress:
                progress(str(rule), rows)
            runs.extend(rows)
        return runs

    def create_graph(self, base_number, how_many_to_add, num_searches) -> dict:
        """The course's P1/P2 helper: PRM cost and runtime for each spec k rule and n.

        Runs ``sweep`` for n = base_number, base_number + how_many_to_add, ... (num_searches
        values) and the five k rules of the spec (5, 10, ln n, 10 ln n, n / 10, each rounded up).

        Returns
        -------
        dict
            k rule ("5", "10", "logn", "10logn", "n/10") -> {"n": [...], "k": [...], "cost":
            [float, or None where no path was found], "runtime_s": [...]}: what P1 (cost
            against n) and P2 (cost against runtime) plot.
        """
        base_number = _positive_int(base_number, "base_number")
        how_many_to_add = _positive_int(how_many_to_add, "how_many_to_add")
        num_searches = _positive_int(num_searches, "num_searches")
        ns = [base_number + i * how_many_to_add for i in range(num_searches)]
        out = {rule: {"n": [], "k": [], "cost": [], "runtime_s": []} for rule in SPEC_K_RULES}
        for run in self.sweep(ns, SPEC_K_RULES):
            for key in ("n", "k", "cost", "runtime_s"):
                out[run["k_rule"]][key].append(run[key])
        return out


def check_ns(ns: Sequence[int]) -> list[int]:
    """``ns`` as a list of increasing positive ints; ValueError otherwise."""
    ns = [_positive_int(n, "n") for n in ns]
    if not ns or any(b <= a for a, b in itertools.pairwise(ns)):
        raise ValueError(f"ns must be increasing positive integers, got {ns}")
    return ns


def _as_list(path: np.ndarray | None) -> list:
    """A path (m, dof) as the course's list of (dof,) configurations; [] for None."""
    return [] if path is None else list(path)
