"""What the end effector inspects, against a slow reference written as the course writes it.

The reference takes one configuration and one point at a time: forward kinematics by the chain of
relative angles, the course's arccos angle of a vector, its field-of-view test on the range
[heading - fov/2, heading + fov/2] with both ends wrapped, and shapely's ``crosses`` of the
segment to the end effector with every obstacle edge (``obstacles_edges``). The batch code must
agree on thousands of random configurations, on the inspection map and on random maps with
obstacles and points in general position.
"""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point

from twoD import inspection
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment

LINKS = np.array([80.0, 70.0, 40.0, 40.0])
FOV, VIS = math.pi / 3, 60.0


def wrap(angle):
    """An angle wrapped to [-pi, pi] by one turn, as the course's compute_link_angle does."""
    if angle > math.pi:
        return angle - 2 * math.pi
    if angle < -math.pi:
        return angle + 2 * math.pi
    return angle


def course_angle(vec):
    vec = vec / np.linalg.norm(vec)
    return math.acos(vec[0]) if vec[1] > 0 else -math.acos(vec[0])


def course_in_range(angle, ee_range):
    if abs((ee_range[1] - FOV) - ee_range[0]) < 1e-5:
        return not (angle < ee_range.min() or angle > ee_range.max())
    return not (ee_range.min() < angle < ee_range.max())


def reference_inspected(q, points, obstacles_edges):
    """The points (rows of ``points``) one configuration q inspects, slowly, and the number of
    points in reach and view but hidden by an obstacle edge."""
    theta = np.cumsum(q)
    ee = np.sum(LINKS[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=1), axis=0)
    heading = float(theta[0])
    for t in np.diff(theta):
        heading = wrap(heading + t)
    ee_range = np.array([wrap(heading - FOV / 2), wrap(heading + FOV / 2)])
    seen, hidden = [], 0
    for p in points:
        rel = p - ee
        if np.linalg.norm(rel) > VIS or not course_in_range(course_angle(rel), ee_range):
            continue
        segment = LineString([Point(*ee), Point(*p)])
        if any(segment.crosses(edge) for edges in obstacles_edges for edge in edges):
            hidden += 1
        else:
            seen.append(p)
    return np.array(seen).reshape(-1, 2), hidden


def agree(bb, configs):
    """Batch answers equal the reference, configuration by configuration; returns the numbers
    of points seen and of points hidden over all configurations."""
    env = bb.env
    batch = bb.get_inspected_points(configs)
    seen = hidden = 0
    for q, got in zip(configs, batch, strict=True):
        want, behind = reference_inspected(q, env.inspection_points, env.obstacles_edges)
        assert np.array_equal(got, want), q
        seen, hidden = seen + len(want), hidden + behind
    return seen, hidden


def test_inspection_map_against_the_reference():
    env = MapEnvironment(HERE / "map_ip.json", task="ip")
    bb = BuildingBlocks2D(env)
    rng = np.random.default_rng(0)
    uniform = rng.uniform(-np.pi, np.pi, (3000, 4))
    # End effectors placed near the ring (under it, in its hollow), so that many points are
    # within reach and the walls hide some: the arm's first three links random, the last
    # turned towards a random inspection point, give or take the field of view.
    near = rng.uniform(-np.pi, np.pi, (3000, 4))
    theta = np.cumsum(near[:, :3], axis=1)
    wrist = np.stack([np.cos(theta) @ LINKS[:3], np.sin(theta) @ LINKS[:3]], axis=1)
    target = env.inspection_points[rng.integers(0, len(env.inspection_points), len(near))]
    aim = np.arctan2(*(target - wrist).T[::-1]) + rng.uniform(-0.7, 0.7, len(near))
    near[:, 3] = aim - theta[:, 2]
    seen, hidden = agree(bb, np.vstack([uniform, near]))
    assert seen > 500 and hidden > 200  # not a comparison of empty answers


