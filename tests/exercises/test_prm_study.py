"""The P1/P2 study: every point is a fresh run_PRM build on its seed's milestones, timed in full."""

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
    edge_pause = 0.05  # seconds per edge_validity_checker call

    def config_validity_checker(self, q):
        time.sleep(self.pause)
        return np.linalg.norm(np.asarray(q) - 0.5, axis=-1) > 0.2

    def edge_validity_checker(self, q1, q2):
        time.sleep(self.edge_pause)
        # Dense samples are enough here: only the timing of the study is under test.
        t = np.linspace(0, 1, 50)[:, None, None]
        pts = q1 + t * (q2 - q1)
        return np.all(np.linalg.norm(pts - 0.5, axis=-1) > 0.2, axis=0)

    def compute_distance(self, a, b):
        return np.linalg.norm(np.asarray(a) - np.asarray(b), axis=-1)


def test_milestones_are_the_seeds_samples_in_chunks(arm):
    milestones, sample_s = prm_study.sample_milestones(
        arm, prm_study.START, prm_study.GOAL, (100, 300), seed=3
    )
    # The same generator drawn by hand: 100, then 200 more.
    sampler = PRMController(prm_study.START, prm_study.GOAL, arm, seed=3)
    by_hand = np.vstack([sampler.gen_coords(100), sampler.gen_coords(200)])
    np.testing.assert_array_equal(milestones, by_hand)
    assert sample_s.shape == (2, 2) and sample_s[:, 0].tolist() == [100, 300]
    assert np.all(sample_s[:, 1] > 0)
    assert arm.config_validity_checker(milestones).all()


def test_points_are_fresh_run_prm_builds(arm):
    ns, rules, seeds = (100, 200, 300), ("5", "10logn"), (0, 1)
    runs = prm_study.run_study(arm, ns=ns, rules=rules, seeds=seeds)
    assert len(runs) == len(ns) * len(rules) * len(seeds)
    assert {tuple(sorted(r)) for r in runs} == {
        ("cost", "edges", "k", "k_rule", "n", "runtime_s", "seed", "success")
    }
    differs = 0
    for seed in seeds:
        # The seed's milestones drawn by hand, 100 at a time.
        sampler = PRMController(prm_study.START, prm_study.GOAL, arm, seed=seed)
        milestones = np.vstack([sampler.gen_coords(100) for _ in ns])
        for rule in rules:
            incremental = PRMController(prm_study.START, prm_study.GOAL, arm)
            for i, n in enumerate(ns):
                k = resolve_k(rule, n, 4)
                # run_PRM itself, fed the first n of those milestones instead of fresh samples.
                prm = PRMController(prm_study.START, prm_study.GOAL, arm)
                prm.gen_coords = lambda m, q=milestones: q[:m]
                path = prm.run_PRM(n, k)
                (got,) = [r for r in runs if (r["seed"], r["k_rule"], r["n"]) == (seed, rule, n)]
                assert got["k"] == k
                assert got["success"] == (path is not None)
                assert got["cost"] == prm.cost
                assert got["edges"] == prm.edges
                # The roadmap grown 100 milestones at a time is another graph: this test tells
                # a fresh run from an incremental one.
                incremental.add_to_graph(milestones[i * 100 : (i + 1) * 100], k)
                differs += incremental.edges != prm.edges
    assert differs > 0


def test_fresh_run_rejects_an_n_between_chunks(arm):
    milestones, sample_s = prm_study.sample_milestones(
        arm, prm_study.START, prm_study.GOAL, (100,), seed=0
    )
    prm = PRMController(prm_study.START, prm_study.GOAL, arm)
    with pytest.raises(ValueError, match="n = 50"):
        prm_study.fresh_run(prm, milestones, sample_s, 50, "5", 0)


def test_runtime_counts_sampling_connecting_and_query():
    bb = SlowSquare()
    ns = (100, 200, 300)
    runs = prm_study.run_study(
        bb, start=[0.05, 0.05], goal=[0.95, 0.95], ns=ns, rules=("5", "10"), seeds=[0]
    )
    for rule in ("5", "10"):
        times = [r["runtime_s"] for r in runs if r["k_rule"] == rule]
        # Run i samples i + 1 chunks (each at least one sleeping validity call) and connects its
        # roadmap (at least one sleeping edge check); every rule pays for all of that.
        for i, t in enumerate(times):
            assert t >= (i + 1) * bb.pause + bb.edge_pause
        assert times[0] < times[-1]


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
