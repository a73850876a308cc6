"""Ball volume near the surface: known answers, Monte-Carlo agreement, JSON keys."""

import json
import math

import numpy as np
import pytest

from exercises import ball_volume as bv


def test_ball_volume_known_answers():
    assert bv.ball_volume(2) == pytest.approx(math.pi)
    assert bv.ball_volume(3, 2.0) == pytest.approx(4 / 3 * math.pi * 8)
    assert bv.ball_volume(4) == pytest.approx(math.pi**2 / 2)


def test_shell_fraction_hand_computed():
    # 1 - (1 - eps)^d by hand: 1 - 0.81, 1 - 0.512, 1 - 0.9^9 = 1 - 0.387420489
    assert bv.shell_fraction(2, 0.1) == pytest.approx(0.19)
    assert bv.shell_fraction(3, 0.2) == pytest.approx(0.488)
    assert bv.shell_fraction(9, 0.1) == pytest.approx(0.612579511)
    assert bv.shell_fraction(10, 0.01) == pytest.approx(1 - 0.99**10)


def test_warmup_answers():
    w = bv.warmup_answers()
    assert w["2"]["option"] == "c"  # roughly 20 %
    assert w["9"]["option"] == "d"  # roughly 60 %


def test_shell_thickness_inverts_shell_fraction():
    d = np.arange(2, 11)
    for f in (0.5, 0.9):
        assert bv.shell_fraction(d, bv.shell_thickness(d, f)) == pytest.approx(np.full(9, f))


def test_sampler_inside_ball_and_agrees_with_rejection_sampling():
    rng = np.random.default_rng(1)
    x = bv.sample_unit_ball(3, 50_000, rng)
    assert x.shape == (50_000, 3)
    assert np.all(np.linalg.norm(x, axis=1) <= 1)
    # Independent reference: uniform points of the cube [-1, 1]^3 kept when inside the ball.
    cube = rng.uniform(-1, 1, size=(100_000, 3))
    ref = np.linalg.norm(cube[np.linalg.norm(cube, axis=1) <= 1], axis=1)
    ours = np.linalg.norm(x, axis=1)
    for eps in (0.1, 0.3, 0.5):
        p, q = np.mean(ours >= 1 - eps), np.mean(ref >= 1 - eps)
        se = math.sqrt(p * (1 - p) / ours.size + q * (1 - q) / ref.size)
        assert abs(p - q) < 4 * se
    # Mean of each coordinate is zero by symmetry.
    assert np.all(np.abs(x.mean(axis=0)) < 4 * x.std(axis=0) / math.sqrt(len(x)))


def test_monte_carlo_agrees_with_formula():
    study = bv.compute(dims=(2, 5, 10), n_samples=40_000, seed=3)
    z = np.abs(study.mc_eta - study.eta) / study.mc_stderr
    assert study.mc_eta.shape == (3, 3)
    assert np.all(z < 4.5)


def test_prm_star_radius_hand_computed():
    # d = 2, n = 1000: 2 sqrt(1.5) sqrt(ln 1000 / 1000)
    expected = 2 * math.sqrt(1.5) * math.sqrt(math.log(1000) / 1000)
    assert bv.prm_star_radius(1000, 2) == pytest.approx(expected)
    n = bv.samples_for_radius(0.1, 4)
    assert bv.prm_star_radius(n, 4) == pytest.approx(0.1)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="eps"):
        bv.shell_fraction(3, 1.5)
    with pytest.raises(ValueError, match="dimension"):
        bv.ball_volume(0)
    with pytest.raises(ValueError, match="n"):
        bv.prm_star_radius(1, 3)


def test_json_keys_and_figure(tmp_path):
    study = bv.compute(n_samples=2_000, seed=0)
    written = bv.save(study, tmp_path)
    names = ["ball_volume.png", "ball_volume_connection.png", "ball_volume.json"]
    assert [p.name for p in written] == names
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)
    data = json.loads((tmp_path / "ball_volume.json").read_text())
    assert data == bv.to_json(study)
    assert data["d"] == list(range(2, 11))
    assert data["eps"] == [0.2, 0.1, 0.01]
    assert set(data["eta"]) == {"0.2", "0.1", "0.01"}
    assert data["eta"]["0.1"][0] == pytest.approx(0.19)
    assert set(data["monte_carlo"]["eta"]) == {"0.2", "0.1", "0.01"}
    for png in written[:2]:
        assert png.read_bytes()[:4] == b"\x89PNG"
