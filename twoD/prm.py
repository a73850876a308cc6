"""PRMController: a k-nearest-neighbour probabilistic roadmap over any planning space.

The controller knows the robot only through ``twoD.planning.PlanningSpace`` (configuration and
edge validity, the weighted metric, the joint box it samples), so it plans for the planar arm and
the UR5e alike; nearest neighbours are found with a KD-tree on q * sqrt(metric_weights).

Two faces, one implementation: the course's methods (``run_PRM``, ``gen_coords``,
``add_to_graph``, ``find_nearest_neighbour``, ``shortest_path``, ``create_graph``, with the
course's keywords and list answers, None without a path) are thin calls of ``plan`` and ``sweep``,
which return arrays and a ``PlanResult``. The k rules are in ``twoD.k_rules``, Dijkstra in
``twoD.graph``; both are re-exported here.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Sequence

import networkx as nx
import numpy as np
from scipy.spatial import cKDTree

from twoD import checks
from twoD.graph import roadmap_path
from twoD.k_rules import SPEC_K_RULES, as_k
from twoD.k_rules import positive_int as _positive_int
from twoD.milestones import Milestones, SampleStream, draw
from twoD.planning import PlanningSpace, PlanResult
from twoD.sampling import make_rng

# isort: split
# Re-exported, so that the k rules' table is found beside the PRM too.
from twoD.graph import dijkstra  # noqa: F401
from twoD.k_rules import K_RULE_DOC, K_RULE_TABLE, K_RULES, KRule, resolve_k  # noqa: F401

# Edges are validated in batches of this many, to bound the memory of the batch checker.
EDGE_BATCH = 50_000
# The most milestones one request samples: 10 million configurations, hundreds of MB.
MAX_MILESTONES = 10_000_000
# Node ids of the query end points; milestones get ids 2, 3, ...
START, GOAL = 0, 1


class PRMController:
    """Probabilistic roadmap (k-nearest variant) between a start and a goal configuration.

    Parameters
    ----------
    start, goal : (dof,) array_like
        Query configurations in the space's joint coordinates (radians for the arms).
    bb : PlanningSpace
        The robot and its environment (``twoD.planning.PlanningSpace``).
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
    checked_edges : int
        Candidate edges (pairs of k-nearest neighbours) checked since the last ``reset``.
    time : float or None
        Wall-clock seconds of the last ``plan`` / ``run_PRM`` (sampling, connecting and query).
    cost : float or None
        Cost of the last path found by ``shortest_path`` (None when there was none).

    Raises
    ------
    ValueError
        When start or goal has the wrong shape or is not a valid configuration.
    """

    def __init__(self, start, goal, bb: PlanningSpace, seed=None):
        self.bb = bb = checks.planning_space(bb, "bb")
        self.dof = int(bb.dof)
        self.rng = make_rng(seed)
        self.start = self._query_config(start, "start")
        self.goal = self._query_config(goal, "goal")
        weights = np.asarray(bb.metric_weights, dtype=float)
        if weights.shape != (self.dof,) or np.any(weights <= 0):
            raise ValueError(f"metric_weights must be {self.dof} positive numbers, got {weights}")
        self._scale = np.sqrt(weights)
        # Spaces that keep what they learn about a configuration (clearances) for the edges
        # that end there: each node is then checked once, when it is sampled or added.
        self._records_kept = callable(getattr(bb, "check_configs", None)) and callable(
            getattr(bb, "check_edges", None)
        )
        self.time = None
        self.cost = None
        self.reset()

    def _query_config(self, q, name: str) -> np.ndarray:
        q = checks.vector(q, name, self.dof)
        if not bool(self.bb.config_validity_checker(q)):
            raise ValueError(
                f"{name} configuration {q.tolist()} is not valid: it collides or leaves the "
                "robot's workspace or joint limits"
            )
        return q

    def reset(self) -> None:
        """Empty the roadmap down to its two query nodes (start and goal, no edges)."""
        self._configs = np.vstack([self.start, self.goal])
        self._records = self._check(self._configs)[1]
        self._edge_a, self._edge_b, self._edge_w = [], [], []
        self._graph = None  # the networkx view, built when first asked for
        self.checked_edges = 0
        self._tree = cKDTree(self._configs * self._scale)
        self.coordinates_history = []
        # Nodes with ids below this are connected; start and goal wait for the first batch of
        # milestones and are then connected like them.
        self._connected = 0

    def _check(self, configs: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Validity (N,) of (N, dof) configurations and, when the space keeps them
        (``PlanningSpace.check_configs``), the records its edge check reuses at the ends."""
        if self._records_kept:
            valid, records = self.bb.check_configs(configs)
            return np.asarray(valid, dtype=bool).reshape(-1), records
        return np.asarray(self.bb.config_validity_checker(configs), dtype=bool).reshape(-1), None

    @property
    def graph(self) -> nx.Graph:
        """The roadmap as a networkx Graph (the course's attribute; see the class docstring),
        built from the controller's arrays when first asked for and kept up to date after."""
        if self._graph is None:
            graph = nx.Graph()
            graph.add_nodes_from((i, {"config": q}) for i, q in enumerate(self._configs))
            for a, b, w in zip(self._edge_a, self._edge_b, self._edge_w, strict=True):
                graph.add_weighted_edges_from(zip(a.tolist(), b.tolist(), w.tolist(), strict=True))
            self._graph = graph
        return self._graph

    @property
    def nodes(self) -> int:
        """Number of roadmap nodes (milestones plus start and goal)."""
        return len(self._configs)

    @property
    def edges(self) -> int:
        """Number of roadmap edges."""
        return sum(len(a) for a in self._edge_a)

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
            If n is not a positive integer of at most ``MAX_MILESTONES``, or if valid
            configurations are so rare that fewer than n were found among 1000 n + 10**6 samples.
        """
        return self.sample(n).configs

    def sample(self, n, stream: SampleStream | None = None) -> Milestones:
        """``gen_coords(n)`` with the records the space keeps for its edge checks
        (``twoD.milestones.draw``: with ``stream``, the first n milestones are the same however
        they are asked for, 700 at once or 100 at a time as the spec's TIP suggests)."""
        n = _positive_int(n, "n")
        if n > MAX_MILESTONES:
            raise ValueError(f"n must be at most {MAX_MILESTONES:,} milestones, got {n:,}")
        limits = np.asarray(self.bb.limits, dtype=float)
        if limits.shape != (self.dof, 2) or not np.all(limits[:, 0] <= limits[:, 1]):
            raise ValueError(f"limits must be {self.dof} rows [low, high], got {limits.tolist()}")
        return draw(self.rng, limits, self._check, n, stream)

    def sample_milestones(self, ns: Sequence[int]) -> tuple[Milestones, np.ndarray]:
        """Milestones drawn in advance, as the spec's TIP suggests, in timed chunks ending at ns.

        Parameters
        ----------
        ns : increasing positive ints; chunk i holds milestones ns[i-1] .. ns[i] - 1, drawn by
            ``sample(ns[i] - ns[i-1])`` from the controller's generator, all chunks one stream:
            the milestones are those of one ``gen_coords(ns[-1])`` of the same generator.

        Returns
        -------
        milestones : Milestones of ns[-1] valid configurations (``configs``, (ns[-1], dof)), in
            the order drawn, with the space's records.
        sample_s : (len(ns), 2) array
            Row i: ns[i] and the seconds taken to sample chunk i; the sampling time of the first
            n milestones is the sum of the rows with ns[i] <= n.
        """
        ns = check_ns(ns)
        chunks, sample_s, stream = [], [], SampleStream()
        for lo, hi in zip([0, *ns[:-1]], ns, strict=True):
            t0 = time.perf_counter()
            chunks.append(self.sample(hi - lo, stream))
            sample_s.append((hi, time.perf_counter() - t0))
        return Milestones.concatenate(chunks), np.array(sample_s, dtype=float)

    def find_nearest_neighbour(self, config, k=5) -> np.ndarray:
        """Indices of the k roadmap nodes nearest to ``config`` in the space's metric.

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
        q, single = checks.configurations(config, self.dof, "config")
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
            New milestones, valid (as from ``gen_coords``; an invalid one is a ValueError);
            M may be 0.
        k : positive int, or a positive real rounded up (``as_k``)
        """
        k = as_k(k)
        if len(configs) == 0:
            configs = np.zeros((0, self.dof))
        configs, _ = checks.configurations(configs, self.dof, "configs")
        valid, records = self._check(configs)
        if not valid.all():
            bad = int(np.argmin(valid))
            raise ValueError(
                f"configs[{bad}] = {configs[bad].tolist()} is not a valid configuration; a "
                "roadmap node must be collision free and within the limits"
            )
        self._connect(Milestones(configs, records), k)

    def _connect(self, milestones: Milestones, k: int) -> None:
        """``add_to_graph`` of milestones known to be valid."""
        configs = milestones.configs
        first = self.nodes
        self.coordinates_history.extend(configs)
        self._configs = np.vstack([self._configs, configs])
        if self._records is not None:
            self._records = np.vstack([self._records, milestones.records])
        self._tree = cKDTree(self._configs * self._scale)
        if self._graph is not None:
            ids = range(first, first + len(configs))
            self._graph.add_nodes_from(
                (i, {"config": q}) for i, q in zip(ids, configs, strict=True)
            )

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
        self.checked_edges += len(codes)
        ok = self._check_edges(a, b)
        a, b = a[ok], b[ok]
        weights = np.asarray(
            self.bb.compute_distance(self._configs[a], self._configs[b]), dtype=float
        ).reshape(len(a))
        self._edge_a.append(a)
        self._edge_b.append(b)
        self._edge_w.append(weights)
        if self._graph is not None:
            self._graph.add_weighted_edges_from(
                zip(a.tolist(), b.tolist(), weights.tolist(), strict=True)
            )

    def _check_edges(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Validity of the segments between nodes a[i] and b[i], checked in batches."""
        valid = np.empty(len(a), dtype=bool)
        for s in range(0, len(a), EDGE_BATCH):
            ia, ib = a[s : s + EDGE_BATCH], b[s : s + EDGE_BATCH]
            qa, qb = self._configs[ia], self._configs[ib]
            if self._records is None:
                answer = self.bb.edge_validity_checker(qa, qb)
            else:
                answer = self.bb.check_edges(qa, qb, self._records[ia], self._records[ib])
            valid[s : s + EDGE_BATCH] = np.asarray(answer)
        return valid

    def _query(self) -> np.ndarray | None:
        """The cheapest roadmap path from start to goal (Dijkstra) as (m, dof), or None; sets
        ``self.cost`` to its cost (None if no path)."""
        edges = [np.concatenate(x) if x else np.zeros(0) for x in (self._edge_a, self._edge_b)]
        weights = np.concatenate(self._edge_w) if self._edge_w else np.zeros(0)
        cost, nodes = roadmap_path(self.nodes, *edges, weights, START, GOAL)
        if nodes is None:
            self.cost = None
            return None
        self.cost = float(cost)
        return self._configs[nodes]

    def shortest_path(self) -> list | None:
        """The cheapest roadmap path from start to goal (Dijkstra): a list of (dof,)
        configurations from start to goal, None when the roadmap does not connect them (as
        ``run_PRM``). Sets ``self.cost`` (None if no path)."""
        return _as_list(self._query())

    def plan(self, num_coords, k, milestones=None) -> PlanResult:
        """Build a fresh roadmap of ``num_coords`` milestones with k neighbours and query it.

        Any earlier roadmap is discarded. The milestones are ``gen_coords(num_coords)``, or the
        first ``num_coords`` of ``milestones`` when given (drawn in advance, as the P1/P2
        study does); they are connected by one ``add_to_graph`` call, the symmetric
        k-nearest-neighbour graph. The wall-clock time of the run (sampling when it samples,
        connecting, query) is ``runtime_s`` and ``self.time`` (seconds).

        Parameters
        ----------
        num_coords : int, positive
            Number of milestones n (start and goal come on top).
        k : positive int, or a positive real rounded up (``as_k``; ``resolve_k`` has the rules)
        milestones : Milestones (from ``sample_milestones``: checked once, when sampled) or a
            (>= num_coords, dof) array of valid configurations (checked here), optional.
        """
        num_coords = _positive_int(num_coords, "num_coords")
        k = as_k(k)
        if milestones is not None:
            given = milestones.configs if isinstance(milestones, Milestones) else milestones
            given = np.asarray(given, dtype=float)
            if given.ndim != 2 or given.shape[1] != self.dof:
                raise ValueError(f"milestones must be (N, {self.dof}), got {given.shape}")
            if len(given) < num_coords:
                raise ValueError(f"{len(given)} milestones given, {num_coords} asked for")
        t0 = time.perf_counter()
        self.reset()
        if milestones is None:
            self._connect(self.sample(num_coords), k)
        elif isinstance(milestones, Milestones) and (
            milestones.records is not None or not self._records_kept
        ):
            self._connect(milestones.first(num_coords), k)
        else:  # plain configurations: checked as add_to_graph checks them
            self.add_to_graph(given[:num_coords], k)
        path = self._query()
        self.time = time.perf_counter() - t0
        return PlanResult(path, self.cost, self.nodes, self.edges, self.time)

    def run_PRM(self, num_coords=100, k=5) -> list | None:
        """The course's PRM run: ``plan(num_coords, k)``, the path as a list of (dof,)
        configurations from start to goal, or None when the roadmap does not connect them (the
        skeleton's "None if couldn't find"; ``compute_path_cost`` refuses None and gives 0 for
        an empty list).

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
        """The P1/P2 runs of ``twoD.prm_sweep.sweep`` on this controller's milestones."""
        from twoD import prm_sweep

        return prm_sweep.sweep(self, ns, rules, progress)

    def create_graph(
        self, base_number=100, how_many_to_add=100, num_searches=7, out_dir=None
    ) -> dict:
        """The course's P1/P2 helper: PRM cost and runtime for each spec k rule and n, and their
        figures (``twoD.prm_sweep.create_graph``).

        Runs ``sweep`` for n = base_number, base_number + how_many_to_add, ... (num_searches
        values; by default the spec's n = 100, 200, ..., 700) and the five k rules of the spec
        (5, 10, ln n, 10 ln n, n / 10, each rounded up), one run per (rule, n) with its
        runtime measured once. Then saves P1 (cost against n) and P2 (cost against runtime)
        as ``prm_p1_<timestamp>.png`` and ``prm_p2_<timestamp>.png`` in ``out_dir`` (default:
        the working directory; no earlier file is overwritten) and prints their paths.

        Returns
        -------
        dict
            k rule ("5", "10", "logn", "10logn", "n/10") -> {"n": [...], "k": [...], "cost":
            [float, or None where no path was found], "runtime_s": [...]}: what P1 (cost
            against n) and P2 (cost against runtime) plot.
        """
        from twoD import prm_sweep

        return prm_sweep.create_graph(self, base_number, how_many_to_add, num_searches, out_dir)


def check_ns(ns: Sequence[int]) -> list[int]:
    """``ns`` as a list of increasing positive ints; ValueError otherwise."""
    ns = [_positive_int(n, "n") for n in ns]
    if not ns or any(b <= a for a, b in itertools.pairwise(ns)):
        raise ValueError(f"ns must be increasing positive integers, got {ns}")
    return ns


def _as_list(path: np.ndarray | None) -> list | None:
    """A path (m, dof) as the course's list of (dof,) configurations; None stays None."""
    return None if path is None else list(path)
