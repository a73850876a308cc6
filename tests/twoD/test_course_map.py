"""CourseMap: a map object with the course's public attributes only, read as this package's map."""

from types import SimpleNamespace

import numpy as np
import pytest
from shapely.geometry import LineString

from twoD.building_blocks import BuildingBlocks2D
from twoD.course_map import CourseMap, as_map
from twoD.environment import HERE, MapEnvironment

RING = MapEnvironment(HERE / "map_mp.json").obstacles
SQUARE = [[10, 10], [20, 10], [20, 20], [10, 20], [10, 10]]


def course_map(obstacles=RING, **extra):
    """A course-style map: xlimit, ylimit, closed obstacles and their LineString edges."""
    obstacles = [[list(p) for p in poly] for poly in obstacles]
    edges = [[LineString([a, b]) for a, b in zip(p[:-1], p[1:], strict=True)] for p in obstacles]
    fields = {"xlimit": [0, 299], "ylimit": [0, 299], "obstacles": obstacles}
    return SimpleNamespace(**fields, obstacles_edges=edges, **extra)


def test_ours_pass_through_theirs_are_read_through_the_view():
    ours = MapEnvironment(HERE / "map_mp.json")
    assert as_map(ours) is ours
    theirs = course_map()
    view = as_map(theirs)
    assert isinstance(view, CourseMap) and view.source is theirs
    np.testing.assert_array_equal(view.obstacle_vertices[0], ours.obstacle_vertices[0])
    assert view.obstacle_polygons[0].equals(ours.obstacle_polygons[0])
    assert view.obstacles is theirs.obstacles and view.obstacles_edges is theirs.obstacles_edges
    assert view.xlimit == [0, 299] and view.inspection_points.shape == (0, 2)
    points = np.array([[0, 0], [299, 299], [-0.5, 3], [3, 300]])
    assert view.contains_points(points).tolist() == ours.contains_points(points).tolist()


def test_a_changed_source_is_read_again():
    theirs = course_map()
    view = CourseMap(theirs)
    first = view.revision
    assert view.revision == first  # unchanged: not derived again
    theirs.obstacles = [SQUARE]  # replaced, as the course's load_obstacles does
    assert view.revision == first + 1
    np.testing.assert_array_equal(view.obstacle_vertices[0], SQUARE[:-1])
    theirs.obstacles[0][2] = [25, 25]  # changed in place
    assert view.revision == first + 2
    np.testing.assert_array_equal(view.obstacle_vertices[0][2], [25, 25])
    theirs.inspection_points = np.array([[5.0, 5.0]])
    assert view.revision == first + 3 and view.inspection_points.tolist() == [[5.0, 5.0]]


def test_building_blocks_follow_the_source():
    start = np.array([0.78, -0.78, 0.0, 0.0])
    theirs = course_map()
    bb = BuildingBlocks2D(theirs)
    assert bb.config_validity_checker(start) is True
    # A square across the start's links 2-4 (y = 56.2 from x = 56.9 to 206.9).
    theirs.obstacles = [[[150, 40], [160, 40], [160, 70], [150, 70], [150, 40]]]
    assert bb.config_validity_checker(start) is False


@pytest.mark.parametrize(
    "change, message",
    [
        ({"xlimit": None}, "xlimit must be a list of numbers, got None"),
        ({"xlimit": [0, 1, 2]}, "xlimit must be 2 numbers"),
        ({"ylimit": [10, 5]}, "ylimit must be \\[low, high\\] with low < high"),
        ({"xlimit": ["0", "299"]}, "xlimit must be a list of numbers"),
        ({"obstacles": [[[290, 10], [310, 10], [300, 20]]]}, "has vertex \\(310, 10\\) outside"),
        ({"obstacles": [[[0, 0], [1, 1]]]}, "a polygon needs at least 3"),
        ({"obstacles": "ring"}, "obstacles must be a list"),
        ({"inspection_points": [[1, "a"]]}, "inspection_points"),
    ],
)
def test_bad_fields_are_refused_with_their_names(change, message):
    theirs = course_map()
    for key, value in change.items():
        setattr(theirs, key, value)
    with pytest.raises(ValueError, match=message):
        CourseMap(theirs)


@pytest.mark.parametrize("bad", [None, 3, "map.json", SimpleNamespace(xlimit=[0, 1])])
def test_not_a_map(bad):
    with pytest.raises(ValueError, match="env must be a MapEnvironment"):
        BuildingBlocks2D(bad)
