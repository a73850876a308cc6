"""The tether study: each map's summary is solve_map's, the growth sweep is over fractions of L."""

import json
import math

import numpy as np
import pytest

from exercises import tether_study as ts
from exercises import timing
from twoD import tether

SWEEP = (0.5, 0.75, 1.0)  # a short sweep keeps the tests fast


@pytest.fixture(scope="module")
def study():
    return ts.compute(sweep=SWEEP)


def without_times(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if not k.endswith("_s") and k != "timing"}


def test_summaries_are_solve_map_and_the_sweep_is_fractions_of_L(study):
    for solved, path in ((study.example, ts.EXAMPLE_MAP), (study.many, ts.MANY_MAP)):
        _, _, summary = tether.solve_map(tether.load_tether_map(path))
        assert without_times(solved.summary) == without_times(summary)
        # Each time is the median of its repeats, which the summary keeps.
        for name in ("visibility", "gh", "query"):
            stats = solved.summary["timing"][name]
            assert solved.summary[f"{name}_time_s"] == stats["median_s"]
            assert stats["min_s"] <= stats["median_s"] <= stats["max_s"]
            assert len(stats["times_s"]) == stats["repeats"] >= timing.MIN_REPEATS
    L = study.many.tmap.L
    rows = study.gh_nodes_by_L
    assert [row["L"] for row in rows] == [0.5 * L, 0.75 * L, L]
    # Each row's G_h is built at its own L (the node counts grow), and the row at the map's
    # own L is the same measurement as the map's G_h, not a second one.
    assert [r["gh_nodes"] for r in rows] == [
        study.many.planner.timed_gh(x)[0] for x in (0.5 * L, 0.75 * L, L)
    ]
    assert rows[0]["gh_nodes"] < rows[1]["gh_nodes"] < rows[2]["gh_nodes"]
    assert rows[-1]["gh_nodes"] == study.many.planner.n_gh_nodes
    assert rows[-1]["gh_time"] == study.many.summary["timing"]["gh"]
    assert rows[-1]["gh_time_s"] == study.many.summary["gh_time_s"]
    assert study.timing["units"] == 6 + 2  # three per map, two more G_h of the sweep
    assert ts.SWEEP[-1] * L == 135  # the writeup's sweep ends at L = 135


def test_growth_summary_by_hand():
    # Nodes 10, 30, 90 at L = 0, 5, 10: a factor 3 per step, ln(nodes) linear with slope ln 3 / 5.
    rows = [{"L": 5.0 * i, "gh_nodes": 10 * 3**i} for i in range(3)]
    g = ts.growth_summary(rows)
    assert g["ratios"] == pytest.approx([3.0, 3.0]) and g["ratio_geomean"] == pytest.approx(3.0)
    assert g["log_slope"] == pytest.approx(math.log(3) / 5) and g["r2"] == pytest.approx(1.0)
    assert g["doubling_L"] == pytest.approx(5 * math.log(2) / math.log(3))
    assert g["step_L"] == 5.0
    assert g["gh_time_per_node_first_s"] is None  # rows without G_h's own time
    assert g["time_grows"] is None
    # G_h's own time per node: 2 ms over 10 nodes at L = 0, 18 ms over 90 nodes at L = 10;
    # the first step's repeats overlap (no growth above the spread), the second's do not.
    times = ([0.002, 0.0045], [0.004, 0.006, 0.007], [0.018, 0.019])
    timed = [
        {**r, "gh_time_s": float(np.median(t)), "gh_time": timing.summary(t)}
        for r, t in zip(rows, times, strict=True)
    ]
    g = ts.growth_summary(timed)
    assert g["gh_time_per_node_first_s"] == pytest.approx(0.00325 / 10)
    assert g["gh_time_per_node_last_s"] == pytest.approx(0.0185 / 90)
    assert g["time_grows"] == [False, True]
    # Linear growth is not a constant factor: the ratios fall.
    linear = ts.growth_summary([{"L": float(i), "gh_nodes": 10 + 10 * i} for i in range(4)])
    assert linear["ratio_max"] == 2.0 and linear["ratio_min"] == pytest.approx(4 / 3)


def test_json_keys_and_files(study, tmp_path):
    data = ts.to_json(study)
    assert list(data) == ["example", "many", "timing"]
    assert list(data["many"])[-2:] == ["gh_growth", "gh_nodes_by_L"]
    assert list(data["example"]) == list(study.example.summary)
    assert "G_h alone" in data["timing"]["includes"]
    for row in data["many"]["gh_nodes_by_L"]:
        t = row["gh_time"]
        assert t["min_s"] <= row["gh_time_s"] == t["median_s"] <= t["max_s"]
        assert row["gh_time_s"] > 0
    lines = []
    written = ts.save(study, tmp_path, progress=lines.append)
    assert [p.name for p in written] == [
        "tether.png",
        "tether_many.png",
        "tether.gif",
        "tether.json",
    ]
    assert lines == ["animating the motion ..."]
    assert json.loads(written[-1].read_text()) == data


def test_progress_names_each_map_and_the_sweep():
    lines = []
    ts.compute(L=150, progress=lines.append, sweep=(0.75, 1.0))
    assert lines[0] == "map_tether.json: building G_h, L = 150 ..."
    assert lines[-3] == (
        "timing the visibility graphs, G_h (also for L = 90, 120) and the queries in interleaved "
        "rounds ..."
    )
    assert lines[-2].startswith("map_tether.json: visibility graph ")
    assert any(
        line.startswith("map_tether_many.json: visibility graph 56 vertices") for line in lines
    )
