"""Hostile arguments to the course-facing classes: a ValueError naming the argument, never a
silent wrong answer, a numpy warning, another exception type or unbounded work."""

import json
import math
import warnings
from fractions import Fraction

import numpy as np
import pytest

from tests.conftest import PointSpace
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS
from twoD import checks
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import MAX_MILESTONES, PRMController
from twoD.rrt import RRTPlanner


@pytest.fixture(scope="module")
def bb2():
    return BuildingBlocks2D(MapEnvironment())


def test_angles_too_large_for_their_sine_are_refused(bb2):
    # At 1e17 rad the float has no digits left below a turn: FK and the end-effector angle
    # would disagree (the angle came out 0.0 against the FK's -2.658).
    for q in ([1e17, 0, 0, 0], [0, 0, 0, -2e6]):
        with pytest.raises(ValueError, match=r"within \+-1e\+06 rad"):
            bb2.compute_ee_angle(given_config=q)
        with pytest.raises(ValueError, match="given_config"):
            bb2.compute_forward_kinematics(given_config=q)
    big = checks.MAX_ABS_ANGLE
    q = np.array([big, 0.0, 0.0, 0.0])  # the bound itself is allowed, and FK agrees with it
    fk = bb2.compute_forward_kinematics(given_config=q)
    ee = np.arctan2(*(fk[-1] - fk[-2])[::-1])
    assert math.isclose(bb2.compute_ee_angle(given_config=q), ee, abs_tol=1e-8)


