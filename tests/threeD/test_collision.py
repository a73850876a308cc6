"""Sphere collision checking of the UR5e against a straightforward per-sphere loop."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.threeD import course_fakes
from threeD.building_blocks import BuildingBlocks3D
from threeD.collision import segment_distance2, spheres_overlap
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS

PAIRS = course_fakes.SELF_PAIRS


def reference_in_collision(transform, env, q):
    """The facts' rules, one sphere pair at a time (each step vectorised over configurations)."""
    centres = transform.sphere_centres(q)
    radius = transform.sphere_radii
    hit = np.zeros(len(q), dtype=bool)
    for link_a, link_b in PAIRS:
        sa, sb = transform.link_slices[link_a], transform.link_slices[link_b]
        for i in range(sa.start, sa.stop):
            for j in range(sb.start, sb.stop):
                gap = np.linalg.norm(centres[:, i] - centres[:, j], axis=1)
                hit |= gap < radius[i] + radius[j]
    shoulder = transform.link_slices["shoulder_link"]
    for i in range(shoulder.stop, len(radius)):
        hit |= centres[:, i, 2] < radius[i]
    for i in range(len(radius)):
        for obstacle in env.obstacles:
            gap = np.linalg.norm(centres[:, i] - obstacle, axis=1)
            hit |= gap < radius[i] + env.radius
    return hit


def make_bb(env_idx, inflation=1.0):
    return BuildingBlocks3D.for_env(env_idx, inflation)


def test_the_checked_pairs_are_the_nine_of_the_model():
    assert make_bb(0).possible_link_collisions == [list(pair) for pair in PAIRS]


def test_spheres_at_exactly_the_sum_of_radii_do_not_collide():
    # 0.5 + 0.25 = 0.75 and 0.75^2 = 0.5625 are exact in binary: touching is not intersecting.
    assert not spheres_overlap([0.0, 0.0, 0.0], 0.5, [0.75, 0.0, 0.0], 0.25)
    assert spheres_overlap([0.0, 0.0, 0.0], 0.5, [0.7499, 0.0, 0.0], 0.25)
    assert spheres_overlap([0.0, 0.0, 0.0], 0.5, [0.0, 0.0, -0.7], 0.25)


@pytest.mark.parametrize("env_idx", [0, 1, 2, 3])
def test_batch_matches_the_per_sphere_loop(env_idx):
    bb = make_bb(env_idx)
    q = np.random.default_rng(100 + env_idx).uniform(-math.pi, math.pi, size=(20000, 6))
    expected = reference_in_collision(bb.transform, bb.env, q)
    got = bb.is_in_collision(q)
    assert np.array_equal(got, expected)
    # Both verdicts occur, so the comparison means something.
    assert 0.05 < expected.mean() < 0.95


@pytest.mark.parametrize("inflation", [1.4, 1.8])
def test_batch_matches_the_loop_when_inflated(inflation):
    bb = make_bb(1, inflation)
    q = np.random.default_rng(7).uniform(-math.pi, math.pi, size=(5000, 6))
    assert np.array_equal(bb.is_in_collision(q), reference_in_collision(bb.transform, bb.env, q))


def test_small_chunks_give_the_same_answer():
    bb = make_bb(3)
    q = np.random.default_rng(8).uniform(-math.pi, math.pi, size=(3000, 6))
    small = BuildingBlocks3D(bb.transform, bb.ur_params, bb.env, chunk_size=7)
    assert np.array_equal(small.is_in_collision(q), bb.is_in_collision(q))


def test_batch_equals_single_row_by_row():
    bb = make_bb(1)
    # Known answers first: the arm upright (free), folded onto itself (5.2.3a's example), the
    # midpoint of 5.2.4's transition (against the wall); then random configurations.
    known = np.array(
        [
            [0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0],
            [0.0, -1.5708, 2.9, 0.6, 0.0, 0.0],
            np.deg2rad([50, -81, 95.5, -105, -90, -10]),
        ]
    )
    random = np.random.default_rng(9).uniform(-math.pi, math.pi, size=(300, 6))
    q = np.vstack([known, random])
    batch = bb.is_in_collision(q)
    assert batch[:3].tolist() == [False, True, True]
    singles = [bb.is_in_collision(conf) for conf in q]
    assert all(isinstance(s, bool) for s in singles)
    assert np.array_equal(batch, singles)
    assert np.array_equal(bb.config_validity_checker(q), ~batch)
    assert bb.config_validity_checker(q[0]) is (not batch[0])


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-math.pi, math.pi, allow_nan=False), min_size=6, max_size=6),
    st.sampled_from([0, 1, 2, 3]),
)
def test_property_single_configuration_matches_the_loop(conf, env_idx):
    bb = make_bb(env_idx)
    q = np.array([conf])
    assert bb.is_in_collision(q[0]) == bool(reference_in_collision(bb.transform, bb.env, q)[0])


def test_obstacle_just_inside_and_just_outside_reach():
    # Upright arm, well above the floor and free of itself; put one obstacle next to the
    # wrist_3 sphere at the tool tip, along +x, at 0.999 and at 1.001 of the sum of radii.
    params = UR5e_PARAMS()
    transform = Transform(params)
    q = np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])
    tip = transform.conf2sphere_coords(q)["wrist_3_link"][-1]
    reach = params.sphere_radius["wrist_3_link"] + 0.05
    free = BuildingBlocks3D(transform, params, Environment.from_spheres([[5, 5, 5]], 0.05))
    assert not free.is_in_collision(q)
    for factor, expected in ((0.999, True), (1.001, False)):
        env = Environment.from_spheres([tip + [factor * reach, 0, 0]], 0.05)
        assert BuildingBlocks3D(transform, params, env).is_in_collision(q) is expected


def test_floor_does_not_count_for_the_shoulder():
    # q = 0: the shoulder's lowest sphere sits at z = 0 (on the floor) and the arm is free.
    assert not make_bb(0).is_in_collision(np.zeros(6))
    # Elbow folded down: the forearm pointing at the floor from 0.1625 m with 0.392 m length.
    assert make_bb(0).is_in_collision([0.0, 0.0, math.pi / 2, 0.0, 0.0, 0.0])


def test_segment_distance_matches_dense_sampling():
    rng = np.random.default_rng(11)
    p1, d1, p2, d2 = rng.normal(size=(4, 200, 3))
    s = np.linspace(0, 1, 101)
    exact = segment_distance2(p1, d1, p2, d2)
    a = p1[:, None, :] + s[None, :, None] * d1[:, None, :]
    b = p2[:, None, :] + s[None, :, None] * d2[:, None, :]
    sampled = (((a[:, :, None] - b[:, None, :]) ** 2).sum(-1)).min(axis=(1, 2))
    assert np.all(exact <= sampled + 1e-12)
    assert np.allclose(np.sqrt(exact), np.sqrt(sampled), atol=5e-2)
    # Parallel segments, offset by 1 along y and overlapping along x.
    par = segment_distance2(
        np.array([0.0, 0, 0]), np.array([2.0, 0, 0]), np.array([1.0, 1, 0]), np.array([2.0, 0, 0])
    )
    assert par == pytest.approx(1.0)
