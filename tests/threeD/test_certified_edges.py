"""Certified UR5e edges: the clearances, the motion bound, and edge verdicts against independent
references (a grown-sphere proof refined near contact, a fine local planner, sunk contacts)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from threeD.building_blocks import BuildingBlocks3D
from threeD.collision import SphereCollisionChecker
from threeD.edge_checks import CertifiedEdges, MotionBound

UPRIGHT = np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])


def make_bb(env_idx=1, **kwargs):
    return BuildingBlocks3D.for_env(env_idx, **kwargs)


def random_edges(bb, rng, count):
    """(count, 6) pairs of valid configurations: half from uniform samples, half from samples
    within 2 cm of a contact; ends a fraction 0.02 .. 1 of the way to another valid sample."""
    q = rng.uniform(-math.pi, math.pi, size=(60 * count, 6))
    q = q[bb.config_validity_checker(q)]
    _, rows = bb.certified_check.evaluate(bb.checker, q)
    least = rows[:, : bb.certified_check.bound(bb.checker).clearance_rows].min(axis=1)
    near, far = q[least < 0.02], q[least >= 0.02]
    half = count // 2
    a = np.concatenate([near[:half], far[: count - half]])
    assert len(a) == count
    other = rng.permutation(q)[:count]
    scale = rng.choice([0.02, 0.1, 0.3, 1.0], size=(count, 1))
    b = a + scale * (other - a)
    keep = bb.config_validity_checker(b)
    return a[keep], b[keep]


def reference_collides(bb, a, b, margin=0.02, finest=1e-8):
    """An independent verdict per edge a -> b: True where some configuration collides.

    Configurations are spaced so that no sphere centre moves more than ``margin`` between
    neighbours and checked with every sphere grown by ``margin`` / 2 (``checker.model``): where
    none collides, every configuration in between is free. Around each that does, the check is
    repeated at an eighth of the margin, down to ``finest``; a configuration colliding with the
    true radii decides True. Returns (collides, unresolved): unresolved edges come within
    ``finest`` of a contact without a collision seen.
    """
    checker = bb.checker
    reach = bb.transform.sphere_joint_reach
    edge = np.arange(len(a))
    lo, hi = np.zeros(len(a)), np.ones(len(a))
    collides = np.zeros(len(a), dtype=bool)
    while len(edge) and margin >= finest:
        dq = b[edge] - a[edge]
        motion = (np.abs(dq) @ reach.T).max(axis=1) * (hi - lo)  # metres over the interval
        m = np.maximum(2, np.ceil(motion / margin).astype(int) + 1)
        rep = np.repeat(np.arange(len(edge)), m)
        k = np.arange(len(rep)) - np.repeat(np.cumsum(m) - m, m)
        t = lo[rep] + (hi[rep] - lo[rep]) * k / (m[rep] - 1)
        q = a[edge[rep]] + t[:, None] * (b[edge[rep]] - a[edge[rep]])
        grown = checker.collide(q, checker.model(margin / 2))
        true = np.zeros(len(q), dtype=bool)
        true[grown] = checker.collide(q[grown])
        collides[edge[rep[true]]] = True
        half = 0.5 * (hi[rep] - lo[rep]) / (m[rep] - 1)
        flagged = grown & ~collides[edge[rep]]
        edge, lo, hi = edge[rep[flagged]], (t - half)[flagged], (t + half)[flagged]
        lo, hi = np.maximum(lo, 0.0), np.minimum(hi, 1.0)
        margin /= 8
    unresolved = np.zeros(len(a), dtype=bool)
    unresolved[edge] = ~collides[edge]
    return collides, unresolved


def brute_clearances(bb, q):
    """Per configuration (6,): the true gaps of the clearance rows, by every sphere pair."""
    t, checker = bb.transform, bb.checker
    c, r, seg = t.sphere_centres(q), t.sphere_radii, t.sphere_segment
    rows = [np.min(c[seg == g, 2] - r[seg == g]) for g in checker.floor_segments]
    for g in range(len(t.segment_link)):
        if len(checker.obstacles):
            gap = np.linalg.norm(c[seg == g][:, None] - checker.obstacles[None], axis=-1)
            rows.append(gap.min() - r[seg == g][0] - checker.obstacle_radius)
        else:
            rows.append(math.inf)
    for ga, gb in zip(*checker.pair_segments, strict=True):
        gap = np.linalg.norm(c[seg == ga][:, None] - c[seg == gb][None], axis=-1)
        rows.append(gap.min() - r[seg == ga][0] - r[seg == gb][0])
    return np.array(rows)


@pytest.mark.parametrize("env_idx", [0, 1, 2, 3])
def test_clearances_give_the_checkers_verdicts_and_bound_the_true_gaps(env_idx):
    bb = make_bb(env_idx)
    cert = bb.certified_check
    q = np.random.default_rng(env_idx).uniform(-math.pi, math.pi, size=(6000, 6))
    valid, rows = cert.evaluate(bb.checker, q)
    assert np.array_equal(valid, ~bb.checker.collide(q))
    n_rows = cert.bound(bb.checker).clearance_rows
    for i in np.flatnonzero(valid)[:150]:
        true = brute_clearances(bb, q[i])
        got = rows[i, :n_rows]
        assert np.all(got <= true + 1e-12)  # lower bounds
        small = true < cert.exact
        np.testing.assert_allclose(got[small], true[small], atol=1e-12)  # exact near contact


def test_axis_distances_are_the_segment_ends_largest():
    bb = make_bb(1)
    bound = bb.certified_check.bound(bb.checker)
    t = bb.transform
    q = np.random.default_rng(4).uniform(-math.pi, math.pi, size=(20, 6))
    frames = t.frames(q)
    start, step = t.segment_points_of(frames)
    end = start + (t.segment_count - 1)[:, None, None] * step
    d = bound.axis_distances(frames, start, end)
    centres = t.sphere_centres(q)
    for n in range(len(q)):
        for k, (g, i) in enumerate(zip(bound.axis_segment, bound.axis_joint, strict=True)):
            rel = centres[n, t.sphere_segment == g] - frames[i, 3, :, n]
            z = frames[i, 2, :, n]
            dist = np.sqrt(np.sum(rel**2, axis=1) - (rel @ z) ** 2)
            assert d[k, n] == pytest.approx(dist.max(), abs=1e-9)


def path_lengths(bb, qa, qb, samples=400):
    """Path length of every sphere centre along a -> b, in the base frame (S,) and, for each
    checked segment pair, of the second sphere in the frame of the first's link (P,), by dense
    sampling (a lower bound of the true length)."""
    t, checker = bb.transform, bb.checker
    s = np.linspace(0, 1, samples)[:, None]
    q = (1 - s) * qa + s * qb
    c = t.sphere_centres(q)  # (n, S, 3)
    absolute = np.linalg.norm(np.diff(c, axis=0), axis=-1).sum(axis=0)
    frames = t.frames(q)  # (6, 4, 3, n)
    link = t.segment_link
    relative = []
    for ga, gb in zip(*checker.pair_segments, strict=True):
        lo, hi = (ga, gb) if link[ga] <= link[gb] else (gb, ga)
        axes, origin = frames[link[lo], :3], frames[link[lo], 3]  # (3, 3, n), (3, n)
        p = c[:, t.sphere_segment == hi] - origin.T[:, None]  # (n, k, 3)
        local = np.einsum("nkc,acn->nka", p, axes)
        relative.append(np.linalg.norm(np.diff(local, axis=0), axis=-1).sum(axis=0).max())
    return absolute, np.array(relative)


def test_the_motion_bound_covers_every_centres_travel():
    bb = make_bb(0)
    cert, checker, t = bb.certified_check, bb.checker, bb.transform
    bound = cert.bound(checker)
    rng = np.random.default_rng(7)
    a = rng.uniform(-math.pi, math.pi, size=(40, 6))
    b = a + rng.choice([0.05, 0.5, 2.0], size=(40, 1)) * rng.normal(size=(40, 6))
    _, ra = cert.evaluate(checker, a)
    _, rb = cert.evaluate(checker, b)
    rows = bound.clearance_rows
    motion = bound.motion(b - a, ra[:, rows:], rb[:, rows:])
    n_floor, n_seg = len(checker.floor_segments), len(t.segment_link)
    tight = 0.0
    for e in range(len(a)):
        absolute, relative = path_lengths(bb, a[e], b[e])
        per_segment = np.array([absolute[t.sphere_segment == g].max() for g in range(n_seg)])
        obstacle_rows = motion[e, n_floor : n_floor + n_seg]
        assert np.all(per_segment <= obstacle_rows * (1 + 1e-9) + 1e-12)
        assert np.array_equal(motion[e, :n_floor], obstacle_rows[checker.floor_segments])
        assert np.all(relative <= motion[e, n_floor + n_seg :] * (1 + 1e-9) + 1e-12)
        moving = obstacle_rows > 0
        tight = max(tight, np.max(per_segment[moving] / obstacle_rows[moving]))
    assert tight > 0.5  # and not vacuous: some bound is within a factor 2 of the travel


def test_a_base_turn_is_bounded_exactly():
    # Joint 0 alone: each centre moves on a circle about the base axis, |dq_0| times its
    # distance to it, and that distance does not change (S_0 = 0): the bound is the travel of
    # the segment's farthest centre.
    bb = make_bb(0)
    cert, t = bb.certified_check, bb.transform
    bound = cert.bound(bb.checker)
    a = UPRIGHT + [0.0, 0.4, -0.8, 0.3, 0.5, 0.0]
    b = a + [0.7, 0, 0, 0, 0, 0]
    _, ra = cert.evaluate(bb.checker, a[None])
    _, rb = cert.evaluate(bb.checker, b[None])
    rows = bound.clearance_rows
    motion = bound.motion((b - a)[None], ra[:, rows:], rb[:, rows:])[0]
    c = t.sphere_centres(a)
    radius = np.hypot(c[:, 0], c[:, 1])
    n_floor = len(bb.checker.floor_segments)
    for g in range(len(t.segment_link)):
        travel = 0.7 * radius[t.sphere_segment == g].max()
        # The segment's end centres are its farthest from the axis (convexity).
        assert motion[n_floor + g] == pytest.approx(travel, rel=1e-12)


@pytest.fixture(scope="module")
def random_edge_verdicts():
    """Certified and reference verdicts on random edges in env 0 to 3."""
    out = []
    for env_idx in (0, 1, 2, 3):
        bb = make_bb(env_idx)
        a, b = random_edges(bb, np.random.default_rng(100 + env_idx), 640)
        certified = bb.certified_edge_validity_checker(a, b)
        collides, unresolved = reference_collides(bb, a, b)
        out.append(
            SimpleNamespace(
                env_idx=env_idx,
                a=a,
                b=b,
                certified=certified,
                collides=collides,
                unresolved=unresolved,
            )
        )
    return out


def test_no_certified_edge_collides_anywhere(random_edge_verdicts):
    total = near = 0
    for run in random_edge_verdicts:
        assert not np.any(run.certified & run.collides)  # never a false "valid"
        assert not np.any(run.certified & run.unresolved)
        # Certification is not timid: the edges the reference proves free are certified.
        free = ~run.collides & ~run.unresolved
        assert run.certified.sum() >= 0.99 * free.sum()
        assert 0 < run.certified.sum() < len(run.a)
        total += len(run.a)
        near += np.sum(run.collides)
    assert total > 2000 and near > 300  # thousands of edges, hundreds of them colliding


def test_agreement_with_a_fine_local_planner(random_edge_verdicts):
    for run in random_edge_verdicts[1:3]:
        fine = make_bb(run.env_idx, resolution=0.005, certify_edges=False)
        a, b, certified = run.a[:300], run.b[:300], run.certified[:300]
        local = fine.edge_validity_checker(a, b)
        assert not np.any(certified & ~local)  # a colliding configuration is never certified
        assert certified.sum() >= 0.98 * local.sum()  # where the fine planner sees none
        assert local.sum() < len(a)


def test_certified_verdicts_batch_equal_single():
    bb = make_bb(2)
    a, b = random_edges(bb, np.random.default_rng(3), 40)
    batch = bb.certified_edge_validity_checker(a, b)
    single = [bb.certified_edge_validity_checker(x, y) for x, y in zip(a, b, strict=True)]
    assert np.array_equal(batch, single)
    assert np.array_equal(CertifiedEdges(edge_chunk=3).valid(bb.checker, a, b, 1 << 18), batch)
    assert np.array_equal(bb.certified_edge_validity_checker(b, a), batch)  # either direction


def test_a_shallow_bisection_rejects_and_never_accepts_more():
    bb = make_bb(1)
    a, b = random_edges(bb, np.random.default_rng(5), 300)
    deep = CertifiedEdges(max_depth=16).valid(bb.checker, a, b, 1 << 18)
    for depth in (0, 2, 5):
        shallow = CertifiedEdges(max_depth=depth).valid(bb.checker, a, b, 1 << 18)
        assert np.all(shallow <= deep)
    assert CertifiedEdges(max_depth=0).valid(bb.checker, a, b, 1 << 18).sum() < deep.sum()


# Edges whose sphere gap dips to -3 micrometres (sunk) or +3 (clear) at t = 0.3, between the
# local planner's checked configurations, built by bisecting on the knob joint for the least gap
# over the moving joint (golden-section search), env 0: floor contact moving the elbow (knob:
# shoulder lift); self-contact moving wrist 1 (knob: wrist 2; forearm against the wrist).
FLOOR_SUNK = (
    [0.0, -1.1048675732052478, 2.6156639157428865, -1.5707963267948966, 0.0, 0.0],
    [0.0, -1.1048675732052478, 2.8156639157428867, -1.5707963267948966, 0.0, 0.0],
)
FLOOR_CLEAR = (
    [0.0, -1.1048989989189009, 2.6156953391506863, -1.5707963267948966, 0.0, 0.0],
    [0.0, -1.1048989989189009, 2.8156953391506865, -1.5707963267948966, 0.0, 0.0],
)
SELF_SUNK = (
    [-1.305, -1.454, -1.201, 1.1200536689395189, 0.9638177320027488, -2.611],
    [-1.305, -1.454, -1.201, 1.3200536689395188, 0.9638177320027488, -2.611],
)
SELF_CLEAR = (
    [-1.305, -1.454, -1.201, 1.1200187321724075, 0.9639605991061098, -2.611],
    [-1.305, -1.454, -1.201, 1.3200187321724075, 0.9639605991061098, -2.611],
)


def dense_hits(bb, a, b, lo=0.25, hi=0.35, samples=40001):
    s = np.linspace(lo, hi, samples)[:, None]
    return bb.is_in_collision((1 - s) * a + s * b)


@pytest.mark.parametrize(("sunk", "clear"), [(FLOOR_SUNK, FLOOR_CLEAR), (SELF_SUNK, SELF_CLEAR)])
def test_a_contact_sunk_micrometres_between_checked_configurations_is_found(sunk, clear):
    bb = make_bb(0)
    a, b = np.array(sunk[0]), np.array(sunk[1])
    assert bb.config_validity_checker(np.stack([a, b])).all()
    hits = dense_hits(bb, a, b)
    assert 0 < hits.mean() < 0.9  # the edge collides, on a narrow stretch around t = 0.3
    assert bb.local_planner(a, b)  # which the local planner's configurations miss
    assert bb.certified_edge_validity_checker(a, b) is False
    # Three micrometres clear instead: certified, and no dense configuration collides.
    a, b = np.array(clear[0]), np.array(clear[1])
    assert not dense_hits(bb, a, b).any()
    assert bb.certified_edge_validity_checker(a, b) is True


def sunk_obstacle(bb, a, b, depth, t_star=0.3):
    """An obstacle sphere (radius 0.05) whose distance to the tool's last sphere centre along
    a -> b is least near t_star and equal to the sum of radii minus ``depth`` there."""
    t = bb.transform
    s = t_star + np.linspace(-0.01, 0.01, 40001)
    path = t.sphere_centres((1 - s)[:, None] * a + s[:, None] * b)[:, -1]  # (n, 3)
    k = len(s) // 2
    tangent = path[k + 1] - path[k - 1]
    side = np.cross(tangent, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    target = t.sphere_radii[-1] + 0.05 - depth
    obstacle = path[k] + target * side
    for _ in range(4):  # move it so that the least distance along the path is the target
        gap = np.linalg.norm(path - obstacle, axis=1)
        j = np.argmin(gap)
        obstacle += (target - gap[j]) * (obstacle - path[j]) / gap[j]
    return obstacle


@pytest.mark.parametrize(("depth", "expected"), [(3e-6, False), (-3e-6, True)])
def test_an_obstacle_sunk_micrometres_into_the_swept_path_is_found(depth, expected):
    bb = make_bb(0)
    a = UPRIGHT + [0.2, 0.3, -0.4, 0.2, 0.1, 0.0]
    b = a + [0.6, 0.0, 0.0, 0.0, 0.0, 0.9]
    bb.env = SimpleNamespace(obstacles=sunk_obstacle(bb, a, b, depth)[None], radius=0.05)
    assert bb.config_validity_checker(np.stack([a, b])).all()
    hits = dense_hits(bb, a, b, 0.29, 0.31)
    assert hits.any() == (not expected)
    assert bb.local_planner(a, b)  # the local planner sees nothing either way
    assert bb.certified_edge_validity_checker(a, b) is expected


def touching_setup(obstacle=(4.0, 4.0, 4.0)):
    """A checker of env 0's arm with one obstacle (radius 1/16), and synthetic segment points
    (G, 3, 1) with dyadic coordinates: segments 2 m apart along x, running up from z = 1 in steps
    of 1/32, clear of each other, of the floor and of the obstacle."""
    bb = make_bb(0)
    env = SimpleNamespace(obstacles=np.array([obstacle]), radius=0.0625)
    checker = SphereCollisionChecker(bb.transform, env, bb.possible_link_collisions)
    n_seg = len(bb.transform.segment_link)
    start = np.zeros((n_seg, 3, 1))
    start[:, 0, 0] = 2.0 * np.arange(n_seg)
    start[:, 2, 0] = 1.0
    step = np.zeros((n_seg, 3, 1))
    step[:, 2, 0] = 0.03125
    return checker, start, step


def verdicts(checker, start, step):
    """Collision verdicts of one configuration given by its segment points: of ``clearances``,
    and of the checker's self, floor and obstacle filters."""
    t = checker.transform
    end = start + (t.segment_count - 1)[:, None, None] * step
    hit, _ = checker.clearances(start, step, end, 0.02, 0.1)
    model = checker.true_model
    self_hit = checker._self_collision(model, start, step, end)
    low = np.minimum(start[checker.floor_segments, 2], end[checker.floor_segments, 2])
    floor_hit = np.any(low < model.floor, axis=0)
    obstacle_hit = checker._obstacle_collision(model, start, step, end)
    return bool(hit[0]), bool(self_hit[0]), bool(floor_hit[0]), bool(obstacle_hit[0])


