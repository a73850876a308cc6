"""The P1/P2 study: every point is a fresh run_PRM build on its seed's milestones, timed in full."""

import json
import time

import numpy as np
import pytest

from exercises import prm_study, timing
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import SPEC_K_RULES, PRMController, SampleStream, resolve_k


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
    prm = PRMController(arm.env.start, arm.env.goal, arm, seed=3)
    milestones, sample_s = prm.sample_milestones((100, 300))
    # The same generator drawn at once, 300, and by hand in one stream: 100, then 200 more.
    at_once = PRMController(arm.env.start, arm.env.goal, arm, seed=3).gen_coords(300)
    np.testing.assert_array_equal(milestones.configs, at_once)
    sampler = PRMController(arm.env.start, arm.env.goal, arm, seed=3)
    stream = SampleStream()
    by_hand = np.vstack([sampler.sample(100, stream).configs, sampler.sample(200, stream).configs])
    np.testing.assert_array_equal(by_hand, at_once)
    # Two separate calls are two streams (the first one's surplus is not handed out later).
    apart = PRMController(arm.env.start, arm.env.goal, arm, seed=3)
    assert not np.array_equal(np.vstack([apart.gen_coords(100), apart.gen_coords(200)]), at_once)
    assert sample_s.shape == (2, 2) and sample_s[:, 0].tolist() == [100, 300]
    assert np.all(sample_s[:, 1] > 0)
    assert arm.config_validity_checker(milestones.configs).all()
    # The records are the arm's clearance rows of those configurations, checked once.
    valid, rows = arm.check_configs(milestones.configs)
    assert valid.all() and np.array_equal(rows, milestones.records)


def test_points_are_fresh_run_prm_builds(arm):
    ns, rules, seeds = (100, 200, 300), ("5", "10logn"), (0, 1)
    study = prm_study.compute(arm, ns=ns, rules=rules, seeds=seeds)
    # The query is the map's START and GOAL.
    np.testing.assert_array_equal(study.start, arm.env.start)
    np.testing.assert_array_equal(study.goal, arm.env.goal)
    runs = study.runs
    assert len(runs) == len(ns) * len(rules) * len(seeds)
    assert {tuple(sorted(r)) for r in runs} == {
        (
            "checked_edges", "cost", "edges", "k", "k_rule", "n", "runtime", "runtime_s", "seed",
            "success",
        )
    }  # fmt: skip
    # Each run is timed by the rule; its runtime is the median of its repeats.
    for r in runs:
        times = r["runtime"]["times_s"]
        assert not timing.RULE.wants_more(times) and len(times) >= timing.MIN_REPEATS
        assert r["runtime_s"] == pytest.approx(np.median(times)) == r["runtime"]["median_s"]
        assert r["runtime"]["rounds"] == list(range(len(times)))  # one run per round
    assert study.timing["units"] == len(runs) and study.timing["rounds"] >= timing.MIN_REPEATS
    differs = 0
    for seed in seeds:
        # The seed's milestones, drawn as run_PRM draws them.
        milestones = PRMController(arm.env.start, arm.env.goal, arm, seed=seed).gen_coords(ns[-1])
        for rule in rules:
            incremental = PRMController(arm.env.start, arm.env.goal, arm)
            for i, n in enumerate(ns):
                k = resolve_k(rule, n, 4)
                # run_PRM itself, seeded: it draws the same first n milestones in one call.
                prm = PRMController(arm.env.start, arm.env.goal, arm, seed=seed)
                path = prm.run_PRM(n, k)
                np.testing.assert_array_equal(prm.coordinates_history, milestones[:n])
                (got,) = [r for r in runs if (r["seed"], r["k_rule"], r["n"]) == (seed, rule, n)]
                assert got["k"] == k
                assert got["success"] == (path is not None)
                assert got["cost"] == prm.cost
                assert got["edges"] == prm.edges and got["checked_edges"] == prm.checked_edges
                # The roadmap grown 100 milestones at a time is another graph: this test tells
                # a fresh run from an incremental one.
                incremental.add_to_graph(milestones[i * 100 : (i + 1) * 100], k)
                differs += incremental.edges != prm.edges
    assert differs > 0


