"""The timing rule: how often a unit runs, rounds over several units, the statistics."""

import pytest

from exercises import timing


def test_a_unit_runs_five_times_or_until_the_budget_but_twice_at_least():
    rule = timing.Rule(min_repeats=2, max_repeats=5, budget_s=0.5)
    assert rule.wants_more([]) and rule.wants_more([0.3])  # fewer than two runs
    assert not rule.wants_more([0.3, 0.3])  # 0.6 s used: the budget is spent
    assert rule.wants_more([0.1, 0.1, 0.1, 0.1])  # 0.4 s: a fifth run
    assert not rule.wants_more([0.1] * 5)  # five runs
    assert not rule.wants_more([0.001] * 5)
    with pytest.raises(ValueError, match="repeats"):
        timing.Rule(min_repeats=3, max_repeats=2)


def test_units_run_in_rounds_and_keep_the_first_answer():
    calls = []
    fake = {"short": 0.05, "long": 0.4}  # seconds each run "takes", reported by the unit

    def unit(name):
        def call():
            calls.append(name)
            return {"name": name, "run": calls.count(name), "seconds": fake[name]}

        return call

    out = timing.repeat_each([unit("short"), unit("long")], seconds=lambda a: a["seconds"])
    # Round 1 runs both, round 2 both (two runs at least), then only the short one.
    assert calls == ["short", "long", "short", "long", "short", "short", "short"]
    (short, t_short), (long, t_long) = out
    assert short == {"name": "short", "run": 1, "seconds": 0.05}  # the first run's answer
    assert t_short == [0.05] * 5 and t_long == [0.4, 0.4]
    answer, times = timing.repeat(unit("long"), seconds=lambda a: a["seconds"])
    assert answer["run"] == 3 and times == [0.4, 0.4]


def test_wall_clock_by_default_and_statistics():
    _, times = timing.repeat(lambda: sum(range(1000)))
    assert 2 <= len(times) <= 5 and all(t > 0 for t in times)
    s = timing.stats([3.0, 1.0, 2.0, 10.0])
    assert (s["median_s"], s["min_s"], s["max_s"], s["repeats"]) == (2.5, 1.0, 10.0, 4)
    assert s["q1_s"] == 1.75 and s["q3_s"] == 4.75
    assert timing.relative_range([1.0, 2.0, 3.0]) == 1.0
    with pytest.raises(ValueError):
        timing.stats([])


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
    assert calls == ["path", "none", "path", "path", "path", "path"]
    assert [len(t) for _, t in out] == [5, 1]
