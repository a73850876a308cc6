"""The goal-biased RRT, on the point robot of tests/conftest.py among boxes (exact geometry), the
planar arm and the UR5e."""

import math

import numpy as np
import pytest

from tests.conftest import PointSpace
from twoD.rrt import RRTPlanner, goal_biased_sampler


def loop_distance(w, a, b):
    """Reference metric, one configuration at a time."""
    return math.sqrt(sum(wi * (ai - bi) ** 2 for wi, ai, bi in zip(w, a, b, strict=True)))


WALL_WITH_GAP = [(4, 0, 6, 4), (4, 6, 6, 10)]
FULL_WALL = [(4, 0, 6, 10)]


# --- the sampler ----------------------------------------------------------------------------------


def test_default_sampler_bias_limits_and_seed():
    limits = np.array([[-1.0, 2.0], [3.0, 4.0]])
    goal = np.array([0.5, 3.5])
    sample = goal_biased_sampler(limits, 0.2, seed=3)
    draws = np.array([sample(goal) for _ in range(10000)])
    is_goal = np.all(draws == goal, axis=1)
    # Binomial(10000, 0.2): standard deviation 0.004, so 0.02 is five of them.
    assert abs(is_goal.mean() - 0.2) < 0.02
    others = draws[~is_goal]
    assert np.all((others >= limits[:, 0]) & (others <= limits[:, 1]))
    assert others[:, 0].min() < -0.9 and others[:, 0].max() > 1.9
    again = goal_biased_sampler(limits, 0.2, seed=3)
    np.testing.assert_array_equal(draws[:50], [again(goal) for _ in range(50)])
    never = goal_biased_sampler(limits, 0.0, seed=3)
    assert not any(np.array_equal(never(goal), goal) for _ in range(1000))
    always = goal_biased_sampler(limits, 1.0, seed=3)
    assert all(np.array_equal(always(goal), goal) for _ in range(100))
    with pytest.raises(ValueError, match="p_bias"):
        goal_biased_sampler(limits, 1.5)
    with pytest.raises(ValueError, match="limits"):
        goal_biased_sampler([[1.0, 0.0], [3.0, 4.0]], 0.2)
    with pytest.raises(ValueError, match="limits"):
        goal_biased_sampler([0.0, 1.0], 0.2)


# --- the planner ----------------------------------------------------------------------------------


def test_rrt_in_free_space_with_full_bias_walks_straight_to_the_goal():
    # Start (1, 1) to goal (9, 7) is 10 long; steps of 3 go along (0.8, 0.6): after three steps the
    # vertex (8.2, 6.4) is 1 from the goal, which then joins directly.
    result = RRTPlanner(
        PointSpace.square(), [1, 1], [9, 7], max_step=3.0, p_bias=1.0, seed=0
    ).plan()
    np.testing.assert_allclose(result.path, [[1, 1], [3.4, 2.8], [5.8, 4.6], [8.2, 6.4], [9, 7]])
    assert result.iterations == 3
    assert result.nodes == 5
    assert result.cost == pytest.approx(10.0)


def test_rrt_start_next_to_goal_needs_no_sample():
    result = RRTPlanner(PointSpace.square(), [1, 1], [1.5, 1], max_step=1.0, seed=0).plan()
    np.testing.assert_array_equal(result.path, [[1, 1], [1.5, 1]])
    assert result.iterations == 0


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("weights", [(1.0, 1.0), (0.25, 4.0)])
def test_rrt_paths_through_a_gap_are_valid_and_respect_the_step(seed, weights):
    bb = PointSpace.square(WALL_WITH_GAP, weights)
    start, goal = np.array([1.0, 1.0]), np.array([9.0, 1.0])
    result = RRTPlanner(bb, start, goal, max_step=0.7, p_bias=0.1, seed=seed).plan()
    assert result.success
    path = result.path
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_array_equal(path[-1], goal)
    assert np.all(bb.config_validity_checker(path))
    assert np.all(bb.edge_validity_checker(path[:-1], path[1:]))
    # The path crosses the wall's line x = 5 only through the gap 4 < y < 6.
    assert path[:, 0].max() > 5
    steps = bb.compute_distance(path[:-1], path[1:])
    assert np.all(steps <= 0.7 + 1e-9)
    # Every step but the last (the jump onto the goal) is a full step unless it reached its sample.
    assert np.sum(np.isclose(steps, 0.7)) >= len(steps) // 2
    assert result.cost == pytest.approx(bb.compute_path_cost(path))
    assert result.cost == pytest.approx(result.tree.costs[-1])
    # A path around the wall is longer than the straight line through it.
    assert result.cost > float(bb.compute_distance(start, goal))


