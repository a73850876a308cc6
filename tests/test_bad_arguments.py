"""Hostile arguments to the course-facing classes: a ValueError naming the argument, never a
silent wrong answer, a numpy warning, another exception type or unbounded work."""

import json
import math
import warnings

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