def test_exact_touching_is_no_collision_in_any_filter():
    checker, start, step = touching_setup()
    assert verdicts(checker, start, step) == (False, False, False, False)
    # Self: segment gb beside segment ga, exactly the sum of radii apart along y (from y = 0),
    # so that every pair of their k-th centres touches.
    ga, gb = checker.pair_segments[0][0], checker.pair_segments[1][0]
    reach = checker.true_model.reach[0]
    touch = start.copy()
    touch[gb, :, 0] = touch[ga, :, 0] + [0.0, reach, 0.0]
    assert (touch[gb, 1, 0] - touch[ga, 1, 0]) ** 2 == reach * reach  # bit for bit
    assert verdicts(checker, touch, step) == (False, False, False, False)
    touch[gb, 1, 0] = np.nextafter(reach, 0.0)
    assert verdicts(checker, touch, step) == (True, True, False, False)
    # Floor: a segment's lowest centre exactly one radius above z = 0.
    g = checker.floor_segments[0]
    radius = checker.transform.segment_radius[g]
    touch = start.copy()
    touch[g, 2, 0] = radius
    assert verdicts(checker, touch, step) == (False, False, False, False)
    touch[g, 2, 0] = np.nextafter(radius, 0.0)
    assert verdicts(checker, touch, step) == (True, False, True, False)
    # Obstacle: a centre at y = 0, the obstacle's exactly the sum of radii away along y.
    r = radius + 0.0625
    checker, start, step = touching_setup(obstacle=(2.0 * g, r, 1.0))
    touch = start.copy()
    assert (r - touch[g, 1, 0]) ** 2 == r * r
    assert verdicts(checker, touch, step) == (False, False, False, False)
    checker, start, step = touching_setup(obstacle=(2.0 * g, np.nextafter(r, 0.0), 1.0))
    assert verdicts(checker, start, step) == (True, False, False, True)


