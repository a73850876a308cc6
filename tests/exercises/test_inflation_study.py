"""Inflation study: the samples and their cache, ground truth, counts, a constructed miss, JSON."""

import json

import numpy as np
import pytest

from exercises import inflation_study as inf
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS


def test_samples_are_the_seeded_uniform_set_and_cached(tmp_path):
    cache = tmp_path / "cache" / "samples.npy"
    expected = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(100_000, 6))
    assert np.array_equal(inf.random_samples(100_000, cache), expected)
    assert np.array_equal(np.load(cache), expected)
    assert np.array_equal(inf.random_samples(10, cache), expected[:10])
    checksum = cache.with_name("samples.npy.sha256")
    assert sorted(cache.parent.iterdir()) == [cache, checksum]  # no temporary left behind


def test_a_damaged_row_anywhere_is_caught_by_the_checksum(tmp_path):
    cache = tmp_path / "samples.npy"
    expected = inf.random_samples(100_000, cache)
    damaged = expected.copy()
    damaged[77_777, 4] = 0.5  # a plausible value, inside [-pi, pi]: only the checksum sees it
    np.save(cache, damaged)
    assert np.array_equal(inf.random_samples(100_000, cache), expected)
    assert np.array_equal(np.load(cache), expected)  # the cache was written again
    cache.with_name("samples.npy.sha256").unlink()  # no checksum: not trusted either
    np.save(cache, damaged)
    assert np.array_equal(inf.random_samples(100_000, cache), expected)


def test_bad_cache_is_replaced(tmp_path):
    cache = tmp_path / "samples.npy"
    np.save(cache, np.zeros((5, 6)))
    assert inf.random_samples(3, cache)[0, 0] != 0
    assert np.load(cache).shape == (100_000, 6)
    cache.write_bytes(b"not a numpy file")
    assert inf.random_samples(3, cache).shape == (3, 6)


def test_sample_count_bounds():
    for n in (0, 100_001, 2.5):
        with pytest.raises(ValueError, match="number of samples"):
            inf.random_samples(n, cache=None)


@pytest.fixture(scope="module")
def small_study():
    return inf.compute(inf.random_samples(1500, cache=None), envs=(0, 1))


def test_ground_truth_has_no_errors_and_counts_add_up(small_study):
    for env in small_study.envs:
        assert env.factor.tolist() == pytest.approx([1.0 + 0.1 * i for i in range(9)])
        assert env.false_negatives[0] == 0 and env.false_positives[0] == 0
        # collisions at a factor = truth + false positives - false negatives
        assert np.array_equal(
            env.in_collision, env.in_collision[0] + env.false_positives - env.false_negatives
        )
        assert np.all(env.time_s > 0)


def test_counts_match_an_unpruned_reference():
    # The reference compares every sphere pair (collision_report: no pruning, no filters), so a
    # wrong ground truth (factor 1.0) would show here too, not only a wrong inflated model.
    samples = inf.random_samples(150, cache=None)
    study = inf.compute(samples, envs=(0, 1))
    for env in study.envs:
        checkers = [inf.make_checker(env.env_idx, float(f)) for f in env.factor]
        reference = [
            np.array([any(c.collision_report(q).values()) for q in samples]) for c in checkers
        ]
        truth = reference[0]
        assert 0 < truth.sum() < len(samples)
        for i, hit in enumerate(reference):
            assert env.in_collision[i] == hit.sum()
            assert env.false_negatives[i] == np.sum(truth & ~hit)
            assert env.false_positives[i] == np.sum(hit & ~truth)


