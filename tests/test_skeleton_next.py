"""The next homework's blocks, driven the way its drivers call them.

The next homework (inspection planning) reuses this package's files: ``MapEnvironment(json_file=...,
task=...)``, the sampling and inspection blocks of ``BuildingBlocks2D``, ``RRTTree(bb, task)``
with any bb that has ``compute_distance``, and ``Visualizer.visualize_plan(plan=..., start=...,
goal=...)`` (shared/facts/skeleton_api.md). Every call uses the course's names and keywords;
known answers are worked out by hand. The course's own map class is the stand-in of
``tests/test_skeleton.py``. This homework's interface is in ``tests/test_skeleton.py``.
"""

import matplotlib

matplotlib.use("Agg")

import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402
from pathlib import Path  # noqa: E402

import imageio.v2 as imageio  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from RRTTree import RRTTree  # noqa: E402
from tests.test_skeleton import CourseMapEnvironment, hand_fk_2d, repo_pictures  # noqa: E402
from twoD.building_blocks import BuildingBlocks2D  # noqa: E402
from twoD.environment import MapEnvironment  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
MAP_IP = REPO / "twoD" / "map_ip.json"
MAP_MP = REPO / "twoD" / "map_mp.json"
PI = math.pi
IP_POINTS = np.array(json.loads(MAP_IP.read_text())["INSPECTION_POINTS"], dtype=float)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def bb_ip():
    return BuildingBlocks2D(MapEnvironment(json_file=str(MAP_IP), task="ip"))


def reach(ee, heading, link3_angle=0.0):
    """A configuration (4,) whose end effector is at ``ee`` with absolute angle ``heading`` and
    whose third link has absolute angle ``link3_angle``: the last two joints are placed back from
    the end effector, the first two by the law of cosines (elbow turning clockwise)."""
    j3 = np.asarray(ee, dtype=float) - 40 * np.array([math.cos(heading), math.sin(heading)])
    j2 = j3 - 40 * np.array([math.cos(link3_angle), math.sin(link3_angle)])
    elbow = -math.acos((j2 @ j2 - 80**2 - 70**2) / (2 * 80 * 70))
    t1 = math.atan2(j2[1], j2[0]) - math.atan2(70 * math.sin(elbow), 80 + 70 * math.cos(elbow))
    t2 = t1 + elbow
    return np.array([t1, elbow, link3_angle - t2, heading - link3_angle])


# Below the ring, looking up (heading pi/2): (95, 80) and (115, 80) on the ring's bottom wall are
# 31.6 away at 108.4 and 71.6 degrees (the view is 60..120); (80, 100) at 116.6 degrees and
# (115, 100) at 78.7, both within 60, lie behind that wall (the segments cross y = 80 at x = 90
# and 111, on the edge from (80, 80) to (130, 80)); (130, 90) is 47.2 away but at 58 degrees.
BELOW = reach((105, 50), PI / 2)
BELOW_SEEN = [[95, 80], [115, 80]]
# Under the ring's gap (x in 130..170), looking up: (130, 90) and (170, 90) on the gap's walls
# are 49.2 away at 114 and 66 degrees, seen through the gap (the segments cross y = 80 at
# x = 134.4 and 165.6, between the two bottom edges); (115, 100) and (185, 100) are 65.2 away.
GAP = reach((150, 45), PI / 2)
GAP_SEEN = [[130, 90], [170, 90]]


# === twoD/environment.py: MapEnvironment(json_file, task) ===================================


def test_task_ip_loads_the_inspection_points():
    env = MapEnvironment(json_file=str(MAP_IP), task="ip")
    assert env.task == "ip"
    assert isinstance(env.inspection_points, np.ndarray)
    assert env.inspection_points.shape == (14, 2)
    assert np.array_equal(env.inspection_points, IP_POINTS)
    assert MapEnvironment(json_file=str(MAP_MP), task="mp").inspection_points.shape == (0, 2)


def test_task_ip_needs_inspection_points_and_tasks_are_named():
    with pytest.raises(ValueError, match="task 'ip' needs .*INSPECTION_POINTS"):
        MapEnvironment(json_file=str(MAP_MP), task="ip")
    with pytest.raises(ValueError, match="task must be 'mp'"):
        MapEnvironment(json_file=str(MAP_IP), task="inspection")


