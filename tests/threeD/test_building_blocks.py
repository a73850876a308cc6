"""BuildingBlocks3D: sampling, distance, local planner, edge checks, reports, bad input."""

import math

import numpy as np
import pytest

from threeD.building_blocks import BuildingBlocks3D
from threeD.edge_checks import CertifiedEdges, LocalPlannerEdges
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS

CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])
WEIGHTS = [0.4, 0.3, 0.2, 0.1, 0.07, 0.05]


def make_bb(env_idx=1, **kwargs):
    return BuildingBlocks3D.for_env(env_idx, **kwargs)


def test_planner_interface_members():
    bb = make_bb()
    assert bb.dof == 6
    assert np.array_equal(bb.limits, np.tile([-math.pi, math.pi], (6, 1)))
    assert np.array_equal(bb.metric_weights, WEIGHTS)


def test_validity_requires_the_joint_limits():
    bb = make_bb(0)
    upright = np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])
    turned = upright + [2 * math.pi, 0, 0, 0, 0, 0]  # the same arm, base joint beyond pi
    assert not bb.is_in_collision(turned)  # the spheres do not see the joint angle
    assert bb.config_validity_checker(upright) is True
    assert bb.config_validity_checker(turned) is False
    assert np.array_equal(bb.config_validity_checker(np.stack([upright, turned])), [True, False])
    assert np.array_equal(bb.within_limits(np.stack([upright, turned])), [True, False])


def test_sample_within_limits_reproducible_and_goal_biased():
    goal = np.full(6, 0.25)
    bb = make_bb(p_bias=0.3, seed=5)
    draws = np.array([bb.sample(goal) for _ in range(4000)])
    is_goal = np.all(draws == goal, axis=1)
    assert 0.27 < is_goal.mean() < 0.33  # binomial sd 0.007
    others = draws[~is_goal]
    assert np.all(others >= -math.pi) and np.all(others <= math.pi)
    assert others.min() < -3.0 and others.max() > 3.0  # spread over the whole range
    again = make_bb(p_bias=0.3, seed=5)
    assert np.array_equal([again.sample(goal) for _ in range(4000)], draws)
    assert np.array_equal(make_bb(p_bias=1.0, seed=1).sample(goal), goal)
    never = make_bb(p_bias=0.0, seed=1)
    assert not any(np.array_equal(never.sample(goal), goal) for _ in range(200))


def test_compute_distance_by_hand():
    bb = make_bb()
    assert bb.compute_distance(np.zeros(6), [1, 0, 0, 0, 0, 0]) == pytest.approx(math.sqrt(0.4))
    assert bb.compute_distance(np.zeros(6), np.ones(6)) == pytest.approx(math.sqrt(1.12))
    # (0, 2, 0, 0, 0, -3): 0.3 * 4 + 0.05 * 9 = 1.65
    assert bb.compute_distance([0, 2, 0, 0, 0, -3], np.zeros(6)) == pytest.approx(math.sqrt(1.65))
    a = np.random.default_rng(0).uniform(-3, 3, size=(20, 6))
    batch = bb.compute_distance(a, np.zeros(6))
    assert np.allclose(batch, [bb.compute_distance(row, np.zeros(6)) for row in a])
    path = np.array([np.zeros(6), [1, 0, 0, 0, 0, 0], [1, 1, 1, 1, 1, 1]])
    # 0.4 + (0.3 + 0.2 + 0.1 + 0.07 + 0.05 = 0.72): sqrt(0.4) + sqrt(0.72)
    assert bb.compute_path_cost(path) == pytest.approx(math.sqrt(0.4) + math.sqrt(0.72))


