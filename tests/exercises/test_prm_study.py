"""The P1/P2 study: its runs are genuine incremental PRM runs, timed in full, and drawn."""

import json
import time

import numpy as np
import pytest

import run
from exercises import prm_study
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import PRMController, resolve_k


@pytest.fixture(scope="module")
def arm():
    return BuildingBlocks2D(MapEnvironment())


class SlowSquare:
    """A point robot in the unit square with one central disc; every validity call sleeps."""

    dof = 2
    limits = np.array([[0.0, 1.0], [0.0, 1.0]])
    metric_weights = np.ones(2)
    pause = 0.02  # seconds per config_validity_checker call

    def config_validity_checker(self, q):
        time.sleep(self.pause)
        return np.linalg.norm(np.asarray(q) - 0.5, axis=-1) > 0.2

    def edge_validity_checker(self, q1, q2):
        # Dense samples are enough here: only the timing of the study is under test.
        t = np.linspace(0, 1, 50)[:, None, None]
        pts = q1 + t * (q2 - q1)
        return np.all(np.linalg.norm(pts - 0.5, axis=-1) > 0.2, axis=0)

    def compute_distance(self, a, b):
        return np.linalg.norm(np.asarray(a) - np.asarray(b), axis=-1)


def test_runs_are_the_incremental_prm_of_their_seed(arm):
    ns, rules, seeds = (100, 200), ("5", "10logn"), (0, 1)
    runs = prm_study.run_study(arm, ns=ns, rules=rules, seeds=seeds)
    assert len(runs) == len(ns) * len(rules) * len(seeds)
    assert {tuple(sorted(r)) for r in runs} == {
        ("cost", "edges", "k", "k_rule", "n", "runtime_s", "seed", "success")
    }
    for seed in seeds:
        for rule in rules:
            # Rebuild the roadmap by hand: the seed's milestones in chunks of 100, k(n) per chunk.
            sampler = PRMController(prm_study.START, prm_study.GOAL, arm, seed=seed)
            prm = PRMController(prm_study.START, prm_study.GOAL, arm)
            for n in ns:
                prm.add_to_graph(sampler.gen_coords(100), resolve_k(rule, n, 4))
                prm.shortest_path()
                (got,) = [r for r in runs if (r["seed"], r["k_rule"], r["n"]) == (seed, rule, n)]
                assert got["k"] == resolve_k(rule, n, 4)
                assert got["success"] == (prm.cost is not None)
                assert got["cost"] == prm.cost
                assert got["edges"] == prm.edges


def test_runtime_counts_sampling_and_grows_with_n():
    bb = SlowSquare()
    runs = prm_study.run_study(
        bb, start=[0.05, 0.05], goal=[0.95, 0.95], ns=(100, 200, 300), rules=("5", "10"), seeds=[0]
    )
    for rule in ("5", "10"):
        times = [r["runtime_s"] for r in runs if r["k_rule"] == rule]
        # Chunk i costs at least one sleeping validity call, and every rule pays for all of them.
        for i, t in enumerate(times):
            assert t >= (i + 1) * bb.pause
        assert times == sorted(times) and times[0] < times[-1]


def test_summarise_by_hand():
    runs = [
        {"n": 100, "k_rule": "5", "k": 5, "seed": s, "cost": c, "runtime_s": t, "success": ok}
        for s, c, t, ok in [(0, 2.0, 1.0, True), (1, 4.0, 3.0, True), (2, None, 2.0, False)]
    ]
    (row,) = prm_study.summarise(runs)
    assert row["successes"] == 2 and row["success_rate"] == pytest.approx(2 / 3)
    assert row["cost_mean"] == 3.0 and row["cost_std"] == 1.0 and row["cost_median"] == 3.0
    assert (row["cost_min"], row["cost_max"]) == (2.0, 4.0)
    assert row["runtime_mean"] == 2.0 and row["runtime_max"] == 3.0
    (none,) = prm_study.summarise([{**runs[2]}])
    assert none["cost_mean"] is None and none["success_rate"] == 0


def test_json_documents_rounding_and_figures_are_written(arm, tmp_path):
    runs = prm_study.run_study(arm, ns=(100, 200), rules=("logn", "kprm"), seeds=(0,))
    data = prm_study.study_json(runs)
    assert data["k_rules"]["logn"] == "k = ceil(ln n)"
    assert "ceil(e (1 + 1/d) ln n)" in data["k_rules"]["kprm"]
    assert "sample" in data["timing"]
    json.dumps(data)  # plain JSON types only
    pngs = prm_study.plot_study(data["summary"], tmp_path)
    assert [p.name for p in pngs] == ["prm_p1.png", "prm_p2.png"]
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(x.name for x in tmp_path.iterdir()) == ["prm_p1.png", "prm_p2.png"]


def test_bad_study_arguments(arm):
    with pytest.raises(ValueError, match="increasing"):
        prm_study.run_study(arm, ns=(200, 100), rules=("5",), seeds=(0,))
    with pytest.raises(ValueError, match="unknown k rule"):
        prm_study.run_study(arm, ns=(100,), rules=("sqrt",), seeds=(0,))


@pytest.mark.parametrize(
    "argv,message",
    [
        (["prm-study", "--seeds", "0"], "--seeds must be a positive integer"),
        (["prm", "--k", "sqrt"], "unknown k rule"),
        (["prm", "--n", "0"], "n must be a positive integer"),
        (["prm", "--map", "nowhere.json"], "map file not found"),
    ],
)
def test_cli_bad_input_is_one_line_and_status_2(argv, message, tmp_path, capsys):
    assert run.main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
