"""The generic PRM and RRT planning for the UR5e: paths re-checked at a five times finer step."""

import numpy as np
import pytest

from tests.threeD.ur5e_paths import (
    CONF1,
    CONF2,
    RESOLUTION,
    assert_valid_path,
    blocks,
    first_colliding_segment,
)
from threeD.environment import query
from twoD.prm import PRMController
from twoD.rrt import RRTPlanner


def test_the_fine_recheck_rejects_the_straight_motion_through_the_wall():
    # The straight conf1 -> conf2 passes through the wall of env 1 (section 5.2.4), so the
    # re-check used below must flag it; it would not in the empty env 0.
    assert first_colliding_segment(np.stack([CONF1, CONF2]), 1) == 0
    assert first_colliding_segment(np.stack([CONF1, CONF2]), 0) is None


@pytest.mark.parametrize("env_idx", [2, 3])
def test_the_queries_of_env_2_and_3_are_valid_and_blocked_by_the_obstacles(env_idx):
    start, goal = query(env_idx)
    bb = blocks(env_idx)
    assert np.all(bb.config_validity_checker(np.stack([start, goal])))
    assert not bb.edge_validity_checker(start, goal)
    assert blocks(0).edge_validity_checker(start, goal)
    # conf1 of the spec collides in these environments, hence the queries of their own.
    assert not bb.config_validity_checker(CONF1)


def test_env_1_uses_the_spec_pair():
    start, goal = query(1)
    np.testing.assert_array_equal(start, CONF1)
    np.testing.assert_array_equal(goal, CONF2)


@pytest.mark.parametrize(("env_idx", "seed"), [(1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (3, 0)])
def test_prm_paths_are_collision_free_at_a_finer_step(env_idx, seed):
    start, goal = query(env_idx)
    bb = blocks(env_idx, resolution=RESOLUTION)
    prm = PRMController(start, goal, bb, seed=seed)
    path = prm.run_PRM(200, 10)
    assert_valid_path(path, env_idx, start, goal)
    assert prm.cost == pytest.approx(bb.compute_path_cost(path))
    # The straight motion is blocked, so the path is a detour, longer than the straight line.
    assert prm.cost > bb.compute_distance(start, goal)


@pytest.mark.parametrize(
    ("env_idx", "seed"), [(1, 0), (1, 1), (1, 2), (1, 3), (1, 4), (2, 0), (2, 1), (3, 0), (3, 1)]
)
def test_rrt_paths_are_collision_free_at_a_finer_step(env_idx, seed):
    start, goal = query(env_idx)
    bb = blocks(env_idx, resolution=RESOLUTION)
    result = RRTPlanner(bb, start, goal, max_step=0.5, p_bias=0.05, seed=seed).plan()
    assert_valid_path(result.path, env_idx, start, goal)
    steps = bb.compute_distance(result.path[:-1], result.path[1:])
    assert np.all(steps <= 0.5 + 1e-9)
    assert result.cost == pytest.approx(bb.compute_path_cost(result.path))
    assert result.cost > bb.compute_distance(start, goal)


@pytest.mark.parametrize("planner", ["prm", "rrt"])
def test_planning_with_certified_edges(planner):
    bb = blocks(1, certify_edges=True)
    if planner == "prm":
        path = PRMController(CONF1, CONF2, bb, seed=1).run_PRM(100, 10)
    else:
        path = RRTPlanner(bb, CONF1, CONF2, seed=1).plan().path
    assert_valid_path(path, 1, CONF1, CONF2)
    assert np.all(bb.certified_edge_validity_checker(path[:-1], path[1:]))


def test_ur5e_planning_is_reproducible():
    def rrt(seed):
        return RRTPlanner(blocks(1), CONF1, CONF2, seed=seed).plan().path

    def prm(seed):
        return PRMController(CONF1, CONF2, blocks(1), seed=seed).run_PRM(100, 10)

    np.testing.assert_array_equal(rrt(3), rrt(3))
    np.testing.assert_array_equal(prm(3), prm(3))
