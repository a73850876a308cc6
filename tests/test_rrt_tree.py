"""RRTTree (the RRT's tree, the course's interface): costs, parents and paths by hand, nearest
neighbours against brute-force loops, and the input it refuses."""

import math

import numpy as np
import pytest

from RRTTree import RRTTree
from tests.conftest import PointSpace


def loop_distance(w, a, b):
    """Reference metric, one configuration at a time."""
    return math.sqrt(sum(wi * (ai - bi) ** 2 for wi, ai, bi in zip(w, a, b, strict=True)))


# --- RRTTree ------------------------------------------------------------------------------------


def test_tree_costs_parents_and_path_by_hand():
    tree = RRTTree(PointSpace.square())
    assert tree.add_vertex([0, 0]) == 0
    assert tree.add_vertex([3, 4], parent_id=0, edge_cost=5.0) == 1
    assert tree.add_vertex([3, 6], parent_id=1, edge_cost=2.0) == 2
    assert tree.add_vertex([1, 0], parent_id=0, edge_cost=1.0) == 3
    np.testing.assert_array_equal(tree.parents, [-1, 0, 1, 0])
    np.testing.assert_array_equal(tree.costs, [0.0, 5.0, 7.0, 1.0])
    np.testing.assert_array_equal(tree.path_to(2), [[0, 0], [3, 4], [3, 6]])
    np.testing.assert_array_equal(tree.path_to(0), [[0, 0]])
    vid, conf, dist = tree.nearest([2.9, 5.8])
    assert vid == 2
    np.testing.assert_array_equal(conf, [3, 6])
    assert dist == pytest.approx(math.hypot(0.1, 0.2))


def test_tree_grows_past_its_capacity_and_keeps_every_vertex():
    rng = np.random.default_rng(1)
    configs = rng.uniform(0, 10, size=(100, 2))
    tree = RRTTree(PointSpace.square(), capacity=2)
    tree.add_vertex(configs[0])
    for i in range(1, 100):
        tree.add_vertex(configs[i], parent_id=i - 1, edge_cost=1.0)
    np.testing.assert_array_equal(tree.configs, configs)
    np.testing.assert_array_equal(tree.costs, np.arange(100.0))
    assert len(tree.path_to(99)) == 100


def test_nearest_matches_a_brute_force_loop_in_a_weighted_metric():
    rng = np.random.default_rng(2)
    bb = PointSpace.square(weights=(0.3, 2.5))
    tree = RRTTree(bb)
    vertices = rng.uniform(0, 10, size=(300, 2))
    tree.add_vertex(vertices[0])
    for v in vertices[1:]:
        tree.add_vertex(v, parent_id=0, edge_cost=0.0)
    for query in rng.uniform(0, 10, size=(1000, 2)):
        dists = [loop_distance(bb.metric_weights, v, query) for v in vertices]
        vid, conf, dist = tree.nearest(query)
        assert dists[vid] == pytest.approx(min(dists), abs=1e-12)
        assert dist == pytest.approx(dists[vid], abs=1e-12)
        np.testing.assert_array_equal(conf, vertices[vid])


def test_course_interface_reads_and_writes_the_same_arrays():
    bb = PointSpace.square(weights=(1.0, 4.0))
    tree = RRTTree(bb, task="mp")
    assert tree.get_root_id() == 0 and len(tree.vertices) == 0 and len(tree.edges) == 0
    root = tree.add_vertex(np.array([0.0, 0.0]))
    a = tree.add_vertex(np.array([3.0, 4.0]))  # the course's two steps: vertex, then edge
    tree.add_edge(root, a, edge_cost=5.0)
    b = tree.add_vertex(np.array([3.0, 6.0]))
    tree.add_edge(a, b, edge_cost=2.0)
    assert (root, a, b) == (0, 1, 2)
    assert dict(tree.edges) == {1: 0, 2: 1} and 0 not in tree.edges
    assert [tree.vertices[i].cost for i in tree.vertices] == [0.0, 5.0, 7.0]
    np.testing.assert_array_equal(tree.vertices[2].config, [3.0, 6.0])
    np.testing.assert_array_equal(tree.costs, [0.0, 5.0, 7.0])
    np.testing.assert_array_equal(tree.parents, [-1, 0, 1])
    states = tree.get_edges_as_states()
    assert len(states) == 2
    np.testing.assert_array_equal(states[1], [[3.0, 4.0], [3.0, 6.0]])
    # Rewiring as RRT* does: a new parent through edges[...] and a new cost through set_cost.
    tree.edges[b] = root
    tree.vertices[b].set_cost(math.sqrt(9 + 4 * 36))
    np.testing.assert_array_equal(tree.path_to(b), [[0.0, 0.0], [3.0, 6.0]])
    assert tree.costs[b] == pytest.approx(12.369, abs=1e-3)
    assert tree.is_goal_exists([3.0, 6.0]) and not tree.is_goal_exists([3.0, 6.5])
    assert tree.get_idx_for_config([3.0, 4.0]) == 1 and tree.get_idx_for_config([9, 9]) is None
    assert tree.get_vertex_for_config([3.0, 4.0]).cost == 5.0
    assert tree.get_vertex_for_config([9, 9]) is None
    vid, conf = tree.get_nearest_config([2.9, 4.2])
    assert vid == 1 and conf.tolist() == [3.0, 4.0]
    with pytest.raises(KeyError):
        tree.vertices[3]
    assert tree.edges.copy() == {1: 0, 2: 0} and isinstance(tree.edges.copy(), dict)
    # A vertex's config is the tree's row, as the course's vertex holds its array.
    tree.vertices[1].config = [3.0, 4.5]
    np.testing.assert_array_equal(tree.configs[1], [3.0, 4.5])
    with pytest.raises(ValueError, match="finite configuration"):
        tree.vertices[1].config = [np.nan, 1.0]