# === twoD/building_blocks.py: the next homework's blocks ====================================


def test_hand_configurations_reach_their_end_effectors(bb_ip):
    for q, ee in ((BELOW, (105, 50)), (GAP, (150, 45))):
        assert np.allclose(hand_fk_2d(q)[-1], ee)
        assert bb_ip.compute_ee_angle(given_config=q) == pytest.approx(PI / 2)
        assert bb_ip.config_validity_checker(config=q) is True


@pytest.mark.parametrize("q, seen", [(BELOW, BELOW_SEEN), (GAP, GAP_SEEN)], ids=["below", "gap"])
def test_get_inspected_points_known_answers(bb_ip, q, seen):
    got = bb_ip.get_inspected_points(config=q)
    assert isinstance(got, np.ndarray) and got.shape == (2, 2)
    assert got.tolist() == seen
    # Turned away (heading -pi/2 from the same point): nothing in view.
    away = reach(hand_fk_2d(q)[-1], -PI / 2, link3_angle=0.5)
    assert np.allclose(hand_fk_2d(away)[-1], hand_fk_2d(q)[-1])
    assert bb_ip.get_inspected_points(config=away).shape == (0, 2)


def test_get_inspected_points_batch_is_the_single_call(bb_ip):
    rng = np.random.default_rng(0)
    configs = np.vstack([rng.uniform(-PI, PI, (300, 4)), BELOW, GAP])
    batch = bb_ip.get_inspected_points(config=configs)
    assert isinstance(batch, list) and len(batch) == len(configs)
    for q, points in zip(configs, batch, strict=True):
        assert np.array_equal(bb_ip.get_inspected_points(config=q), points)


def test_inspected_points_from_the_course_map_class(bb_ip):
    course_env = CourseMapEnvironment(json_file=str(MAP_IP), task="ip")
    assert not hasattr(course_env, "revision")
    bb = BuildingBlocks2D(course_env)
    rng = np.random.default_rng(1)
    configs = np.vstack([rng.uniform(-PI, PI, (1000, 4)), BELOW, GAP])
    ours = bb_ip.get_inspected_points(config=configs)
    theirs = bb.get_inspected_points(config=configs)
    assert sum(len(p) for p in ours) > 20
    assert all(np.array_equal(a, b) for a, b in zip(ours, theirs, strict=True))
    assert bb.compute_coverage(inspected_points=theirs[-1]) == pytest.approx(2 / 14)


@pytest.mark.parametrize(
    "vec, angle",
    [((1, 0), 0.0), ((0, 2), PI / 2), ((-3, 0), -PI), ((0, -1), -PI / 2), ((1, 1), PI / 4),
     ((-1, 1), 3 * PI / 4), ((-1, -1), -3 * PI / 4)],
)  # fmt: skip
def test_compute_angle_of_vector_known_answers(bb_ip, vec, angle):
    got = bb_ip.compute_angle_of_vector(vec=np.array(vec, dtype=float))
    assert isinstance(got, float)
    assert got == pytest.approx(angle, abs=1e-12)


def test_check_if_angle_in_range_plain_and_across_pi(bb_ip):
    # The course's range: the end effector's angle -+ ee_fov / 2, each end wrapped.
    def ee_range(heading):
        return np.array(
            [
                bb_ip.compute_link_angle(link_angle=heading, given_angle=-bb_ip.ee_fov / 2),
                bb_ip.compute_link_angle(link_angle=heading, given_angle=bb_ip.ee_fov / 2),
            ]
        )

    plain = ee_range(0.0)  # [-pi/6, pi/6]
    for angle, inside in ((0.0, True), (0.5, True), (PI / 6, True), (0.53, False), (-0.53, False)):
        assert bb_ip.check_if_angle_in_range(angle=angle, ee_range=plain) is inside
    across = ee_range(PI)  # [5 pi/6, -5 pi/6], through pi
    assert across[0] == pytest.approx(5 * PI / 6) and across[1] == pytest.approx(-5 * PI / 6)
    for angle, inside in ((PI, True), (-PI, True), (2.7, True), (-2.7, True), (2.5, False),
                          (0.0, False), (-2.5, False)):  # fmt: skip
        assert bb_ip.check_if_angle_in_range(angle=angle, ee_range=across) is inside


