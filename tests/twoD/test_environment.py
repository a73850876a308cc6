"""MapEnvironment: the shipped maps, open and closed polygons, and every bad-map message."""

import itertools
import json
import re

import numpy as np
import pytest
import shapely

from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment, as_number, as_points, as_polygon, as_vector

RING = [
    [130, 80], [80, 80], [80, 220], [220, 220], [220, 80], [170, 80],
    [170, 100], [200, 100], [200, 200], [100, 200], [100, 100], [130, 100],
]  # fmt: skip


def write_map(tmp_path, **data):
    path = tmp_path / "map.json"
    path.write_text(json.dumps(data))
    return path


def good(**extra):
    data = {"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [RING]}
    data.update(extra)
    return data


def test_motion_planning_map():
    env = MapEnvironment(HERE / "map_mp.json")
    np.testing.assert_array_equal(env.xlimit, [0, 299])
    np.testing.assert_array_equal(env.ylimit, [0, 299])
    assert len(env.obstacle_vertices) == 1
    np.testing.assert_array_equal(env.obstacle_vertices[0], RING)
    assert env.obstacle_polygons[0].area == 140 * 140 - 100 * 100 - 40 * 20  # ring minus gap
    np.testing.assert_array_equal(env.start, [0.78, -0.78, 0.0, 0.0])
    np.testing.assert_array_equal(env.goal, [0.8, 0.8, 0.3, 0.5])
    assert env.inspection_points.shape == (0, 2)


def test_course_attributes_closed_lists_and_edges():
    env = MapEnvironment(HERE / "map_mp.json")
    assert env.xlimit == [0, 299] and env.ylimit == [0, 299]
    assert all(type(v) is int for v in env.xlimit + env.ylimit)
    (ring,) = env.obstacles
    assert ring == [*RING, RING[0]]  # closed: the first vertex repeated at the end
    edges = env.obstacles_edges[0]
    assert len(edges) == len(RING)
    for (a, b), line in zip(itertools.pairwise(ring), edges, strict=True):
        assert list(line.coords) == [tuple(a), tuple(b)]


def test_load_obstacles_replaces_or_refuses(tmp_path):
    env = MapEnvironment(write_map(tmp_path, **good()))
    revision = env.revision
    square = [[10, 10], [20, 10], [20, 20], [10, 20]]
    env.load_obstacles([square])
    assert env.obstacles == [[*square, square[0]]] and env.revision == revision + 1
    np.testing.assert_array_equal(env.obstacle_vertices[0], square)
    assert env.obstacle_polygons[0].area == 100
    with pytest.raises(ValueError, match=r"OBSTACLES\[1\] has vertex \(300, 10\) outside the map"):
        env.load_obstacles([square, [[290, 10], [300, 10], [295, 20]]])
    assert env.obstacles == [[*square, square[0]]]  # unchanged after a refused load


def test_inspection_map():
    env = MapEnvironment(HERE / "map_ip.json")
    np.testing.assert_array_equal(env.obstacle_vertices[0], RING)
    assert env.goal is None
    assert BuildingBlocks2D(env).config_validity_checker(env.start)
    pts = env.inspection_points
    assert pts.shape[0] >= 8 and pts.shape[1] == 2
    # Every inspection point lies on the ring's boundary.
    boundary = env.obstacle_polygons[0].boundary
    assert all(boundary.distance(shapely.Point(p)) == 0 for p in pts)


def test_open_and_closed_polygons_load_alike(tmp_path):
    open_env = MapEnvironment(write_map(tmp_path, **good()))
    closed_env = MapEnvironment(write_map(tmp_path, **good(OBSTACLES=[[*RING, RING[0]]])))
    np.testing.assert_array_equal(open_env.obstacle_vertices[0], closed_env.obstacle_vertices[0])
    assert len(closed_env.obstacle_vertices[0]) == 12


def test_repeated_vertices_are_dropped(tmp_path):
    square = [[10, 10], [20, 10], [20, 10], [20, 20], [10, 20], [10, 10], [10, 10]]
    env = MapEnvironment(write_map(tmp_path, **good(OBSTACLES=[square])))
    np.testing.assert_array_equal(
        env.obstacle_vertices[0], [[10, 10], [20, 10], [20, 20], [10, 20]]
    )


def test_extra_keys_are_kept(tmp_path):
    env = MapEnvironment(write_map(tmp_path, **good(BASE=[10, 10], L=50)))
    assert env.data["BASE"] == [10, 10] and env.data["L"] == 50


def test_missing_file(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(FileNotFoundError, match=re.escape(f"map file not found: {path}")):
        MapEnvironment(path)


def test_invalid_json_names_line_and_column(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{\n  "WIDTH": 300,\n  "HEIGHT": ,\n}')
    with pytest.raises(ValueError, match=r"invalid JSON at line 3, column 13"):
        MapEnvironment(path)


def test_not_an_object(tmp_path):
    path = tmp_path / "list.json"
    path.write_text("[1, 2]")
    with pytest.raises(ValueError, match="expected a JSON object"):
        MapEnvironment(path)


@pytest.mark.parametrize("key", ["WIDTH", "HEIGHT", "OBSTACLES"])
def test_missing_key(tmp_path, key):
    data = good()
    del data[key]
    with pytest.raises(ValueError, match=f"missing key {key}"):
        MapEnvironment(write_map(tmp_path, **data))


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("WIDTH", "300", r"WIDTH must be a finite number, got '300'"),
        ("HEIGHT", None, r"HEIGHT must be a finite number, got None"),
        ("WIDTH", True, r"WIDTH must be a finite number, got True"),
        ("WIDTH", -5, r"WIDTH must be positive, got -5"),
        ("HEIGHT", 1, r"WIDTH and HEIGHT must exceed 1"),
        ("WIDTH", 300.5, r"WIDTH must be a whole number of map units, got 300.5"),
        ("OBSTACLES", {"a": 1}, r"OBSTACLES must be a list of polygons"),
    ],
)
def test_bad_size_or_obstacle_list(tmp_path, key, value, message):
    with pytest.raises(ValueError, match=message):
        MapEnvironment(write_map(tmp_path, **good(**{key: value})))


def test_non_finite_width(tmp_path):
    path = tmp_path / "nan.json"
    path.write_text('{"WIDTH": NaN, "HEIGHT": 300, "OBSTACLES": []}')
    with pytest.raises(ValueError, match=r"WIDTH must be a finite number, got nan"):
        MapEnvironment(path)


@pytest.mark.parametrize(
    "obstacle, message",
    [
        ([[10, 10], [20, 20]], r"OBSTACLES\[0\] has 2 vertices; a polygon needs at least 3"),
        ([[10, 10], [20, 20], [10, 10]], r"OBSTACLES\[0\] has 2 vertices"),
        (
            [[10, 10], [20, 20], [20, 10], [10, 20]],
            r"OBSTACLES\[0\] is not a simple polygon \(Self-intersection",
        ),
        ([[10, 10], [20, 20], [30, 30]], r"OBSTACLES\[0\] is not a simple polygon"),
        ([[10, 10], [20, "x"], [10, 20]], r"OBSTACLES\[0\]\[1\] must be a list of numbers"),
        ([[10, 10], [20, 10, 5], [10, 20]], r"OBSTACLES\[0\]\[1\] must be 2 numbers"),
        ("square", r"OBSTACLES\[0\] must be a list of \[x, y\] points"),
        (
            [[10, 10], [350, 10], [10, 20]],
            r"OBSTACLES\[0\] has vertex \(350, 10\) outside the map \[0, 299\] x \[0, 299\]",
        ),
        ([[10, -1], [20, 10], [10, 20]], r"OBSTACLES\[0\] has vertex \(10, -1\) outside the map"),
    ],
)
def test_bad_obstacle(tmp_path, obstacle, message):
    with pytest.raises(ValueError, match=message):
        MapEnvironment(write_map(tmp_path, **good(OBSTACLES=[obstacle])))


def test_bad_obstacle_is_named_by_index(tmp_path):
    data = good(OBSTACLES=[RING, [[1, 1], [2, 2]]])
    with pytest.raises(ValueError, match=r"OBSTACLES\[1\] has 2 vertices"):
        MapEnvironment(write_map(tmp_path, **data))


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("START", [0.1, 0.2, 0.3], r"START must be 4 numbers, got \[0.1, 0.2, 0.3\]"),
        ("GOAL", [0, 0, 0, 0, 0], r"GOAL must be 4 numbers"),
        ("START", 0.5, r"START must be 4 numbers, got 0.5"),
        ("GOAL", [0, "a", 0, 0], r"GOAL must be a list of numbers"),
        ("INSPECTION_POINTS", [[1, 2], [3]], r"INSPECTION_POINTS\[1\] must be 2 numbers"),
        ("INSPECTION_POINTS", 7, r"INSPECTION_POINTS must be a list of \[x, y\] points"),
    ],
)
def test_bad_start_goal_points(tmp_path, key, value, message):
    with pytest.raises(ValueError, match=message):
        MapEnvironment(write_map(tmp_path, **good(**{key: value})))


