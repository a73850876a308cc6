"""Tethered robot: G_h and queries vs hand values, networkx over placements, and map errors."""

import json
import math
import re

import networkx as nx
import numpy as np
import pytest
import shapely

from twoD.homotopy import reduce_word, segment_free, segment_word
from twoD.tether import HERE, TetherPlanner, load_tether_map, planner_for

RECT = np.array([[0, 0], [4, 0], [4, 2], [0, 2]], dtype=float)
TRIANGLE = np.array([[6, -1], [9, 0], [7, 3]], dtype=float)
R2, R5 = math.sqrt(2), math.sqrt(5)


# --- hand-computed single-rectangle cases -------------------------------------------------------


def lengths_by_word(planner, point):
    return {k.word: k.length for k in planner.classes_at(point)}


def test_target_behind_rectangle_over_the_top_only_between_the_wrap_lengths():
    base, target = (-1, 1.5), (5, 1)
    over = math.sqrt(1.25) + 4 + R2  # (-1, 1.5) -> (0, 2) -> (4, 2) -> (5, 1)
    under = math.sqrt(3.25) + 4 + R2  # (-1, 1.5) -> (0, 0) -> (4, 0) -> (5, 1)
    assert lengths_by_word(TetherPlanner([RECT], base, over - 0.05), target) == {}
    only = lengths_by_word(TetherPlanner([RECT], base, 0.5 * (over + under)), target)
    assert only.keys() == {(1,)} and only[(1,)] == pytest.approx(over)
    both = lengths_by_word(TetherPlanner([RECT], base, under + 0.05), target)
    assert both == pytest.approx({(1,): over, (): under})
    cable = TetherPlanner([RECT], base, 7.0).classes_at(target)[0].cable
    np.testing.assert_allclose(cable, [base, (0, 2), (4, 2), target])


def test_classes_near_the_base_grow_one_three_five():
    base, point = (-1, 1), (-2, 1)
    loop = R2 + 4 + 2 + 4 + R5  # once around, clockwise or counter-clockwise (symmetric)
    counts = [len(TetherPlanner([RECT], base, L).classes_at(point)) for L in (13, 14, 26)]
    assert counts == [1, 3, 5]
    found = lengths_by_word(TetherPlanner([RECT], base, 26), point)
    assert found == pytest.approx(
        {(): 1.0, (1,): loop, (-1,): loop, (1, 1): loop + 12, (-1, -1): loop + 12}
    )


def test_query_retracts_the_cable_when_the_short_way_needs_too_much_cable():
    base, p_s, p_t = (-1, 1), (5, 1), (0.5, -1)
    planner = TetherPlanner([RECT], base, 10.0)
    result = planner.query(p_s, p_t, [1])
    assert result.start.length == pytest.approx(4 + 2 * R2)
    # back over the top to (0, 2), down the left side, then to p_t
    assert result.length == pytest.approx(R2 + 4 + 2 + math.sqrt(1.25))
    np.testing.assert_allclose(result.path, [p_s, (4, 2), (0, 2), (0, 0), p_t])
    assert result.retract == 2 and result.target_word == ()
    assert result.target.length == pytest.approx(2.5)
    # with more cable the robot goes round the bottom-right corner instead, keeping its wrap
    wide = TetherPlanner([RECT], base, 12.0).query(p_s, p_t, (1,))
    assert wide.length == pytest.approx(R2 + math.sqrt(13.25))
    assert wide.target_word == (1,) and wide.retract == 0
    assert wide.target.length == pytest.approx(R2 + 4 + 2 + math.sqrt(13.25))


def test_query_to_the_start_point_stays_put():
    result = TetherPlanner([RECT], (-1, 1), 10.0).query((5, 1), (5, 1), (1, -1, 1))
    assert result.length == 0 and result.target_word == (1,)
    assert result.target.length == pytest.approx(4 + 2 * R2)


def test_free_plane_without_obstacles_is_a_straight_motion():
    result = TetherPlanner([], (0, 0), 10.0).query((3, 4), (6, 8), ())
    assert result.reachable and result.target_word == ()
    assert result.length == pytest.approx(5.0)
    np.testing.assert_allclose(result.path, [[3, 4], [6, 8]])
    assert result.target.length == pytest.approx(10.0)


def test_unreachable_target_is_reported_with_L():
    result = TetherPlanner([RECT], (-1, 1), 6.0).query((-1, 2), (8, 1), ())
    assert not result.reachable and result.path is None and math.isinf(result.length)
    assert "unreachable with L = 6" in result.reason