def test_compute_union_of_points(bb_ip):
    a = np.array([[95.0, 80.0], [115.0, 80.0]])
    b = np.array([[115.0, 80.0], [130.0, 90.0]])
    union = bb_ip.compute_union_of_points(points1=a, points2=b)
    assert union.shape == (3, 2)
    assert {tuple(p) for p in union} == {(95, 80), (115, 80), (130, 90)}
    # The course's code starts from np.array([]) (shape (0,)) when nothing is inspected yet.
    assert np.array_equal(bb_ip.compute_union_of_points(points1=np.array([]), points2=a), a)
    assert bb_ip.compute_union_of_points(points1=[], points2=np.array([])).shape == (0, 2)


def test_compute_coverage(bb_ip):
    seen = bb_ip.get_inspected_points(config=BELOW)
    assert bb_ip.compute_coverage(inspected_points=seen) == pytest.approx(2 / 14)
    both = bb_ip.compute_union_of_points(seen, bb_ip.get_inspected_points(config=GAP))
    assert bb_ip.compute_coverage(inspected_points=both) == pytest.approx(4 / 14)
    assert bb_ip.compute_coverage(inspected_points=np.array([])) == 0.0
    assert bb_ip.compute_coverage(inspected_points=IP_POINTS) == 1.0
    with pytest.raises(ValueError, match=r"\(1, 2\) is not one of the map's inspection points"):
        bb_ip.compute_coverage(inspected_points=[[1, 2]])


def test_sample_random_config_goal_bias_validity_and_seed(bb_ip):
    goal = GAP
    assert np.array_equal(bb_ip.sample_random_config(goal_prob=1.0, goal=goal), goal)
    np.random.seed(5)
    draws = np.array([bb_ip.sample_random_config(goal_prob=0.0, goal=goal) for _ in range(40)])
    assert draws.shape == (40, 4)
    assert np.all(np.abs(draws) <= PI)
    assert bb_ip.config_validity_checker(config=draws).all()
    assert len({tuple(q) for q in draws}) == 40
    np.random.seed(5)
    again = np.array([bb_ip.sample_random_config(goal_prob=0.0, goal=goal) for _ in range(40)])
    assert np.array_equal(draws, again)  # the course's np.random.seed repeats the samples
    np.random.seed(6)
    mixed = [bb_ip.sample_random_config(goal_prob=0.3, goal=goal) for _ in range(400)]
    share = np.mean([np.array_equal(q, goal) for q in mixed])
    assert 0.2 < share < 0.4  # 0.3 -+ 4 standard deviations of 400 draws


# === RRTTree.py: any bb with compute_distance, and the inspection task ======================


class CoursePointRobot:
    """The next homework's point robot as its tree sees it: compute_distance of one pair at a
    time (here the Manhattan distance, so that a tree assuming Euclidean would fail) and the
    course's compute_coverage; no dof, no metric_weights."""

    def __init__(self, points):
        self.points = np.asarray(points, dtype=float)

    def compute_distance(self, prev_config, next_config):
        return float(np.sum(np.abs(np.array(next_config) - np.array(prev_config))))

    def compute_coverage(self, inspected_points):
        return len(inspected_points) / len(self.points)