def test_spec_local_planner_example():
    # Joint-space distance: the degree differences (-60, -18, -11, 30, 0, 0) have norm
    # sqrt(4945) = 70.32 deg = 1.2273 rad.
    distance = math.radians(math.sqrt(4945))
    bb = make_bb(1, min_configs=2)
    assert np.linalg.norm(CONF2 - CONF1) == pytest.approx(distance)
    bb.resolution = 0.1  # ceil(12.27) + 1 = 14 configurations
    assert len(bb.local_planner_configs(CONF1, CONF2)) == 14
    assert bb.local_planner(CONF1, CONF2) is False
    bb.resolution = 1.3  # >= the distance: only the two given configurations
    assert len(bb.local_planner_configs(CONF1, CONF2)) == 2
    assert bb.local_planner(CONF1, CONF2) is True
    bb.min_configs = 3  # the midpoint is checked too, and it is inside the wall
    assert len(bb.local_planner_configs(CONF1, CONF2)) == 3
    assert bb.local_planner(CONF1, CONF2) is False
    assert bb.is_in_collision((CONF1 + CONF2) / 2)
    assert not bb.is_in_collision(CONF1) and not bb.is_in_collision(CONF2)


def test_the_local_planner_checks_three_configurations_by_default():
    # The spec's final setting: at least the two ends and the midpoint. conf1 -> conf2 in env 1
    # is blocked in the middle only, so at a resolution coarser than the edge the default
    # answer is False, built the course's way (no min_configs given) or by for_env.
    params = UR5e_PARAMS(inflation_factor=1.0)
    for bb in (
        BuildingBlocks3D(Transform(params), params, Environment(1), resolution=1.3),
        make_bb(1, resolution=1.3),
    ):
        assert bb.min_configs == 3 and bb.local_check.min_configs == 3
        assert LocalPlannerEdges().min_configs == 3
        assert len(bb.local_planner_configs(CONF1, CONF2)) == 3
        assert bb.local_planner(CONF1, CONF2) is False
        bb.certify_edges = False
        assert bb.edge_validity_checker(CONF1, CONF2) is False


def test_local_planner_configs_are_even_and_close():
    bb = make_bb(resolution=0.07)
    rng = np.random.default_rng(3)
    for _ in range(50):
        a, b = rng.uniform(-3, 3, size=(2, 6))
        configs = bb.local_planner_configs(a, b)
        assert np.array_equal(configs[0], a) and np.array_equal(configs[-1], b)
        steps = np.linalg.norm(np.diff(configs, axis=0), axis=1)
        assert steps.max() <= 0.07 + 1e-12
        assert np.allclose(steps, steps[0])
        # One fewer configuration would break the resolution.
        assert np.linalg.norm(b - a) / (len(configs) - 2) > 0.07


def test_edge_checker_matches_local_planner_and_reference():
    bb = make_bb(3, resolution=0.2, certify_edges=False)
    rng = np.random.default_rng(4)
    q = rng.uniform(-math.pi, math.pi, size=(4000, 6))
    free = q[bb.config_validity_checker(q)]
    a, b = free[:150], free[150:300]
    batch = bb.edge_validity_checker(a, b)
    looped = [bb.local_planner(x, y) for x, y in zip(a, b, strict=True)]
    assert np.array_equal(batch, looped)
    assert 0 < batch.sum() < len(batch)
    # Independent statement: every interpolated configuration passes the configuration check.
    for x, y, ok in zip(a[:40], b[:40], batch[:40], strict=True):
        configs = bb.local_planner_configs(x, y)
        assert ok == all(bb.config_validity_checker(c) for c in configs)
    small_groups = bb.edge_validity_checker(a, b, max_configs=10)
    assert np.array_equal(small_groups, batch)
    assert bb.edge_validity_checker(a[0], b[0]) is bool(batch[0])


def test_collision_report_agrees_with_the_checker():
    for env_idx in (1, 3):
        bb = make_bb(env_idx)
        q = np.random.default_rng(env_idx).uniform(-math.pi, math.pi, size=(600, 6))
        verdicts = bb.is_in_collision(q)
        reported = [any(bb.collision_report(conf).values()) for conf in q]
        assert np.array_equal(verdicts, reported)