def test_the_bound_follows_the_pairs_in_either_order():
    bb = make_bb(1)
    swapped = make_bb(1)
    swapped.possible_link_collisions = [pair[::-1] for pair in bb.possible_link_collisions]
    a, b = random_edges(bb, np.random.default_rng(9), 80)
    assert np.array_equal(
        swapped.certified_edge_validity_checker(a, b), bb.certified_edge_validity_checker(a, b)
    )
    assert isinstance(swapped.certified_check.bound(swapped.checker), MotionBound)


def test_records_of_the_planners_give_the_checkers_answers(random_edge_verdicts):
    # check_configs / check_edges (each roadmap node checked once) answer as
    # config_validity_checker / edge_validity_checker, with either edge check.
    run = random_edge_verdicts[1]
    for certify in (True, False):
        bb = make_bb(run.env_idx, certify_edges=certify)
        q = np.random.default_rng(4).uniform(-4, 4, size=(2000, 6))  # some beyond the limits
        valid, rows = bb.check_configs(q)
        assert np.array_equal(valid, bb.config_validity_checker(q))
        assert 0 < valid.sum() < len(q) and np.isnan(rows[~valid]).all()
        a, b = run.a, run.b
        got = bb.check_edges(a, b, bb.check_configs(a)[1], bb.check_configs(b)[1])
        assert np.array_equal(got, bb.edge_validity_checker(a, b))
        if certify:
            assert np.array_equal(got, run.certified)