def test_every_tree_edge_is_valid_and_every_vertex_is_within_a_step_of_its_parent():
    bb = PointSpace.square(WALL_WITH_GAP, (0.5, 2.0))
    result = RRTPlanner(bb, [1, 1], [9, 1], max_step=0.7, seed=11).plan()
    tree = result.tree
    children = np.arange(1, len(tree))
    parents = tree.parents[1:]
    assert np.all(parents < children)
    assert np.all(bb.edge_validity_checker(tree.configs[parents], tree.configs[children]))
    edge = bb.compute_distance(tree.configs[parents], tree.configs[children])
    assert np.all(edge <= 0.7 + 1e-9)
    np.testing.assert_allclose(tree.costs[children], tree.costs[parents] + edge)


def test_same_seed_same_path_other_seed_other_path():
    def plan(seed):
        return RRTPlanner(PointSpace.square(WALL_WITH_GAP), [1, 1], [9, 1], seed=seed).plan()

    a, b, c = plan(5), plan(5), plan(6)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.cost == b.cost
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)


def test_rrt_gives_up_when_the_goal_is_cut_off():
    bb = PointSpace.square(FULL_WALL)
    seen = []
    result = RRTPlanner(bb, [1, 1], [9, 1], max_iterations=2500, seed=0).plan(
        lambda iterations, nodes: seen.append((iterations, nodes))
    )
    assert not result.success
    assert result.path is None and result.cost is None
    assert result.iterations == 2500
    assert [it for it, _ in seen] == [1000, 2000]
    assert seen[-1][1] <= result.nodes
    assert result.nodes > 50
    assert np.all(result.tree.configs[:, 0] < 4)


def test_rrt_draws_from_the_sampler_it_is_given():
    calls = []
    rng = np.random.default_rng(0)

    def sampler(goal_conf):
        calls.append(np.array(goal_conf))
        return rng.uniform(0, 10, size=2)

    goal = np.array([9.0, 9.0])
    result = RRTPlanner(
        PointSpace.square(), [1, 1], goal, sampler=sampler, max_iterations=2000
    ).plan()
    assert result.success
    assert len(calls) == result.iterations > 0
    assert all(np.array_equal(c, goal) for c in calls)


def loop_rrt(bb, start, goal, max_step, sampler, max_iterations):
    """Reference RRT: the same algorithm with a Python loop over vertices for the nearest one."""
    vertices, parents = [np.asarray(start, float)], [-1]
    w = bb.metric_weights
    for _ in range(max_iterations):
        target = np.asarray(sampler(goal), float)
        dists = [loop_distance(w, v, target) for v in vertices]
        near_id = int(np.argmin(dists))
        if dists[near_id] == 0:
            continue
        near = vertices[near_id]
        d = dists[near_id]
        new = target.copy() if d <= max_step else near + (target - near) * (max_step / d)
        if not bb.edge_validity_checker(near, new):
            continue
        vertices.append(new)
        parents.append(near_id)
        if np.array_equal(new, goal):
            break
        if loop_distance(w, new, goal) <= max_step and bb.edge_validity_checker(new, goal):
            vertices.append(np.asarray(goal, float))
            parents.append(len(vertices) - 2)
            break
    return np.array(vertices), np.array(parents)


def test_rrt_grows_the_same_tree_as_a_loop_reference():
    bb = PointSpace.square(WALL_WITH_GAP, (0.7, 1.6))
    start, goal = [1.0, 1.0], [9.0, 1.0]
    result = RRTPlanner(
        bb, start, goal, max_step=0.6, sampler=goal_biased_sampler(bb.limits, 0.05, 21)
    ).plan()
    vertices, parents = loop_rrt(
        bb, start, goal, 0.6, goal_biased_sampler(bb.limits, 0.05, 21), 20000
    )
    np.testing.assert_allclose(result.tree.configs, vertices, atol=1e-12)
    np.testing.assert_array_equal(result.tree.parents, parents)