# --- the constraint along motions and collision freedom ----------------------------------------


def check_motion(planner, result):
    for a, b in zip(result.path[:-1], result.path[1:], strict=True):
        line = shapely.LineString([a, b])
        assert not any(line.relate_pattern(p, "T********") for p in planner.polygons)
    samples = planner.cables_along(result.path, result.start.word, samples=150)
    lengths = [c.length for _, _, c in samples]
    assert len(lengths) >= 150 and max(lengths) <= planner.L + 1e-9
    assert samples[-1][1] == result.target_word
    assert lengths[-1] == pytest.approx(result.target.length)


@pytest.mark.parametrize("name", ["map_tether.json", "map_tether_many.json"])
def test_map_queries_keep_the_cable_within_L(name):
    tmap = load_tether_map(HERE / name)
    planner = planner_for(tmap)
    result = planner.query(tmap.p_s, tmap.p_t, tmap.w_s)
    assert result.reachable
    check_motion(planner, result)


def test_random_queries_keep_the_cable_within_L():
    tmap = load_tether_map()
    planner = planner_for(tmap)
    rng = np.random.default_rng(3)
    done = 0
    while done < 12:
        p_s, p_t = rng.uniform(0, 100, (2, 2))
        if any(p.contains(shapely.Point(q)) for p in planner.polygons for q in (p_s, p_t)):
            continue
        classes = planner.classes_at(p_s)
        if not classes:
            continue
        result = planner.query(p_s, p_t, classes[rng.integers(len(classes))].word)
        if result.reachable:
            check_motion(planner, result)
            done += 1


# --- brute force: Dijkstra on a lifted graph built by networkx ----------------------------------


def lifted_graph(planner, max_word, extra=()):
    """(vertex, word) graph over visibility edges, words up to ``max_word`` letters, by BFS."""
    pts = [*planner.vertices, *extra]
    near = {v: [] for v in range(len(pts))}
    for u in range(len(pts)):
        for v in range(u + 1, len(pts)):
            if segment_free(pts[u], pts[v], planner.polygons):
                d, c = (
                    float(np.linalg.norm(pts[v] - pts[u])),
                    segment_word(pts[u], pts[v], planner.refs),
                )
                near[u].append((v, d, c))
                near[v].append((u, d, tuple(-x for x in reversed(c))))
    graph = nx.Graph()
    frontier = [(planner.base_index, ())]
    seen = set(frontier)
    while frontier:
        nxt = []
        for v, w in frontier:
            for u, d, c in near[v]:
                word = reduce_word(w + c)
                if len(word) <= max_word:
                    graph.add_edge((v, w), (u, word), weight=d)
                    if (u, word) not in seen:
                        seen.add((u, word))
                        nxt.append((u, word))
        frontier = nxt
    return graph


SMALL = ([RECT, TRIANGLE], (-1.0, 1.0), 30.0)


def test_gh_equals_networkx_dijkstra_on_the_lifted_graph():
    obstacles, base, L = SMALL
    planner = TetherPlanner(obstacles, base, L)
    graph = lifted_graph(planner, max_word=6)
    dist = nx.single_source_dijkstra_path_length(graph, (planner.base_index, ()), cutoff=L)
    # truncation at 6 letters cannot matter: every node within L has at most 6 - 2 - 1 letters
    assert max(len(w) for _, w in dist) <= 3
    assert dist.keys() == planner.g.keys()
    assert dist == pytest.approx(planner.g)
    assert len(dist) > 100


@pytest.mark.parametrize(
    "p_s, p_t, refs",
    [
        ((10, 1), (3, -2), None),
        ((5, 4), (-2, -1), None),
        ((1.5, 3.0), (8.0, 4.0), [(1.5, 1.0), (7.0, 0.5)]),  # p_s on the line of ray 1
    ],
)
def test_query_equals_networkx_over_placements(p_s, p_t, refs):
    obstacles, base, L = SMALL
    planner = TetherPlanner(obstacles, base, L, refs=refs)
    S, T = len(planner.vertices), len(planner.vertices) + 1
    graph = lifted_graph(planner, max_word=7, extra=[np.array(p_s), np.array(p_t)])
    to_base = nx.single_source_dijkstra_path_length(graph, (planner.base_index, ()), cutoff=L)
    assert max(len(w) for _, w in to_base) <= 7 - 2 - 1
    admissible = graph.subgraph(to_base)  # placements whose cable is <= L
    for start in planner.classes_at(p_s)[:4]:
        result = planner.query(p_s, p_t, start.word)
        assert to_base[(S, start.word)] == pytest.approx(start.length)
        travel = nx.single_source_dijkstra_path_length(admissible, (S, start.word))
        targets = {k: d for k, d in travel.items() if k[0] == T}
        assert result.reachable == bool(targets)
        best = min(targets, key=targets.get)
        assert result.length == pytest.approx(targets[best])
        assert to_base[(T, result.target_word)] <= L