def test_planar_distance_checks_its_arguments_and_pairs_batches(bb2):
    assert bb2.compute_distance([0, 0, 0, 0], [3, 4, 0, 0]) == 5.0
    a = np.array([[0, 0, 0, 0], [1, 1, 1, 1.0]])
    # A single configuration pairs with every row of a batch.
    np.testing.assert_array_equal(bb2.compute_distance(a, [0, 0, 0, 0]), [0.0, 2.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning: refused before the arithmetic
        for bad in ([np.nan, 0, 0, 0], [1e308, 0, 0, 0], [0, 0, 0]):
            with pytest.raises(ValueError, match="prev_config"):
                bb2.compute_distance(bad, [0, 0, 0, 0])
    with pytest.raises(ValueError, match="as many configurations"):
        bb2.compute_distance(np.zeros((3, 4)), np.zeros((2, 4)))


def test_a_path_cost_of_no_path_says_so(bb2):
    assert bb2.compute_path_cost([]) == 0.0  # an empty path costs nothing
    assert bb2.compute_path_cost([[0, 0, 0, 0], [3, 4, 0, 0]]) == 5.0
    bb3 = BuildingBlocks3D.for_env(0)
    for bb in (bb2, bb3):
        with pytest.raises(ValueError, match="path must be"):
            bb.compute_path_cost(None)


def test_link_angle_refuses_what_is_not_a_finite_angle(bb2):
    assert bb2.compute_link_angle(3.0, 1.0) == pytest.approx(4.0 - 2 * math.pi)
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(ValueError, match="finite angles"):
            bb2.compute_link_angle(bad, 0.0)


@pytest.mark.parametrize("bad", [None, 5, b"map.json", ["map.json"]])
def test_a_map_is_named_by_a_path(bad):
    with pytest.raises(ValueError, match="json_file must be a path"):
        MapEnvironment(json_file=bad)


def test_a_map_giving_a_key_twice_or_absurd_sizes_is_refused(tmp_path):
    twice = tmp_path / "twice.json"
    twice.write_text('{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [], "HEIGHT": 20}')
    with pytest.raises(ValueError, match="key 'HEIGHT' appears twice"):
        MapEnvironment(json_file=twice)
    huge = tmp_path / "huge.json"
    huge.write_text(json.dumps({"WIDTH": 10**26, "HEIGHT": 300, "OBSTACLES": []}))
    with pytest.raises(ValueError, match="at most 1e"):
        MapEnvironment(json_file=huge)
    loop = tmp_path / "loop.json"
    loop.symlink_to(loop)
    with pytest.raises(FileNotFoundError, match="link loop"):
        MapEnvironment(json_file=loop)


@pytest.mark.parametrize("factor", [0, -1.0, np.nan, 100.5, 1e308])
def test_inflation_factor_out_of_range(factor):
    with pytest.raises(ValueError, match=r"inflation_factor must be a number in \(0, 100\]"):
        UR5e_PARAMS(inflation_factor=factor)


@pytest.mark.filterwarnings("ignore:the matrix subclass:PendingDeprecationWarning")
def test_global_sphere_coords_need_every_link_pose():
    t = Transform(UR5e_PARAMS())
    poses = t.get_trans_matrix(np.zeros(6))
    coords = t.get_global_sphere_coords(poses)
    for link, centres in t.conf2sphere_coords(np.zeros(6)).items():
        np.testing.assert_allclose(coords[link], centres, atol=1e-12)
    missing = {k: v for k, v in poses.items() if k != "wrist_3_link"}
    wrong = {**poses, "forearm_link": np.eye(3)}
    # The course's own kinematics gives np.matrix poses: the same centres.
    as_matrices = {k: np.matrix(v) for k, v in poses.items()}
    for link, centres in t.get_global_sphere_coords(as_matrices).items():
        np.testing.assert_allclose(centres, coords[link], atol=1e-12)
    for bad, what in (({"x": 1}, "keys"), (None, "NoneType"), (missing, "keys")):
        with pytest.raises(ValueError, match=what):
            t.get_global_sphere_coords(bad)
    with pytest.raises(ValueError, match="forearm_link.*4x4"):
        t.get_global_sphere_coords(wrong)


@pytest.mark.parametrize("env", [None, 1, "env"])
def test_building_blocks_need_an_environment(env):
    params = UR5e_PARAMS()
    with pytest.raises(ValueError, match="env must be an Environment"):
        BuildingBlocks3D(Transform(params), params, env)
    BuildingBlocks3D(Transform(params), params, Environment(0))  # the real one is taken

    class CourseEnvironment:  # what the course's environment module provides: spheres
        obstacles = np.array([[0.5, 0.5, 0.5]])
        radius = 0.05

    bb = BuildingBlocks3D(Transform(params), params, CourseEnvironment())
    assert bb.env.radius == 0.05


def test_requests_for_absurd_numbers_of_milestones_are_refused_at_once(bb2):
    prm = PRMController([0.78, -0.78, 0, 0], [0.8, 0.8, 0.3, 0.5], bb2, seed=0)
    with pytest.raises(ValueError, match=f"at most {MAX_MILESTONES:,}"):
        prm.gen_coords(n=10**12)
    with pytest.raises(ValueError, match=f"at most {MAX_MILESTONES:,}"):
        prm.run_PRM(num_coords=10**30, k=5)
    with pytest.raises(ValueError, match="would need more than"):
        prm.create_graph(10**9, 100, 2)
    with pytest.raises(ValueError, match="would need more than"):
        prm.create_graph(1, 1, 10**12)  # a list of 10**12 n would exhaust memory first
    assert len(prm.gen_coords(n=3)) == 3


def test_a_goal_only_rrt_stops_at_its_first_blocked_extension():
    # A wall between start and goal: with p_bias = 1 every sample is the goal, the first
    # extension hits the wall, and every later sample would repeat it.
    space = PointSpace.square(boxes=[(4.0, 0.0, 6.0, 10.0)])
    rrt = RRTPlanner(space, [1.0, 5.0], [9.0, 5.0], max_step=1.0, p_bias=1.0, seed=0)
    first = rrt.plan()
    # Steps of 1 from x = 1 reach x = 2 and 3; the third, to x = 4, touches the wall (touching
    # counts as meeting it) and ends the search: nodes at x = 1, 2, 3.
    assert first.path is None and first.iterations == 3 and first.nodes == 3
    np.testing.assert_array_equal(first.tree.configs[:, 0], [1.0, 2.0, 3.0])
    # With a little exploration it goes on sampling up to its bound.
    rrt = RRTPlanner(space, [1.0, 5.0], [9.0, 5.0], 1.0, p_bias=0.9, seed=0, max_iterations=50)
    assert rrt.plan().iterations == 50


# --- numbers where numbers belong: one shared check, a ValueError naming the value ------------

NOT_NUMBERS = ["1", b"1", True, np.bool_(False), 1 + 2j, {"a": 1}, None, object()]


def machin_pi(digits: int) -> Fraction:
    """pi to ``digits`` decimals, exactly as a fraction, by Machin's formula in integers:
    pi = 16 atan(1/5) - 4 atan(1/239)."""
    scale = 10 ** (digits + 10)

    def atan_inv(x: int) -> int:
        total, term, n, sign = 0, scale // x, 1, 1
        while term:
            total += sign * (term // n)
            term //= x * x
            n, sign = n + 2, -sign
        return total

    return Fraction(16 * atan_inv(5) - 4 * atan_inv(239), scale)


PI_EXACT = machin_pi(400)


def wrapped_exactly(x: float) -> float:
    """The angle ``x`` (a float, taken exactly) wrapped to [-pi, pi], in exact arithmetic."""
    turn = 2 * PI_EXACT
    exact = Fraction(x)
    return float(exact - turn * round(exact / turn))


def test_link_angles_of_any_size_are_wrapped_exactly(bb2):
    # The float 1e17 is 10**17 exactly; 10**17 rad lies -2.658... rad from a whole turn.
    assert bb2.compute_link_angle(1e17, 0) == pytest.approx(-2.6584887370946806, abs=1e-12)
    assert wrapped_exactly(1e17) == pytest.approx(-2.6584887370946806, abs=1e-12)
    rng = np.random.default_rng(25)
    a = rng.uniform(-1, 1, 400) * 10.0 ** rng.uniform(0, 300, 400)
    b = rng.uniform(-1, 1, 400) * 10.0 ** rng.uniform(0, 30, 400)
    got = bb2.compute_link_angle(a, b)
    for x, y, angle in zip(a, b, got, strict=True):
        want = wrapped_exactly(wrapped_exactly(x) + wrapped_exactly(y))
        gap = abs(angle - want)
        assert min(gap, 2 * math.pi - gap) < 1e-9, (x, y, angle, want)
        assert -math.pi <= angle <= math.pi
    # The course's answers for angles of [-pi, pi] are kept: pi stays pi, one turn comes off.
    assert bb2.compute_link_angle(math.pi, 0.0) == math.pi
    assert bb2.compute_link_angle(3.0, 1.0) == 4.0 - 2 * math.pi


@pytest.mark.parametrize("bad", NOT_NUMBERS)
def test_link_angles_must_be_numbers(bb2, bad):
    for args in ((bad, 0.0), (0.0, bad), ([0.1, bad], 0.0)):
        with pytest.raises(ValueError, match="(link|given)_angle must be"):
            bb2.compute_link_angle(*args)


@pytest.mark.parametrize("bad", NOT_NUMBERS)
def test_configurations_and_positions_must_be_numbers(bb2, bad):
    start, goal = [0.78, -0.78, 0.0, 0.0], [0.8, 0.8, 0.3, 0.5]
    positions = bb2.compute_forward_kinematics(start).tolist()
    positions[1][0] = bad
    with pytest.raises(ValueError, match="robot_positions must be"):
        bb2.validate_robot(robot_positions=positions)
    with pytest.raises(ValueError, match="robot_positions must be"):
        bb2.validate_robot(robot_positions=bad)
    for args in (([*start[:3], bad], goal), (start, [bad, *goal[1:]]), (bad, goal)):
        with pytest.raises(ValueError, match="(start|goal) must be"):
            PRMController(*args, bb2, seed=0)
    prm = PRMController(start, goal, bb2, seed=0)
    with pytest.raises(ValueError, match="config must be"):
        prm.find_nearest_neighbour([0.1, bad, 0.0, 0.0], k=1)
    with pytest.raises(ValueError, match="configs must be"):
        prm.add_to_graph([[0.1, bad, 0.0, 0.0]], k=1)


def test_strings_are_not_read_as_numbers(bb2):
    # '1' + '2' made 3.0, and string coordinates passed for numbers.
    with pytest.raises(ValueError, match=r"link_angle must be .*got '1'"):
        bb2.compute_link_angle("1", "2")
    with pytest.raises(ValueError, match="robot_positions must be"):
        bb2.validate_robot([["80", "0"], ["150", "0"], ["190", "0"], ["230", "0"]])
    with pytest.raises(ValueError, match="start must be"):
        PRMController(["0.78", "-0.78", "0", "0"], [0.8, 0.8, 0.3, 0.5], bb2)


def test_a_planner_needs_a_planning_space():
    for bad in (None, 5, "bb"):
        with pytest.raises(ValueError, match="bb must be a planning space"):
            PRMController([0.0, 0.0], [1.0, 1.0], bad)


def test_a_path_cost_takes_a_sequence_of_configurations(bb2):
    path = [[0.0, 0.0, 0.0, 0.0], [3.0, 4.0, 0.0, 0.0]]
    assert bb2.compute_path_cost(path) == 5.0
    for bb in (bb2, BuildingBlocks3D.for_env(0)):
        for bad in (iter(path), (p for p in path), {"a": 1}, "path"):
            with pytest.raises(ValueError, match="path must be"):
                bb.compute_path_cost(bad)


def test_map_points_must_be_points(bb2):
    env = bb2.env
    for bad in (None, "xy", {"x": 1}, [[1, "2"]], [1.0], True):
        with pytest.raises(ValueError, match="points must be"):
            env.contains_points(bad)
    assert env.contains_points([[10, 10], [-1, 10]]).tolist() == [True, False]


@pytest.mark.parametrize("bad", ["5", 2.5, True, 0, -1, None])
def test_edge_checks_take_a_positive_whole_max_configs(bad):
    bb = BuildingBlocks3D.for_env(0)
    q = np.deg2rad([20, -90, 90, -90, -90, -10])
    with pytest.raises(ValueError, match=f"max_configs must be a positive integer, got {bad!r}"):
        bb.edge_validity_checker(q, q + 0.1, max_configs=bad)
    assert bb.edge_validity_checker(q, q + 0.1, max_configs=5) is True


# --- the UR5e's parameters and obstacles ---------------------------------------------------------


@pytest.mark.parametrize("value", [0.5, "abc", None])
def test_the_tool_length_is_fixed_with_its_sphere_model(value):
    params = UR5e_PARAMS(tool_lenght=0.135)
    tool = [g for g in params.ur_geometry if g[0] == "wrist_3_link"]
    spheres = Transform(params).local_sphere_coords["wrist_3_link"]
    for name in ("tool_lenght", "tool_length"):
        with pytest.raises(AttributeError, match="fixed when the parameters are made"):
            setattr(params, name, value)
    # Nothing moved: the number and the spheres built from it agree.
    assert params.tool_lenght == params.tool_length == 0.135
    assert [g for g in params.ur_geometry if g[0] == "wrist_3_link"] == tool
    assert len(spheres) == len(Transform(params).local_sphere_coords["wrist_3_link"])
    longer = UR5e_PARAMS(tool_lenght=0.5)  # the way to a longer tool: 14 spheres on it
    assert Transform(longer).segment_count[-1] == 14 == max(math.ceil(0.5 / 0.04) + 1, 3)


@pytest.mark.parametrize(
    "centres, radius, message",
    [
        (np.zeros((3, 2)), 0.05, r"obstacles must be centres \[x, y, z\].*shape \(3, 2\)"),
        (np.zeros((2, 3, 1)), 0.05, r"obstacles must be centres \[x, y, z\]"),
        ([[0, 0, "1"]], 0.05, "obstacles must be"),
        ([[0, 0, 1]], True, "radius must be a positive number of metres, got True"),
        ([[0, 0, 1]], "0.05", "radius must be a positive number of metres, got '0.05'"),
        ([[0, 0, 1]], 1 + 0j, "radius must be a positive number"),
        ([[0, 0, 1]], -0.05, "radius must be a positive number"),
        (np.zeros((2_000_001, 3)), 0.05, "at most 1,000,000 obstacle spheres"),
    ],
)
def test_obstacle_spheres_must_be_centres_and_a_radius(centres, radius, message):
    with pytest.raises(ValueError, match=message):
        Environment.from_spheres(centres, radius)


def test_one_centre_or_none_make_an_environment():
    assert Environment.from_spheres([0.1, 0.2, 0.3], 0.05).obstacles.tolist() == [[0.1, 0.2, 0.3]]
    assert Environment.from_spheres(np.zeros((0, 3)), 0.05).obstacles.shape == (0, 3)


@pytest.mark.parametrize(
    "args",
    [
        (0, 0, 1e6, 1e6, 1e6),  # 23 GB of centres before: refused before any is made
        (0, 0, 1e3, 1e3, 0.1),
        (0, 0, np.inf, 1, 1),
        (0, 0, "1", 1, 1),
    ],
)
def test_a_box_of_absurd_size_is_refused_up_front(args):
    env = Environment(0)
    obstacles: list = []
    with pytest.raises(ValueError, match=r"box|must be a finite number"):
        env.box(*args, obstacles)
    assert obstacles == []
    env.box(0, 0, 0.2, 0.2, 0.2, obstacles)  # a box of the homework's size
    assert len(obstacles) == 5 * 4 * 4  # ceil(0.2 / (2 r)) + 2 = 4 centres per extent


def test_a_wall_of_absurd_size_is_refused_up_front():
    env = Environment(0)
    with pytest.raises(ValueError, match="spheres; at most"):
        env.wall_x_const(0, -1e6, 1e6, 0, 1e6)


# --- poses of the inverse kinematics --------------------------------------------------------------


@pytest.mark.filterwarnings("ignore:the matrix subclass:PendingDeprecationWarning")
def test_a_pose_must_be_homogeneous():
    from threeD import inverse_kinematics as ik

    pose = ik.forward_kinematics(np.deg2rad([20, -90, 90, -90, -90, -10]))
    assert len(ik.inverse_kinematics(pose)) > 0
    for row in ([0, 0, 0, 2], [0, 0, 1, 1], [0.1, 0, 0, 1]):
        bad = pose.copy()
        bad[3] = row
        with pytest.raises(ValueError, match=r"bottom row must be \[0, 0, 0, 1\]"):
            ik.inverse_kinematics(bad)
        with pytest.raises(ValueError, match=r"bottom row must be \[0, 0, 0, 1\]"):
            ik.inverse_kinematic_solution(ik.DH_matrix_UR5e, np.matrix(bad))
    with pytest.raises(ValueError, match="pose must be"):
        ik.inverse_kinematics(pose.astype(str))


# --- long values are cut in messages --------------------------------------------------------------


def test_a_long_value_is_cut_in_the_message(bb2):
    long_word = list(range(1, 100_001))
    with pytest.raises(ValueError) as info:
        bb2.compute_link_angle("x" * 100_000, 0.0)
    assert len(str(info.value)) < 200 and "..." in str(info.value)
    with pytest.raises(ValueError) as info:
        PRMController([0.0] * 3 + ["x" * 100_000], [0.8, 0.8, 0.3, 0.5], bb2)
    assert len(str(info.value)) < 200
    with pytest.raises(ValueError) as info:
        checks.number(long_word, "L")
    assert len(str(info.value)) < 200 and "..." in str(info.value)
    assert checks.shown("x" * 10) == repr("x" * 10)
    assert len(checks.shown("x" * 1000)) <= 80


def test_numbers_too_large_for_a_float_are_not_finite():
    assert not checks.is_real(10**400)
    with pytest.raises(ValueError, match="WIDTH must be a finite number, got 1000"):
        checks.number(10**400, "WIDTH")
