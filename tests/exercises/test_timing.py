"""The timing rule: how often a unit runs, interleaved rounds over all units, the statistics."""

import time

import numpy as np
import pytest

from exercises import timing


def test_a_unit_runs_five_times_or_until_the_budget_but_twice_at_least():
    rule = timing.Rule(min_repeats=2, max_repeats=5, budget_s=0.1)
    assert rule.wants_more([]) and rule.wants_more([0.3])  # fewer than two runs
    assert not rule.wants_more([0.3, 0.3])  # 0.6 s used: the budget is spent
    assert rule.wants_more([0.02, 0.02, 0.02, 0.02])  # 0.08 s: a fifth run
    assert not rule.wants_more([0.02] * 5)  # five runs
    assert not rule.wants_more([0.001] * 5)
    assert rule == timing.RULE  # the studies' rule
    with pytest.raises(ValueError, match="repeats"):
        timing.Rule(min_repeats=3, max_repeats=2)


def fake_units(seconds: dict, calls: list):
    """Units that record their calls and answer {name, run, seconds}."""

    def unit(name):
        def call():
            calls.append(name)
            return {"name": name, "run": calls.count(name), "seconds": seconds[name]}

        return call

    return [unit(name) for name in seconds]


def test_every_round_runs_each_pending_unit_once_in_a_shuffled_order():
    calls = []
    units = fake_units({"short": 0.01, "long": 0.4, "mid": 0.025}, calls)
    out = timing.repeat_each(units, seconds=lambda a: a["seconds"], seed=3)
    short, long_, mid = out
    # Two runs each at least; the short one five times (0.05 s < budget), the middle one
    # until 0.1 s (four runs), the long one twice (0.8 s).
    assert (len(short.times), len(long_.times), len(mid.times)) == (5, 2, 4)
    assert short.answer == {"name": "short", "run": 1, "seconds": 0.01}  # the first answer
    assert short.times == (0.01,) * 5 and long_.rounds == (0, 1)
    assert short.rounds == (0, 1, 2, 3, 4) and mid.rounds == (0, 1, 2, 3)
    # Rounds: the first two hold every unit once, the next two the short and middle ones, the
    # last the short one alone.
    rounds = [calls[0:3], calls[3:6], calls[6:8], calls[8:10], calls[10:11]]
    for r in rounds[:2]:
        assert sorted(r) == ["long", "mid", "short"]
    for r in rounds[2:4]:
        assert sorted(r) == ["mid", "short"]
    assert rounds[4] == ["short"]
    orders = {tuple(r) for r in rounds[:4]}
    assert len(orders) > 1  # shuffled anew each round, not one fixed order
    calls2 = []
    timing.repeat_each(
        fake_units({"short": 0.01, "long": 0.4, "mid": 0.025}, calls2),
        seconds=lambda a: a["seconds"],
        seed=3,
    )
    assert calls2 == calls  # the order is the seed's
    one = timing.repeat(fake_units({"long": 0.4}, [])[0], seconds=lambda a: a["seconds"])
    assert one.times == (0.4, 0.4) and one.median == 0.4


def test_a_slow_spell_falls_on_every_seed_alike_only_when_the_rounds_interleave():
    # Points (seed, n): the work of a point depends on n only, but the machine is three times
    # slower from 20 s of its (fake) clock on, as when other work starts on a shared machine.
    # Timed seed after seed, the spell lands on whole seeds; in interleaved rounds, on all of
    # them alike.
    seeds, ns = range(4), (1, 2, 3, 4, 5)
    points = [(s, n) for s in seeds for n in ns]

    def measure(order_of_runs):
        clock = [0.0]

        def run(n):
            slow = 3.0 if clock[0] >= 20.0 else 1.0  # the spell
            took = 0.5 * n * slow
            clock[0] += took
            return took

        def unit(point):
            return lambda: run(point[1])

        medians = order_of_runs([unit(p) for p in points])
        by_seed = np.array(medians).reshape(len(seeds), len(ns))
        return by_seed.max(axis=0) / by_seed.min(axis=0)  # seeds' disagreement per n

    def interleaved(calls):
        return [t.median for t in timing.repeat_each(calls, seconds=lambda s: s, seed=0)]

    def seed_after_seed(calls):
        out = []
        for s in seeds:  # each seed's points in rounds of their own, as a per-seed loop does
            mine = calls[s * len(ns) : (s + 1) * len(ns)]
            out += [t.median for t in timing.repeat_each(mine, seconds=lambda x: x, seed=0)]
        return out

    together, apart = measure(interleaved), measure(seed_after_seed)
    assert np.median(together) <= 1.5
    assert np.median(apart) >= 2.5  # the spell made some seeds three times slower


def test_wall_clock_by_default_and_the_one_summary():
    timed = timing.repeat(lambda: sum(range(1000)))
    assert 2 <= len(timed.times) <= 5 and all(t > 0 for t in timed.times)
    s = timing.summary([3.0, 1.0, 2.0, 10.0])
    assert (s["median_s"], s["min_s"], s["max_s"], s["repeats"]) == (2.5, 1.0, 10.0, 4)
    assert s["q1_s"] == 1.75 and s["q3_s"] == 4.75
    assert s["spread"] == 10.0 and s["steady"] is False
    assert s["times_s"] == [3.0, 1.0, 2.0, 10.0]
    assert timing.summary([1.0, 1.9])["steady"] and not timing.summary([1.0, 2.1])["steady"]
    assert timed.summary()["rounds"] == list(timed.rounds)
    with pytest.raises(ValueError):
        timing.summary([])


def test_the_design_counts_units_rounds_runs_and_unsteady_ones():
    timed = [
        timing.Timed(None, (1.0, 1.1, 1.2), (0, 1, 2)),
        timing.Timed(None, (1.0, 3.0, 1.1, 1.0), (0, 1, 2, 3)),
    ]
    d = timing.design(timed, timing.RULE, "what a time includes", seed=7)
    assert (d["units"], d["rounds"], d["runs"], d["unsteady"]) == (2, 4, 7, 1)
    assert d["includes"] == "what a time includes" and d["order_seed"] == 7
    assert d["rule"]["min_repeats"] == timing.MIN_REPEATS


def test_a_unit_whose_first_answer_says_no_runs_once():
    calls = []

    def unit(name):
        def call():
            calls.append(name)
            return name

        return call

    out = timing.repeat_each(
        [unit("path"), unit("none")], seconds=lambda a: 0.01, again=lambda a: a == "path"
    )
    assert sorted(calls) == ["none"] + ["path"] * 5
    assert [len(t.times) for t in out] == [5, 1]


def test_own_times_are_wall_clock_of_the_call():
    timed = timing.repeat(lambda: time.sleep(0.01))
    assert all(t >= 0.009 for t in timed.times)