# A base swing of 1.5 rad of the upright arm: an obstacle sphere at the place one sphere of the
# arm passes through in the middle of the swing (spheres of the tool and wrist 2, which travel
# 0.29 to 0.5 m, more than the two radii). Both ends are free and the middle collides
# deeply (the obstacle holds that sphere's centre), so no bound that covers the motion may
# certify the edge: halving the motion bound certified it.
SWING_A = np.array([-0.75, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])
SWING_B = SWING_A + [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]


@pytest.mark.parametrize(
    ("sphere", "t"),
    [(-1, 0.5), (-1, 0.4), (-1, 0.63), (-3, 0.5), (-9, 0.5)],
    ids=["tool-tip-middle", "tool-tip-0.4", "tool-tip-0.63", "tool-middle", "wrist-2"],
)
def test_an_edge_through_an_obstacle_deep_in_its_middle_is_rejected(sphere, t):
    bb = make_bb(0)
    centre = bb.transform.sphere_centres((1 - t) * SWING_A + t * SWING_B)[sphere]
    bb.env = SimpleNamespace(obstacles=centre[None], radius=0.05)
    assert bb.config_validity_checker(np.stack([SWING_A, SWING_B])).all()
    assert bb.is_in_collision((1 - t) * SWING_A + t * SWING_B)
    hits = dense_hits(bb, SWING_A, SWING_B, 0.0, 1.0, 2001)
    assert hits[0] == hits[-1] == False and hits.any()  # noqa: E712  free ends, a deep middle
    assert bb.certified_edge_validity_checker(SWING_A, SWING_B) is False
    assert bb.edge_validity_checker(SWING_A, SWING_B) is False
    edges = bb.certified_edge_validity_checker(np.stack([SWING_A] * 3), np.stack([SWING_B] * 3))
    assert not edges.any()
