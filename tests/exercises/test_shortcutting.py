"""The planning studies' shortcutting: repeated timings, one path, the dense re-check."""

import numpy as np
import pytest

from exercises import planar_prm, shortcutting, timing
from twoD.planning import PRMSettings
from twoD.shortcut import densely_valid


@pytest.fixture(scope="module")
def plan():
    return planar_prm.compute(settings=PRMSettings(n=300, k="10logn", seed=1), shortcut=True)


def test_the_planar_plan_is_shortened_and_rechecked(plan):
    run, result = plan.run.shortcut, plan.run.result
    assert run.cost_before == pytest.approx(result.cost)
    assert run.cost_after < run.cost_before
    assert run.cost_after == pytest.approx(plan.bb.compute_path_cost(run.path))
    np.testing.assert_array_equal(run.path[[0, -1]], result.path[[0, -1]])
    assert timing.RULE.min_repeats <= len(run.seconds) <= timing.RULE.max_repeats
    assert min(run.seconds) > 0 and not timing.RULE.wants_more(run.seconds)
    assert run.dense_valid_before and run.dense_valid_after
    data = planar_prm.to_json(plan)["shortcut"]
    assert data["time_s"] == pytest.approx(np.median(run.seconds)) == data["time"]["median_s"]
    assert data["time"]["min_s"] <= data["time_s"] <= data["time"]["max_s"]
    assert data["time"]["times_s"] == run.seconds
    assert data["gain"] == pytest.approx(run.cost_before - run.cost_after)


def test_repeats_give_the_same_path_and_the_dense_check_sees_a_collision(plan):
    rule = timing.Rule(min_repeats=2, max_repeats=2)
    again = shortcutting.run(plan.run.result.path, plan.bb, seed=plan.settings.seed, rule=rule)
    assert len(again.seconds) == 2
    np.testing.assert_array_equal(again.path, plan.run.shortcut.path)
    # A straight start -> goal motion crosses the ring: the dense re-check must say so.
    straight = plan.run.result.path[[0, -1]]
    assert not densely_valid(straight, plan.bb, shortcutting.DENSE_STEP)
    assert densely_valid(plan.run.result.path, plan.bb, shortcutting.DENSE_STEP)