def test_rrt_tree_with_a_bb_that_only_measures_distances():
    robot = CoursePointRobot(IP_POINTS)
    assert not hasattr(robot, "dof") and not hasattr(robot, "metric_weights")
    tree = RRTTree(bb=robot, task="mp")
    rng = np.random.default_rng(3)
    configs = rng.uniform(0, 300, (80, 2))
    assert tree.add_vertex(config=configs[0]) == 0
    for i, q in enumerate(configs[1:], start=1):
        vid = tree.add_vertex(config=q)
        tree.add_edge(sid=i - 1, eid=vid, edge_cost=robot.compute_distance(configs[i - 1], q))
    assert tree.dof == 2  # from the first configuration
    for query in rng.uniform(0, 300, (30, 2)):
        l1 = np.abs(configs - query).sum(axis=1)
        vid, conf = tree.get_nearest_config(config=query)
        assert vid == int(np.argmin(l1)) and np.array_equal(conf, configs[vid])
        ids, confs = tree.get_k_nearest_neighbors(config=query, k=4)
        assert sorted(ids) == sorted(np.argsort(l1)[:4].tolist())
    total = sum(
        robot.compute_distance(a, b) for a, b in zip(configs[:-1], configs[1:], strict=True)
    )
    assert tree.vertices[79].cost == pytest.approx(total)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        tree.add_vertex(config=[1.0, 2.0, 3.0])


def test_rrt_tree_ip_keeps_the_best_coverage():
    robot = CoursePointRobot(IP_POINTS)
    tree = RRTTree(bb=robot, task="ip")
    assert (tree.max_coverage, tree.max_coverage_id) == (0, 0)
    seen = [IP_POINTS[:1], IP_POINTS[:3], IP_POINTS[:2], IP_POINTS[:3], IP_POINTS[:5]]
    best = []
    for i, points in enumerate(seen):
        vid = tree.add_vertex(config=[float(i), 0.0], inspected_points=points)
        assert tree.vertices[vid].inspected_points is points
        best.append((tree.max_coverage, tree.max_coverage_id))
    # Coverage 1/14, 3/14, 2/14, 3/14 (not larger: the first vertex with 3/14 stays), 5/14.
    assert best == [(1 / 14, 0), (3 / 14, 1), (3 / 14, 1), (3 / 14, 1), (5 / 14, 4)]
    tree.add_vertex(config=[9.0, 9.0])  # no inspected points: the best stays
    assert (tree.max_coverage, tree.max_coverage_id) == (5 / 14, 4)

    class DistanceOnly:
        def compute_distance(self, prev_config, next_config):
            return 0.0

    with pytest.raises(ValueError, match="compute_coverage"):
        RRTTree(bb=DistanceOnly(), task="ip")


def test_rrt_tree_ip_with_the_arm_on_the_inspection_map(bb_ip):
    tree = RRTTree(bb=bb_ip, task="ip")
    rng = np.random.default_rng(4)
    configs = [BELOW, *rng.uniform(-PI, PI, (40, 4)), GAP]
    union = np.array([])
    for q in configs:
        union = bb_ip.compute_union_of_points(union, bb_ip.get_inspected_points(config=q))
        tree.add_vertex(config=q, inspected_points=union)  # each vertex: all seen so far
    assert tree.max_coverage == pytest.approx(len(union) / 14)
    assert tree.max_coverage >= 4 / 14  # BELOW's two and GAP's two at least
    want = [bb_ip.compute_coverage(tree.vertices[i].inspected_points) for i in tree.vertices]
    assert tree.max_coverage_id == int(np.argmax(want))


# === twoD/visualizer.py: visualize_plan(plan, start, goal) ==================================


@pytest.mark.parametrize("form", ["keywords", "positional"])
def test_visualize_plan_with_start_and_goal_writes_a_gif(bb_ip, tmp_path, monkeypatch, form):
    from twoD.visualizer import Visualizer

    monkeypatch.chdir(tmp_path)
    before = repo_pictures()
    visualizer = Visualizer(bb=bb_ip)
    plan = [BELOW, BELOW + np.array([0.05, 0.0, 0.0, -0.05]), BELOW + np.array([0.1, 0, 0, -0.1])]
    if form == "keywords":
        out = visualizer.visualize_plan(plan=plan, start=plan[0], goal=plan[-1])
    else:
        out = visualizer.visualize_plan(plan, plan[0], plan[-1])
    gifs = list(tmp_path.glob("plan_*.gif"))
    assert gifs == [Path(out)]
    assert re.fullmatch(r"plan_[\d_-]+\.gif", gifs[0].name)
    frames = imageio.mimread(gifs[0])
    assert len(frames) >= 3
    assert repo_pictures() == before
