"""The P1/P2 analysis the writeup states: known answers on small made-up run lists."""

import pytest

from exercises import prm_analysis as pa


def run(rule, seed, n, cost, runtime_s=1.0, k=5):
    """One run; ``cost`` None means no path."""
    return {
        "n": n,
        "k_rule": rule,
        "k": k,
        "seed": seed,
        "cost": cost,
        "runtime_s": runtime_s,
        "success": cost is not None,
    }


def grid(costs: dict, ns=(100, 200, 300), k=None, runtime=None) -> list[dict]:
    """Runs from ``costs[(rule, seed)]`` (one cost per n); k and runtime by rule (default 5, 1)."""
    k, runtime = k or {}, runtime or {}
    return [
        run(rule, seed, n, c, runtime.get(rule, 1.0) * n / 100, k.get(rule, 5))
        for (rule, seed), row in costs.items()
        for n, c in zip(ns, row, strict=True)
    ]


def test_front_of_three_points_by_hand():
    # (runtime, cost): A (1, 5) and B (2, 3) are on the front; C (3, 4) costs more than the
    # faster B; D (4, 2) is the cheapest.
    pts = [(3.0, 4.0, "c", 100), (1.0, 5.0, "a", 100), (4.0, 2.0, "d", 100), (2.0, 3.0, "b", 100)]
    assert [(p["rule"], p["runtime_s"], p["cost"]) for p in pa.front(pts)] == [
        ("a", 1.0, 5.0),
        ("b", 2.0, 3.0),
        ("d", 4.0, 2.0),
    ]
    # Within 5% of the best cost 2: only D itself (B costs 50% more); with a second point of
    # cost 2.08 at time 2.5 that one is the near-best point, 4 / 2.5 = 1.6 times faster.
    assert pa.near_best(pts)["rule"] == "d" and pa.near_best(pts)["speedup"] == 1.0
    near = pa.near_best([*pts, (2.5, 2.08, "e", 100)])
    assert (near["rule"], near["best_cost"], near["speedup"]) == ("e", 2.0, pytest.approx(1.6))
    assert pa.front([]) == [] and pa.near_best([]) is None


def test_points_need_every_seed():
    runs = grid({("5", 0): [3.0, None, 2.0], ("5", 1): [4.0, 3.0, 2.0]})
    # n = 200 has a seed without a path: no point; the others are means over both seeds.
    assert pa.points(pa.Grid(runs)) == [(1.0, 3.5, "5", 100), (3.0, 2.0, "5", 300)]


def test_a_rise_of_the_mean_explained_by_a_seed_that_joins():
    # Seed 0: 10, 9; seed 1: none, 12. The mean rises 10 -> 10.5 only because seed 1 joins
    # (seed 0 alone falls 10 -> 9), and seed 1 is the costly one.
    runs = grid({("5", 0): [10.0, 9.0], ("5", 1): [None, 12.0]}, ns=(100, 200))
    mean = pa.mean_rises(pa.Grid(runs))
    assert (mean["steps"], mean["rises"], mean["by_membership"], mean["own"]) == (1, 1, 1, 0)
    ex = mean["example"]
    assert (ex["mean_n0"], ex["mean_n1"], ex["both_mean_n0"], ex["both_mean_n1"]) == (
        10.0,
        10.5,
        10.0,
        9.0,
    )
    assert (ex["seeds_joined"], ex["joined_mean_n1"], ex["joined_costlier"]) == ([1], 12.0, True)


def test_a_rise_of_the_seeds_own_costs_is_no_artefact():
    # Both seeds get costlier 100 -> 200: one own rise, no example; then both fall.
    runs = grid({("5", 0): [8.0, 9.0, 7.0], ("5", 1): [10.0, 11.0, 9.0]})
    mean = pa.mean_rises(pa.Grid(runs))
    assert (mean["steps"], mean["rises"], mean["by_membership"], mean["own"]) == (2, 1, 0, 1)
    assert mean["example"] is None
    rises = pa.seed_rises(pa.Grid(runs))
    assert (rises["rises"], rises["steps"], rises["fraction"]) == (2, 4, 0.5)
    # Ties in the rise (1 and 1): the larger seed.
    assert rises["largest"] == {"rule": "5", "seed": 1, "n0": 100, "n1": 200, "rise": 1.0}


def test_rises_by_neighbour_groups():
    # Rule "5" (k = 5): seed 0 rises 8 -> 10; rule "big" (k = 50) rises 8 -> 8.5 once in two steps.
    runs = grid({("5", 0): [8.0, 10.0, 9.0], ("big", 0): [8.0, 8.5, 8.0]}, k={"5": 5, "big": 50})
    rises = pa.seed_rises(pa.Grid(runs))
    few, more = rises["groups"]["few_neighbours"], rises["groups"]["more_neighbours"]
    assert (few["rules"], few["steps"], few["rises"], few["max_rise"]) == (["5"], 2, 1, 2.0)
    assert (more["rules"], more["steps"], more["rises"], more["max_rise"]) == (["big"], 2, 1, 0.5)
    # As often (1 of 2 each), though smaller: not "rarer and smaller".
    assert rises["rarer_and_smaller_with_more_neighbours"] is False
    runs = grid({("5", 0): [8.0, 10.0, 11.0], ("big", 0): [8.0, 8.5, 8.0]}, k={"5": 5, "big": 50})
    assert pa.seed_rises(pa.Grid(runs))["rarer_and_smaller_with_more_neighbours"] is True