def test_rrt_rejects_bad_input():
    bb = PointSpace.square(WALL_WITH_GAP)
    with pytest.raises(ValueError, match="start"):
        RRTPlanner(bb, [5, 1], [9, 1])
    with pytest.raises(ValueError, match="goal"):
        RRTPlanner(bb, [1, 1], [5, 9])
    with pytest.raises(ValueError, match="goal"):
        RRTPlanner(bb, [1, 1], [1, 1, 1])
    with pytest.raises(ValueError, match="max_step"):
        RRTPlanner(bb, [1, 1], [9, 1], max_step=0)
    with pytest.raises(ValueError, match="max_iterations"):
        RRTPlanner(bb, [1, 1], [9, 1], max_iterations=0)
    with pytest.raises(ValueError, match="p_bias"):
        RRTPlanner(bb, [1, 1], [9, 1], p_bias=-0.1)


# --- the planar arm -------------------------------------------------------------------------------


def test_rrt_plans_for_the_planar_arm_with_certified_edges():
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    result = RRTPlanner(bb, env.start, env.goal, max_step=1.0, p_bias=0.05, seed=4).plan()
    assert result.success
    path = result.path
    np.testing.assert_array_equal(path[0], env.start)
    np.testing.assert_array_equal(path[-1], env.goal)
    # The planar edge checker certifies whole segments (a True is a proof of validity).
    assert np.all(bb.edge_validity_checker(path[:-1], path[1:]))
    assert np.all(bb.compute_distance(path[:-1], path[1:]) <= 1.0 + 1e-9)
    assert result.cost == pytest.approx(bb.compute_path_cost(path))


def test_rrt_returns_the_planners_one_result_type():
    from twoD.planning import PlanResult

    result = RRTPlanner(PointSpace.square(WALL_WITH_GAP), [1, 1], [9, 1], seed=2).plan()
    assert isinstance(result, PlanResult)
    assert result.edges == result.nodes - 1 == len(result.tree) - 1
    assert result.iterations > 0


# --- the UR5e -------------------------------------------------------------------------------------


@pytest.mark.parametrize(("seed", "p_bias"), [(0, 0.05), (1, 0.2), (2, 0.05)])
def test_rrt_own_sampler_draws_as_the_ur5e_blocks_sample(seed, p_bias):
    # The package plans with the RRT's own goal bias and generator; with the same p_bias and seed,
    # the draws, hence the tree and the path, are those of BuildingBlocks3D.sample (which
    # ``run.py ur5e-rrt`` used to pass as the sampler).
    from threeD.building_blocks import BuildingBlocks3D
    from threeD.environment import query

    start, goal = query(1)
    bb = BuildingBlocks3D.for_env(1, p_bias=p_bias, seed=seed)
    old = RRTPlanner(bb, start, goal, 0.5, sampler=bb.sample).plan()
    bb = BuildingBlocks3D.for_env(1)  # its own generator and p_bias play no part below
    new = RRTPlanner(bb, start, goal, 0.5, p_bias=p_bias, seed=seed).plan()
    assert new.success and old.success
    assert new.iterations == old.iterations
    np.testing.assert_array_equal(new.tree.configs, old.tree.configs)
    np.testing.assert_array_equal(new.tree.parents, old.tree.parents)
    np.testing.assert_array_equal(new.path, old.path)
    assert new.cost == old.cost


def test_rrt_without_a_seed_draws_as_the_ur5e_blocks_from_the_global_state():
    from threeD.building_blocks import BuildingBlocks3D
    from threeD.environment import query

    start, goal = query(1)
    bb = BuildingBlocks3D.for_env(1)
    np.random.seed(4)  # noqa: NPY002 (the course seeds this way)
    old = RRTPlanner(bb, start, goal, 0.5, sampler=bb.sample).plan()
    np.random.seed(4)  # noqa: NPY002 (the course seeds this way)
    new = RRTPlanner(bb, start, goal, 0.5, p_bias=bb.p_bias).plan()
    np.testing.assert_array_equal(new.tree.configs, old.tree.configs)
    np.testing.assert_array_equal(new.path, old.path)


@pytest.mark.parametrize("bad", [math.nan, math.inf, 0.0, -1.0, "0.5", True])
def test_a_bad_max_step_is_refused_at_once(bad):
    with pytest.raises(ValueError, match="max_step must be a positive number"):
        RRTPlanner(PointSpace([[0, 10], [0, 10]]), [1, 1], [9, 9], max_step=bad)
