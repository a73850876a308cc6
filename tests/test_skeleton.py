"""The course skeleton's interface, driven the way the course's drivers and graders call it.

Every test calls the package with the skeleton's names and keyword arguments
(shared/facts/skeleton_api.md) and checks the attributes, types and kinds of answers the
skeleton gives: Python int lists, closed polygons, shapely LineStrings, dicts keyed by link,
numpy matrices, lists of configurations. Known answers are worked out by hand (or by an
independent re-implementation of the course's formulas in this file), never read back from
the package. Headless: figures go to files in pytest's tmp_path only.
"""

import matplotlib

matplotlib.use("Agg")

import inspect  # noqa: E402
import itertools  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import os  # noqa: E402
import re  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from shapely.geometry import LineString, Point  # noqa: E402

from RRTTree import RRTTree  # noqa: E402
from tests.conftest import PointSpace  # noqa: E402
from tests.threeD import course_fakes  # noqa: E402
from threeD.building_blocks import BuildingBlocks3D  # noqa: E402
from threeD.environment import Environment  # noqa: E402
from threeD.kinematics import Transform, UR5e_PARAMS  # noqa: E402
from twoD.building_blocks import BuildingBlocks2D  # noqa: E402
from twoD.environment import MapEnvironment  # noqa: E402
from twoD.prm import PRMController  # noqa: E402

# The course's inverse kinematics exchanges np.matrix objects; numpy's notice about them is
# not something the course's callers can act on.
pytestmark = pytest.mark.filterwarnings("ignore:the matrix subclass:PendingDeprecationWarning")

REPO = Path(__file__).resolve().parent.parent
MAP_MP = REPO / "twoD" / "map_mp.json"
PI = math.pi

# --- the planar arm (robot2d.md) ------------------------------------------------------------
START = np.array([0.78, -0.78, 0.0, 0.0])
GOAL = np.array([0.8, 0.8, 0.3, 0.5])
# Links 1 and 3 cross (checked by hand in test_self_colliding_configuration_by_geometry);
# every joint inside the map and far from the ring obstacle (x < 80): only a self-collision.
SELF_COLLIDING = np.array([0.78, 3.04, 2.16, 1.0])
LINKS_2D = np.array([80.0, 70.0, 40.0, 40.0])
RING = [
    [130, 80],
    [80, 80],
    [80, 220],
    [220, 220],
    [220, 80],
    [170, 80],
    [170, 100],
    [200, 100],
    [200, 200],
    [100, 200],
    [100, 100],
    [130, 100],
]
K_RULES = ("5", "10", "logn", "10logn", "n/10")

# --- the UR5e (ur5e.md) -----------------------------------------------------------------------
UR_LINKS, UR_DH = course_fakes.LINKS, course_fakes.DH


def ur_geometry(tool_length=0.135):
    """The facts' segment table with the tool (wrist 3's segment) ``tool_length`` metres long."""
    return [*course_fakes.GEOMETRY[:-1], ("wrist_3_link", (0, 0, tool_length), "z")]


MIN_RADIUS = course_fakes.MIN_RADIUS
LINK_COLOURS = {
    "shoulder_link": "gray",
    "upper_arm_link": "yellow",
    "forearm_link": "green",
    "wrist_1_link": "purple",
    "wrist_2_link": "black",
    "wrist_3_link": "blue",
}
SELF_PAIRS_3D = {frozenset(p) for p in course_fakes.SELF_PAIRS}
WEIGHTS_3D = np.array([0.4, 0.3, 0.2, 0.1, 0.07, 0.05])
CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])  # spec 5.2.4
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])
MIDPOINT = np.deg2rad([50, -81, 95.5, -105, -90, -10])  # halfway, against env 1's wall


# --- helpers ----------------------------------------------------------------------------------


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def bb2d():
    return BuildingBlocks2D(MapEnvironment(json_file=str(MAP_MP)))


@pytest.fixture(scope="module")
def ur():
    params = UR5e_PARAMS(inflation_factor=1.0, tool_lenght=0.135)
    return params, Transform(ur_params=params)


@pytest.fixture(scope="module")
def bb3d(ur):
    params, transform = ur
    return BuildingBlocks3D(
        transform=transform,
        ur_params=params,
        env=Environment(env_idx=1),
        resolution=0.1,
        p_bias=0.05,
    )


def hand_fk_2d(q):
    """(4, 2) link ends of the planar arm, by the chain of relative angles."""
    angles = np.cumsum(q)
    steps = LINKS_2D[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return np.cumsum(steps, axis=0)


class CourseMapEnvironment:
    """The course's own MapEnvironment, written as the course writes it: the public attributes
    xlimit, ylimit, obstacles (closed lists), obstacles_edges (LineStrings) and, for the
    inspection task, inspection_points; nothing of this package."""

    def __init__(self, json_file, task="mp"):
        with open(json_file) as f:
            json_dict = json.load(f)
        self.xlimit = [0, json_dict["WIDTH"] - 1]
        self.ylimit = [0, json_dict["HEIGHT"] - 1]
        self.load_obstacles(obstacles=json_dict["OBSTACLES"])
        if task == "ip":
            self.inspection_points = np.array(json_dict["INSPECTION_POINTS"])

    def load_obstacles(self, obstacles):
        self.obstacles, self.obstacles_edges = [], []
        for obstacle in obstacles:
            outside = [
                x[0] < self.xlimit[0]
                or x[0] > self.xlimit[1]
                or x[1] < self.ylimit[0]
                or x[1] > self.ylimit[1]
                for x in obstacle
            ]
            if any(outside):
                raise ValueError("An obstacle coincides with the maps boundaries!")
            if obstacle[0] != obstacle[-1]:
                obstacle.append(obstacle[0])
            self.obstacles_edges.append(
                [
                    LineString([Point(x[0], x[1]), Point(y[0], y[1])])
                    for x, y in zip(obstacle[:-1], obstacle[1:], strict=True)
                ]
            )
            self.obstacles.append(obstacle)


def segments_cross(p1, p2, p3, p4):
    """True when segments p1-p2 and p3-p4 cross properly (strict orientation test)."""

    def orient(a, b, c):
        return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    return (orient(p1, p2, p3) * orient(p1, p2, p4) < 0) and (
        orient(p3, p4, p1) * orient(p3, p4, p2) < 0
    )


def repo_pictures():
    """Pictures where a cwd- or module-relative save would land in the repository."""
    found = set()
    for folder in (REPO, REPO / "twoD", REPO / "threeD", REPO / "tests"):
        for pattern in ("*.png", "*.gif"):
            found |= set(folder.glob(pattern))
    return found


def drawn_points(fig):
    """All data points drawn on a figure: line vertices, collection offsets and paths, patches."""
    pts = [np.zeros((0, 2))]
    for ax in fig.axes:
        for line in ax.lines:
            pts.append(np.asarray(line.get_xydata(), dtype=float).reshape(-1, 2))
        for coll in ax.collections:
            pts.append(np.asarray(coll.get_offsets(), dtype=float).reshape(-1, 2))
            for path in coll.get_paths():
                pts.append(np.asarray(path.vertices, dtype=float).reshape(-1, 2))
        for patch in ax.patches:
            verts = patch.get_patch_transform().transform(patch.get_path().vertices)
            pts.append(np.asarray(verts, dtype=float).reshape(-1, 2))
            if hasattr(patch, "center"):  # a dot drawn as a circle or ellipse
                pts.append(np.asarray(patch.center, dtype=float).reshape(-1, 2))
    return np.concatenate(pts)


def near_drawn(fig, point, tol=1e-3):
    pts = drawn_points(fig)
    return len(pts) > 0 and bool(np.min(np.linalg.norm(pts - np.asarray(point), axis=1)) < tol)


def artist_colours(fig):
    colours = []
    for ax in fig.axes:
        for line in ax.lines:
            colours.append(to_rgba(line.get_color()))
        for coll in ax.collections:
            colours += [tuple(c) for c in np.atleast_2d(coll.get_edgecolor())]
            colours += [tuple(c) for c in np.atleast_2d(coll.get_facecolor())]
        for patch in ax.patches:
            colours += [tuple(patch.get_edgecolor()), tuple(patch.get_facecolor())]
    return colours


def same_plan(a, b):
    """Both None (no path), or lists of the same configurations."""
    if a is None or b is None:
        return a is None and b is None
    return len(a) == len(b) and all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))


def edge_set(graph):
    return {frozenset(e) for e in graph.edges()}


