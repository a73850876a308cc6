"""PRMController and Dijkstra: against brute force, networkx and exact geometry."""

import itertools
import math

import networkx as nx
import numpy as np
import pytest

from tests.conftest import PointSpace
from twoD.graph import path_to, roadmap_path, shortest_paths
from twoD.prm import (
    K_RULE_DOC,
    K_RULE_TABLE,
    K_RULES,
    SPEC_K_RULES,
    PRMController,
    dijkstra,
    resolve_k,
)


def plane_world():
    """Two-dimensional world: three discs between the corners (0.05, 0.05) and (0.95, 0.95)."""
    return PointSpace.unit_cube(
        [[0.5, 0.5], [0.25, 0.7], [0.75, 0.3]], [0.2, 0.12, 0.12], [1.0, 1.0]
    )


def weighted_world():
    """Three-dimensional world with an anisotropic metric."""
    return PointSpace.unit_cube([[0.5, 0.5, 0.5], [0.2, 0.8, 0.3]], [0.25, 0.1], [1.0, 4.0, 0.25])


START2, GOAL2 = [0.05, 0.05], [0.95, 0.95]
START3, GOAL3 = [0.05, 0.05, 0.05], [0.95, 0.95, 0.95]


# --- Dijkstra ---------------------------------------------------------------------------------


def random_graph(rng, n, m):
    graph = nx.gnm_random_graph(n, m, seed=int(rng.integers(2**31)))
    for u, v in graph.edges:
        graph[u][v]["weight"] = float(rng.uniform(0.0, 10.0))
    return graph


def test_dijkstra_matches_networkx_on_random_graphs():
    rng = np.random.default_rng(1)
    disconnected = 0
    for _ in range(300):
        n = int(rng.integers(2, 40))
        graph = random_graph(rng, n, int(rng.integers(0, 2 * n)))
        s, t = (int(x) for x in rng.integers(0, n, size=2))
        length, path = dijkstra(graph, s, t)
        try:
            expected = nx.shortest_path_length(graph, s, t, weight="weight")
        except nx.NetworkXNoPath:
            disconnected += 1
            assert length == math.inf and path is None
            continue
        assert length == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert path[0] == s and path[-1] == t
        assert sum(graph[u][v]["weight"] for u, v in itertools.pairwise(path)) == pytest.approx(
            length, rel=1e-12, abs=1e-12
        )
    assert disconnected > 20  # the sample really contains unreachable targets


def test_roadmap_path_on_arrays_matches_networkx_on_random_graphs():
    rng = np.random.default_rng(2)
    disconnected = 0
    for _ in range(300):
        n = int(rng.integers(2, 40))
        graph = random_graph(rng, n, int(rng.integers(0, 2 * n)))
        a, b = (np.array([e[i] for e in graph.edges], dtype=int) for i in (0, 1))
        w = np.array([graph[u][v]["weight"] for u, v in graph.edges])
        s, t = (int(x) for x in rng.integers(0, n, size=2))
        length, path = roadmap_path(n, a, b, w, s, t)
        assert (length, path) == dijkstra(graph, s, t)  # same core, same neighbour order
        try:
            expected = nx.shortest_path_length(graph, s, t, weight="weight")
        except nx.NetworkXNoPath:
            disconnected += 1
            assert length == math.inf and path is None
            continue
        assert length == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert disconnected > 20


def test_roadmap_path_known_answer_and_bad_input():
    # a - b - c is cheaper than a - c; d hangs off c; e is alone.
    a, b, w = [0, 1, 0, 2], [1, 2, 2, 3], [1.0, 1.5, 3.0, 1.0]
    assert roadmap_path(5, a, b, w, 0, 3) == (3.5, [0, 1, 2, 3])
    assert roadmap_path(5, a, b, w, 3, 0) == (3.5, [3, 2, 1, 0])
    assert roadmap_path(5, a, b, w, 0, 4) == (math.inf, None)
    assert roadmap_path(1, [], [], [], 0, 0) == (0.0, [0])
    with pytest.raises(ValueError, match="target node 5"):
        roadmap_path(5, a, b, w, 0, 5)
    with pytest.raises(ValueError, match="weights must be >= 0"):
        roadmap_path(5, a, b, [1.0, -1.0, 3.0, 1.0], 0, 3)
    with pytest.raises(ValueError, match="one length"):
        roadmap_path(5, a, b, w[:3], 0, 3)


