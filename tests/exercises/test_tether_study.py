"""The tether study: each map's summary is solve_map's, the growth sweep is over fractions of L."""

import json

import pytest

from exercises import tether_study as ts
from twoD import tether


@pytest.fixture(scope="module")
def study():
    return ts.compute()


def without_times(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if not k.endswith("_s")}


def test_summaries_are_solve_map_and_the_sweep_is_fractions_of_L(study):
    for solved, path in ((study.example, ts.EXAMPLE_MAP), (study.many, ts.MANY_MAP)):
        _, _, summary = tether.solve_map(tether.load_tether_map(path))
        assert without_times(solved.summary) == without_times(summary)
    L = study.many.tmap.L
    assert [row["L"] for row in study.gh_nodes_by_L] == [0.75 * L, 0.875 * L, L]
    assert study.gh_nodes_by_L[-1]["gh_nodes"] == study.many.planner.n_gh_nodes


def test_json_keys_and_files(study, tmp_path):
    data = ts.to_json(study)
    assert list(data) == ["example", "many"]
    assert list(data["many"])[-1] == "gh_nodes_by_L" and list(data["example"]) == list(
        study.example.summary
    )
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
    ts.compute(L=150, progress=lines.append)
    assert lines[0] == "map_tether.json: building G_h, L = 150 ..."
    assert lines[-1] == "map_tether_many.json: G_h for L = [90.0, 105.0, 120.0] ..."
    assert any(
        line.startswith("map_tether_many.json: visibility graph 56 vertices") for line in lines
    )