def test_collision_report_names_what_collides():
    bb = make_bb(1)
    wall = bb.collision_report((CONF1 + CONF2) / 2)
    assert wall["self"] == [] and wall["floor"] == []
    assert {hit["link"] for hit in wall["obstacles"]} >= {"wrist_3_link", "forearm_link"}
    # Elbow folded down to the floor: the forearm and the wrists are below their radius.
    down = make_bb(0).collision_report([0.0, 0.0, math.pi / 2, 0.0, 0.0, 0.0])
    assert "forearm_link" in down["floor"]


def test_prm_plans_for_the_ur5e():
    from twoD.prm import PRMController

    bb = make_bb(1)
    prm = PRMController(CONF1, CONF2, bb, seed=0)
    path = prm.run_PRM(150, 10)
    assert path is not None
    assert np.allclose(path[0], CONF1) and np.allclose(path[-1], CONF2)
    # Every edge is free all along: checked at 200 configurations each.
    s = np.linspace(0, 1, 200)[:, None]
    for x, y in zip(path[:-1], path[1:], strict=True):
        assert not bb.is_in_collision((1 - s) * x + s * y).any()
    assert prm.cost == pytest.approx(bb.compute_path_cost(path))


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"resolution": 0.0}, "resolution"),
        ({"resolution": -1}, "resolution"),
        ({"resolution": float("nan")}, "resolution"),
        ({"p_bias": 1.5}, "p_bias"),
        ({"p_bias": -0.1}, "p_bias"),
        ({"min_configs": 1}, "min_configs"),
    ],
)
def test_bad_parameters_are_value_errors(kwargs, word):
    with pytest.raises(ValueError, match=word):
        make_bb(**kwargs)


def test_bad_configurations_are_value_errors():
    bb = make_bb()
    with pytest.raises(ValueError, match="conf"):
        bb.is_in_collision(np.zeros(5))
    with pytest.raises(ValueError, match="finite"):
        bb.is_in_collision([0, 0, 0, 0, 0, float("nan")])
    with pytest.raises(ValueError, match="goal_conf"):
        bb.sample(np.zeros((2, 6)))
    with pytest.raises(ValueError, match="same shape"):
        bb.edge_validity_checker(np.zeros((2, 6)), np.zeros((3, 6)))
    with pytest.raises(ValueError, match="prev_conf"):
        bb.local_planner(np.zeros(7), np.zeros(6))


def test_environments():
    # Wall counts: ceil(|extent| / (2 r)) + 2 per extent.
    # env 1: y 0.58/0.1 -> 8, z 0.45/0.1 -> 7; env 2: y 0.35/0.1 -> 6, z 0.5/0.1 -> 7.
    e1, e2 = Environment(1), Environment(2)
    assert e1.obstacles.shape == (56, 3) and e1.radius == 0.05
    assert np.all(e1.obstacles[:, 0] == -0.17)
    assert np.allclose(e1.obstacles.min(axis=0), [-0.17, -0.58, 0.0])
    assert np.allclose(e1.obstacles.max(axis=0), [-0.17, 0.0, 0.45])
    assert e2.obstacles.shape == (42, 3)
    assert Environment(0).obstacles.shape == (0, 3)
    # env 3, r = 0.025 (2 r = 0.05), with the course's arithmetic (the reference): faces keep
    # the centres they share with their neighbours, and plain floating point gives box 1's x
    # extent (-0.3 + 0.075) - (-0.3 - 0.075) = 0.15000000000000002 a sixth row. Box 1: +x wall
    # 8 x 5, -y and +y walls 6 x 5 each, top 6 x 8 = 148 centres (120 distinct); box 2: -x and
    # +x walls 5 x 5, +y wall 8 x 5, top 8 x 5 = 130 (104 distinct): 278 centres, 224 distinct.
    e3 = Environment(3)
    assert e3.obstacles.shape == (278, 3) and e3.radius == 0.025
    assert len(np.unique(e3.obstacles, axis=0)) == 224
    box1 = e3.obstacles[e3.obstacles[:, 1] > -0.5]
    inside_y = (box1[:, 1] > -0.44) & (box1[:, 1] < -0.16) & (box1[:, 2] < 0.14)
    assert not np.any(np.isclose(box1[:, 0], -0.375) & inside_y)  # the -x wall is open
    assert np.sum(np.isclose(box1[:, 0], -0.225) & inside_y) == 6 * 4  # the +x wall is not