def test_failures_lost_and_never_found():
    runs = grid(
        {
            ("5", 0): [None, 9.0, None],  # lost at 300: it had a path at 200
            ("5", 1): [None, None, 9.0],  # at 200 it never had a path: not lost
            ("big", 0): [9.0, 8.0, 7.0],
            ("big", 1): [9.0, 8.0, 7.0],
        },
        k={"5": 5, "big": 50},
    )
    f = pa.failures(pa.Grid(runs))
    assert (f["count"], f["fraction"], f["at_n"]) == (4, 4 / 12, [100, 200, 300])
    assert f["at_smallest_n"] == {"count": 2, "k_max": 5, "k_min_connecting_every_seed": 50}
    assert f["later"] == {
        "count": 2,
        "lost": 1,
        "places": [{"rule": "5", "seed": 0, "ns": [300]}, {"rule": "5", "seed": 1, "ns": [200]}],
    }


def test_best_worst_and_the_beat_point():
    # At n = 300: rule "a" costs 7 in 3 s, rule "b" 9 in 1.5 s; "a" first beats 9 at n = 200.
    runs = grid(
        {("a", 0): [12.0, 8.0, 7.0], ("b", 0): [11.0, 10.0, 9.0]}, runtime={"a": 1.0, "b": 0.5}
    )
    at = pa.at_largest_n(pa.Grid(runs))
    assert (at["best"]["rule"], at["best"]["cost"], at["best"]["runtime_s"]) == ("a", 7.0, 3.0)
    assert (at["worst"]["rule"], at["fastest"]["rule"], at["slowest"]["rule"]) == ("b", "b", "a")
    assert at["time_ratio"] == 2.0 and at["cost_gain"] == pytest.approx(2 / 9)
    assert at["beat"] == {"rule": "a", "n": 200, "cost": 8.0, "runtime_s": 2.0}


def test_ties_of_the_best_and_rules_with_the_same_costs_in_every_seed():
    # At n = 200: "a" and "b" cost 7 and 9 in seeds 0 and 1 (mean 8, the same in each seed);
    # "c" costs 9 and 7 (mean 8 too, a tie of the best mean, not the same per seed); "d" 10.
    runs = grid(
        {
            ("a", 0): [9.0, 7.0], ("a", 1): [9.0, 9.0],
            ("b", 0): [8.0, 7.0], ("b", 1): [9.5, 9.0],
            ("c", 0): [8.0, 9.0], ("c", 1): [9.5, 7.0],
            ("d", 0): [None, 10.0], ("d", 1): [11.0, 10.0],
        },
        ns=(100, 200),
    )  # fmt: skip
    at = pa.at_largest_n(pa.Grid(runs))
    assert at["best"]["rule"] == "a" and at["best"]["cost"] == 8.0
    assert at["best_ties"] == ["b", "c"]
    assert at["same_costs"] == [["a", "b"]]


def test_nothing_at_the_largest_n_and_an_incomplete_grid():
    runs = grid({("a", 0): [1.0, None]}, ns=(100, 200))
    assert pa.at_largest_n(pa.Grid(runs)) is None
    with pytest.raises(ValueError, match="one run per"):
        pa.Grid(runs[:1] + runs)
    with pytest.raises(ValueError, match="no runs"):
        pa.Grid([])


def test_rule_labels_come_from_the_one_table():
    assert pa.rule_labels("10logn") == {"tex": r"$k=\lceil 10\ln n\rceil$", "key": "tenlogn"}
    assert pa.rule_labels("n/10")["key"] == "ntenth"
    assert pa.rule_labels("7") == {"tex": r"\texttt{7}", "key": "7"}


def timed_run(rule, seed, n, runtime_s, checked_edges):
    return {**run(rule, seed, n, 1.0, runtime_s), "checked_edges": checked_edges}


def test_runtime_against_checked_edges_by_hand():
    from exercises.prm_runtime import runtime_fit

    # 10 ms plus 2 us per checked edge, exactly: the line and R^2 = 1.
    runs = [timed_run("5", s, 100, 0.01 + 2e-6 * e, e) for s, e in enumerate((500, 1000, 4000))]
    fit = runtime_fit(runs)
    assert fit["per_checked_edge_s"] == pytest.approx(2e-6)
    assert fit["fixed_s"] == pytest.approx(0.01)
    assert fit["r2"] == pytest.approx(1.0)
    assert (fit["runs"], fit["checked_edges_min"], fit["checked_edges_max"]) == (3, 500, 4000)
    # Times that do not follow the edges: (1, 0), (2, 2), (3, 1) in units of 1000 edges and s.
    loose = [timed_run("5", s, 100, t, 1000 * (s + 1)) for s, t in enumerate((0.0, 2.0, 1.0))]
    assert runtime_fit(loose)["r2"] == pytest.approx(0.25)
    assert runtime_fit([run("5", 0, 100, 1.0)]) is None  # no checked edges recorded


def test_seed_agreement_is_the_ratio_of_times_per_edge():
    from exercises.prm_runtime import seed_agreement

    # At n = 300 the seeds take 1 and 1.5 us per edge, at n = 400 1 and 1.2; n = 200 is left out.
    runs = [
        timed_run("5", 0, 300, 1e-3, 1000),
        timed_run("5", 1, 300, 3e-3, 2000),
        timed_run("5", 0, 400, 1e-3, 1000),
        timed_run("5", 1, 400, 1.2e-3, 1000),
        timed_run("5", 0, 200, 1e-3, 1000),
        timed_run("5", 1, 200, 9e-3, 1000),
    ]
    agree = seed_agreement(runs)
    assert agree["points"] == 2
    assert agree["ratio_median"] == pytest.approx(1.35) and agree["ratio_max"] == pytest.approx(1.5)
