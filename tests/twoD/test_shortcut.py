"""Certified shortcutting: never longer, same ends, every segment free at a dense re-check, the
straight line found where it is free, batched checks, seeds."""

import json
import math

import numpy as np
import pytest

from tests.conftest import PointSpace
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import query
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import PRMController, resolve_k
from twoD.shortcut import ShortcutResult, shortcut


def dense_configs(path, step):
    """Configurations along every segment of ``path``, at most ``step`` apart (joint norm)."""
    out = []
    for a, b in zip(path[:-1], path[1:], strict=True):
        m = max(2, math.ceil(np.linalg.norm(b - a) / step) + 1)
        s = np.linspace(0.0, 1.0, m)[:, None]
        out.append((1 - s) * a + s * b)
    return np.concatenate(out)


def check_shortcut(path, bb, shorter, result):
    assert isinstance(result, ShortcutResult)
    np.testing.assert_array_equal(shorter[0], path[0])
    np.testing.assert_array_equal(shorter[-1], path[-1])
    assert result.cost_before == pytest.approx(bb.compute_path_cost(path), rel=1e-12)
    assert result.cost_after == pytest.approx(bb.compute_path_cost(shorter), rel=1e-12)
    assert result.cost_after <= result.cost_before
    assert result.vertices_before == len(path) and result.vertices_after == len(shorter)
    assert result.seconds > 0 and result.edges_checked > 0


@pytest.fixture(scope="module")
def planar():
    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    n = 400
    plan = PRMController(env.start, env.goal, bb, seed=1).plan(n, resolve_k("10logn", n, bb.dof))
    assert plan.success
    return bb, plan.path


def test_planar_shortcut_is_shorter_and_free_all_along(planar):
    bb, path = planar
    shorter, result = shortcut(path, bb, seed=0)
    check_shortcut(path, bb, shorter, result)
    assert result.cost_after < 0.97 * result.cost_before
    # Every configuration along the new path, 0.002 rad apart, is valid.
    assert np.all(bb.config_validity_checker(dense_configs(shorter, 0.002)))


def test_ur5e_shortcut_is_shorter_and_free_all_along():
    bb = BuildingBlocks3D.for_env(1)
    start, goal = query(1)
    plan = PRMController(start, goal, bb, seed=0).plan(100, resolve_k("kprm", 100, bb.dof))
    assert plan.success
    shorter, result = shortcut(plan.path, bb, seed=0, iterations=4)
    check_shortcut(plan.path, bb, shorter, result)
    assert result.cost_after < 0.9 * result.cost_before
    # A 0.002 rad step moves no sphere centre more than about 2 mm (radii 40 to 60 mm).
    assert not np.any(bb.is_in_collision(dense_configs(shorter, 0.002)))


def test_an_l_shaped_path_in_an_empty_map_becomes_the_straight_line(tmp_path):
    map_file = tmp_path / "empty.json"
    start, goal = [0.7, 0.1, 0.1, 0.1], [0.9, 0.3, 0.1, 0.1]
    map_file.write_text(
        json.dumps({"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [], "START": start, "GOAL": goal})
    )
    bb = BuildingBlocks2D(MapEnvironment(map_file))
    path = np.array([start, [0.9, 0.1, 0.1, 0.1], goal])
    assert np.all(bb.edge_validity_checker(path[:-1], path[1:]))
    shorter, result = shortcut(path, bb, seed=0)
    np.testing.assert_array_equal(shorter, [start, goal])
    assert result.cost_after == pytest.approx(math.hypot(0.2, 0.2), rel=1e-12)


def test_a_point_robot_goes_round_a_box_tautly():
    # From (1, 5) to (9, 5) round the box [4, 6] x [0, 6]: the shortest path touches no box
    # (touching counts as meeting), so it runs just above the corners (4, 6) and (6, 6).
    space = PointSpace.square(boxes=[(4.0, 0.0, 6.0, 6.0)])
    path = np.array([[1.0, 5.0], [1.0, 9.0], [9.0, 9.0], [9.0, 5.0]])
    shorter, result = shortcut(path, space, seed=3, iterations=40)
    check_shortcut(path, space, shorter, result)
    assert np.all(space.edge_validity_checker(shorter[:-1], shorter[1:]))
    best = 2 * math.hypot(3.0, 1.0) + 2.0  # via the corners themselves
    assert best < result.cost_after < best + 0.05


def test_a_straight_path_stays_as_it_is():
    space = PointSpace.square()
    path = np.array([[1.0, 1.0], [9.0, 9.0]])
    shorter, result = shortcut(path, space, seed=0)
    np.testing.assert_array_equal(shorter, path)
    assert result.cost_after == result.cost_before


class Counting:
    """A planning space that counts the calls of its edge checker and their edges."""

    def __init__(self, space):
        self.space, self.calls, self.edges = space, 0, 0
        self.dof = space.dof

    def edge_validity_checker(self, a, b):
        self.calls += 1
        self.edges += len(a)
        return self.space.edge_validity_checker(a, b)

    def compute_distance(self, a, b):
        return self.space.compute_distance(a, b)


def test_candidates_are_checked_in_batches(planar):
    bb, path = planar
    counting = Counting(bb)
    _, result = shortcut(path, counting, seed=0, iterations=6)
    assert counting.edges == result.edges_checked
    assert counting.calls <= result.iterations + 2  # one call per round
    assert counting.edges >= 20 * counting.calls


def test_seeds_repeat_and_none_follows_numpys_global_state(planar):
    bb, path = planar
    one, _ = shortcut(path, bb, seed=5, iterations=3)
    again, _ = shortcut(path, bb, seed=np.random.default_rng(5), iterations=3)
    np.testing.assert_array_equal(one, again)
    np.random.seed(11)  # noqa: NPY002 (the global state, on purpose)
    first, _ = shortcut(path, bb, iterations=3)
    np.random.seed(11)  # noqa: NPY002 (the global state, on purpose)
    second, _ = shortcut(path, bb, iterations=3)
    np.testing.assert_array_equal(first, second)


def test_a_time_budget_stops_the_rounds(planar):
    bb, path = planar
    _, result = shortcut(path, bb, seed=0, iterations=1000, time_budget_s=1e-6)
    assert result.iterations == 0 and result.cost_after <= result.cost_before


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"path": np.zeros((1, 4))}, "path"),
        ({"path": np.zeros((3, 2))}, "path"),
        ({"iterations": -1}, "iterations"),
        ({"time_budget_s": 0.0}, "time_budget_s"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_arguments_are_value_errors(planar, kwargs, word):
    bb, path = planar
    args = {"path": path, "bb": bb} | kwargs
    with pytest.raises(ValueError, match=word):
        shortcut(**args)
