"""UR5e planning results: the JSON of each planner, files only for a path, the query's source."""

import json

import numpy as np
import pytest

from exercises import timing
from exercises import ur5e_planning as up
from threeD.environment import QUERIES_DEG, query
from twoD.planning import PRMSettings, RRTSettings

RUN_KEYS = ["success", "cost", "nodes", "edges", "runtime_s", "runtime", "path"]
PRM_KEYS = [
    "command", "env", "start", "goal", "n", "k_rule", "k", "seed", "edge_check", "resolution",
    "path_certified", *RUN_KEYS, "k_rule_tex", "straight_cost", "detour_ratio",
]  # fmt: skip
RRT_KEYS = [
    "command", "env", "start", "goal", "p_bias", "max_step", "max_iterations", "seed",
    "edge_check", "resolution", "path_certified", *RUN_KEYS[:4], "iterations", *RUN_KEYS[4:],
    "straight_cost", "detour_ratio",
]  # fmt: skip


def test_json_keys_of_each_planner_and_no_pictures_without_a_path(tmp_path):
    # One milestone: no way around the wall.
    prm = up.compute_prm(up.Query(env=1), PRMSettings(n=1, k="1"))
    assert prm.path is None and not prm.success
    data = up.to_json(prm)
    assert list(data) == PRM_KEYS
    assert (data["n"], data["k_rule"], data["k"], data["cost"]) == (1, "1", 1, None)
    # No path, nothing to certify; certified edges record no resolution (they use none).
    assert data["path_certified"] is None and data["resolution"] is None
    # A run without a path is timed once (no result reports its time).
    assert data["runtime"]["times_s"] == [data["runtime_s"]] and data["runtime"]["repeats"] == 1
    rrt = up.compute_rrt(up.Query(env=1), RRTSettings(max_iterations=1))
    result = rrt.run.result
    assert list(up.to_json(rrt)) == RRT_KEYS and up.to_json(rrt)["edges"] == result.nodes - 1
    assert up.draw(rrt, tmp_path) == []
    written = up.save(rrt, tmp_path)
    assert [p.name for p in written] == ["ur5e_rrt.json"]
    assert json.loads(written[0].read_text()) == up.to_json(rrt)


def test_the_query_is_the_environments_unless_given():
    start, goal = query(2)
    plan = up.compute_rrt(up.Query(env=2), RRTSettings(max_iterations=1))
    np.testing.assert_array_equal(plan.start, start)
    np.testing.assert_array_equal(plan.goal, goal)
    swapped = up.compute_rrt(
        up.Query(env=2, start_deg=QUERIES_DEG[2][1], goal_deg=QUERIES_DEG[2][0]),
        RRTSettings(max_iterations=1),
    )
    np.testing.assert_array_equal(swapped.start, goal)
    np.testing.assert_array_equal(swapped.goal, start)


def test_progress_and_summary_line(monkeypatch):
    lines = []
    settings = PRMSettings(n=60, k="10", seed=1)
    plan = up.compute_prm(up.Query(env=0), settings, progress=lines.append)
    assert lines == ["env 0, n = 60, k = 10 (rule 10), seed 1 ..."]
    assert plan.success  # env 0 has no obstacles
    # A run with a path is repeated by the timing rule, and every repeat rebuilds the same
    # roadmap from the same seed (each repeat's path recorded here).
    times = plan.run.times
    assert timing.MIN_REPEATS <= len(times) <= timing.MAX_REPEATS
    assert plan.run.runtime_s == pytest.approx(np.median(times))
    paths = []
    real_plan = up.PRMController.plan

    def recording(self, *args, **kwargs):
        result = real_plan(self, *args, **kwargs)
        paths.append(result.path)
        return result

    monkeypatch.setattr(up.PRMController, "plan", recording)
    again = up.compute_prm(up.Query(env=0), settings)
    assert len(paths) == len(again.run.times) >= 2
    for path in paths:
        np.testing.assert_array_equal(path, plan.path)
    result = plan.run.result
    assert up.summary_line(plan).startswith(
        f"path cost {result.cost:.4f} through {len(plan.path)} configurations, {result.nodes} nodes"
    )


def test_bad_edge_check_is_refused():
    with pytest.raises(ValueError, match="edge_check"):
        up.compute_prm(up.Query(edge_check="sometimes"))