@pytest.mark.parametrize("env_idx", [1.5, "1", True])
def test_environment_index_must_be_an_integer(env_idx):
    with pytest.raises(ValueError, match=r"integer, one of \[0, 1, 2, 3\]"):
        Environment(env_idx)


@pytest.mark.parametrize("env_idx", [4, -1])
def test_other_environment_indices_warn_and_have_no_obstacles(env_idx):
    # The course's code builds obstacles for 1, 2 and 3 only; its IK example uses env_idx = 4.
    with pytest.warns(UserWarning, match=r"only 1, 2 and 3 have obstacles"):
        env = Environment(env_idx)
    assert env.obstacles.shape == (0, 3) and env.radius == 0.05
    # Our own constructor of building blocks takes the homework's environments only.
    with pytest.raises(ValueError, match=r"\[0, 1, 2, 3\]"):
        BuildingBlocks3D.for_env(env_idx)


def test_certified_edges_hold_along_the_whole_edge():
    bb = make_bb(3)
    rng = np.random.default_rng(12)
    q = rng.uniform(-math.pi, math.pi, size=(3000, 6))
    free = q[bb.config_validity_checker(q)]
    a = free[:200]
    b = a + 0.2 * (free[200:400] - a)  # neighbour-like edges
    certified = bb.certified_edge_validity_checker(a, b)
    s = np.linspace(0, 1, 401)[:, None]
    dense = np.array(
        [not bb.is_in_collision((1 - s) * x + s * y).any() for x, y in zip(a, b, strict=True)]
    )
    assert not np.any(certified & ~dense)  # never a false "valid"
    assert certified.sum() >= 0.9 * dense.sum()  # and few false "invalid"
    assert 0 < certified.sum() < len(a)
    bb.resolution = 0.1
    assert all(bb.local_planner(x, y) for x, y in zip(a[certified], b[certified], strict=True))
    assert np.array_equal(
        [bb.certified_edge_validity_checker(x, y) for x, y in zip(a[:30], b[:30], strict=True)],
        certified[:30],
    )
    flagged = make_bb(3, certify_edges=True)
    assert np.array_equal(flagged.edge_validity_checker(a, b), certified)


def test_certified_spec_edge_is_invalid_and_a_clear_edge_valid():
    bb = make_bb(1)
    assert bb.certified_edge_validity_checker(CONF1, CONF2) is False
    upright = np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])
    assert bb.certified_edge_validity_checker(upright, upright + [0.3, 0, 0, 0, 0, 0.5]) is True


def test_the_keyword_chooses_the_edge_strategy():
    certified = make_bb(1, certify_depth=9)
    assert isinstance(certified.edge_check, CertifiedEdges) and certified.certify_edges
    assert certified.edge_check is certified.certified_check
    assert certified.certified_check.max_depth == 9
    local = make_bb(1, resolution=0.3, min_configs=4, certify_edges=False)
    assert isinstance(local.edge_check, LocalPlannerEdges) and not local.certify_edges
    assert local.edge_check is local.local_check
    assert (local.local_check.resolution, local.local_check.min_configs) == (0.3, 4)
    # The building blocks' parameters are the strategy's fields, so a resolution study that
    # changes them changes what both the local planner and the batched check test.
    local.resolution, local.min_configs = 1.3, 2
    assert (local.local_check.resolution, local.local_check.min_configs) == (1.3, 2)
    assert local.edge_validity_checker(CONF1, CONF2) is True  # only the two ends: both free
    local.certify_edges = True  # choosing again after construction
    assert local.edge_check is local.certified_check
    assert local.edge_validity_checker(CONF1, CONF2) is False