def test_a_slow_spell_falls_on_every_seed_alike_under_the_studys_timing():
    # The study's own timing (``time_points``) of fake points whose run takes 0.4 n s of a fake
    # clock, three times longer from 20 s of that clock on (other work starting on a shared
    # machine). Interleaved, the seeds of a point agree; timed seed after seed, they do not.
    seeds, rules, ns = (0, 1, 2), ("5", "10"), (1, 2, 3, 4)
    points = [(s, r, n) for s in seeds for r in rules for n in ns]

    def seeds_disagree(timed_points):
        clock = [0.0]

        def run(seed, rule, n):
            took = 0.4 * n * (3.0 if clock[0] >= 20.0 else 1.0)
            clock[0] += took
            return {"runtime_s": took}

        medians = {p: t.median for p, t in zip(points, timed_points(run), strict=True)}
        ratios = [
            max(medians[(s, r, n)] for s in seeds) / min(medians[(s, r, n)] for s in seeds)
            for r in rules
            for n in ns
        ]
        return float(np.median(ratios))

    def studys(run):
        return prm_study.time_points(points, run, timing.RULE)

    def seed_after_seed(run):
        out = []
        for seed in seeds:
            mine = [p for p in points if p[0] == seed]
            out += prm_study.time_points(mine, run, timing.RULE)
        return out

    assert seeds_disagree(studys) <= 1.2
    assert seeds_disagree(seed_after_seed) >= 2.5


def test_a_run_needs_enough_milestones(arm):
    prm = PRMController(arm.env.start, arm.env.goal, arm, seed=0)
    milestones, _ = prm.sample_milestones((100,))
    with pytest.raises(ValueError, match="100 milestones given, 150 asked for"):
        prm.plan(150, 5, milestones)
    with pytest.raises(ValueError, match="ns must be increasing"):
        prm.sweep((200, 100))


def test_runtime_counts_sampling_connecting_and_query():
    bb = SlowSquare()
    ns = (100, 200, 300)
    once = timing.Rule(min_repeats=1, max_repeats=1)  # the sleeps make every run slow
    runs = prm_study.compute(
        bb,
        start=[0.05, 0.05],
        goal=[0.95, 0.95],
        ns=ns,
        rules=("5", "10"),
        seeds=[0],
        timing_rule=once,
    ).runs
    for rule in ("5", "10"):
        times = [r["runtime_s"] for r in runs if r["k_rule"] == rule]
        # Run i samples i + 1 chunks (each at least one sleeping validity call) and connects its
        # roadmap (at least one sleeping edge check); every rule pays for all of that.
        for i, t in enumerate(times):
            assert t >= (i + 1) * bb.pause + bb.edge_pause
        assert times[0] < times[-1]


def test_summarise_by_hand():
    runs = [
        {
            "n": 100, "k_rule": "5", "k": 5, "seed": s, "cost": c, "runtime_s": t, "success": ok,
            "runtime": timing.summary(times),
        }
        for s, c, t, ok, times in [
            (0, 2.0, 1.0, True, [1.0, 1.1, 0.9]),
            (1, 4.0, 3.0, True, [3.0, 7.0, 3.0]),
            (2, None, 2.0, False, [2.0]),
        ]
    ]  # fmt: skip
    (row,) = prm_study.summarise(runs)
    assert row["unsteady"] == 1  # seed 1's repeats differ by more than twice
    assert row["successes"] == 2 and row["success_rate"] == pytest.approx(2 / 3)
    assert row["cost_mean"] == 3.0 and row["cost_std"] == 1.0 and row["cost_median"] == 3.0
    assert (row["cost_min"], row["cost_max"]) == (2.0, 4.0)
    assert row["runtime_mean"] == 2.0 and row["runtime_max"] == 3.0
    (none,) = prm_study.summarise([{**runs[2]}])
    assert none["cost_mean"] is None and none["success_rate"] == 0


