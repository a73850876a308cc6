"""The tether study: each map's summary is solve_map's, the growth sweep is over fractions of L."""

import json
import math

import pytest

from exercises import tether_study as ts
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
        for name in ("visibility", "build", "query"):
            stats = solved.summary["timing"][name]
            assert solved.summary[f"{name}_time_s"] == stats["median_s"]
            assert stats["min_s"] <= stats["median_s"] <= stats["max_s"]
            assert len(stats["repeats_s"]) == stats["repeats"] >= 2
    L = study.many.tmap.L
    assert [row["L"] for row in study.gh_nodes_by_L] == [0.5 * L, 0.75 * L, L]
    assert study.gh_nodes_by_L[-1]["gh_nodes"] == study.many.planner.n_gh_nodes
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
    # G_h's own time per node: 2 ms over 10 nodes at L = 0, 18 ms over 90 nodes at L = 10.
    timed = [{**r, "gh_time_s": t} for r, t in zip(rows, (0.002, 0.006, 0.018), strict=True)]
    g = ts.growth_summary(timed)
    assert g["gh_time_per_node_first_s"] == pytest.approx(2e-4)
    assert g["gh_time_per_node_last_s"] == pytest.approx(2e-4)
    # Linear growth is not a constant factor: the ratios fall.
    linear = ts.growth_summary([{"L": float(i), "gh_nodes": 10 + 10 * i} for i in range(4)])
    assert linear["ratio_max"] == 2.0 and linear["ratio_min"] == pytest.approx(4 / 3)


def test_json_keys_and_files(study, tmp_path):
    data = ts.to_json(study)
    assert list(data) == ["example", "many", "timing_rule"]
    assert list(data["many"])[-2:] == ["gh_growth", "gh_nodes_by_L"]
    assert list(data["example"]) == list(study.example.summary)
    for row in data["many"]["gh_nodes_by_L"]:
        assert row["build_time_min_s"] <= row["build_time_s"] <= row["build_time_max_s"]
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
    assert lines[-1] == "map_tether_many.json: G_h for L = [90.0, 120.0] ..."
    assert any(
        line.startswith("map_tether_many.json: visibility graph 56 vertices") for line in lines
    )