def test_inflated_model_can_miss_a_collision():
    # The docstring's example: a small obstacle beside the upper arm's fifth sphere (0.1889 m
    # along the x segment) touches it at factor 1.0, but the 9 spheres of factor 1.1 are 0.0497 m
    # thick there, so the inflated model does not reach the obstacle.
    samples = inf.random_samples(200, cache=None)
    conf = samples[np.flatnonzero(~inf.make_checker(0, 1.1).is_in_collision(samples))[0]]
    params = UR5e_PARAMS(1.0)
    transform = Transform(params)
    centres = transform.sphere_centres(conf)[transform.link_slices["upper_arm_link"]][:10]
    axis = (centres[-1] - centres[0]) / np.linalg.norm(centres[-1] - centres[0])
    side = np.cross(axis, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    obstacle = Environment.from_spheres(centres[4] + 0.0509 * side, 0.001)
    for factor, expected in ((1.0, True), (1.1, False)):
        p = UR5e_PARAMS(factor)
        assert BuildingBlocks3D(Transform(p), p, obstacle).is_in_collision(conf) is expected


def test_factors_must_start_with_ground_truth():
    with pytest.raises(ValueError, match="ground truth"):
        inf.study_envs([0], inf.random_samples(5, cache=None), factors=(1.2, 1.0))


def test_json_keys_and_figure(small_study, tmp_path):
    written = inf.save(small_study, tmp_path)
    assert [p.name for p in written] == ["inflation_study.png", "inflation_study.json"]
    data = json.loads((tmp_path / "inflation_study.json").read_text())
    assert data == inf.to_json(small_study)
    assert list(data) == ["0", "1"]
    for entry in data.values():
        for key in ("factor", "time_s", "in_collision", "false_negatives", "false_positives"):
            assert len(entry[key]) == 9
        assert entry["n_samples"] == 1500
    assert (tmp_path / "inflation_study.png").read_bytes()[:4] == b"\x89PNG"


# --- samples files: the course's random_samples_100k.npy or any (N, 6) array -------------------


def test_load_samples_reads_a_plain_float_array(tmp_path):
    samples = np.random.default_rng(1).uniform(-3, 3, size=(40, 6)).astype(np.float32)
    np.save(tmp_path / "s.npy", samples)
    loaded = inf.load_samples(tmp_path / "s.npy")
    assert loaded.dtype == np.float64 and np.array_equal(loaded, samples)


def _nan_row():
    a = np.zeros((5, 6))
    a[2, 4] = np.nan
    return a


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (np.array([[1, 2]], dtype=object), "Python objects"),
        (np.zeros((10, 5)), r"shape \(10, 5\)"),
        (np.zeros((0, 6)), r"shape \(0, 6\)"),
        (np.zeros(6), r"shape \(6,\)"),
        (np.zeros((4, 6), dtype=int), "int64 values"),
        (_nan_row(), "non-finite value in row 2"),
        (b"not numpy at all", "not a .npy file"),
        (b"\x93NUMPY\x01\x00", "damaged"),
    ],
)
def test_bad_samples_files_are_one_clear_line(tmp_path, content, message):
    path = tmp_path / "bad.npy"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        np.save(path, content, allow_pickle=True)
    with pytest.raises(ValueError, match=message) as info:
        inf.load_samples(path)
    text = str(info.value)
    assert "\n" not in text and str(path) in text and "(N, 6)" in text
    with pytest.raises(FileNotFoundError, match="missing.npy"):
        inf.load_samples(tmp_path / "missing.npy")


def test_study_samples_prefers_the_course_file(tmp_path):
    course = np.random.default_rng(2).uniform(-3, 3, size=(50, 6))
    np.save(tmp_path / "random_samples_100K.npy", course)
    spellings = [tmp_path / "random_samples_100k.npy", tmp_path / "random_samples_100K.npy"]
    samples, source = inf.study_samples(20, course_files=spellings)
    assert np.array_equal(samples, course[:20]) and source == f"file {spellings[1]}"
    assert "stand-in" not in inf.describe_samples(samples, source)
    with pytest.raises(ValueError, match=r"\[1, 50\]"):
        inf.study_samples(51, course_files=spellings)
    samples, source = inf.study_samples(7, course_files=[tmp_path / "none.npy"])
    assert source == inf.STAND_IN and np.array_equal(samples, inf.random_samples(7))
    assert "stand-in" in inf.describe_samples(samples, source)