def test_classes_do_not_depend_on_the_choice_of_rays():
    obstacles, base, L = SMALL
    one = TetherPlanner(obstacles, base, L)
    other = TetherPlanner(obstacles, base, L, refs=[(0.5, 1.9), (8.0, -0.3)])
    assert not np.allclose(one.refs, other.refs)
    for point in [(5, 1), (-2, 3), (10, 4), (2, -3), (7, 5)]:
        a = sorted(k.length for k in one.classes_at(point))
        b = sorted(k.length for k in other.classes_at(point))
        assert len(a) > 2 and a == pytest.approx(b)


# --- errors -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, message",
    [
        (([RECT], (1, 1), 5.0), "base = (1, 1) lies inside obstacle 0"),
        (([RECT], (-1, 1), 0.0), "L must be positive"),
        (([RECT, RECT + 1], (-1, 1), 5.0), "obstacles 0 and 1 intersect"),
        (([RECT], (-1, 1), 5.0, [(9, 9)]), "refs[0]"),
    ],
)
def test_planner_errors(args, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        TetherPlanner(*args)


@pytest.mark.parametrize(
    "query, message",
    [
        (((2, 1), (5, 1), ()), "p_s = (2, 1) lies inside obstacle 0"),
        (((-1, 2), (3, 1), ()), "p_t = (3, 1) lies inside obstacle 0"),
        (((-1, 2), (5, 1), (1, 1)), "w_s = [1, 1] is not admissible"),
        (((-1, 2), (5, 1), (2,)), "letter 2"),
        (((-1, 2), (5, 1), (0,)), "each letter of w_s must be a nonzero integer"),
        (((-1, 2), (5, 1), (True,)), "each letter of w_s must be a nonzero integer"),
    ],
)
def test_query_errors(query, message):
    planner = TetherPlanner([RECT], (-1, 1), 10.0)
    with pytest.raises(ValueError, match=re.escape(message)):
        planner.query(*query)


def write_map(tmp_path, **changes):
    data = json.loads((HERE / "map_tether.json").read_text())
    data.update(changes)
    for key, value in changes.items():
        if value is None:
            del data[key]
    path = tmp_path / "map.json"
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"BASE": None}, "missing key BASE"),
        ({"L": -3}, "L must be positive"),
        ({"BASE": [200, 5]}, "BASE (200, 5) is outside the map"),
        ({"QUERY": {"START": [1, 2]}}, "QUERY must be an object"),
        ({"QUERY": {"START": [1, 2], "TARGET": [3], "START_WORD": []}}, "QUERY.START/TARGET"),
        ({"QUERY": {"START": [1, 2], "TARGET": [3, 4], "START_WORD": [9]}}, "START_WORD"),
    ],
)
def test_map_errors(tmp_path, changes, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        load_tether_map(write_map(tmp_path, **changes))


def test_cables_along_needs_a_path_and_cable_lengths_may_be_numpy_integers():
    planner = TetherPlanner([RECT], (-1, 1), np.int64(10))
    assert planner.L == 10.0
    for path in ([], [[-1, 2]], [[-1, 2], [np.nan, 1]]):
        with pytest.raises(ValueError, match="path must be"):
            planner.cables_along(path, ())
    with pytest.raises(ValueError, match="samples must be a positive integer"):
        planner.cables_along([[-1, 2], [-1, 3]], (), samples=0)
    with pytest.raises(ValueError, match="L must be a finite number"):
        TetherPlanner([RECT], (-1, 1), "10")


def test_a_growing_g_h_is_bounded():
    planner = TetherPlanner([RECT], (-1, 1), 60.0, max_nodes=None)
    size = planner.n_gh_nodes
    assert TetherPlanner([RECT], (-1, 1), 60.0, max_nodes=size).n_gh_nodes == size
    with pytest.raises(ValueError, match=f"would exceed {size - 1:,} nodes"):
        TetherPlanner([RECT], (-1, 1), 60.0, max_nodes=size - 1)