def test_k_nearest_matches_a_brute_force_loop():
    rng = np.random.default_rng(8)
    bb = PointSpace.square(weights=(0.3, 2.0))
    tree = RRTTree(bb)
    configs = rng.uniform(0, 10, (60, 2))
    for q in configs:
        tree.add_vertex(q)
    for query in rng.uniform(0, 10, (40, 2)):
        dists = [loop_distance(bb.metric_weights, query, v) for v in configs]
        for k in (1, 5, 60, 80):
            ids, confs = tree.get_k_nearest_neighbors(query, k)
            assert ids == sorted(range(60), key=lambda i: (dists[i], i))[:k]
            np.testing.assert_array_equal(np.array(confs), configs[ids])
        vid, conf = tree.get_nearest_config(query)
        assert vid == int(np.argmin(dists)) and np.array_equal(conf, configs[vid])


def test_tree_rejects_bad_input():
    tree = RRTTree(PointSpace.square())
    with pytest.raises(ValueError, match="empty"):
        tree.nearest([1, 1])
    with pytest.raises(ValueError, match="its own parent"):
        tree.add_vertex([0, 0], parent_id=0)  # the root has no parent to attach to
    assert len(tree) == 0
    tree.add_vertex([0, 0])
    with pytest.raises(ValueError, match="existing vertex id"):
        tree.add_vertex([1, 1], parent_id=5)
    assert len(tree) == 1  # a refused vertex is not added
    with pytest.raises(ValueError, match="non-negative"):
        tree.add_vertex([1, 1], parent_id=0, edge_cost=-1.0)
    with pytest.raises(ValueError, match="shape"):
        tree.add_vertex([1, 1, 1], parent_id=0)
    with pytest.raises(ValueError, match="finite"):
        tree.add_vertex([np.nan, 1], parent_id=0)
    with pytest.raises(ValueError, match="shape"):
        tree.nearest([1, 1, 1])
    with pytest.raises(ValueError, match="its own parent"):
        tree.add_edge(0, 0)
    with pytest.raises(ValueError, match="task"):
        RRTTree(PointSpace.square(), task="xx")
    with pytest.raises(ValueError, match="metric_weights"):
        RRTTree(PointSpace.square(weights=(1.0, 0.0)))


@pytest.mark.parametrize(
    "config",
    [["1", "2"], [True, 1.0], np.array([True, False]), "12", None, {"a": 1}, [[1, 2], [3]]],
)
def test_tree_refuses_configurations_that_are_not_numbers(config):
    tree = RRTTree(PointSpace.square())
    with pytest.raises(ValueError, match="configuration"):
        tree.add_vertex(config)
    assert len(tree) == 0
    tree.add_vertex([1.0, 2.0])
    with pytest.raises(ValueError, match="configuration"):
        tree.nearest(config)
    assert len(tree) == 1


def test_tree_takes_a_column_or_a_row_of_numbers():
    tree = RRTTree(PointSpace.square())
    tree.add_vertex(np.array([[1], [2]]))
    tree.add_vertex(np.array([[3.0, 4.0]]))
    np.testing.assert_array_equal(tree.configs, [[1.0, 2.0], [3.0, 4.0]])


@pytest.mark.parametrize("bb", [None, 3, "bb", PointSpace.square().metric_weights])
def test_tree_needs_building_blocks_with_a_distance(bb):
    with pytest.raises(ValueError, match="bb must be building blocks with compute_distance"):
        RRTTree(bb)


def test_tree_refuses_parent_cycles_and_ids_that_are_not_integers():
    tree = RRTTree(PointSpace.square())
    for q in ([0, 0], [1, 0], [2, 0], [3, 0]):
        tree.add_vertex(q)
    tree.add_edge(0, 1, 1.0)
    tree.add_edge(1, 2, 1.0)
    tree.add_edge(2, 3, 1.0)
    with pytest.raises(ValueError, match="ancestor"):
        tree.add_edge(3, 0)  # 0 -> 1 -> 2 -> 3 -> 0
    with pytest.raises(ValueError, match="ancestor"):
        tree.add_edge(3, 1)
    with pytest.raises(ValueError, match="ancestor"):
        tree.edges[1] = 2  # the course's dict form is checked alike
    np.testing.assert_array_equal(tree.parents, [-1, 0, 1, 2])
    np.testing.assert_array_equal(tree.costs, [0.0, 1.0, 2.0, 3.0])
    assert len(tree.path_to(3)) == 4
    for sid, eid in (("0", 1), (0, "1"), (0.0, 1), (True, 1), (0, None)):
        with pytest.raises(ValueError, match="vertex id must be an integer"):
            tree.add_edge(sid, eid)
    for cost in ("1", None, float("nan"), -1.0):
        with pytest.raises(ValueError, match="edge_cost must be a non-negative number"):
            tree.add_edge(0, 3, cost)
    with pytest.raises(ValueError, match="cost must be a non-negative number"):
        tree.vertices[2].set_cost("2")
    tree.add_edge(0, 3, 0.5)  # a rewiring that keeps the tree a tree
    np.testing.assert_array_equal(tree.parents, [-1, 0, 1, 0])