def test_random_maps_in_general_position_against_the_reference():
    rng = np.random.default_rng(1)
    for _ in range(3):
        centres = rng.uniform(40, 260, (12, 2))
        triangles = [
            (c + rng.uniform(-25, 25, (3, 2))).clip(0, 299).round(3).tolist() for c in centres
        ]
        triangles = [t for t in triangles if shapely.Polygon(t).area > 25]
        points = rng.uniform(0, 299, (150, 2)).round(3).tolist()
        env = MapEnvironment.from_fields([0, 299], [0, 299], triangles, points)
        bb = BuildingBlocks2D(env)
        seen, hidden = agree(bb, rng.uniform(-np.pi, np.pi, (1500, 4)))
        assert seen > 300 and hidden > 30


@pytest.mark.parametrize(
    "a, b, crosses",
    [
        ((0, -1), (0, 1), True),  # proper crossing of the edge (-1, 0)-(1, 0)
        ((0, 1), (0, 0), False),  # ends on the edge's interior: touching
        ((0, 1), (0, 0.5), False),  # short of it
        ((-1, 1), (-1, -1), False),  # through the edge's end point (a vertex)
        ((-2, 0), (0.5, 0), False),  # along the edge: collinear overlap
        ((2, 1), (2, -1), False),  # beyond the edge's end
    ],
)
def test_crossings_by_hand(a, b, crosses):
    edge = np.array([[[-1.0, 0.0], [1.0, 0.0]]])
    got = inspection.crossings(np.array([a], float), np.array([b], float), edge, 0.0)
    assert got.tolist() == [crosses]
    assert LineString([a, b]).crosses(LineString(edge[0])) is crosses


def test_angles_in_range_is_the_course_test_on_its_ranges():
    rng = np.random.default_rng(2)
    headings = rng.uniform(-np.pi, np.pi, 4000)
    angles = rng.uniform(-np.pi, np.pi, 4000)
    starts = np.array([wrap(h - FOV / 2) for h in headings])
    ends = np.array([wrap(h + FOV / 2) for h in headings])
    got = inspection.angles_in_range(angles, starts, ends)
    want = [
        course_in_range(a, np.array([s, e])) for a, s, e in zip(angles, starts, ends, strict=True)
    ]
    assert got.tolist() == want
    assert 0.1 < got.mean() < 0.25  # fov / (2 pi) = 1/6 of them


def test_vector_angles_are_the_course_angles():
    rng = np.random.default_rng(3)
    vecs = rng.normal(size=(5000, 2))
    vecs[:10, 1] = 0.0  # on the x axis: the course gives -0 and -pi
    got = inspection.vector_angles(vecs)
    want = np.array([course_angle(v) for v in vecs])
    assert np.allclose(got, want, atol=1e-12, rtol=0)
    assert np.all((got >= -np.pi) & (got < np.pi))
    with pytest.raises(ValueError, match="zero vector"):
        inspection.vector_angles([[0.0, 0.0]])


def test_union_and_coverage_against_sets():
    rng = np.random.default_rng(4)
    grid = rng.integers(0, 6, (40, 2)).astype(float)
    pool = np.unique(grid, axis=0)
    for _ in range(50):
        a = pool[rng.integers(0, len(pool), rng.integers(0, 8))]
        b = pool[rng.integers(0, len(pool), rng.integers(0, 8))]
        union = inspection.union_of_points(a, b)
        assert {tuple(p) for p in union} == {tuple(p) for p in a} | {tuple(p) for p in b}
        assert len(union) == len({tuple(p) for p in union})
        assert inspection.coverage(union, pool) == pytest.approx(len(union) / len(pool))
    with pytest.raises(ValueError, match="no inspection points"):
        inspection.coverage([], np.zeros((0, 2)))
    with pytest.raises(ValueError, match="list of"):
        inspection.union_of_points([[1, 2, 3]], [])