def test_json_documents_rounding_and_figures_are_written(arm, tmp_path):
    study = prm_study.compute(arm, ns=(100, 200), rules=("logn", "kprm"), seeds=(0,))
    data = prm_study.to_json(study)
    assert data["start"] == [0.78, -0.78, 0.0, 0.0] and data["goal"] == [0.8, 0.8, 0.3, 0.5]
    assert data["runs"] == study.runs and data["summary"] == prm_study.summarise(study.runs)
    assert data["k_rules"]["logn"] == "k = ceil(ln n)"
    assert "ceil(e (1 + 1/d) ln n)" in data["k_rules"]["kprm"]
    assert "sampling its n milestones" in data["timing"]["includes"]
    assert data["timing"]["rule"] == timing.RULE.to_json()
    assert data["analysis"]["repeats"]["repeats_min"] >= timing.MIN_REPEATS
    json.dumps(data)  # plain JSON types only
    pngs = prm_study.draw(study, tmp_path)
    assert [p.name for p in pngs] == ["prm_p1.png", "prm_p2.png"]
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(x.name for x in tmp_path.iterdir()) == ["prm_p1.png", "prm_p2.png"]
    written = prm_study.save(study, tmp_path / "saved")
    assert [p.name for p in written] == ["prm_p1.png", "prm_p2.png", "prm_study.json"]
    assert json.loads(written[-1].read_text()) == data


def test_bad_study_arguments(arm):
    with pytest.raises(ValueError, match="increasing"):
        prm_study.compute(arm, ns=(200, 100), rules=("5",), seeds=(0,))
    with pytest.raises(ValueError, match="unknown k rule"):
        prm_study.compute(arm, ns=(100,), rules=("sqrt",), seeds=(0,))


def test_the_query_is_the_maps_unless_given(tmp_path):
    bare = tmp_path / "bare.json"
    bare.write_text('{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": []}')
    arm = BuildingBlocks2D(MapEnvironment(bare))
    with pytest.raises(ValueError, match="bare.json: the map needs START and GOAL"):
        prm_study.compute(arm, ns=(100,), rules=("5",), seeds=(0,))
    study = prm_study.compute(
        arm, [0.5, 0, 0, 0], [1.0, 0, 0, 0], ns=(100,), rules=("5",), seeds=(0,)
    )
    assert study.start.tolist() == [0.5, 0, 0, 0] and study.runs[0]["success"]


def test_headline_is_the_median_over_the_seeds_with_a_path():
    study = hand_study()
    # k = ceil(10 ln n) at n = 300: seed 0 costs 7, seed 1 found no path.
    assert (
        prm_study.headline(study, n=300) == "median cost at n = 300, k = ceil(10 ln n): 7.000 rad"
    )
    assert prm_study.headline(study) == "median cost at n = 700, k = ceil(10 ln n): no path"


def hand_study() -> prm_study.PRMStudy:
    """Two rules, two seeds, n = 100, 200, 300; costs chosen so every count is known.

    k = 5: seed 0 costs 10, 9.5, 9; seed 1 none, 12, 13 (one rise).
    k = ceil(10 ln n): seed 0 costs 8, 7, 7; seed 1 9, 8, none (a path lost at n = 300).
    """
    costs = {
        ("5", 0): [10.0, 9.5, 9.0],
        ("5", 1): [None, 12.0, 13.0],
        ("10logn", 0): [8.0, 7.0, 7.0],
        ("10logn", 1): [9.0, 8.0, None],
    }
    runs = [
        {
            "n": n,
            "k_rule": rule,
            "k": resolve_k(rule, n, 4),
            "seed": seed,
            "cost": c,
            "runtime_s": n * resolve_k(rule, n, 4) * 1e-5,
            "success": c is not None,
            "edges": n,
        }
        for (rule, seed), row in costs.items()
        for n, c in zip((100, 200, 300), row, strict=True)
    ]
    env = MapEnvironment()
    return prm_study.PRMStudy(env.start, env.goal, 4, runs)


