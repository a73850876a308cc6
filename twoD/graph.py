"""Dijkstra's algorithm: one core over lazily generated edges, and the roadmap's wrapper.

The core, ``shortest_paths``, never sees a graph: it asks ``edges(node, d)`` for the edges out of
each node as the node is settled, so the tethered robot's homotopy-augmented graph, which is
never built, and the PRM's roadmap (``dijkstra``, a networkx graph) share it.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Hashable, Iterable

import numpy as np


class TooManyNodes(ValueError):
    """A search reached its ``max_nodes``; ``distance`` is where it was when it stopped."""

    def __init__(self, max_nodes: int, distance: float):
        super().__init__(f"more than {max_nodes:,} nodes (at distance {distance:.4g})")
        self.max_nodes, self.distance = max_nodes, distance


def shortest_paths(
    source: Hashable,
    edges: Callable[[Hashable, float], Iterable[tuple[Hashable, float]]],
    stop: Callable[[Hashable], bool] | None = None,
    max_nodes: int | None = None,
) -> tuple[dict, dict, Hashable | None]:
    """Dijkstra's algorithm with a binary heap, from ``source`` over edges given on demand.

    Parameters
    ----------
    source : hashable
        The start node.
    edges : callable
        ``edges(node, d)`` yields (next node, edge length >= 0) for the edges out of ``node``,
        settled at distance ``d`` (so it can drop edges past a bound before building their
        nodes). It is called once per settled node, and never after the search stopped.
    stop : callable, optional
        ``stop(node)`` True ends the search as soon as that node is settled (an early exit at
        the target); by default the search runs until every reachable node is settled.
    max_nodes : int, optional
        Settle at most this many nodes: one more raises ``TooManyNodes`` (a bound on the work
        and memory of a search whose size is not known in advance).

    Returns
    -------
    dist : dict
        Node -> its shortest distance from ``source``, for every settled node.
    parent : dict
        Node -> its predecessor on a shortest path (None for ``source``), for every settled
        node; ``path_to(parent, node)`` follows it.
    stopped : hashable or None
        The node that stopped the search, or None when none did.

    Notes
    -----
    Nodes are settled in order of distance, ties in the order their best entry was pushed, so
    among equally short paths the first one found wins. Entries are never decreased: a node is
    pushed again only at a shorter distance than it was pushed before, so it may sit in the heap
    several times, and every entry after the first is skipped when popped.
    """
    dist: dict = {}
    parent: dict = {}
    best = {source: 0.0}  # the shortest distance pushed so far, per node not yet settled
    tie = itertools.count()  # breaks ties in the heap so that nodes are never compared
    heap = [(0.0, next(tie), source, None)]
    while heap:
        d, _, node, par = heapq.heappop(heap)
        if node in dist:
            continue  # a stale entry: the node was settled at a smaller distance
        dist[node], parent[node] = d, par
        del best[node]
        if max_nodes is not None and len(dist) > max_nodes:
            raise TooManyNodes(max_nodes, d)
        if stop is not None and stop(node):
            return dist, parent, node
        for nxt, length in edges(node, d):
            if nxt in dist:
                continue
            total = d + length
            if total < best.get(nxt, math.inf):  # only entries that improve are pushed
                best[nxt] = total
                heapq.heappush(heap, (total, next(tie), nxt, node))
    return dist, parent, None


def path_to(parent: dict, node: Hashable) -> list:
    """The nodes from the search's source to ``node``, following ``parent`` (of
    ``shortest_paths``)."""
    nodes = []
    while node is not None:
        nodes.append(node)
        node = parent[node]
    return nodes[::-1]


def dijkstra(graph, source, target, weight: str = "weight"):
    """Shortest path from ``source`` to ``target`` in a weighted undirected graph.

    ``shortest_paths`` over the graph's adjacency, stopping at ``target``.

    Parameters
    ----------
    graph : nx.Graph
        Undirected graph whose edges carry a non-negative ``weight`` attribute.
    source, target : hashable
        Nodes of ``graph``.

    Returns
    -------
    (float, list or None)
        The path length and the list of nodes from source to target, or (inf, None) when the
        target cannot be reached.

    Raises
    ------
    ValueError
        When source or target is not in the graph, or an edge met has a negative weight.

    Examples
    --------
    >>> import networkx as nx
    >>> g = nx.Graph()
    >>> g.add_weighted_edges_from([("a", "b", 1.0), ("b", "c", 1.5), ("a", "c", 3.0)])
    >>> dijkstra(g, "a", "c")
    (2.5, ['a', 'b', 'c'])
    """
    for name, node in (("source", source), ("target", target)):
        if node not in graph:
            raise ValueError(f"{name} node {node!r} is not in the graph")

    def edges(u, _):
        for v, attrs in graph.adj[u].items():
            w = attrs[weight]
            if w < 0:
                raise ValueError(f"edge ({u!r}, {v!r}) has negative weight {w}; expected >= 0")
            yield v, w

    dist, parent, end = shortest_paths(source, edges, stop=lambda node: node == target)
    if end is None:
        return math.inf, None
    return dist[end], path_to(parent, end)


def roadmap_path(nodes: int, a, b, weights, source: int, target: int):
    """Shortest path from ``source`` to ``target`` in an undirected graph given as arrays.

    ``shortest_paths`` over the edges a[e] -- b[e] of length weights[e] (e.g. a PRM's roadmap,
    without building a networkx graph): the neighbours of each node in the order of its edges.

    Parameters
    ----------
    nodes : int, the node ids are 0 .. nodes - 1.
    a, b : (E,) int arrays, the edges' end nodes.
    weights : (E,) non-negative edge lengths.
    source, target : node ids.

    Returns
    -------
    (float, list or None)
        As ``dijkstra``: the path length and the node ids from source to target, or
        (inf, None) when the target cannot be reached.

    Examples
    --------
    >>> roadmap_path(3, [0, 1, 0], [1, 2, 2], [1.0, 1.5, 3.0], 0, 2)
    (2.5, [0, 1, 2])
    """
    a, b = np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64)
    weights = np.asarray(weights, dtype=float)
    if not (a.shape == b.shape == weights.shape) or a.ndim != 1:
        raise ValueError(f"a, b and weights must be (E,) arrays of one length, got {a.shape}, "
                         f"{b.shape} and {weights.shape}")  # fmt: skip
    for name, node in (("source", source), ("target", target)):
        if not 0 <= node < nodes:
            raise ValueError(f"{name} node {node!r} is not in the graph of {nodes} nodes")
    if len(weights) and weights.min() < 0:
        raise ValueError(f"edge weights must be >= 0, got {weights.min()}")
    tail = np.concatenate([a, b])
    order = np.argsort(tail, kind="stable")
    head = np.concatenate([b, a])[order].tolist()
    length = np.concatenate([weights, weights])[order].tolist()
    start = np.concatenate([[0], np.cumsum(np.bincount(tail, minlength=nodes))]).tolist()

    def edges(u, _):
        lo, hi = start[u], start[u + 1]
        return zip(head[lo:hi], length[lo:hi], strict=True)

    dist, parent, end = shortest_paths(source, edges, stop=lambda node: node == target)
    if end is None:
        return math.inf, None
    return dist[end], path_to(parent, end)
