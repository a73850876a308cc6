"""The generic PRM and RRT planning for the UR5e: paths re-checked at a five times finer step."""

import json

import numpy as np
import pytest

import run
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import QUERIES_DEG, query
from twoD.prm import PRMController
from twoD.rrt import RRTPlanner

# Section 5.2.4 of the spec, degrees -> radians.
CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])
RESOLUTION = 0.1  # radians, the planners' local-planner step


def blocks(env_idx, **kwargs):
    return BuildingBlocks3D.for_env(env_idx, **kwargs)


def first_colliding_segment(path, env_idx):
    """Index of the first segment of ``path`` with a colliding configuration at a step of
    RESOLUTION / 5, or None when every configuration along the path is collision free."""
    fine = blocks(env_idx, resolution=RESOLUTION / 5)
    for i, (a, b) in enumerate(zip(path[:-1], path[1:], strict=True)):
        configs = fine.local_planner_configs(a, b)
        # The finer check really is finer: consecutive configurations at most resolution / 5 apart.
        assert np.all(np.linalg.norm(np.diff(configs, axis=0), axis=1) <= RESOLUTION / 5 + 1e-12)
        if np.any(fine.is_in_collision(configs)):
            return i
    return None


def assert_valid_path(path, env_idx, start, goal):
    assert path is not None
    path = np.asarray(path, dtype=float)
    assert path.ndim == 2 and path.shape[1] == 6 and len(path) >= 2
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_array_equal(path[-1], goal)
    assert first_colliding_segment(path, env_idx) is None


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
    bb = blocks(env_idx, resolution=RESOLUTION, p_bias=0.05, seed=seed)
    result = RRTPlanner(bb, start, goal, max_step=0.5, sampler=bb.sample).plan()
    assert_valid_path(result.path, env_idx, start, goal)
    steps = bb.compute_distance(result.path[:-1], result.path[1:])
    assert np.all(steps <= 0.5 + 1e-9)
    assert result.cost == pytest.approx(bb.compute_path_cost(result.path))
    assert result.cost > bb.compute_distance(start, goal)


@pytest.mark.parametrize("planner", ["prm", "rrt"])
def test_planning_with_certified_edges(planner):
    bb = blocks(1, certify_edges=True, seed=1)
    if planner == "prm":
        path = PRMController(CONF1, CONF2, bb, seed=1).run_PRM(100, 10)
    else:
        path = RRTPlanner(bb, CONF1, CONF2, sampler=bb.sample).plan().path
    assert_valid_path(path, 1, CONF1, CONF2)
    assert np.all(bb.certified_edge_validity_checker(path[:-1], path[1:]))


def test_ur5e_planning_is_reproducible():
    def rrt(seed):
        bb = blocks(1, seed=seed)
        return RRTPlanner(bb, CONF1, CONF2, sampler=bb.sample).plan().path

    def prm(seed):
        return PRMController(CONF1, CONF2, blocks(1), seed=seed).run_PRM(100, 10)

    np.testing.assert_array_equal(rrt(3), rrt(3))
    np.testing.assert_array_equal(prm(3), prm(3))


# --- the subcommands ------------------------------------------------------------------------------


def read_json(path):
    return json.loads(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    ("command", "extra"),
    [("ur5e-prm", ["--n", "150", "--k", "10"]), ("ur5e-rrt", ["--seed", "2"])],
)
def test_subcommand_plans_conf1_to_conf2_and_writes_its_json(tmp_path, capsys, command, extra):
    assert run.main([command, "--no-gif", "--out", str(tmp_path), *extra]) == 0
    name = command.replace("-", "_")
    data = read_json(tmp_path / f"{name}.json")
    assert {"path", "cost", "runtime_s", "nodes", "edges"} <= set(data)
    assert data["success"] is True and data["env"] == 1
    assert data["edge_check"] == "certified"
    path = np.array(data["path"])
    assert_valid_path(path, 1, CONF1, CONF2)
    assert data["cost"] == pytest.approx(blocks(1).compute_path_cost(path))
    assert data["nodes"] >= len(path) and data["edges"] >= len(path) - 1
    assert data["runtime_s"] > 0
    assert f"wrote {tmp_path / f'{name}.json'}" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{name}.json"]


def test_rrt_subcommand_writes_key_frames_and_gif(tmp_path):
    import imageio.v3 as iio

    assert run.main(["ur5e-rrt", "--seed", "2", "--out", str(tmp_path)]) == 0
    png = iio.imread(tmp_path / "ur5e_rrt.png")
    assert png.ndim == 3 and png.shape[0] > 200 and png.shape[1] > 200
    frames = iio.imread(tmp_path / "ur5e_rrt.gif", index=None)
    assert 2 <= len(frames) <= run.UR5E_GIF_FRAMES + 10
    # The arm moves: the first and last frames differ.
    assert np.any(frames[0] != frames[-1])


def test_subcommand_with_own_start_and_goal_in_env_2(tmp_path):
    start, goal = QUERIES_DEG[2]
    argv = ["ur5e-rrt", "--env", "2", "--start", *map(str, goal), "--goal", *map(str, start)]
    argv += ["--edge-check", "local-planner", "--resolution", "0.05"]
    assert run.main([*argv, "--no-gif", "--out", str(tmp_path)]) == 0
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["edge_check"] == "local-planner" and data["resolution"] == 0.05
    path = data["path"]
    assert_valid_path(path, 2, np.deg2rad(goal), np.deg2rad(start))


def test_subcommand_without_a_path_exits_1_and_says_so(tmp_path, capsys):
    assert run.main(["ur5e-rrt", "--max-iterations", "1", "--no-gif", "--out", str(tmp_path)]) == 1
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["success"] is False and data["path"] is None and data["cost"] is None
    assert "no path" in capsys.readouterr().err
    assert not (tmp_path / "ur5e_rrt.gif").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["ur5e-rrt", "--env", "7"], "--env"),
        (["ur5e-prm", "--n", "0"], "n must be a positive integer"),
        (["ur5e-prm", "--k", "many"], "unknown k rule"),
        (["ur5e-rrt", "--p-bias", "1.5"], "p_bias"),
        (["ur5e-rrt", "--max-step", "0"], "max_step"),
        (["ur5e-rrt", "--resolution", "-1"], "resolution"),
        (["ur5e-prm", "--env", "2", "--start", "80", "-72", "101", "-120", "-90", "-10"], "start"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    assert run.main([*argv, "--no-gif", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())