def test_writeup_counts_rises_and_failures_by_hand(tmp_path):
    from report.extract import generate

    data = prm_study.to_json(hand_study())
    a = data["analysis"]
    # Steps where both runs found a path: k = 5 seed 0: 2, seed 1: 1; 10 ln n seed 0: 2, seed 1: 1.
    rises = a["seed_rises"]
    assert (rises["rises"], rises["steps"]) == (1, 6)
    assert rises["largest"] == {"rule": "5", "seed": 1, "n0": 200, "n1": 300, "rise": 1.0}
    groups = rises["groups"]
    assert (groups["few_neighbours"]["rises"], groups["few_neighbours"]["steps"]) == (1, 3)
    assert (groups["more_neighbours"]["rises"], groups["more_neighbours"]["steps"]) == (0, 3)
    # Means of k = 5: 10 (seed 0 alone), 10.75, 11: two rises; the first only because seed 1
    # joins (seed 0 alone falls 10 -> 9.5), the second a rise of seed 1 itself. The means of
    # 10 ln n fall: 8.5, 7.5, 7.
    mean = a["mean_rises"]
    assert (mean["rises"], mean["steps"], mean["by_membership"], mean["own"]) == (2, 4, 1, 1)
    ex = mean["example"]
    assert {k: ex[k] for k in ("rule", "n0", "n1", "mean_n0", "mean_n1", "joined_costlier")} == {
        "rule": "5", "n0": 100, "n1": 200, "mean_n0": 10, "mean_n1": 10.75, "joined_costlier": True
    }  # fmt: skip
    assert (ex["seeds_n0"], ex["seeds_n1"], ex["seeds_both"], ex["seeds_joined"]) == (
        [0], [0, 1], [0], [1]
    )  # fmt: skip
    assert (ex["both_mean_n0"], ex["both_mean_n1"], ex["joined_mean_n1"]) == (10, 9.5, 12)
    # Failures: one at n = 100 (k = 5), one lost at n = 300 (10 ln n, seed 1).
    fail = a["failures"]
    assert (fail["count"], fail["at_smallest_n"]["count"], fail["at_smallest_n"]["k_max"]) == (
        2, 1, 5
    )  # fmt: skip
    assert fail["at_smallest_n"]["k_min_connecting_every_seed"] == resolve_k("10logn", 100, 4)
    later = fail["later"]
    assert later == {"count": 1, "lost": 1, "places": [{"rule": "10logn", "seed": 1, "ns": [300]}]}
    # The writeup quotes them.
    (tmp_path / "prm_study.json").write_text(json.dumps(data))
    v = generate(tmp_path, ["prm_study.json"]).text
    assert (v["prm.seedrises"], v["prm.seedsteps"], v["prm.rise.max"]) == ("1", "6", "1.00")
    assert "seed 1, $n=200\\to300$" in v["prm.rise.where"]
    assert (v["prm.meanrise.ex.seeds0"], v["prm.meanrise.ex.late"]) == ("1", "12.00")
    assert (v["prm.fail"], v["prm.fail.later.count"], v["prm.fail.later.lost"]) == ("2", "1", "1")
    assert v["prm.fail.later.places"] == "$k=\\lceil 10\\ln n\\rceil$, seed 1, at $n=300$"


def test_create_graph_is_the_study_on_the_spec_rules(arm, tmp_path):
    # The course's P1/P2 helper and the study run the same fresh runs on the same milestones.
    graph = PRMController(arm.env.start, arm.env.goal, arm, seed=2).create_graph(
        base_number=100, how_many_to_add=100, num_searches=2, out_dir=tmp_path
    )
    runs = prm_study.compute(arm, ns=(100, 200), rules=SPEC_K_RULES, seeds=[2]).runs
    assert list(graph) == list(SPEC_K_RULES) == ["5", "10", "logn", "10logn", "n/10"]
    for rule, rows in graph.items():
        mine = [r for r in runs if r["k_rule"] == rule]
        assert rows["n"] == [100, 200]
        assert rows["k"] == [r["k"] for r in mine] == [resolve_k(rule, n, 4) for n in (100, 200)]
        assert rows["cost"] == [r["cost"] for r in mine]
        assert all(t > 0 for t in rows["runtime_s"])
    assert graph["10logn"]["k"] == [47, 53] and graph["n/10"]["k"] == [10, 20]