def course_sphere_count(offset_on_axis, radius):
    """The course's count of sphere centres on a segment, in plain floating point."""
    return max(int(math.ceil(abs(offset_on_axis / radius))) + 1, 3)


def course_local_spheres(params):
    """link -> list of homogeneous (4,) sphere centres, as the course's Transform builds them."""
    out = {link: [] for link in params.ur_links}
    for link, offset, axis in params.ur_geometry:
        i = "xyz".index(axis)
        radius = params.sphere_radius[link]
        count = course_sphere_count(offset[i], radius)
        for value in np.linspace(0, offset[i], count):
            centre = np.array(offset, dtype=float)
            centre[i] = value
            out[link].append(np.append(centre, 1.0))
    return out


def modified_dh_chain(dh, links, conf):
    """link -> 4x4 base-frame transform by the modified-DH link transforms of ur5e.md."""
    out, total = {}, np.eye(4)
    for (alpha, a, d, offset), link, q in zip(dh, links, conf, strict=True):
        t = q + offset
        ct, st, ca, sa = math.cos(t), math.sin(t), math.cos(alpha), math.sin(alpha)
        step = np.array(
            [
                [ct, -st, 0, a],
                [st * ca, ct * ca, -sa, -d * sa],
                [st * sa, ct * sa, ca, d * ca],
                [0, 0, 0, 1],
            ]
        )
        total = total @ step
        out[link] = total
    return out


class CourseTransform:
    """A Transform as the course's own kinematics module builds it (not a subclass of ours).

    Attributes and methods of the course's class only: ``ur`` (the UR5e_PARAMS), ``frame_list``,
    ``sphere_radius``, ``robot_geometry``, ``local_sphere_coords``, ``get_trans_matrix``,
    ``get_global_sphere_coords``, ``conf2sphere_coords``.
    """

    def __init__(self, ur_params):
        self.ur = ur_params
        self.frame_list = ["base_link", *ur_params.ur_links]
        self.sphere_radius = dict(ur_params.sphere_radius)
        self.robot_geometry = ur_params.ur_geometry
        self.local_sphere_coords = course_local_spheres(ur_params)

    def get_trans_matrix(self, conf):
        conf = np.asarray(conf, dtype=float).ravel()
        return modified_dh_chain(self.ur.ur_DH, self.ur.ur_links, conf)

    def get_global_sphere_coords(self, trans_matrix):
        return {
            link: np.array([trans_matrix[link] @ s for s in spheres])[:, :3]
            for link, spheres in self.local_sphere_coords.items()
        }

    def conf2sphere_coords(self, conf):
        return self.get_global_sphere_coords(self.get_trans_matrix(conf))


def standard_dh(row, theta):
    a, alpha, d = row
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def env_quiet(idx):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Environment(env_idx=idx)


# === twoD/environment.py: MapEnvironment ======================================================


