"""The no-false-negative bound of the inflated sphere model: f >= 2 / sqrt(3) (spec 5.2.5).

The lemma is checked on random segments by sampling, containment against a brute-force check of
points on the fine spheres, and the consequence on the UR5e model itself.
"""

import math

import numpy as np
import pytest

from exercises import inflation_bound as ib
from exercises import inflation_study as inf

FACTORS = [round(1.0 + 0.1 * i, 1) for i in range(9)]


def coarse_axis(length: float, radius: float) -> np.ndarray:
    """Centres of the model's rule on a segment: max(ceil(L / R) + 1, 3), evenly spaced."""
    return np.linspace(0.0, length, max(math.ceil(length / radius) + 1, 3))


def test_the_bound_is_two_over_root_three():
    assert abs(ib.F_MIN - 2 / math.sqrt(3)) < 1e-15
    # With the spacing h = R (the largest the rule allows) the capsule radius is (sqrt 3 / 2) R,
    # exactly the fine radius rho at f = 2 / sqrt(3).
    assert ib.capsule_radius(ib.F_MIN, ib.F_MIN) == pytest.approx(1.0)


def test_lemma_points_near_the_segment_are_covered():
    rng = np.random.default_rng(3)
    for _ in range(30):
        length, radius = rng.uniform(0.05, 0.6), rng.uniform(0.03, 0.1)
        axis = coarse_axis(length, radius)
        spacing = axis[1] - axis[0]
        assert spacing <= radius * (1 + 1e-12)
        t = ib.capsule_radius(radius, spacing)
        # Random points within t of the segment (ends included), in 3-D.
        s = rng.uniform(-t, length + t, 4000)
        direction = rng.normal(size=(4000, 2))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        nearest = np.clip(s, 0.0, length)
        room = np.sqrt(np.maximum(t**2 - (s - nearest) ** 2, 0.0))
        r = room * np.sqrt(rng.uniform(0, 1, 4000))
        points = np.column_stack([s, r[:, None] * direction])
        centres = np.column_stack([axis, np.zeros((len(axis), 2))])
        dist = np.linalg.norm(points[:, None] - centres[None], axis=2).min(axis=1)
        assert np.all(dist <= radius * (1 + 1e-9))


def test_containment_against_points_on_the_fine_spheres():
    rng = np.random.default_rng(4)
    rho, length = 0.05, 0.425  # the upper arm's x segment
    fine = coarse_axis(length, rho)
    for f, expected in ((1.1, False), (1.2, True), (1.5, True)):
        coarse = coarse_axis(length, f * rho)
        inside, escape = ib.containment(fine, rho, coarse, f * rho)
        assert inside is expected and bool(escape > 0) is (not expected)
        # Brute force: points on the surface of every fine sphere, against the coarse union.
        u = rng.normal(size=(20_000, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        points = fine[:, None, None] * np.array([1.0, 0, 0]) + rho * u[None]
        points = points.reshape(-1, 3)
        centres = np.column_stack([coarse, np.zeros((len(coarse), 2))])
        out = np.linalg.norm(points[:, None] - centres[None], axis=2).min(axis=1) - f * rho
        assert bool(out.max() > 0) is (not expected)
        if not expected:  # the escape depth is the largest shortfall found by sampling, or more
            assert escape >= out.max() - 1e-4 > 0


def test_the_model_is_contained_from_factor_1_2_and_not_at_1_1():
    cover = ib.cover_analysis(FACTORS, inf.TOOL_LENGTH)
    assert cover["not_contained"] == [1.1]
    for f, row in cover["per_factor"].items():
        assert row["theorem"] is (float(f) >= ib.F_MIN)
        if row["theorem"]:  # the lemma applies and containment follows
            assert row["capsule_ratio_min"] >= 1 and row["contained"] and row["escape_m"] <= 0
    fail = cover["per_factor"]["1.1"]
    assert fail["worst_link"] == "upper_arm_link" and fail["worst_spheres"] == 9
    assert 0 < fail["escape_m"] < 0.002  # a sliver under two millimetres


def test_no_false_negative_from_factor_1_2_on_samples():
    # The consequence, on configurations: whatever collides at factor 1 collides when inflated.
    samples = inf.random_samples(3000, cache=None)
    for env in (0, 1):
        truth = inf.make_checker(env, 1.0).is_in_collision(samples)
        for f in (1.2, 1.5):
            assert not np.any(truth & ~inf.make_checker(env, f).is_in_collision(samples))