def test_the_strategies_answer_as_the_building_blocks_do():
    bb = make_bb(1, resolution=0.2, certify_edges=False)
    rng = np.random.default_rng(21)
    q = rng.uniform(-math.pi, math.pi, size=(3000, 6))
    free = q[bb.config_validity_checker(q)]
    a, b = free[:120], free[:120] + 0.3 * (free[120:240] - free[:120])
    local = LocalPlannerEdges(resolution=0.2, min_configs=3)
    looped = [bb.local_planner(x, y) for x, y in zip(a, b, strict=True)]
    assert np.array_equal(local.valid(bb.checker, a, b, 1 << 18), looped)
    assert np.array_equal(
        local.counts(a, b), [len(bb.local_planner_configs(x, y)) for x, y in zip(a, b, strict=True)]
    )
    certified = CertifiedEdges()
    verdicts = certified.valid(bb.checker, a, b, 1 << 18)
    assert np.array_equal(verdicts, bb.certified_edge_validity_checker(a, b))
    assert 0 < verdicts.sum() < len(a)
    assert not np.any(verdicts & ~np.array(looped))  # certified edges pass the local planner
    # A shallower bisection certifies no more edges, and groups of edges answer alike.
    assert np.all(CertifiedEdges(max_depth=2).valid(bb.checker, a, b, 1 << 18) <= verdicts)
    assert np.array_equal(CertifiedEdges(edge_chunk=7).valid(bb.checker, a, b, 5), verdicts)


def test_any_strategy_object_can_be_assigned():
    class Record:
        def valid(self, checker, q1, q2, max_configs):
            self.seen = (checker, q1.shape, q2.shape, max_configs)
            return np.arange(len(q1)) % 2 == 0

    bb = make_bb(0)
    bb.edge_check = record = Record()
    assert np.array_equal(bb.edge_validity_checker(np.zeros((3, 6)), np.ones((3, 6))), [1, 0, 1])
    assert record.seen == (bb.checker, (3, 6), (3, 6), 1 << 18)
    assert bb.edge_validity_checker(np.zeros(6), np.ones(6), max_configs=7) is True
    assert record.seen[1:] == ((1, 6), (1, 6), 7)
    assert not bb.certify_edges


def test_the_certified_bound_follows_the_checker():
    bb = make_bb(1)
    bound = bb.certified_check.bound(bb.checker)
    assert bb.certified_check.bound(bb.checker) is bound  # kept while the checker is the same
    bb.possible_link_collisions = bb.possible_link_collisions[:3]
    fresh = bb.certified_check.bound(bb.checker)
    assert fresh is not bound
    assert fresh.clearance_rows < bound.clearance_rows  # fewer pairs checked


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [({"certify_depth": -1}, "max_depth"), ({"certify_depth": 2.5}, "max_depth")],
)
def test_bad_certify_depth_is_a_value_error(kwargs, word):
    with pytest.raises(ValueError, match=word):
        make_bb(**kwargs)


def test_params_must_match_the_transform():
    with pytest.raises(ValueError, match=r"sphere_radius .*\(ur_params\) vs .*\(transform.ur\)"):
        BuildingBlocks3D(Transform(UR5e_PARAMS(1.0)), UR5e_PARAMS(2.0), Environment(0))
    with pytest.raises(ValueError, match="ur_geometry"):
        BuildingBlocks3D(
            Transform(UR5e_PARAMS(tool_length=0.1)), UR5e_PARAMS(tool_length=0.2), Environment(0)
        )