@pytest.mark.parametrize("text", ["[0.1, NaN, 0, 0]", "[0.1, Infinity, 0, 0]", "[1e999, 0, 0, 0]"])
def test_non_finite_start(tmp_path, text):
    path = tmp_path / "m.json"
    path.write_text(f'{{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [], "START": {text}}}')
    with pytest.raises(ValueError, match=r"START must be finite"):
        MapEnvironment(path)


def test_messages_name_the_file(tmp_path):
    path = write_map(tmp_path, **good(WIDTH="wide"))
    with pytest.raises(ValueError, match=re.escape(str(path))):
        MapEnvironment(path)


def test_validators_directly():
    assert as_number(3, "L", positive=True) == 3.0
    with pytest.raises(ValueError, match="L must be positive, got 0"):
        as_number(0, "L", positive=True)
    np.testing.assert_array_equal(as_vector([1, 2], "BASE", 2), [1.0, 2.0])
    with pytest.raises(ValueError, match=r"BASE must be 2 numbers"):
        as_vector([[1, 2]], "BASE", 2)
    assert as_points([], "P").shape == (0, 2)
    assert as_polygon([[0, 0], [1, 0], [0, 1], [0, 0]], "T").shape == (3, 2)


def test_contains_points_boundary_included():
    env = MapEnvironment()
    inside = env.contains_points(np.array([[0, 0], [299, 299], [299.5, 10], [10, -1e-9]]))
    np.testing.assert_array_equal(inside, [True, True, False, False])


@pytest.mark.parametrize(
    "key, value",
    [("START", ["0.78", -0.78, 0, 0]), ("START", [True, 0, 0, 0]), ("GOAL", [0.8, 0.8, 0.3, "x"])],
)
def test_map_values_must_be_numbers_not_strings_or_bools(tmp_path, key, value):
    with pytest.raises(ValueError, match=f"{key} must be a list of numbers"):
        MapEnvironment(write_map(tmp_path, **good(**{key: value})))


@pytest.mark.parametrize("vertex", [["130", 80], [True, 80], [130, None]])
def test_obstacle_vertices_must_be_numbers(tmp_path, vertex):
    ring = [vertex, *RING[1:]]
    with pytest.raises(ValueError, match=r"OBSTACLES\[0\]\[0\] must be a list of numbers"):
        MapEnvironment(write_map(tmp_path, **good(OBSTACLES=[ring])))


def test_a_map_that_is_not_a_regular_file_is_refused(tmp_path):
    for path in ("/dev/zero", tmp_path):
        with pytest.raises(ValueError, match="is not a regular file"):
            MapEnvironment(path)
    deep = tmp_path / "deep.json"
    deep.write_text('{"WIDTH": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(ValueError, match="nested too deeply"):
        MapEnvironment(deep)