def run_python(args, cwd, timeout=120) -> subprocess.CompletedProcess:
    """``python *args`` in a real process in ``cwd`` as the course runs its scripts: headless
    matplotlib, no PYTHONPATH (so imports resolve as they would for a student)."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    env.pop("PYTHONPATH", None)
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


def test_map_limits_are_python_int_lists():
    env = MapEnvironment(json_file=str(MAP_MP))
    for limit in (env.xlimit, env.ylimit):
        assert isinstance(limit, list)
        assert limit == [0, 299]
        assert all(type(v) is int for v in limit)
    # The skeleton's visualizer builds its background this way.
    assert np.zeros((env.ylimit[1] + 1, env.xlimit[1] + 1)).shape == (300, 300)


def test_map_obstacles_closed_with_linestring_edges():
    env = MapEnvironment(json_file=str(MAP_MP))
    assert isinstance(env.obstacles, list)
    assert len(env.obstacles) == 1
    poly = np.asarray(env.obstacles[0], dtype=float)
    assert poly.shape == (len(RING) + 1, 2)
    assert np.array_equal(poly[0], poly[-1])
    assert np.array_equal(poly[:-1], np.array(RING, dtype=float))
    assert len(env.obstacles_edges) == len(env.obstacles)
    for poly, edges in zip(env.obstacles, env.obstacles_edges, strict=True):
        assert isinstance(edges, list)
        assert len(edges) == len(poly) - 1
        assert all(isinstance(e, LineString) for e in edges)
        for i, edge in enumerate(edges):
            coords = np.asarray(edge.coords)
            assert np.allclose(coords, [poly[i], poly[i + 1]])


def test_course_map_without_start_goal_loads(tmp_path):
    path = tmp_path / "course_map.json"
    path.write_text(json.dumps({"WIDTH": 300, "HEIGHT": 250, "OBSTACLES": [RING]}))
    env = MapEnvironment(json_file=str(path))
    assert env.xlimit == [0, 299]
    assert env.ylimit == [0, 249]
    assert np.array_equal(np.asarray(env.obstacles[0])[0], np.asarray(env.obstacles[0])[-1])
    assert len(env.obstacles_edges[0]) == len(RING)


def test_map_path_relative_to_working_directory(monkeypatch):
    monkeypatch.chdir(REPO)
    env = MapEnvironment(json_file="./twoD/map_mp.json")
    assert env.xlimit == [0, 299]
    assert len(env.obstacles) == 1


@pytest.mark.parametrize("bad", [[300, 10], [-1, 10], [10, 300], [10, -0.5]])
def test_load_obstacles_rejects_vertex_outside_limits(bad):
    env = MapEnvironment(json_file=str(MAP_MP))
    with pytest.raises(ValueError):
        env.load_obstacles(obstacles=[[[20, 20], [40, 20], bad]])


def test_load_obstacles_replaces_obstacles_seen_by_building_blocks():
    env = MapEnvironment(json_file=str(MAP_MP))
    assert BuildingBlocks2D(env).config_validity_checker(config=START) is True
    # The start's links 2-4 run along y = 56.2 from x = 56.9 to 206.9: this square cuts them
    # and lies far below the ring (y < 80), which load_obstacles removes.
    square = [[150, 40], [160, 40], [160, 70], [150, 70]]
    env.load_obstacles(obstacles=[square])
    assert len(env.obstacles) == 1
    poly = np.asarray(env.obstacles[0], dtype=float)
    assert np.array_equal(poly[:-1], np.array(square, dtype=float))
    assert np.array_equal(poly[0], poly[-1])
    assert len(env.obstacles_edges[0]) == 4
    assert BuildingBlocks2D(env).config_validity_checker(config=START) is False


# === twoD/building_blocks.py: BuildingBlocks2D ================================================


def test_bb2d_attributes(bb2d):
    assert isinstance(bb2d.env, MapEnvironment)
    assert isinstance(bb2d.links, np.ndarray)
    assert np.array_equal(bb2d.links, LINKS_2D)
    assert bb2d.dim == 4
    assert bb2d.ee_fov == pytest.approx(PI / 3)
    assert bb2d.vis_dist == pytest.approx(60.0)


@pytest.mark.parametrize(
    "q, expected",
    [
        ([0, 0, 0, 0], [[80, 0], [150, 0], [190, 0], [230, 0]]),
        ([PI / 2, 0, 0, 0], [[0, 80], [0, 150], [0, 190], [0, 230]]),
        ([0, PI / 2, 0, 0], [[80, 0], [80, 70], [80, 110], [80, 150]]),
        ([0, 0, PI / 2, 0], [[80, 0], [150, 0], [150, 40], [150, 80]]),
        ([0, 0, 0, -PI / 2], [[80, 0], [150, 0], [190, 0], [190, -40]]),
        ([PI / 2, -PI / 2, 0, PI / 2], [[0, 80], [70, 80], [110, 80], [110, 120]]),
    ],
)
def test_forward_kinematics_known_answers(bb2d, q, expected):
    pos = bb2d.compute_forward_kinematics(given_config=np.array(q, dtype=float))
    assert isinstance(pos, np.ndarray)
    assert pos.shape == (4, 2)
    assert np.allclose(pos, expected, atol=1e-9)


def test_forward_kinematics_matches_relative_angle_chain(bb2d):
    rng = np.random.default_rng(3)
    for q in rng.uniform(-PI, PI, size=(20, 4)):
        pos = bb2d.compute_forward_kinematics(given_config=q)
        assert np.allclose(pos, hand_fk_2d(q), atol=1e-9)
        assert np.linalg.norm(pos[-1] - pos[-2]) == pytest.approx(40.0)


@pytest.mark.parametrize(
    "q, expected",
    [
        ([3, 1, 0, 0], 4 - 2 * PI),
        ([0.5, 0.5, 0.5, 0.5], 2.0),
        ([-3, -1, 0, 0], -4 + 2 * PI),
        ([0, 0, 0, 0], 0.0),
        ([1, -2, 0.25, 0], -0.75),
    ],
)
def test_compute_ee_angle_known_answers(bb2d, q, expected):
    angle = bb2d.compute_ee_angle(given_config=np.array(q, dtype=float))
    assert float(angle) == pytest.approx(expected, abs=1e-12)
    assert -PI <= float(angle) <= PI


@pytest.mark.parametrize(
    "link_angle, given_angle, expected",
    [(3, 1, 4 - 2 * PI), (-3, -1, 2 * PI - 4), (1, 1, 2.0), (PI, 0, PI), (-1, 0.5, -0.5)],
)
def test_compute_link_angle_known_answers(bb2d, link_angle, given_angle, expected):
    angle = bb2d.compute_link_angle(link_angle=link_angle, given_angle=given_angle)
    assert float(angle) == pytest.approx(expected, abs=1e-12)


def test_compute_distance_and_path_cost_of_a_list(bb2d):
    a, b = np.array([0.1, 0.2, -0.3, 0.4]), np.array([0.5, -0.1, 0.3, 0.4])
    d = bb2d.compute_distance(prev_config=a, next_config=b)
    assert float(d) == pytest.approx(math.sqrt(0.16 + 0.09 + 0.36))
    path = [START, np.array([0.5, 0.0, 0.1, 0.2]), np.array([0.6, 0.5, 0.2, 0.4]), GOAL]
    expected = sum(
        bb2d.compute_distance(prev_config=a, next_config=b)
        for a, b in zip(path[:-1], path[1:], strict=True)
    )
    cost = bb2d.compute_path_cost(path=path)
    assert float(cost) == pytest.approx(expected)
    assert float(cost) == pytest.approx(
        sum(np.linalg.norm(b - a) for a, b in zip(path[:-1], path[1:], strict=True))
    )


@pytest.mark.parametrize(
    "q, free", [(START, True), (GOAL, True), (SELF_COLLIDING, False)], ids=["start", "goal", "self"]
)
def test_validate_robot_accepts_fk_output_and_origin_row(bb2d, q, free):
    pos = bb2d.compute_forward_kinematics(given_config=q)
    without_origin = bb2d.validate_robot(robot_positions=pos)
    with_origin = bb2d.validate_robot(robot_positions=np.vstack([[0.0, 0.0], pos]))
    assert isinstance(without_origin, bool) and isinstance(with_origin, bool)
    assert without_origin is free
    assert with_origin is free


def test_self_colliding_configuration_by_geometry(bb2d):
    pts = np.vstack([[0.0, 0.0], hand_fk_2d(SELF_COLLIDING)])
    assert segments_cross(pts[0], pts[1], pts[2], pts[3])  # links 1 and 3 cross
    assert np.all((pts >= 0) & (pts <= 299))
    assert pts[:, 0].max() < 80  # clear of the ring obstacle
    assert bb2d.config_validity_checker(config=SELF_COLLIDING) is False


@pytest.mark.parametrize("q", [START, GOAL], ids=["start", "goal"])
def test_config_validity_checker_spec_start_goal(bb2d, q):
    assert bb2d.config_validity_checker(config=q) is True


def test_edge_validity_checker_returns_bool(bb2d):
    short = bb2d.edge_validity_checker(config1=START, config2=START + [0.01, 0.0, 0.0, 0.0])
    into_self = bb2d.edge_validity_checker(config1=START, config2=SELF_COLLIDING)
    direct = bb2d.edge_validity_checker(config1=START, config2=GOAL)
    assert isinstance(short, bool) and isinstance(into_self, bool) and isinstance(direct, bool)
    assert short is True
    assert into_self is False
    # Straight start -> goal sweeps link 2 through the ring's bottom-left corner.
    assert direct is False


def test_bb2d_works_on_the_course_map_class(bb2d):
    # Graders may build the map with the course's own class, which has public attributes only.
    course_env = CourseMapEnvironment(json_file=str(MAP_MP))
    assert not any(
        hasattr(course_env, a) for a in ("revision", "obstacle_vertices", "contains_points")
    )
    bb = BuildingBlocks2D(course_env)
    rng = np.random.default_rng(5)
    configs = np.vstack([rng.uniform(-PI, PI, (3000, 4)), START + rng.normal(0, 0.4, (1000, 4))])
    want = bb2d.config_validity_checker(config=configs)
    got = bb.config_validity_checker(config=configs)
    assert 100 < want.sum() < len(configs) - 100
    assert np.array_equal(got, want)
    ends = configs[want][:300]
    other = ends + rng.normal(0, 0.3, ends.shape)
    edges = bb2d.edge_validity_checker(config1=ends, config2=other)
    assert 0 < edges.sum() < len(ends)
    assert np.array_equal(bb.edge_validity_checker(config1=ends, config2=other), edges)
    assert bb.config_validity_checker(config=START) is True
    # The course's load_obstacles replaces the obstacles: the building blocks see the new ones
    # (this square cuts the start's links 2-4 along y = 56.2, x = 56.9..206.9).
    square = [[150, 40], [160, 40], [160, 70], [150, 70]]
    course_env.load_obstacles(obstacles=[list(map(list, square))])
    assert bb.config_validity_checker(config=START) is False
    from twoD.visualizer import Visualizer

    Visualizer(bb).visualize_map(config=GOAL, show_map=False)
    assert all(near_drawn(plt.gcf(), v) for v in square)


def test_bb2d_refuses_what_is_not_a_map():
    with pytest.raises(ValueError, match="MapEnvironment"):
        BuildingBlocks2D(None)
    course_env = CourseMapEnvironment(json_file=str(MAP_MP))
    del course_env.obstacles
    with pytest.raises(ValueError, match="without obstacles"):
        BuildingBlocks2D(course_env)


# === twoD/prm.py: PRMController ===============================================================


def new_prm(bb, **kwargs):
    return PRMController(start=START, goal=GOAL, bb=bb, **kwargs)


def test_prm_attributes(bb2d):
    prm = new_prm(bb2d)
    assert isinstance(prm.graph, nx.Graph)
    assert prm.bb is bb2d
    assert np.allclose(prm.start, START)
    assert np.allclose(prm.goal, GOAL)
    assert isinstance(prm.coordinates_history, list)


def test_run_prm_finds_spec_path_as_list(bb2d):
    np.random.seed(0)
    prm = new_prm(bb2d)
    n = 300
    path = prm.run_PRM(num_coords=n, k=10 * np.log(n))
    assert isinstance(path, list)
    assert len(path) >= 3  # the direct edge is invalid
    for q in path:
        assert isinstance(q, np.ndarray) and q.shape == (4,)
    assert np.allclose(path[0], START)
    assert np.allclose(path[-1], GOAL)
    for a, b in zip(path[:-1], path[1:], strict=True):
        assert bb2d.edge_validity_checker(config1=a, config2=b) is True
    assert isinstance(prm.coordinates_history, list)
    assert len(prm.coordinates_history) == n


def test_run_prm_answers_none_without_path(bb2d):
    np.random.seed(1)
    prm = new_prm(bb2d)
    path = prm.run_PRM(num_coords=40, k=5)
    assert path is None or isinstance(path, list)
    if path is not None:
        assert np.allclose(path[0], START) and np.allclose(path[-1], GOAL)
    assert len(prm.coordinates_history) == 40
    np.random.seed(0)
    prm = new_prm(bb2d)
    # Two milestones cannot bridge start and goal (the goal reaches through the ring's gap).
    path = prm.run_PRM(num_coords=2, k=2)
    assert path is None  # the skeleton: "return the found plan and None if couldn't find"
    assert prm.shortest_path() is None
    # The cost of no path: an empty list costs 0, None is refused (there is nothing to measure).
    assert bb2d.compute_path_cost(path=[]) == 0.0
    with pytest.raises(ValueError, match="path"):
        bb2d.compute_path_cost(path=None)


@pytest.mark.parametrize("k_float, k_int", [(4.2, 5), (60 / 10, 6), (10 * np.log(60), 41)])
def test_run_prm_float_k_is_rounded_up(bb2d, k_float, k_int):
    np.random.seed(4)
    prm = new_prm(bb2d)
    path_f = prm.run_PRM(num_coords=60, k=k_float)
    edges_f, nodes_f = edge_set(prm.graph), prm.graph.number_of_nodes()
    np.random.seed(4)
    prm = new_prm(bb2d)
    path_i = prm.run_PRM(num_coords=60, k=k_int)
    assert edge_set(prm.graph) == edges_f
    assert prm.graph.number_of_nodes() == nodes_f
    assert same_plan(path_f, path_i)


def test_prm_default_arguments(bb2d):
    run = inspect.signature(PRMController.run_PRM).parameters
    assert run["num_coords"].default == 100
    assert run["k"].default == 5
    assert inspect.signature(PRMController.gen_coords).parameters["n"].default == 5
    nearest = inspect.signature(PRMController.find_nearest_neighbour).parameters
    assert nearest["k"].default == 5
    np.random.seed(2)
    prm = new_prm(bb2d)
    path = prm.run_PRM()
    assert isinstance(path, list)
    assert len(prm.coordinates_history) == 100


def test_gen_coords_default_gives_five_valid(bb2d):
    np.random.seed(3)
    coords = new_prm(bb2d).gen_coords()
    assert isinstance(coords, np.ndarray)
    assert coords.shape == (5, 4)
    assert all(bb2d.config_validity_checker(config=q) is True for q in coords)
    assert len({tuple(q) for q in coords}) == 5


def test_add_to_graph_adds_the_nodes(bb2d):
    np.random.seed(5)
    prm = new_prm(bb2d)
    configs = prm.gen_coords(n=30)
    before = prm.graph.number_of_nodes()
    prm.add_to_graph(configs=configs, k=5)
    assert prm.graph.number_of_nodes() == before + 30
    assert prm.graph.number_of_edges() > 0


def test_find_nearest_neighbour_returns_k_node_ids(bb2d):
    np.random.seed(6)
    prm = new_prm(bb2d)
    prm.add_to_graph(configs=prm.gen_coords(n=30), k=5)
    ids = list(prm.find_nearest_neighbour(config=START + [0.01, 0, 0, 0]))
    assert len(ids) == 5
    assert len(set(ids)) == 5
    assert all(i in prm.graph for i in ids)
    ids3 = list(prm.find_nearest_neighbour(config=START + [0.01, 0, 0, 0], k=3))
    assert len(ids3) == 3
    assert set(ids3) <= set(ids)


def test_shortest_path_same_kind_as_run_prm(bb2d):
    np.random.seed(7)
    prm = new_prm(bb2d)
    path = prm.run_PRM(num_coords=200, k=10 * np.log(200))
    again = prm.shortest_path()
    assert isinstance(again, list)
    assert len(again) == len(path)
    assert all(np.allclose(a, b) for a, b in zip(again, path, strict=True))


def test_create_graph_returns_the_study_per_k_rule(bb2d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    np.random.seed(8)
    prm = new_prm(bb2d)
    result = prm.create_graph(base_number=50, how_many_to_add=50, num_searches=2)
    assert isinstance(result, dict)
    assert set(result) == set(K_RULES)
    ns = [50, 100]
    expected_k = {
        "5": [5, 5],
        "10": [10, 10],
        "logn": [math.ceil(math.log(n)) for n in ns],
        "10logn": [math.ceil(10 * math.log(n)) for n in ns],
        "n/10": [math.ceil(n / 10) for n in ns],
    }
    for rule, row in result.items():
        assert isinstance(row, dict)
        assert {"n", "k", "cost", "runtime_s"} <= set(row)
        assert all(isinstance(row[key], list) for key in ("n", "k", "cost", "runtime_s"))
        assert row["n"] == ns
        assert row["k"] == expected_k[rule]
        assert len(row["cost"]) == len(row["runtime_s"]) == 2
        assert all(c is None or (isinstance(c, float) and c > 0) for c in row["cost"])
        assert all(isinstance(t, float) and t >= 0 for t in row["runtime_s"])


def test_create_graph_without_arguments_runs_p1_p2_and_saves_the_figures(
    tmp_path, monkeypatch, capsys
):
    # The course's run.py calls prm.create_graph() bare: the defaults are the P1/P2 sweep.
    params = inspect.signature(PRMController.create_graph).parameters
    defaults = [params[name].default for name in ("base_number", "how_many_to_add", "num_searches")]
    assert defaults == [100, 100, 7]
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    # A point robot in [0, 10]^2 behind a wall x in [4, 6], y <= 8: a fast space, a known answer.
    bb = PointSpace.square(boxes=[(4, 0, 6, 8)])
    np.random.seed(3)
    result = PRMController([1.0, 1.0], [9.0, 1.0], bb).create_graph()
    assert set(result) == set(K_RULES)
    assert all(row["n"] == [100, 200, 300, 400, 500, 600, 700] for row in result.values())
    # Around the wall's top corners (4, 8) and (6, 8): no path is shorter than this.
    around = 2 * math.hypot(3, 7) + 2
    costs = [c for row in result.values() for c in row["cost"] if c is not None]
    assert costs and all(c >= around - 1e-9 for c in costs)
    pngs = sorted(tmp_path.glob("*.png"))
    assert [re.fullmatch(r"prm_(p[12])_[\d_-]+\.png", p.name).group(1) for p in pngs] == [
        "p1",
        "p2",
    ]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    printed = capsys.readouterr().out
    assert all(str(p) in printed for p in pngs)
    assert repo_pictures() == before
    # Another call writes two more figures beside them, overwriting none.
    PRMController([1.0, 1.0], [9.0, 1.0], bb, seed=1).create_graph(10, 10, 2, out_dir=tmp_path)
    assert len(list(tmp_path.glob("prm_p*.png"))) == 4 and set(pngs) <= set(tmp_path.iterdir())


def test_np_random_seed_makes_prm_repeatable(bb2d):
    np.random.seed(11)
    a = new_prm(bb2d).gen_coords(n=10)
    np.random.seed(11)
    b = new_prm(bb2d).gen_coords(n=10)
    np.random.seed(12)
    c = new_prm(bb2d).gen_coords(n=10)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)

    prm = new_prm(bb2d)
    np.random.seed(13)
    path1 = prm.run_PRM(num_coords=60, k=5)
    edges1 = edge_set(prm.graph)
    np.random.seed(13)
    path2 = prm.run_PRM(num_coords=60, k=5)
    assert edge_set(prm.graph) == edges1
    assert same_plan(path1, path2)


def test_explicit_seed_ignores_global_state(bb2d):
    np.random.seed(1)
    a = new_prm(bb2d, seed=7)
    coords_a = a.gen_coords(n=10)
    np.random.seed(2)
    b = new_prm(bb2d, seed=7)
    coords_b = b.gen_coords(n=10)
    assert np.array_equal(coords_a, coords_b)
    np.random.seed(3)
    a = new_prm(bb2d, seed=7)
    a.run_PRM(num_coords=50, k=5)
    np.random.seed(4)
    b = new_prm(bb2d, seed=7)
    b.run_PRM(num_coords=50, k=5)
    assert edge_set(a.graph) == edge_set(b.graph)


# === twoD/visualizer.py: Visualizer ===========================================================


@pytest.fixture
def vis2d(bb2d):
    from twoD.visualizer import Visualizer

    return Visualizer(bb=bb2d)


def test_visualize_map_returns_pyplot_and_saves_png(vis2d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    out = vis2d.visualize_map(config=START, plan=None, show_map=True)
    assert out is plt
    assert len(list(tmp_path.glob("*.png"))) == 1
    assert list(tmp_path.glob("*.png"))[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert repo_pictures() == before


def test_visualize_map_without_show_writes_nothing(vis2d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    out = vis2d.visualize_map(config=GOAL, plan=[START, GOAL], show_map=False)
    assert out is plt
    assert list(tmp_path.iterdir()) == []
    assert repo_pictures() == before


def test_create_map_and_visualize_obstacles(vis2d):
    vis2d.create_map_visualization()
    assert plt.get_fignums()
    vis2d.visualize_obstacles(plt=plt)
    fig = plt.gcf()
    for vertex in RING:
        assert near_drawn(fig, vertex)


@pytest.mark.parametrize("q", [START, GOAL, np.zeros(4)], ids=["start", "goal", "zeros"])
def test_visualize_robot_and_point_location_draw_the_end_effector(vis2d, bb2d, q):
    ee = hand_fk_2d(q)[-1]
    vis2d.create_map_visualization()
    vis2d.visualize_robot(plt=plt, config=q)
    fig = plt.gcf()
    for joint in hand_fk_2d(q):
        assert near_drawn(fig, joint)
    plt.close("all")
    vis2d.create_map_visualization()
    vis2d.visualize_point_location(plt=plt, config=q, color="r")
    assert near_drawn(plt.gcf(), ee)


def test_visualize_plan_draws_in_the_colour(vis2d):
    plan = [START, np.array([0.79, 0.0, 0.1, 0.2]), GOAL]
    vis2d.create_map_visualization()
    before = len(drawn_points(plt.gcf()))
    vis2d.visualize_plan(plt=plt, plan=plan, color="navy")
    fig = plt.gcf()
    assert len(drawn_points(fig)) > before
    assert any(np.allclose(c, to_rgba("navy")) for c in artist_colours(fig))


def test_interpolate_plan_keeps_the_ends(vis2d):
    plan = [START, np.array([0.79, 0.0, 0.1, 0.2]), GOAL]
    dense = vis2d.interpolate_plan(plan_configs=plan)
    assert isinstance(dense, list)
    assert len(dense) >= len(plan)
    assert all(np.shape(q) == (4,) for q in dense)
    assert np.allclose(dense[0], START)
    assert np.allclose(dense[-1], GOAL)


def test_visualize_plan_as_gif_writes_timestamped_gif(vis2d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    vis2d.visualize_plan_as_gif(plan=[START, START + np.array([0.05, 0.05, 0.0, 0.0])])
    gifs = list(tmp_path.glob("plan_*.gif"))
    assert len(gifs) == 1
    assert re.fullmatch(r"plan_.*\d.*\.gif", gifs[0].name)
    assert gifs[0].read_bytes()[:4] == b"GIF8"
    assert repo_pictures() == before


def test_visualize_map_draws_an_n_by_2_plan_as_workspace_points(vis2d):
    # The drivers pass the end effector's positions: rows are (x, y) points joined by lines.
    points = np.array([[60.0, 40.0], [120.0, 50.0], [200.0, 60.0], [250.0, 150.0]])
    out = vis2d.visualize_map(config=START, plan=points, show_map=False)
    assert out is plt
    lines = [ln for ln in plt.gca().lines if np.array_equal(ln.get_xydata(), points)]
    assert len(lines) == 1
    assert to_rgba(lines[0].get_color()) == to_rgba("navy")
    plt.close("all")
    vis2d.create_map_visualization()
    vis2d.visualize_plan(plt=plt, plan=points.tolist(), color="green")
    lines = [ln for ln in plt.gca().lines if np.array_equal(ln.get_xydata(), points)]
    assert len(lines) == 1 and to_rgba(lines[0].get_color()) == to_rgba("green")


def test_visualize_plan_of_configurations_traces_the_end_effector(vis2d):
    plan = np.array([START, [0.79, 0.0, 0.1, 0.2], GOAL])
    vis2d.create_map_visualization()
    vis2d.visualize_plan(plt=plt, plan=plan, color="navy")
    assert all(near_drawn(plt.gcf(), hand_fk_2d(q)[-1]) for q in plan)


@pytest.mark.parametrize("shape", [(3, 3), (4,), (2, 5), (2, 2, 2)])
def test_visualize_plan_refuses_other_shapes(vis2d, shape):
    vis2d.create_map_visualization()
    with pytest.raises(ValueError, match=r"\(N, 4\) configurations or \(N, 2\) workspace points"):
        vis2d.visualize_plan(plt=plt, plan=np.zeros(shape), color="r")


# === threeD/kinematics.py: UR5e_PARAMS, Transform =============================================


@pytest.mark.parametrize("keyword", ["tool_lenght", "tool_length"])
def test_ur5e_params_tool_length_spellings(keyword):
    params = UR5e_PARAMS(inflation_factor=1.0, **{keyword: 0.2})
    wrist_3 = [g for g in params.ur_geometry if g[0] == "wrist_3_link"]
    assert len(wrist_3) == 1
    assert np.allclose(wrist_3[0][1], [0, 0, 0.2])
    assert wrist_3[0][2] == "z"


def test_ur5e_params_dh_and_dimension(ur):
    params, _ = ur
    dh = params.ur_DH
    assert len(dh) == 6
    assert all(len(row) == 4 for row in dh)
    assert np.allclose(np.array(dh, dtype=float), UR_DH)
    assert params.ur_dim == 6


def test_ur5e_params_geometry_triples(ur):
    params, _ = ur
    geometry = params.ur_geometry
    assert len(geometry) == 11
    for (link, offset, axis), (name, end, want_axis) in zip(
        geometry, ur_geometry(0.135), strict=True
    ):
        assert isinstance(link, str) and link == name
        assert isinstance(offset, np.ndarray) and offset.shape == (3,)
        assert np.allclose(offset, end)
        assert axis == want_axis


def test_ur5e_params_links_and_colours(ur):
    params, _ = ur
    assert list(params.ur_links) == UR_LINKS
    colours = params.ur_links_color
    assert isinstance(colours, dict)
    assert {"base_link", "base_link_inertia"} <= set(colours)
    for link, colour in LINK_COLOURS.items():
        assert to_rgba(colours[link]) == to_rgba(colour)


@pytest.mark.parametrize("name", ["mechamical_limits", "mechanical_limits"])
def test_ur5e_params_mechanical_limits(ur, name):
    params, _ = ur
    limits = getattr(params, name)
    assert isinstance(limits, dict)
    assert set(limits) == set(UR_LINKS)
    for lo_hi in limits.values():
        assert np.allclose(lo_hi, [-PI, PI])


@pytest.mark.parametrize("inflation", [1.0, 1.5, 3.0])
def test_ur5e_params_sphere_radii(inflation):
    params = UR5e_PARAMS(inflation_factor=inflation, tool_lenght=0.135)
    assert isinstance(params.min_sphere_radius, dict)
    assert isinstance(params.sphere_radius, dict)
    for link, r in MIN_RADIUS.items():
        assert params.min_sphere_radius[link] == pytest.approx(r)
        assert params.sphere_radius[link] == pytest.approx(r * inflation)


def test_transform_attributes(ur):
    params, transform = ur
    assert transform.ur is params
    assert set(UR_LINKS) <= set(transform.frame_list)
    assert isinstance(transform.sphere_radius, dict)
    for link in UR_LINKS:
        assert transform.sphere_radius[link] == pytest.approx(params.sphere_radius[link])
    assert len(transform.robot_geometry) == 11
    assert isinstance(transform.local_sphere_coords, dict)
    assert set(transform.local_sphere_coords) >= set(UR_LINKS)


@pytest.mark.parametrize("inflation", [1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 3.0])
def test_transform_local_spheres_follow_course_formula(inflation):
    params = UR5e_PARAMS(inflation_factor=inflation, tool_lenght=0.135)
    transform = Transform(ur_params=params)
    expected = course_local_spheres(params)
    for link in UR_LINKS:
        counts = [
            course_sphere_count(end["xyz".index(axis)], MIN_RADIUS[link] * inflation)
            for name, end, axis in ur_geometry(0.135)
            if name == link
        ]
        local = transform.local_sphere_coords[link]
        assert isinstance(local, list)
        assert len(local) == sum(counts)
        for point in local:
            assert np.shape(point) == (4,)
            assert point[3] == 1
        assert np.allclose(np.array(local, dtype=float), np.array(expected[link]))


def test_transform_get_trans_matrix_is_modified_dh(ur):
    _, transform = ur
    rng = np.random.default_rng(5)
    for conf in rng.uniform(-PI, PI, size=(5, 6)):
        mats = transform.get_trans_matrix(conf=conf)
        assert isinstance(mats, dict)
        expected = modified_dh_chain(UR_DH, UR_LINKS, conf)
        for link in UR_LINKS:
            assert np.shape(mats[link]) == (4, 4)
            assert np.allclose(mats[link], expected[link], atol=1e-12)


def test_transform_global_spheres_equal_conf2sphere_and_course_model(ur):
    params, transform = ur
    course = CourseTransform(params)
    rng = np.random.default_rng(6)
    for conf in rng.uniform(-PI, PI, size=(5, 6)):
        global_coords = transform.get_global_sphere_coords(
            trans_matrix=transform.get_trans_matrix(conf=conf)
        )
        direct = transform.conf2sphere_coords(conf=conf)
        want = course.conf2sphere_coords(conf)
        assert isinstance(global_coords, dict)
        for link in UR_LINKS:
            assert np.shape(global_coords[link]) == want[link].shape
            assert want[link].shape[1] == 3
            assert np.allclose(global_coords[link], direct[link])
            assert np.allclose(global_coords[link], want[link], atol=1e-12)


# === threeD/environment.py: Environment =======================================================


@pytest.mark.parametrize(
    "idx, count, radius", [(0, 0, None), (1, 56, 0.05), (2, 42, 0.05), (3, 278, 0.025)]
)
def test_environment_sphere_counts(idx, count, radius):
    env = Environment(env_idx=idx)
    obstacles = np.asarray(env.obstacles, dtype=float)
    assert obstacles.size == 3 * count
    if count:
        assert isinstance(env.obstacles, np.ndarray)
        assert env.obstacles.shape == (count, 3)
        assert env.radius == pytest.approx(radius)


def test_environment_known_walls():
    env1 = Environment(env_idx=1).obstacles
    assert np.allclose(env1[:, 0], -0.17)
    assert env1[:, 1].min() == pytest.approx(-0.58) and env1[:, 1].max() == pytest.approx(0)
    assert env1[:, 2].min() == pytest.approx(0) and env1[:, 2].max() == pytest.approx(0.45)
    env2 = Environment(env_idx=2).obstacles
    assert np.allclose(env2[:, 0], 0.0)
    assert env2[:, 1].min() == pytest.approx(-0.65) and env2[:, 1].max() == pytest.approx(-0.3)
    env3 = Environment(env_idx=3).obstacles
    assert len(np.unique(env3, axis=0)) == 224
    assert env3[:, 2].min() == pytest.approx(0) and env3[:, 2].max() == pytest.approx(0.15)


def test_environment_unknown_index_is_obstacle_free():
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        env = Environment(env_idx=4)
    assert np.asarray(env.obstacles, dtype=float).size == 0
    assert env.radius > 0


def test_environment_helpers():
    env1 = Environment(env_idx=1)
    for name in ("sphere_num", "wall_x_const", "wall_y_const", "wall_z_const", "box"):
        assert callable(getattr(env1, name))
    assert env1.sphere_num(0.0, 0.45) == 7
    assert env1.sphere_num(-0.58, 0.0) == 8
    env3 = Environment(env_idx=3)
    # Plain floating point: (-0.3 + 0.075) - (-0.3 - 0.075) = 0.15000000000000002 gains a row,
    # (-0.6 + 0.075) - (-0.6 - 0.075) = 0.1499999999999999 does not.
    assert env3.sphere_num(-0.3 - 0.15 / 2, -0.3 + 0.15 / 2) == 6
    assert env3.sphere_num(-0.6 - 0.15 / 2, -0.6 + 0.15 / 2) == 5
    obstacles = [[0.0, 0.0, 0.0]]
    env1.box(x=0.3, y=0.2, dx=0.2, dy=0.1, dz=0.3, obstacles=obstacles, skip=[])
    assert len(obstacles) > 1
    added = np.asarray(obstacles[1:], dtype=float).reshape(-1, 3)
    assert np.all(added[:, 0] >= 0.2 - 1e-9) and np.all(added[:, 0] <= 0.4 + 1e-9)
    assert np.all(added[:, 1] >= 0.15 - 1e-9) and np.all(added[:, 1] <= 0.25 + 1e-9)
    assert np.all(added[:, 2] >= -1e-9) and np.all(added[:, 2] <= 0.3 + 1e-9)


# === threeD/building_blocks.py: BuildingBlocks3D ==============================================


def test_bb3d_attributes(bb3d, ur):
    params, transform = ur
    assert bb3d.transform is transform
    assert bb3d.ur_params is params
    assert isinstance(bb3d.env, Environment)
    assert bb3d.resolution == pytest.approx(0.1)
    assert bb3d.p_bias == pytest.approx(0.05)
    assert np.allclose(np.asarray(bb3d.cost_weights, dtype=float), WEIGHTS_3D)
    assert bb3d.cost_weights == [0.4, 0.3, 0.2, 0.1, 0.07, 0.05]  # a list, as the facts write it
    assert bb3d.single_mechanical_limit == pytest.approx(PI)
    pairs = bb3d.possible_link_collisions
    assert isinstance(pairs, list)
    assert len(pairs) == 9
    assert all(len(p) == 2 for p in pairs)
    assert {frozenset(p) for p in pairs} == SELF_PAIRS_3D


@pytest.mark.parametrize("p_bias", [0.0, 1.0])
def test_bb3d_sample_within_limits_and_goal_bias(ur, p_bias):
    params, transform = ur
    bb = BuildingBlocks3D(
        transform=transform,
        ur_params=params,
        env=Environment(env_idx=1),
        resolution=0.1,
        p_bias=p_bias,
    )
    for _ in range(30):
        q = np.asarray(bb.sample(goal_conf=CONF2), dtype=float)
        assert q.shape == (6,)
        assert np.all((q >= -PI) & (q <= PI))
        assert np.allclose(q, CONF2) is (p_bias == 1.0)


def test_bb3d_is_in_collision_known_answers(bb3d):
    hit = bb3d.is_in_collision(conf=MIDPOINT)
    free = bb3d.is_in_collision(conf=CONF1)
    assert isinstance(hit, bool) and isinstance(free, bool)
    assert hit is True
    assert free is False
    assert bb3d.is_in_collision(conf=CONF2) is False


def test_bb3d_local_planner_spec_pair(bb3d):
    blocked = bb3d.local_planner(prev_conf=CONF1, current_conf=CONF2)
    assert isinstance(blocked, bool)
    assert blocked is False
    short = bb3d.local_planner(prev_conf=CONF2, current_conf=CONF2 + 0.02)
    assert short is True


def test_bb3d_edge_cost_and_distance_by_hand(bb3d):
    a = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    b = np.array([-0.3, 0.2, 0.1, 0.9, 0.5, -0.4])
    by_hand = math.sqrt(0.4 * 0.16 + 0.3 * 0.16 + 0.2 * 0.04 + 0.1 * 0.25 + 0.07 * 1.0 + 0.05 * 1.0)
    assert float(bb3d.edge_cost(conf1=a, conf2=b)) == pytest.approx(by_hand)
    assert float(bb3d.compute_distance(conf1=a, conf2=b)) == pytest.approx(by_hand)


def test_bb3d_sample_random_config(bb3d):
    got = bb3d.sample_random_config(goal_prob=1.0, goal_conf=CONF2)
    assert np.allclose(got, CONF2)
    for _ in range(20):
        q = np.asarray(bb3d.sample_random_config(goal_prob=0.0, goal_conf=CONF2), dtype=float)
        assert q.shape == (6,)
        assert not np.allclose(q, CONF2)
        assert np.all((q >= -PI) & (q <= PI))


def test_bb3d_next_homework_validity_checkers(bb3d):
    assert bb3d.config_validity_checker(conf=CONF2) is True
    assert bb3d.config_validity_checker(conf=MIDPOINT) is False
    blocked = bb3d.edge_validity_checker(prev_conf=CONF1, current_conf=CONF2)
    short = bb3d.edge_validity_checker(prev_conf=CONF2, current_conf=CONF2 + 0.02)
    assert isinstance(blocked, bool) and isinstance(short, bool)
    assert blocked is False
    assert short is True


def test_bb3d_validity_is_the_limits_and_no_collision(bb3d):
    # is_in_collision tests collisions only (the course's); config_validity_checker adds the
    # mechanical limits, [-pi, pi] for every joint.
    rng = np.random.default_rng(23)
    confs = rng.uniform(-1.25 * PI, 1.25 * PI, size=(1500, 6))
    inside = np.all(np.abs(confs) <= PI, axis=1)
    collide = bb3d.is_in_collision(conf=confs)
    valid = bb3d.config_validity_checker(conf=confs)
    assert np.array_equal(valid, inside & ~collide)
    assert valid.any() and collide.any()
    differ = np.flatnonzero(~inside & ~collide)
    assert len(differ)  # free of collision, outside the limits: the one case where they differ
    for q in confs[differ[:5]]:
        assert bb3d.is_in_collision(conf=q) is False
        assert bb3d.config_validity_checker(conf=q) is False
    for q in confs[:50]:
        assert bb3d.config_validity_checker(conf=q) is (
            bool(np.all(np.abs(q) <= PI)) and not bb3d.is_in_collision(conf=q)
        )
    readme = " ".join((REPO / "README.md").read_text().split())
    assert "config_validity_checker(q) == within_limits(q) and not is_in_collision(q)" in readme


def test_bb3d_sample_follows_np_random_seed(ur):
    params, transform = ur

    def build():
        return BuildingBlocks3D(
            transform=transform,
            ur_params=params,
            env=Environment(env_idx=1),
            resolution=0.1,
            p_bias=0.05,
        )

    np.random.seed(21)
    bb = build()
    first = [bb.sample(goal_conf=CONF2) for _ in range(5)]
    np.random.seed(21)
    second = [build().sample(goal_conf=CONF2) for _ in range(5)]
    np.random.seed(21)
    rerun = [bb.sample(goal_conf=CONF2) for _ in range(5)]
    np.random.seed(22)
    other = [build().sample(goal_conf=CONF2) for _ in range(5)]
    assert np.array_equal(first, second)
    assert np.array_equal(first, rerun)
    assert not np.allclose(first, other)


def test_bb3d_accepts_course_transform(ur):
    params, transform = ur
    env = Environment(env_idx=1)
    course = CourseTransform(params)
    assert not isinstance(course, Transform)
    ours = BuildingBlocks3D(transform=transform, ur_params=params, env=env)
    theirs = BuildingBlocks3D(transform=course, ur_params=params, env=env)
    rng = np.random.default_rng(17)
    confs = [*rng.uniform(-PI, PI, size=(300, 6)), MIDPOINT, CONF1, CONF2]
    want = [ours.is_in_collision(conf=q) for q in confs]
    got = [theirs.is_in_collision(conf=q) for q in confs]
    assert any(want) and not all(want)
    assert got == want


# === threeD/visualizer.py: Visualize_UR =======================================================


@pytest.fixture
def vis3d(ur, bb3d):
    from threeD.visualizer import Visualize_UR

    params, transform = ur
    return Visualize_UR(params, env=bb3d.env, transform=transform, bb=bb3d)


def test_visualize_ur_show_conf_saves_png(vis3d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    vis3d.show_conf(conf=CONF2)
    pngs = list(tmp_path.glob("*.png"))
    assert len(pngs) == 1
    assert pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert repo_pictures() == before


def test_visualize_ur_show_path_saves_gif(vis3d, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    vis3d.show_path(path=[CONF2, CONF2 + 0.05])
    gifs = list(tmp_path.glob("*.gif"))
    assert len(gifs) == 1
    assert gifs[0].read_bytes()[:4] == b"GIF8"
    assert repo_pictures() == before


def test_visualize_ur_drawing_calls_then_show(vis3d, ur, tmp_path, monkeypatch):
    _, transform = ur
    monkeypatch.chdir(tmp_path)
    vis3d.draw_spheres(
        global_sphere_coords=transform.conf2sphere_coords(conf=CONF1), track_end_effector=False
    )
    vis3d.draw_obstacles()
    mats = transform.get_trans_matrix(conf=CONF1)
    vis3d.plot_links(end_effectors=np.array([mats[link][:3, 3] for link in UR_LINKS]))
    vis3d.show(end_effectors=None)
    pngs = list(tmp_path.glob("*.png"))
    assert len(pngs) == 1
    assert pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# === threeD/inverse_kinematics.py =============================================================


def test_dh_matrix_ur5e_standard_table():
    from threeD.inverse_kinematics import DH_matrix_UR5e

    assert isinstance(DH_matrix_UR5e, np.matrix)
    assert DH_matrix_UR5e.shape == (6, 3)
    assert DH_matrix_UR5e[3, 2] == pytest.approx(0.1333)
    assert DH_matrix_UR5e[5, 2] == pytest.approx(0.0996 + 0.135)
    expected = [
        [0, PI / 2, 0.1625],
        [-0.425, 0, 0],
        [-0.3922, 0, 0],
        [0, PI / 2, 0.1333],
        [0, -PI / 2, 0.0997],
        [0, 0, 0.0996 + 0.135],
    ]
    assert np.allclose(np.asarray(DH_matrix_UR5e), expected)


def test_mat_transtorm_dh_chain_is_forward_kinematics():
    from threeD.inverse_kinematics import (
        DH_matrix_UR5e,
        forward_kinematic_solution,
        mat_transtorm_DH,
    )

    q = np.array([0.3, -1.1, 1.2, -0.7, 0.9, 0.4])
    edges = np.matrix(q).T
    assert edges.shape == (6, 1)
    total = np.eye(4)
    rows = np.asarray(DH_matrix_UR5e)
    for n in range(1, 7):
        step = np.asarray(mat_transtorm_DH(DH_matrix=DH_matrix_UR5e, n=n, edges=edges))
        assert step.shape == (4, 4)
        assert np.allclose(step, standard_dh(rows[n - 1], q[n - 1]), atol=1e-12)
        total = total @ step
    pose = np.asarray(forward_kinematic_solution(DH_matrix=DH_matrix_UR5e, edges=edges))
    assert pose.shape == (4, 4)
    assert np.allclose(pose, total, atol=1e-12)
    assert np.allclose(pose[3], [0, 0, 0, 1])
    assert np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-9)


def test_inverse_kinematics_columns_reproduce_the_pose():
    from threeD.inverse_kinematics import (
        DH_matrix_UR5e,
        forward_kinematic_solution,
        inverse_kinematic_solution,
    )

    rng = np.random.default_rng(9)
    for q in rng.uniform(-PI, PI, size=(6, 6)):
        pose = forward_kinematic_solution(DH_matrix=DH_matrix_UR5e, edges=np.matrix(q).T)
        iks = inverse_kinematic_solution(DH_matrix=DH_matrix_UR5e, transform_matrix=pose)
        assert isinstance(iks, np.matrix)
        assert iks.shape == (6, 8)
        errors = []
        for i in range(8):
            column = iks[:, i]
            assert column.shape == (6, 1)
            if not np.all(np.isfinite(column)):
                continue
            got = forward_kinematic_solution(DH_matrix=DH_matrix_UR5e, edges=column)
            errors.append(np.abs(np.asarray(got) - np.asarray(pose)).max())
        assert errors and min(errors) < 1e-6


def test_inverse_kinematics_course_example(tmp_path, monkeypatch):
    from threeD.inverse_kinematics import (
        DH_matrix_UR5e,
        forward_kinematic_solution,
        inverse_kinematic_solution,
    )
    from threeD.visualizer import Visualize_UR

    monkeypatch.chdir(tmp_path)
    ur_params = UR5e_PARAMS(inflation_factor=1)
    transform = Transform(ur_params)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = Environment(env_idx=4)
    bb = BuildingBlocks3D(
        transform=transform, ur_params=ur_params, env=env, resolution=0.1, p_bias=0.05
    )
    visualizer = Visualize_UR(ur_params, env=env, transform=transform, bb=bb)
    pose = forward_kinematic_solution(DH_matrix_UR5e, np.matrix(CONF2).T)
    iks = inverse_kinematic_solution(DH_matrix_UR5e, pose)
    free = []
    for i in range(iks.shape[1]):
        verdict = bb.is_in_collision(iks[:, i])
        assert isinstance(verdict, bool)
        if not verdict:
            free.append(iks[:, i])
    assert free
    visualizer.show_conf(free[0])
    assert len(list(tmp_path.glob("*.png"))) == 1


# === threeD/exercise_5_graph.py ===============================================================


@pytest.mark.parametrize(
    "cwd, script",
    [(REPO / "threeD", "exercise_5_graph.py"), (REPO, "threeD/exercise_5_graph.py")],
    ids=["inside-threeD", "from-root"],
)
def test_exercise_5_graph_runs_as_a_script(tmp_path, cwd, script):
    proc = run_python([script, "--samples", "2000", "--out", str(tmp_path)], cwd, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "inflation_study.json").is_file()
    json.loads((tmp_path / "inflation_study.json").read_text())
    png = tmp_path / "inflation_study.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.search(r"stand[- ]?in", proc.stdout, re.IGNORECASE), proc.stdout


def test_ur5e_params_signature_defaults():
    params = inspect.signature(UR5e_PARAMS).parameters
    assert params["inflation_factor"].default == 1.0
    assert params["tool_lenght"].default == 0.135


def test_threed_modules_import_without_the_package_prefix(tmp_path):
    """From inside threeD/ the course's templates import `kinematics`, `building_blocks`, ...;
    a Transform made by the plain `kinematics` is the package's Transform."""
    code = (
        "from kinematics import UR5e_PARAMS, Transform\n"
        "from environment import Environment\n"
        "from building_blocks import BuildingBlocks3D\n"
        "from visualizer import Visualize_UR\n"
        "from inverse_kinematics import DH_matrix_UR5e, inverse_kinematic_solution\n"
        "import threeD.kinematics\n"
        "p = UR5e_PARAMS(inflation_factor=1); t = Transform(p)\n"
        "bb = BuildingBlocks3D(transform=t, ur_params=p, env=Environment(env_idx=1))\n"
        "assert Transform is threeD.kinematics.Transform and bb.transform is t\n"
        "print(bb.is_in_collision([0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0]))\n"
    )
    run = run_python(["-c", code], REPO / "threeD")
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip() == "False"
    # The inverse-kinematics module's own example, run as the course runs it: a script in
    # threeD/ (here with the working directory elsewhere, so that its PNG lands in tmp_path).
    run = run_python([str(REPO / "threeD" / "inverse_kinematics.py")], tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "8 of 8 columns reach the pose without collision" in run.stdout
    assert len(list(tmp_path.glob("ur5e_conf_*.png"))) == 1


# === RRTTree.py ===============================================================================


def random_tree(bb2d, n=50, seed=0):
    rng = np.random.default_rng(seed)
    tree = RRTTree(bb=bb2d, task="mp")
    configs = rng.uniform(-PI, PI, size=(n, 4))
    ids = [tree.add_vertex(config=configs[0])]
    costs = {ids[0]: 0.0}
    parents = {}
    for q in configs[1:]:
        vid = tree.add_vertex(config=q)
        parent = int(rng.choice(ids))
        cost = float(rng.uniform(0.1, 2.0))
        tree.add_edge(sid=parent, eid=vid, edge_cost=cost)
        parents[vid] = parent
        costs[vid] = costs[parent] + cost
        ids.append(vid)
    return tree, configs, ids, parents, costs


def test_rrt_tree_vertices_edges_and_costs(bb2d):
    tree, configs, ids, parents, costs = random_tree(bb2d)
    assert ids[0] == 0
    assert tree.get_root_id() == 0
    assert ids == list(range(len(configs)))
    assert len(tree.vertices) == len(configs)
    for vid in ids:
        assert np.allclose(tree.vertices[vid].config, configs[vid])
        assert tree.vertices[vid].cost == pytest.approx(costs[vid])
    assert len(tree.edges) == len(configs) - 1
    for child, parent in parents.items():
        assert tree.edges[child] == parent


def test_rrt_tree_lookups_and_edges_as_states(bb2d):
    tree, configs, _, parents, _ = random_tree(bb2d)
    absent = np.array([3.0, 3.0, 3.0, 3.0])
    assert tree.is_goal_exists(config=configs[17]) is True
    assert tree.is_goal_exists(config=absent) is False
    assert np.allclose(tree.get_vertex_for_config(config=configs[17]).config, configs[17])
    assert tree.get_idx_for_config(config=configs[17]) == 17
    assert tree.get_idx_for_config(config=absent) is None

    states = tree.get_edges_as_states()
    assert isinstance(states, list)
    assert len(states) == len(parents)
    want = {(tuple(configs[p].round(12)), tuple(configs[c].round(12))) for c, p in parents.items()}
    got = {
        (tuple(np.asarray(a, dtype=float).round(12)), tuple(np.asarray(b, dtype=float).round(12)))
        for a, b in states
    }
    assert got == want


def test_rrt_tree_nearest_config_by_brute_force(bb2d):
    tree, configs, _, _, _ = random_tree(bb2d)
    rng = np.random.default_rng(1)
    for query in rng.uniform(-PI, PI, size=(10, 4)):
        answer = tree.get_nearest_config(config=query)
        assert isinstance(answer, tuple) and len(answer) == 2
        vid, conf = answer
        dists = [bb2d.compute_distance(prev_config=c, next_config=query) for c in configs]
        assert vid == int(np.argmin(dists))
        assert np.allclose(conf, configs[vid])


def test_rrt_tree_k_nearest_by_brute_force(bb2d):
    tree, configs, _, _, _ = random_tree(bb2d)
    rng = np.random.default_rng(2)
    for query in rng.uniform(-PI, PI, size=(10, 4)):
        ids, confs = tree.get_k_nearest_neighbors(config=query, k=5)
        dists = [bb2d.compute_distance(prev_config=c, next_config=query) for c in configs]
        want = set(np.argsort(dists)[:5].tolist())
        assert {int(i) for i in ids} == want
        assert len(confs) == 5
        for i, c in zip(ids, confs, strict=True):
            assert np.allclose(c, configs[int(i)])


# === the course's run.py, as a driver ==========================================================


def test_course_run_py_driver_end_to_end(tmp_path, monkeypatch):
    """The course's driver functions (run_2d, run_prm, generate_graph, run_3d), written the way
    its run.py writes them: keywords, relative map path, np.random.seed, plots shown."""
    from threeD.visualizer import Visualize_UR
    from twoD.visualizer import Visualizer

    (tmp_path / "twoD").mkdir()
    shutil.copy(MAP_MP, tmp_path / "twoD" / "map_mp.json")
    monkeypatch.chdir(tmp_path)

    def run_2d():
        conf = np.array([0.78, -0.78, 0.0, 0.0])
        planning_env = MapEnvironment(json_file="./twoD/map_mp.json")
        bb = BuildingBlocks2D(planning_env)
        visualizer = Visualizer(bb)
        visualizer.visualize_map(conf)
        robot_positions = bb.compute_forward_kinematics(given_config=conf)
        return bb.validate_robot(robot_positions=robot_positions), bb.config_validity_checker(
            config=conf
        )

    def run_prm():
        conf1 = np.array([0.78, -0.78, 0.0, 0.0])
        conf2 = np.array([0.8, 0.8, 0.3, 0.5])
        planning_env = MapEnvironment(json_file="./twoD/map_mp.json")
        bb = BuildingBlocks2D(planning_env)
        visualizer = Visualizer(bb)
        prm = PRMController(conf1, conf2, bb)
        n = 300
        plan = prm.run_PRM(num_coords=n, k=10 * np.log(n))
        if plan is None:
            return None, None, bb
        cost = bb.compute_path_cost(plan)
        visualizer.visualize_plan_as_gif(plan)
        # The drivers draw the end effector's positions as a plan of (N, 2) workspace points.
        ee_plan = np.array([bb.compute_forward_kinematics(given_config=q)[-1] for q in plan])
        visualizer.visualize_map(conf1, plan=ee_plan, show_map=False)
        plt.close("all")
        return plan, cost, bb

    def generate_graph():
        conf1 = np.array([0.78, -0.78, 0.0, 0.0])
        conf2 = np.array([0.8, 0.8, 0.3, 0.5])
        bb = BuildingBlocks2D(MapEnvironment(json_file="./twoD/map_mp.json"))
        prm = PRMController(conf1, conf2, bb)
        # The course calls create_graph() bare (n = 100..700, as tested on a point robot above);
        # two sizes keep this run short. It draws and saves P1 and P2 itself.
        return prm.create_graph(base_number=100, how_many_to_add=100, num_searches=2)

    def run_3d():
        ur_params = UR5e_PARAMS(inflation_factor=1)
        env = Environment(env_idx=0)
        transform = Transform(ur_params)
        bb = BuildingBlocks3D(
            transform=transform, ur_params=ur_params, env=env, resolution=0.1, p_bias=0.05
        )
        visualizer = Visualize_UR(ur_params, env=env, transform=transform, bb=bb)
        conf = [-0.694, -1.376, -2.212, -1.122, 1.570, -2.26]
        visualizer.show_conf(conf)
        return bb.is_in_collision(conf)

    np.random.seed(0)
    assert run_2d() == (True, True)
    plan, cost, bb = run_prm()
    assert plan and np.allclose(plan[0], START) and np.allclose(plan[-1], GOAL)
    assert cost == pytest.approx(
        sum(np.linalg.norm(b - a) for a, b in zip(plan[:-1], plan[1:], strict=True))
    )
    assert all(bb.edge_validity_checker(config1=a, config2=b) for a, b in itertools.pairwise(plan))
    result = generate_graph()
    assert set(result) == set(K_RULES) and all(row["n"] == [100, 200] for row in result.values())
    assert run_3d() is False  # the spec's 5.2.2c configuration is free at inflation 1
    names = sorted(p.name.split("_")[0] for p in tmp_path.iterdir() if p.is_file())
    assert names == ["map", "plan", "prm", "prm", "ur5e"], names
    # The course's drivers seed numpy's global state: the same seed, the same plan.
    np.random.seed(0)
    run_2d()
    again = PRMController(START, GOAL, bb).run_PRM(num_coords=300, k=10 * np.log(300))
    again_cost = bb.compute_path_cost(again)
    assert again_cost == cost and len(again) == len(plan)
    assert all(np.array_equal(a, b) for a, b in zip(plan, again, strict=True))
