"""Sphere cover of a cylinder: hand-computed radii, coverage, excess volume, JSON keys."""

import json
import math

import numpy as np
import pytest

from exercises import sphere_cover as sc


def test_radii_and_centres_by_hand():
    centres, radius = sc.cover(1)
    assert radius == pytest.approx(math.sqrt(26))  # half the diagonal of the 10 x 2 section
    assert centres.tolist() == [[5.0, 0.0, 0.0]]
    centres, radius = sc.cover(10)
    assert radius == pytest.approx(math.sqrt(5) / 2)  # sqrt(1 + 0.5^2)
    assert centres[:, 0] == pytest.approx(np.arange(10) + 0.5)
    assert np.all(centres[:, 1:] == 0)
    assert sc.cover(5)[1] == pytest.approx(math.sqrt(2))


def test_covered_matches_loop_reference():
    rng = np.random.default_rng(4)
    points = rng.uniform(-2, 12, size=(3000, 3))
    centres, radius = sc.cover(5)
    expected = [any(math.dist(p, c) <= radius for c in centres.tolist()) for p in points.tolist()]
    assert sc.covered(points, centres, radius).tolist() == expected


def test_each_sphere_contains_its_sub_cylinder_and_all_points_covered():
    rng = np.random.default_rng(5)
    for k in sc.SPHERE_COUNTS:
        centres, radius = sc.cover(k)
        points = sc.sample_cylinder(20_000, rng)
        assert sc.covered(points, centres, radius).all()
        assert sc.covered(sc.rim_points(k), centres, radius).all()
        own = np.minimum((points[:, 0] // (10 / k)).astype(int), k - 1)
        assert np.all(np.linalg.norm(points - centres[own], axis=1) <= radius)


def test_shrunk_radius_misses_the_boundary_rim_point():
    for k in sc.SPHERE_COUNTS:
        centres, radius = sc.cover(k)
        # rim point at the first sub-cylinder boundary (the end face when k = 1)
        witness = np.array([[10 / k if k > 1 else 0.0, 1.0, 0.0]])
        assert sc.covered(witness, centres, radius)[0]
        assert not sc.covered(witness, centres, 0.99 * radius)[0]


def test_smaller_radius_fails_for_perturbed_arrangements():
    # Shifting the spheres anywhere near the optimum never lets a 1 % smaller radius suffice.
    rng = np.random.default_rng(6)
    points = np.vstack([sc.sample_cylinder(20_000, rng), sc.rim_points(2, 64)])
    centres, radius = sc.cover(2)
    for _ in range(100):
        moved = centres + rng.normal(scale=0.2, size=centres.shape)
        assert not sc.covered(points, moved, 0.99 * radius).all()


def test_union_volume_exact_and_monte_carlo():
    # One sphere: the union is the sphere itself.
    assert sc.union_volume_exact(1) == pytest.approx(4 / 3 * math.pi * 26**1.5)
    rng = np.random.default_rng(7)
    for k in (1, 10):
        centres, radius = sc.cover(k)
        ratio, stderr = sc.excess_volume_monte_carlo(centres, radius, 200_000, rng)
        exact = sc.union_volume_exact(k) / sc.CYLINDER_VOLUME - 1
        assert abs(ratio - exact) < 4 * stderr


def test_exact_excess_volumes_are_the_known_values():
    # The union of the spheres minus the cylinder, lenses counted once, in cylinder volumes.
    known = {1: 16.677, 2: 4.186, 5: 0.7105, 10: 0.2363}
    for k, value in known.items():
        excess = sc.union_volume_exact(k) / sc.CYLINDER_VOLUME - 1
        assert excess == pytest.approx(value, abs=6e-4 if k < 5 else 6e-5)
    # Two spheres by hand: two balls of radius R with centres s = 5 apart minus their lens
    # (two caps of height R - s/2), against the cylinder's 10 pi.
    radius, s = math.sqrt(29) / 2, 5.0
    h = radius - s / 2
    lens = 2 * math.pi * h**2 * (3 * radius - h) / 3
    union = 2 * 4 / 3 * math.pi * radius**3 - lens
    assert sc.union_volume_exact(2) == pytest.approx(union)
    # The study prints them, with the Monte-Carlo estimate beside them.
    study = sc.compute(n_points=500, n_volume=200_000, seed=2)
    for res in study.covers:
        assert res.excess_volume_ratio_exact == pytest.approx(known[res.k], rel=2e-4)
        assert abs(res.excess_volume_ratio - res.excess_volume_ratio_exact) < 4 * (
            res.excess_volume_ratio_stderr
        )


def test_lateral_area_against_surface_sampling():
    assert sc.lateral_area(0.0, math.sqrt(2)) == pytest.approx(4 * math.pi)
    rng = np.random.default_rng(8)
    n = 200_000
    for rho, radius in ((0.7, 1.2), (1.0, 0.8), (1.5, 1.0)):
        x = rng.uniform(-3, 3, n)
        t = rng.uniform(0, 2 * np.pi, n)
        inside = x**2 + (np.cos(t) - rho) ** 2 + np.sin(t) ** 2 <= radius**2
        area, se = 12 * np.pi * inside.mean(), 12 * np.pi * inside.std() / math.sqrt(n)
        assert abs(sc.lateral_area(rho, radius) - area) < 4 * se + 1e-9


def test_lateral_area_argument_holds_for_the_asked_counts_only():
    for k in sc.SPHERE_COUNTS:
        assert sc.max_lateral_area_ratio(k) < 1
    assert sc.max_lateral_area_ratio(20) > 1  # many small spheres: the argument no longer applies


def test_bad_count_raises():
    with pytest.raises(ValueError, match="k must be"):
        sc.cover(0)


def test_json_keys_and_figure(tmp_path):
    study = sc.compute(n_points=2000, n_volume=20_000, seed=0)
    written = sc.save(study, tmp_path)
    assert [p.name for p in written] == ["sphere_cover.png", "sphere_cover.json"]
    data = json.loads((tmp_path / "sphere_cover.json").read_text())
    assert data == sc.to_json(study)
    assert list(data) == ["1", "2", "5", "10"]
    for k, entry in data.items():
        assert {"centres", "radius", "excess_volume_ratio"} <= set(entry)
        assert len(entry["centres"]) == int(k)
        assert entry["all_covered"] and entry["shrunk_1pct_rim_point_uncovered"]
        assert entry["seed"] == 0
    assert (tmp_path / "sphere_cover.png").read_bytes()[:4] == b"\x89PNG"
