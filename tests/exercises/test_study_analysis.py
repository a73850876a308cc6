"""Derived numbers the studies write for the writeup: known answers by hand."""

import math

import numpy as np
import pytest

from exercises import ball_volume as bv
from exercises import inflation_study as inf
from exercises import ur5e_planning as up
from exercises.planning_run import PlanningRun
from twoD.planning import PlanResult, PRMSettings, RRTSettings


def made_up_inflation(false_negatives=((0, 1, 0), (0, 0, 0))) -> inf.InflationStudy:
    """Two environments, 10 samples, factors 1.0, 1.1, 1.2; env 0 collides 4, 6, 10 times, env 1
    2, 3, 9 times; false positives 0, 3, 6 and 0, 1, 7."""
    factors = np.array([1.0, 1.1, 1.2])
    rows = (([4, 6, 10], [0, 3, 6], [0.2, 0.1, 0.4]), ([2, 3, 9], [0, 1, 7], [0.3, 0.3, 0.3]))
    envs = [
        inf.EnvStudy(e, factors, np.array(t), np.array(hits), np.array(fn), np.array(fp))
        for e, ((hits, fp, t), fn) in enumerate(zip(rows, false_negatives, strict=True))
    ]
    spheres = {"1.0": {"a": 3, "b": 4}, "1.1": {"a": 3, "b": 3}, "1.2": {"a": 2, "b": 2}}
    return inf.InflationStudy(envs, 10, 1.3, spheres)


def test_inflation_analysis_by_hand():
    data = inf.to_json(made_up_inflation())
    assert list(data) == ["0", "1"]
    a0, a1 = data["0"]["analysis"], data["1"]["analysis"]
    assert (a0["false_negatives_total"], a0["false_negatives_max"], a0["false_positives_max"]) == (
        1, 1, 6
    )  # fmt: skip
    assert (a0["time_min_s"], a0["time_max_s"], a0["time_ratio"]) == (0.1, 0.4, 4.0)
    assert (a0["in_collision_fraction_first"], a0["in_collision_fraction_last"]) == (0.4, 1.0)
    # 6 false positives at factor 1.2 of the 6 samples free at factor 1.0: all of them.
    assert (a0["false_positives_fraction_last"], a0["false_positives_last_of_free"]) == (0.6, 1.0)
    assert a0["all_collide_from"] == 1.2 and a1["all_collide_from"] is None
    assert a1["false_positives_last_of_free"] == 7 / 8
    assert a0["spheres_total"] == {"1.0": 7, "1.1": 6, "1.2": 4}
    # The total over both environments, in each entry.
    assert a0["false_negatives_all_envs"] == a1["false_negatives_all_envs"] == 1
    none = inf.to_json(made_up_inflation(((0, 0, 0), (0, 0, 0))))
    assert none["1"]["analysis"]["false_negatives_all_envs"] == 0


def test_inflation_time_trends_are_lines_with_r2_by_hand():
    a0, a1 = (entry["analysis"] for entry in inf.to_json(made_up_inflation()).values())
    # Environment 0, times 0.2, 0.1, 0.4 s at factors 1.0, 1.1, 1.2: slope 1 s per unit of
    # factor; residuals 1/15, -2/15, 1/15 s: 6/225 against a total of 7/150, R^2 = 3/7.
    assert a0["time_slope_s_per_factor"] == pytest.approx(1.0)
    assert a0["time_r2"] == pytest.approx(3 / 7)
    assert (a0["falling_steps"], a0["steps"], a0["time_falls"]) == (1, 2, False)
    # Environment 1 takes 0.3 s at every factor: a flat line that explains everything.
    assert a1["time_slope_s_per_factor"] == pytest.approx(0.0, abs=1e-12) and a1["time_r2"] == 1
    # What the obstacles add: 0.1, 0.2, -0.1 s over environment 0 for the 6, 4, 0 samples that
    # environment 0 leaves free; the line through them has slope 11/280 s per sample.
    stage = a1["obstacle_stage"]
    assert stage["reaching_obstacle_check"] == [6, 4, 0]
    assert stage["extra_time_s"] == pytest.approx([0.1, 0.2, -0.1])
    assert stage["extra_time_per_reaching_sample_s"] == pytest.approx(11 / 280)
    assert stage["extra_time_fixed_s"] == pytest.approx(0.2 / 3 - 11 / 280 * 10 / 3)
    assert stage["extra_time_r2"] == pytest.approx(1 - 0.0178571 / (0.14 / 3), rel=1e-4)
    assert a0["obstacle_stage"] is None


def test_sphere_radii_are_the_minimum_radii_times_the_factor():
    # The course's minimum radii (metres): shoulder 0.06, upper arm and forearm 0.05, wrists 0.04.
    minimum = {"shoulder_link": 0.06, "upper_arm_link": 0.05, "forearm_link": 0.05}
    minimum |= {f"wrist_{i}_link": 0.04 for i in (1, 2, 3)}
    for factor in (1.0, 1.5, 1.8):
        assert inf.sphere_radii(factor) == pytest.approx(
            {k: factor * r for k, r in minimum.items()}
        )
    study = made_up_inflation()
    study.radii = {"1.0": inf.sphere_radii(1.0)}
    assert inf.to_json(study)["1"]["sphere_radius_m"] == {"1.0": inf.sphere_radii(1.0)}


def test_ur5e_straight_cost_is_the_planners_metric_by_hand():
    conf1 = np.deg2rad([80, -72, 101, -120, -90, -10])
    conf2 = np.deg2rad([20, -90, 90, -90, -90, -10])
    found = PlanResult(np.array([conf1, conf2]), 1.5, nodes=3, edges=2, runtime_s=1.0)
    plan = up.UR5ePlan(
        command="ur5e-prm",
        query=up.Query(env=1),
        settings=PRMSettings(n=3, k="kprm"),
        start=conf1,
        goal=conf2,
        run=PlanningRun(found, [1.0]),
        k=2,
    )
    data = up.to_json(plan)
    # sqrt(sum w_i dq_i^2) with the UR5e's weights 0.4, 0.3, 0.2, 0.1, 0.07, 0.05.
    straight = math.sqrt(np.dot([0.4, 0.3, 0.2, 0.1, 0.07, 0.05], (conf2 - conf1) ** 2))
    assert data["straight_cost"] == pytest.approx(straight, rel=1e-12)
    assert data["detour_ratio"] == pytest.approx(1.5 / straight, rel=1e-12)
    assert data["k_rule_tex"] == r"$k$-PRM$^*$"
    none = PlanResult(None, None, nodes=1, edges=0, runtime_s=1.0, iterations=9)
    lost = up.to_json(
        up.UR5ePlan(
            "ur5e-rrt", up.Query(env=1), RRTSettings(), conf1, conf2, PlanningRun(none, [1.0])
        )
    )
    assert lost["detour_ratio"] is None and "k_rule_tex" not in lost


def test_ball_volume_keeps_the_inner_ball():
    data = bv.to_json(bv.compute(n_samples=200, seed=0))
    # d = 2, eps = 0.1: the inner ball of radius 0.9 keeps 0.81 of the area.
    assert data["keep"]["0.1"][0] == pytest.approx(0.81)
    assert data["monte_carlo"]["comparisons"] == len(data["d"]) * len(data["eps"])