def test_dijkstra_known_answer_prefers_two_cheap_edges():
    graph = nx.Graph()
    graph.add_weighted_edges_from(
        [("a", "b", 1.0), ("b", "c", 1.5), ("a", "c", 3.0), ("c", "d", 1)]
    )
    assert dijkstra(graph, "a", "d") == (3.5, ["a", "b", "c", "d"])
    assert dijkstra(graph, "a", "a") == (0.0, ["a"])


def test_dijkstra_rejects_missing_nodes_and_negative_weights():
    graph = nx.Graph()
    graph.add_edge(0, 1, weight=-1.0)
    with pytest.raises(ValueError, match="target node 7"):
        dijkstra(graph, 0, 7)
    with pytest.raises(ValueError, match="negative weight"):
        dijkstra(graph, 0, 1)


def test_the_lazy_core_matches_networkx_and_stops_at_the_first_target():
    # A grid graph given only as a neighbour function; the core must find networkx's distances,
    # a parent map whose chains are shortest paths, and stop without expanding past the target.
    rng = np.random.default_rng(3)
    size = 12
    graph = nx.grid_2d_graph(size, size)
    for u, v in graph.edges:
        graph[u][v]["weight"] = float(rng.uniform(0.5, 2.0))
    expanded = []

    def edges(node, d):
        expanded.append((node, d))
        return ((v, graph[node][v]["weight"]) for v in graph.adj[node])

    dist, parent, end = shortest_paths((0, 0), edges)
    expected = nx.single_source_dijkstra_path_length(graph, (0, 0))
    assert end is None and dist.keys() == expected.keys()
    for node, d in expected.items():
        assert dist[node] == pytest.approx(d, rel=1e-12)
        chain = path_to(parent, node)
        assert chain[0] == (0, 0) and chain[-1] == node
        length = sum(graph[u][v]["weight"] for u, v in itertools.pairwise(chain))
        assert length == pytest.approx(d, rel=1e-12)
    assert parent[(0, 0)] is None
    # Each node is expanded once, at its settled distance, in order of distance.
    assert [n for n, _ in expanded] == list(dist)
    assert all(d == dist[n] for n, d in expanded)
    assert [d for _, d in expanded] == sorted(d for _, d in expanded)

    expanded.clear()
    target = (size // 2, size // 2)
    dist, parent, end = shortest_paths((0, 0), edges, stop=lambda node: node == target)
    assert end == target
    assert dist[target] == pytest.approx(expected[target], rel=1e-12)
    assert target not in (n for n, _ in expanded)  # the target is settled, never expanded
    assert max(dist.values()) == dist[target]  # nothing farther than the target was settled
    assert len(dist) < size * size


def test_the_lazy_core_honours_bounds_in_its_edges():
    # A path 0 - 1 - 2 - ... with unit edges, cut at distance 3.5 by the edge function (as the
    # tether's G_h drops cables longer than L): nodes 0..3 are settled, nothing beyond.
    def edges(node, d):
        return [(node + 1, 1.0)] if d + 1.0 <= 3.5 else []

    dist, parent, end = shortest_paths(0, edges)
    assert dist == {0: 0.0, 1: 1.0, 2: 2.0, 3: 3.0} and end is None
    assert path_to(parent, 3) == [0, 1, 2, 3]


# --- k rules ----------------------------------------------------------------------------------


def test_the_table_of_k_rules_gives_names_formulas_and_labels():
    assert tuple(rule.name for rule in K_RULE_TABLE) == K_RULES
    assert K_RULES == ("5", "10", "logn", "10logn", "n/10", "kprm")
    assert K_RULES[:5] == SPEC_K_RULES
    assert {rule.name: rule.doc for rule in K_RULE_TABLE} == K_RULE_DOC
    assert K_RULE_DOC["10logn"] == "k = ceil(10 ln n)"
    by_name = {rule.name: rule for rule in K_RULE_TABLE}
    assert by_name["logn"].label == "k = ⌈ln n⌉"
    assert by_name["kprm"].label == "k-PRM*: ⌈e(1+1/d) ln n⌉ (addition)"
    assert by_name["10logn"].tex == r"$k=\lceil 10\ln n\rceil$"
    assert by_name["n/10"].tex == r"$k=\lceil n/10\rceil$"
    assert [rule.key for rule in K_RULE_TABLE] == [
        "k5", "k10", "logn", "tenlogn", "ntenth", "kprm"
    ]  # fmt: skip
    assert [rule.spec for rule in K_RULE_TABLE] == [True] * 5 + [False]
    for rule in K_RULE_TABLE:
        assert rule.key.isalnum() and rule.doc.startswith("k = ")
        for n, dof in ((1, 2), (100, 4), (700, 6)):
            assert rule.k(n, dof) == resolve_k(rule.name, n, dof) >= 1


def test_resolve_k_rules_by_hand():
    # ln 100 = 4.605, ln 700 = 6.551; e (1 + 1/4) = 3.398
    assert resolve_k("logn", 100, 4) == 5
    assert resolve_k("10logn", 100, 4) == 47
    assert resolve_k("10logn", 700, 4) == 66
    assert resolve_k("n/10", 700, 4) == 70
    assert resolve_k("n/10", 105, 4) == 11
    assert resolve_k("kprm", 100, 4) == 16  # 15.65 rounded up
    assert resolve_k("kprm", 700, 4) == 23  # 22.26 rounded up
    assert resolve_k("kprm", 700, 6) == 21  # e (7/6) ln 700 = 20.78
    assert resolve_k("5", 300, 4) == 5
    assert resolve_k(12, 300, 4) == 12


@pytest.mark.parametrize("rule", ["0", 0, -3, "logk", "n/0", -2.5, 0.0, math.nan, math.inf, True])
def test_resolve_k_rejects_bad_rules(rule):
    with pytest.raises(ValueError, match="k"):
        resolve_k(rule, 100, 4)


def test_resolve_k_rejects_bad_n():
    with pytest.raises(ValueError, match="n must be a positive integer"):
        resolve_k("logn", 0, 4)


# --- sampling and neighbours ------------------------------------------------------------------


def test_gen_coords_valid_within_limits_and_seeded():
    bb = plane_world()
    q = PRMController(START2, GOAL2, bb, seed=3).gen_coords(500)
    assert q.shape == (500, 2)
    assert bb.config_validity_checker(q).all()
    assert np.all((q >= 0) & (q <= 1))
    again = PRMController(START2, GOAL2, bb, seed=3).gen_coords(500)
    other = PRMController(START2, GOAL2, bb, seed=4).gen_coords(500)
    np.testing.assert_array_equal(q, again)
    assert not np.array_equal(q, other)


def test_gen_coords_gives_up_on_an_empty_free_space():
    bb = PointSpace.unit_cube([[0.5, 0.5]], [2.0], [1.0, 1.0])
    prm = PRMController.__new__(PRMController)  # start/goal cannot be valid in a full world
    prm.bb, prm.dof, prm.rng, prm._records_kept = bb, 2, np.random.default_rng(0), False
    with pytest.raises(ValueError, match="free space"):
        prm.gen_coords(1)


def test_find_nearest_neighbour_matches_brute_force():
    bb = weighted_world()
    prm = PRMController(START3, GOAL3, bb, seed=0)
    prm.add_to_graph(prm.gen_coords(300), 1)
    nodes = prm._configs
    rng = np.random.default_rng(5)
    queries = np.vstack([nodes[rng.choice(len(nodes), 50, replace=False)], rng.random((50, 3))])
    got = prm.find_nearest_neighbour(queries, 7)
    assert got.shape == (100, 7)
    for i, q in enumerate(queries):
        d = bb.compute_distance(nodes, q)
        order = [j for j in np.argsort(d, kind="stable") if d[j] > 0][:7]
        np.testing.assert_array_equal(got[i], order)
        np.testing.assert_array_equal(prm.find_nearest_neighbour(q, 7), got[i])


def reference_edges(bb, nodes, stages):
    """Valid edges of an incremental k-nearest roadmap, by loops over all pairs.

    ``stages`` lists (node count after the stage, k): the nodes that arrive in a stage (in the
    first, start and goal too) are each joined to their k nearest among the nodes present then.
    """
    near = set()
    done = 0
    for count, k in stages:
        for i in range(done, count):
            d = [
                (float(bb.compute_distance(nodes[i], nodes[j])), j) for j in range(count) if j != i
            ]
            near |= {(min(i, j), max(i, j)) for _, j in sorted(d)[:k]}
        done = count
    return {
        (i, j): float(bb.compute_distance(nodes[i], nodes[j]))
        for i, j in near
        if bb.edge_validity_checker(nodes[i], nodes[j])
    }


def graph_edges(prm):
    return {(min(u, v), max(u, v)): w for u, v, w in prm.graph.edges(data="weight")}


@pytest.mark.parametrize(
    "make,start,goal", [(plane_world, START2, GOAL2), (weighted_world, START3, GOAL3)]
)
def test_add_to_graph_is_the_symmetric_knn_graph_of_valid_edges(make, start, goal):
    bb = make()
    prm = PRMController(start, goal, bb, seed=2)
    prm.add_to_graph(prm.gen_coords(150), 6)
    expected = reference_edges(bb, prm._configs, [(152, 6)])
    got = graph_edges(prm)
    assert got.keys() == expected.keys()
    for key, w in expected.items():
        assert got[key] == pytest.approx(w, rel=1e-12)
    for i in prm.graph.nodes:
        np.testing.assert_array_equal(prm.graph.nodes[i]["config"], prm._configs[i])


def test_add_to_graph_in_chunks_joins_each_new_node_to_its_k_nearest_then():
    bb = plane_world()
    prm = PRMController(START2, GOAL2, bb, seed=7)
    stages = []
    for n in range(100, 401, 100):
        k = resolve_k("10logn", n, 2)
        prm.add_to_graph(prm.gen_coords(100), k)
        stages.append((n + 2, k))
    expected = reference_edges(bb, prm._configs, stages)
    got = graph_edges(prm)
    assert got.keys() == expected.keys()
    for key, w in expected.items():
        assert got[key] == pytest.approx(w, rel=1e-12)
    assert prm.nodes == 402
    # Old nodes are not rewired: fewer pairs than one call with the final k would join.
    one = PRMController(START2, GOAL2, bb)
    one.add_to_graph(prm._configs[2:], resolve_k("10logn", 400, 2))
    assert graph_edges(one).keys() != got.keys()


def test_add_to_graph_never_checks_a_pair_twice():
    bb = plane_world()
    calls = []
    checker = bb.edge_validity_checker

    def counting(q1, q2):
        calls.extend(map(tuple, np.hstack([q1, q2]).round(12)))
        calls.extend(map(tuple, np.hstack([q2, q1]).round(12)))
        return checker(q1, q2)

    bb.edge_validity_checker = counting
    prm = PRMController(START2, GOAL2, bb, seed=1)
    for _ in range(3):
        prm.add_to_graph(prm.gen_coords(100), 8)
    assert len(calls) == len(set(calls)) > 0


# --- whole runs -------------------------------------------------------------------------------


def test_run_prm_path_is_valid_and_costed_on_every_seed():
    bb = plane_world()
    for seed in range(20):
        prm = PRMController(START2, GOAL2, bb, seed=seed)
        path = prm.run_PRM(200, resolve_k("10logn", 200, 2))
        assert path is not None, seed
        np.testing.assert_array_equal(path[0], START2)
        np.testing.assert_array_equal(path[-1], GOAL2)
        assert bb.edge_validity_checker(path[:-1], path[1:]).all()
        assert prm.cost == pytest.approx(bb.compute_path_cost(path), rel=1e-12)
        expected = nx.shortest_path_length(prm.graph, 0, 1, weight="weight")
        assert prm.cost == pytest.approx(expected, rel=1e-12)
        # No path can beat the straight line, which here crosses the central disc.
        assert prm.cost > math.dist(START2, GOAL2)
        assert prm.time > 0 and prm.nodes == 202 and prm.edges > 200


def test_same_seed_same_path():
    bb = weighted_world()
    a = PRMController(START3, GOAL3, bb, seed=11).run_PRM(300, 10)
    b = PRMController(START3, GOAL3, bb, seed=11).run_PRM(300, 10)
    c = PRMController(START3, GOAL3, bb, seed=12).run_PRM(300, 10)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_without_a_seed_numpy_global_state_decides():
    bb = weighted_world()

    def run(global_seed, seed=None):
        np.random.seed(global_seed)  # noqa: NPY002 (the course seeds this way)
        prm = PRMController(START3, GOAL3, bb, seed=seed)
        return np.array(prm.run_PRM(200, 10)), np.array(prm.coordinates_history)

    (pa, ma), (pb, mb), (_, mc) = run(5), run(5), run(6)
    np.testing.assert_array_equal(ma, mb)
    np.testing.assert_array_equal(pa, pb)
    assert not np.array_equal(ma, mc)
    # An explicit seed wins over the global state.
    np.testing.assert_array_equal(run(5, seed=9)[1], run(6, seed=9)[1])
    np.random.seed(1)  # noqa: NPY002 (the course seeds this way)
    first = PRMController(START3, GOAL3, bb).gen_coords()
    np.random.seed(1)  # noqa: NPY002 (the course seeds this way)
    np.testing.assert_array_equal(PRMController(START3, GOAL3, bb).gen_coords(), first)
    assert first.shape == (5, 3)


def test_run_prm_reports_no_path_through_a_wall():
    # Touching discs of radius 0.1 along x = 0.5 close the square off from one side to the other.
    ys = np.linspace(-0.05, 1.05, 12)
    bb = PointSpace.unit_cube(
        np.column_stack([np.full_like(ys, 0.5), ys]), np.full(12, 0.1), [1.0, 1.0]
    )
    prm = PRMController([0.1, 0.5], [0.9, 0.5], bb, seed=0)
    assert prm.run_PRM(300, 20) is None
    assert prm.cost is None and prm.edges > 0
    assert prm.plan(300, 20).path is None and prm.shortest_path() is None


def test_run_prm_discards_the_previous_roadmap():
    bb = plane_world()
    prm = PRMController(START2, GOAL2, bb, seed=0)
    prm.run_PRM(200, 5)
    prm.run_PRM(100, 5)
    assert prm.nodes == 102


@pytest.mark.parametrize("which", ["start", "goal"])
def test_invalid_query_configuration_names_it(which):
    bb = plane_world()
    ends = {"start": START2, "goal": GOAL2}
    ends[which] = [0.5, 0.5]  # the centre of a disc
    with pytest.raises(ValueError, match=f"{which} configuration"):
        PRMController(ends["start"], ends["goal"], bb)
    ends[which] = [0.5, 0.5, 0.5]
    with pytest.raises(ValueError, match=f"{which} must be 2"):
        PRMController(ends["start"], ends["goal"], bb)


def test_negative_seed_is_named():
    for bad in (-1, 1.5, True, "3"):
        with pytest.raises(
            ValueError,
            match=f"seed must be None, a non-negative integer or a numpy Generator, got {bad!r}",
        ):
            PRMController(START2, GOAL2, plane_world(), seed=bad)


@pytest.mark.parametrize(
    "n,k", [(0, 5), (-1, 5), (10, 0), (10, -2), (2.5, 5), (10, 0.0), (10, math.nan), (10, "5")]
)
def test_run_prm_rejects_non_positive_n_or_k(n, k):
    prm = PRMController(START2, GOAL2, plane_world(), seed=0)
    with pytest.raises(ValueError, match="must be a positive integer"):
        prm.run_PRM(n, k)


@pytest.mark.parametrize("real, whole", [(1.5, 2), (46.0517, 47), (10.0, 10), (0.2, 1)])
def test_a_real_k_is_rounded_up(real, whole):
    bb = weighted_world()
    a = PRMController(START3, GOAL3, bb, seed=4)
    b = PRMController(START3, GOAL3, bb, seed=4)
    pa, pb = a.run_PRM(num_coords=150, k=real), b.run_PRM(num_coords=150, k=whole)
    if pa is None:  # k of 1 or 2 may leave start and goal apart: then both find no path
        assert pb is None
    else:
        assert isinstance(pa, list) and all(q.shape == (3,) for q in pa)
        np.testing.assert_array_equal(np.array(pa), np.array(pb))
    assert a.edges == b.edges and len(a.coordinates_history) == 150
    assert resolve_k(real, 150, 3) == whole
    # The course's drivers pass 10 ln n and n / 10: the same k as the rules.
    for n in (100, 250, 700):
        assert resolve_k(10 * np.log(n), n, 4) == resolve_k("10logn", n, 4)
        assert resolve_k(n / 10, n, 4) == resolve_k("n/10", n, 4)
        assert resolve_k(np.log(n), n, 4) == resolve_k("logn", n, 4)


# --- the planar arm ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def arm():
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    env = MapEnvironment()
    return env, BuildingBlocks2D(env)


# Re-check step along each path segment, radians of joint-space distance: five times finer than
# a 0.01 rad fixed-step local planner.
RECHECK_STEP = 0.002


def dense(path, step):
    """Configurations every ``step`` (or closer) along the polyline ``path`` (m, dof)."""
    pieces = []
    for a, b in itertools.pairwise(path):
        m = max(2, math.ceil(np.linalg.norm(b - a) / step) + 1)
        pieces.append(a + np.linspace(0, 1, m)[:, None] * (b - a))
    return np.vstack(pieces)


# Paths re-checked, and the number of seeds tried to find them (most seeds find one).
RECHECK_PATHS, RECHECK_MAX_SEEDS = 20, 40


def test_arm_paths_are_collision_free_along_their_length(arm):
    env, bb = arm
    found = 0
    for seed in range(RECHECK_MAX_SEEDS):
        if found == RECHECK_PATHS:
            break
        prm = PRMController(env.start, env.goal, bb, seed=seed)
        path = prm.plan(300, 10).path
        if path is None:
            continue
        found += 1
        np.testing.assert_array_equal(path[0], env.start)
        np.testing.assert_array_equal(path[-1], env.goal)
        assert bb.config_validity_checker(dense(path, RECHECK_STEP)).all(), seed
        assert prm.cost == pytest.approx(bb.compute_path_cost(path), rel=1e-12)
    assert found == RECHECK_PATHS


def test_arm_same_seed_same_path(arm):
    env, bb = arm
    a = PRMController(env.start, env.goal, bb, seed=5)
    b = PRMController(env.start, env.goal, bb, seed=5)
    pa, pb = a.run_PRM(200, 10), b.run_PRM(200, 10)
    np.testing.assert_array_equal(pa, pb)
    assert a.cost == b.cost and a.edges == b.edges


def test_arm_invalid_goal_is_named(arm):
    env, bb = arm
    with pytest.raises(ValueError, match="goal configuration"):
        PRMController(env.start, [np.pi, 0, 0, 0], bb)  # the arm points out of the map


def test_add_to_graph_refuses_an_invalid_node():
    bb = plane_world()
    prm = PRMController(START2, GOAL2, bb, seed=0)
    inside = [0.5, 0.5]  # the centre of a disc
    with pytest.raises(
        ValueError, match=r"configs\[1\] = \[0.5, 0.5\] is not a valid configuration"
    ):
        prm.add_to_graph([[0.05, 0.95], inside], 3)
    assert prm.nodes == 2 and prm.coordinates_history == []  # nothing was added
    with pytest.raises(ValueError, match="configs must have shape"):
        prm.add_to_graph(np.zeros((4, 3)), 3)
    prm.add_to_graph([], 3)  # no milestones: nothing to add
    assert prm.nodes == 2


def test_each_milestone_is_checked_once_and_the_roadmap_is_the_same(arm):
    # The planar arm keeps each node's clearances (check_configs) for the edges that end there:
    # a run checks every drawn configuration once, and edges between nodes never check their
    # ends again; the roadmap equals the one built from the plain checkers.
    env, bb = arm
    seen = []
    evaluate = bb._valid_with_clearances

    def counting(q, need=None):
        seen.append(np.array(q))
        return evaluate(q, need)

    bb._valid_with_clearances = counting
    try:
        prm = PRMController(env.start, env.goal, bb, seed=3)
        result = prm.plan(200, 12)
    finally:
        del bb._valid_with_clearances
    rows = np.vstack(seen)
    for node in prm.coordinates_history[:50]:
        assert np.sum(np.all(rows == node, axis=1)) == 1
    plain = PRMController(env.start, env.goal, PointLike(bb), seed=3)
    again = plain.plan(200, 12)
    assert edge_set(plain.graph) == edge_set(prm.graph) and again.cost == result.cost


def edge_set(graph):
    return {tuple(sorted(e)) for e in graph.edges}


class PointLike:
    """A space with the arm's checkers but none of its records (``check_configs``)."""

    def __init__(self, bb):
        self.bb, self.dof, self.limits = bb, bb.dof, bb.limits
        self.metric_weights = bb.metric_weights

    def config_validity_checker(self, q):
        return self.bb.config_validity_checker(q)

    def edge_validity_checker(self, q1, q2):
        return self.bb.edge_validity_checker(q1, q2)

    def compute_distance(self, q1, q2):
        return self.bb.compute_distance(q1, q2)
