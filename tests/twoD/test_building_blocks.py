"""BuildingBlocks2D: known answers, batch == single, and a slow exact shapely reference."""

import json
import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from twoD.building_blocks import LINK_LENGTHS, BuildingBlocks2D
from twoD.edge_bounds import Points, Steps, bisect_edges
from twoD.environment import MapEnvironment
from twoD.segments import EdgeSet, chain_box_clearance, chain_self_tests, points_in_polygon

PI = math.pi
BB = BuildingBlocks2D(MapEnvironment())  # for property tests, which cannot take fixtures


# --- slow exact reference: one configuration at a time, shapely objects ----------------------


def reference_joints(q):
    """Joint positions, base first, by an explicit loop over the links."""
    pts = [(0.0, 0.0)]
    theta = 0.0
    for qi, length in zip(q, LINK_LENGTHS, strict=True):
        theta += qi
        x, y = pts[-1]
        pts.append((x + length * math.cos(theta), y + length * math.sin(theta)))
    return pts


def reference_reasons(env, q):
    """The set of reasons why q is invalid, from shapely predicates (empty when valid)."""
    reasons = set()
    if any(abs(qi) > PI for qi in q):
        reasons.add("joint limits")
    pts = reference_joints(q)
    if not all(0 <= x <= env.xlimit[1] and 0 <= y <= env.ylimit[1] for x, y in pts):
        reasons.add("out of bounds")
    links = [shapely.LineString(pts[i : i + 2]) for i in range(4)]
    if any(link.intersects(poly) for link in links for poly in env.obstacle_polygons):
        reasons.add("obstacle")
    folded = any(abs(abs(qi) - PI) < 1e-12 for qi in q[1:])
    if folded or any(links[a].intersects(links[c]) for a, c in [(0, 2), (0, 3), (1, 3)]):
        reasons.add("self-collision")
    return reasons


def mixed_configurations(rng, n):
    """A third uniform in the joint box; a third with the first link pointing into the map and
    the others bent little (arms in bounds that reach the ring); a third pointing into the map
    and bent anyhow (arms in bounds that fold onto themselves)."""
    m = n // 3
    uniform = rng.uniform(-PI, PI, (m, 4))
    reach = np.column_stack([rng.uniform(0, PI / 2, m), rng.normal(0, 1.2, (m, 3))])
    bent = np.column_stack([rng.uniform(0.3, 1.3, n - 2 * m), rng.uniform(-PI, PI, (n - 2 * m, 3))])
    return np.clip(np.vstack([uniform, reach, bent]), -PI, PI)


# --- distance ------------------------------------------------------------------------------


def test_distance_and_path_cost_known_answers(bb):
    assert bb.compute_distance([0, 0, 0, 0], [1, 2, 2, 0]) == pytest.approx(3.0)
    path = np.array([[0, 0, 0, 0], [1, 2, 2, 0], [1, 2, 2, 4]], dtype=float)
    assert bb.compute_path_cost(path) == pytest.approx(7.0)
    assert bb.compute_path_cost(path[:1]) == 0.0
    d = bb.compute_distance(path, np.zeros(4))
    assert d.shape == (3,)
    np.testing.assert_allclose(d, [0.0, 3.0, 5.0])


# --- forward kinematics --------------------------------------------------------------------


def test_fk_straight_arm(bb):
    np.testing.assert_allclose(
        bb.compute_forward_kinematics([0, 0, 0, 0]), [[80, 0], [150, 0], [190, 0], [230, 0]]
    )


def test_fk_spec_start(bb, env):
    # q = [0.78, -0.78, 0, 0]: link 1 at 0.78 rad, links 2-4 horizontal (absolute angle 0).
    c, s = 80 * math.cos(0.78), 80 * math.sin(0.78)
    expected = [[c, s], [c + 70, s], [c + 110, s], [c + 150, s]]
    np.testing.assert_allclose(bb.compute_forward_kinematics(env.start), expected, atol=1e-12)


def test_fk_right_angles(bb):
    # Up 80, right 70, up 40, right 40.
    q = [PI / 2, -PI / 2, PI / 2, -PI / 2]
    expected = [[0, 80], [70, 80], [70, 120], [110, 120]]
    np.testing.assert_allclose(bb.compute_forward_kinematics(q), expected, atol=1e-12)


def test_fk_batch_equals_single_and_reference(bb):
    q = np.random.default_rng(1).uniform(-PI, PI, (200, 4))
    batch = bb.compute_forward_kinematics(q)
    assert batch.shape == (200, 4, 2)
    for i in range(len(q)):
        np.testing.assert_array_equal(batch[i], bb.compute_forward_kinematics(q[i]))
        np.testing.assert_allclose(batch[i], reference_joints(q[i])[1:], atol=1e-9)


@pytest.mark.parametrize("bad", [np.zeros(3), np.zeros((2, 5)), np.zeros((2, 2, 4))])
def test_fk_rejects_bad_shapes(bb, bad):
    with pytest.raises(ValueError, match="shape"):
        bb.compute_forward_kinematics(bad)


# --- self-collision ------------------------------------------------------------------------


def with_base(bb, q):
    return np.vstack([[0.0, 0.0], bb.compute_forward_kinematics(q)])


def test_straight_and_start_arms_are_free(bb, env):
    assert bb.validate_robot(with_base(bb, [0, 0, 0, 0]))
    # Links 2, 3 and 4 exactly collinear, not overlapping: not a collision.
    assert bb.validate_robot(with_base(bb, env.start))


@pytest.mark.parametrize("q", [[0.5, PI, 0, 0], [0.5, 0, -PI, 0], [0.3, 0.2, 0.1, PI]])
def test_folded_joint_collides(bb, q):
    assert not bb.validate_robot(with_base(bb, q))


def test_crossing_links_collide(bb):
    # q = [0, 2.5, 2.5, 0]: J1 = (80, 0), J2 = (80 + 70 cos 2.5, 70 sin 2.5) ~ (23.9, 41.9),
    # J3 = J2 + 40 (cos 5, sin 5) ~ (35.2, 3.5), J4 ~ (46.6, -34.9): link 4 crosses y = 0 at
    # x ~ 36, inside link 1.
    assert not bb.validate_robot(with_base(bb, [0, 2.5, 2.5, 0]))
    # Hand-made positions: link 3 from (80, 70) to (40, -10) crosses link 1 at x = 45.
    assert not bb.validate_robot([[0, 0], [80, 0], [80, 70], [40, -10], [0, -10]])


def test_link_end_touching_another_link_collides(bb):
    # The end effector (40, 0) lies on link 1; one unit higher it is free.
    assert not bb.validate_robot([[0, 0], [80, 0], [80, 60], [40, 60], [40, 0]])
    assert bb.validate_robot([[0, 0], [80, 0], [80, 60], [40, 60], [40, 1]])
    # The end effector (80, 30) ends on the middle of link 2 (a T-junction).
    assert not bb.validate_robot([[0, 0], [80, 0], [80, 60], [40, 30], [80, 30]])


def test_collinear_links_overlap_or_not(bb):
    # Link 4 on the line of link 1: disjoint (gap from x = 10 to 12) is free, overlapping is not.
    assert bb.validate_robot([[0, 0], [10, 0], [11, 5], [12, 0], [20, 0]])
    assert not bb.validate_robot([[0, 0], [10, 0], [11, 5], [12, 0], [9, 0]])


def test_validate_robot_batch_equals_single(bb):
    q = mixed_configurations(np.random.default_rng(2), 400)
    pos = np.concatenate([np.zeros((len(q), 1, 2)), bb.compute_forward_kinematics(q)], axis=1)
    batch = bb.validate_robot(pos)
    assert batch.shape == (len(q),) and (~batch).sum() > 20 and batch.sum() > 20
    assert all(batch[i] == bb.validate_robot(pos[i]) for i in range(len(q)))


def test_validate_robot_rejects_bad_shape(bb):
    with pytest.raises(ValueError, match="robot_positions must have shape"):
        bb.validate_robot(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="robot_positions must be finite"):
        bb.validate_robot([[0, 0], [80, 0], [80, np.nan], [40, 60], [40, 1]])


def test_validate_robot_takes_the_kinematics_output_without_the_base(bb):
    q = mixed_configurations(np.random.default_rng(3), 300)
    fk = bb.compute_forward_kinematics(q)  # (N, 4, 2), base excluded
    with_base = np.concatenate([np.zeros((len(q), 1, 2)), fk], axis=1)
    np.testing.assert_array_equal(bb.validate_robot(fk), bb.validate_robot(with_base))
    assert all(bb.validate_robot(fk[i]) == bb.validate_robot(with_base[i]) for i in range(50))
    # Known answer: links 3 and 4 point down from (23.9, 41.9) and link 4 crosses link 1 near
    # x = 36 (links 2 and 3 turn by 2.5 rad each).
    assert not bb.validate_robot(bb.compute_forward_kinematics([0.0, 2.5, 2.5, 0.0]))
    assert bb.validate_robot(bb.compute_forward_kinematics([0.78, -0.78, 0.0, 0.0]))


# --- segment tests against shapely (exact on small integer coordinates) ---------------------

coords = st.integers(0, 6)
point = st.tuples(coords, coords)


@settings(max_examples=300, deadline=None)
@given(st.lists(point, min_size=3, max_size=3), st.lists(point, min_size=2, max_size=2))
def test_chain_against_polygon_edges_matches_shapely(chain_pts, tri):
    # A 2-link chain (3 distinct points) against the boundary of the triangle with vertices
    # tri[0], tri[1] and (6, 6) (a proper triangle: drawings that degenerate are discarded).
    tri = [tri[0], tri[1], (6, 6)]
    poly = shapely.Polygon(tri)
    assume(poly.is_valid and poly.area > 0 and len(set(chain_pts)) == 3)
    pts = np.array(chain_pts, dtype=float)
    vec = np.diff(pts, axis=0)
    lengths = np.hypot(vec[:, 0], vec[:, 1])
    edges = EdgeSet([np.array(tri, dtype=float)], 1e-9)
    hits, clear = edges.chain_tests(pts[None], (vec / lengths[:, None])[None], lengths, True)
    boundary = poly.exterior
    links = [shapely.LineString(pts[i : i + 2]) for i in range(2)]
    assert bool(hits[0]) == any(link.intersects(boundary) for link in links)
    if not hits[0]:
        np.testing.assert_allclose(clear[0], [link.distance(boundary) for link in links])


@settings(max_examples=400, deadline=None)
@given(st.lists(point, min_size=5, max_size=5))
def test_validate_robot_matches_shapely(pts):
    # Small integer chains: collinear, touching and folded links are frequent and exact. Links
    # have positive length (a drawing with a repeated joint is discarded).
    assume(all(pts[i] != pts[i + 1] for i in range(4)))
    links = [shapely.LineString(pts[i : i + 2]) for i in range(4)]
    crossing = any(links[a].intersects(links[c]) for a, c in [(0, 2), (0, 3), (1, 3)])
    folded = any(links[i].intersection(links[i + 1]).length > 0 for i in range(3))
    assert BB.validate_robot(np.array(pts, dtype=float)) == (not (crossing or folded))


def test_points_in_polygon_matches_shapely(env):
    pts = np.random.default_rng(9).uniform(0, 299, (5000, 2))
    poly = env.obstacle_polygons[0]
    expected = shapely.contains_xy(poly, pts[:, 0], pts[:, 1])
    assert 300 < expected.sum() < 4700  # the ring covers about 10% of the map
    np.testing.assert_array_equal(points_in_polygon(pts, env.obstacle_vertices[0]), expected)


# --- validity of configurations ------------------------------------------------------------


def test_config_validity_matches_shapely_reference(bb, env):
    rng = np.random.default_rng(3)
    q = mixed_configurations(rng, 24000)
    got = bb.config_validity_checker(q)
    reasons = [reference_reasons(env, qi) for qi in q]
    expected = np.array([not r for r in reasons])
    mismatch = np.flatnonzero(got != expected)
    assert mismatch.size == 0, f"disagrees at {q[mismatch[:5]].tolist()}"
    # The sample exercises every case, in bounds.
    in_bounds = [r for r in reasons if "out of bounds" not in r]
    assert len(in_bounds) > 8000
    assert sum("obstacle" in r for r in in_bounds) > 2000
    assert sum("self-collision" in r for r in in_bounds) > 600
    assert expected.sum() > 2000


def test_invalidity_reasons_match_reference(bb, env):
    q = mixed_configurations(np.random.default_rng(4), 2000)
    for qi in q:
        assert set(bb.invalidity_reasons(qi)) == reference_reasons(env, qi)


def test_config_validity_batch_equals_single(bb):
    # Known answers first: the spec's start and goal (valid), links 3 and 4 crossing link 1
    # (self-collision), the arm pointing left out of the map, link 2 through the ring's wall.
    known = [[0.78, -0.78, 0, 0], [0.8, 0.8, 0.3, 0.5], [0, 2.5, 2.5, 0], [math.pi, 0, 0, 0],
             [0.78, 0.0, 0.0, 0.0]]  # fmt: skip
    q = np.vstack([known, mixed_configurations(np.random.default_rng(5), 1500)])
    batch = bb.config_validity_checker(q)
    assert batch[:5].tolist() == [True, True, False, False, False]
    assert bb.invalidity_reasons(known[4]) == ["obstacle"]
    assert batch.dtype == bool and batch.shape == (len(q),)
    assert all(batch[i] == bb.config_validity_checker(q[i]) for i in range(len(q)))


def test_known_configurations(bb, env):
    assert bb.config_validity_checker(env.start)
    assert bb.config_validity_checker(env.goal)
    assert bb.invalidity_reasons([0.78, 0, 0, 0]) == ["obstacle"]  # straight into the ring
    assert bb.invalidity_reasons([-0.5, 0, 0, 0]) == ["out of bounds"]
    assert "joint limits" in bb.invalidity_reasons([0.5, 0, 0, 4.0])
    assert "self-collision" in bb.invalidity_reasons([0.5, 0.5, PI, 0])


def test_base_inside_an_obstacle_makes_everything_invalid(tmp_path):
    path = tmp_path / "m.json"
    path.write_text('{"WIDTH": 50, "HEIGHT": 50, "OBSTACLES": [[[0, 0], [30, 0], [0, 30]]]}')
    bb = BuildingBlocks2D(MapEnvironment(path))
    assert not bb.config_validity_checker([0.5, 0, 0, 0])
    path.write_text('{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": []}')
    free = BuildingBlocks2D(MapEnvironment(path))
    assert free.config_validity_checker([0.7, 0, 0, 0])
    assert free.edge_validity_checker([0.2, 0, 0, 0], [1.3, 0, 0, 0])


# --- validity of edges ---------------------------------------------------------------------


def test_motion_bounds_hold(bb):
    """Along a straight joint-space step, points of link j travel (path length) at most D_j,
    and points of link c, seen from link a's frame, at most the pair bound."""
    rng = np.random.default_rng(6)
    q = rng.uniform(-PI, PI, (300, 4))
    dq = rng.normal(0, 0.4, (300, 4))
    ends = [
        np.concatenate([np.zeros((300, 1, 2)), bb.compute_forward_kinematics(x)], axis=1)
        for x in (q, q + dq)
    ]
    bounds = bb.edge_bounds
    bound = bounds.motion(dq, bounds.reaches(ends[0]), bounds.reaches(ends[1]))
    t = np.linspace(0, 1, 401)
    qt = (q[:, None] + t[None, :, None] * dq[:, None]).reshape(-1, 4)
    traj = bb.compute_forward_kinematics(qt).reshape(300, len(t), 4, 2)
    joints = np.concatenate([np.zeros((300, len(t), 1, 2)), traj], axis=2)  # (300, T, 5, 2)
    theta = np.cumsum(qt, axis=1).reshape(300, len(t), 4)
    for frac in (0.0, 0.3, 1.0):  # a point that far along each link
        pts = joints[:, :, :-1] + frac * (joints[:, :, 1:] - joints[:, :, :-1])
        travelled = np.linalg.norm(np.diff(pts, axis=1), axis=3).sum(axis=1)  # (300, 4)
        assert np.all(travelled <= bound[:, :4] + 1e-9)
        assert np.any(travelled > 0.5 * bound[:, :4])  # the bound is not vacuous
        for k, (a, c) in enumerate([(0, 2), (0, 3), (1, 3)]):
            rel = pts[:, :, c] - joints[:, :, a]
            cos, sin = np.cos(theta[:, :, a]), np.sin(theta[:, :, a])
            local = np.stack(
                [cos * rel[..., 0] + sin * rel[..., 1], cos * rel[..., 1] - sin * rel[..., 0]], -1
            )
            moved = np.linalg.norm(np.diff(local, axis=1), axis=2).sum(axis=1)
            assert np.all(moved <= bound[:, 8 + k] + 1e-9)


def test_motion_bounds_of_a_rigid_turn(bb):
    """q = (0.3, 0, 0, 0) -> (1.3, -1, 0, 0): link 1 turns 1 rad, links 2-4 keep their absolute
    angle, so every point of links 2-4 travels exactly 80 (an arc of radius 80), link 1's end
    too; in link 1's frame the straight links 2-4 turn rigidly by -1 rad about joint 2, so
    link 3 travels at most 70 + 40 = 110 and link 4 at most 150 there; links 2 and 4 keep their
    relative pose. The per-joint rule alone would give 230 + 150 = 380 for link 4."""
    q = np.array([[0.3, 0.0, 0.0, 0.0]])
    dq = np.array([[1.0, -1.0, 0.0, 0.0]])
    ends = [with_base(bb, x[0])[None] for x in (q, q + dq)]
    bounds = bb.edge_bounds
    bound = bounds.motion(dq, bounds.reaches(ends[0]), bounds.reaches(ends[1]))
    np.testing.assert_allclose(bound[0], [80] * 8 + [110, 150, 0], atol=1e-9)


def test_clearances_bound_the_shapely_distances(bb, env):
    """The clearance columns of valid configurations: link-to-obstacle distances between the
    distances to the obstacles' bounding box and to the obstacles (shapely), exact for arms
    reaching into the box; map-border and link-pair distances exact."""
    q = mixed_configurations(np.random.default_rng(10), 15000)
    valid, clear = bb._valid_with_clearances(q)
    q, clear = q[valid], clear[valid]
    ring = env.obstacle_polygons[0]
    (x0, y0), (x1, y1) = ring.bounds[:2], ring.bounds[2:]
    box = shapely.box(x0 - bb.tol, y0 - bb.tol, x1 + bb.tol, y1 + bb.tol)  # grown by tol
    inside = below = 0
    for qi, row in zip(q, clear, strict=True):
        pts = reference_joints(qi)
        links = [shapely.LineString(pts[i : i + 2]) for i in range(4)]
        exact = np.array([link.distance(ring) for link in links])
        to_box = np.array([link.distance(box) for link in links])
        assert np.all(row[:4] <= exact + 1e-9) and np.all(row[:4] >= to_box - 1e-9)
        if np.any(to_box == 0):  # reaches into the box: exact
            inside += 1
            np.testing.assert_allclose(row[:4], exact, atol=1e-9)
        below += np.any(row[:4] < exact - 1e-3)
        border = [min(x, y, 299 - x, 299 - y) for x, y in pts[1:]]
        np.testing.assert_allclose(row[4:8], border, atol=1e-9)
        pairs = [links[a].distance(links[c]) for a, c in [(0, 2), (0, 3), (1, 3)]]
        np.testing.assert_allclose(row[8:11], pairs, atol=1e-9)
    assert inside > 100 and below > 100  # both kinds well represented


def test_validity_with_and_without_clearances_agree(bb):
    q = mixed_configurations(np.random.default_rng(11), 30000)
    valid = bb._valid(q)
    again, clear = bb._valid_with_clearances(q)
    assert valid.dtype == bool and valid.shape == (len(q),)
    assert np.array_equal(again, valid) and np.array_equal(valid, bb.config_validity_checker(q))
    assert 0.1 < valid.mean() < 0.9
    assert clear.shape == (len(q), bb.edge_bounds.columns) == (len(q), 17)
    assert np.all(np.isfinite(clear[valid])) and np.all(np.isnan(clear[~valid]))
    assert np.all(clear[valid][:, :11] > 0)  # valid arms keep clear of everything


def test_wanted_columns_are_the_full_rows_and_their_tests_alone_judge_validity(bb):
    # The bisection asks only for the columns an earlier step had not proven: a configuration
    # is then judged on the obstacle test (if an obstacle column is wanted), the self test (if
    # a pair column is), and the bounds; the wanted columns are those of the full row.
    rng = np.random.default_rng(12)
    q = mixed_configurations(rng, 30000)
    full_valid, full = bb._valid_with_clearances(q)
    need = rng.random((len(q), 11)) < 0.3
    valid, rows = bb._valid_with_clearances(q, need)
    assert rows.shape == full.shape
    # Valid configurations stay valid, with the same wanted columns and no reaches.
    both = full_valid & valid
    assert np.array_equal(both, full_valid)
    np.testing.assert_array_equal(rows[both][:, :11][need[both]], full[both][:, :11][need[both]])
    assert np.isnan(rows[both][:, 11:]).all()
    np.testing.assert_array_equal(rows[both][:, 4:8], full[both][:, 4:8])  # bounds always
    # An invalid configuration is found exactly when a wanted test sees its collision.
    reasons = {i: bb.invalidity_reasons(q[i]) for i in np.flatnonzero(~full_valid)[:3000]}
    seen = 0
    for i, why in reasons.items():
        wants = set()
        if need[i, :4].any():
            wants.add("obstacle")
        if need[i, 8:].any():
            wants.add("self-collision")
        caught = bool({"joint limits", "out of bounds"} & set(why)) or bool(wants & set(why))
        assert valid[i] == (not caught), (i, why, wants)
        seen += caught
    assert 300 < seen < len(reasons)  # both outcomes well represented


def test_records_of_the_planners_give_the_checkers_answers(bb):
    # check_configs / check_edges, what the PRM calls so that each node is checked once, answer
    # as config_validity_checker / edge_validity_checker.
    rng = np.random.default_rng(13)
    q = mixed_configurations(rng, 3000)
    valid, records = bb.check_configs(q)
    assert np.array_equal(valid, bb.config_validity_checker(q))
    np.testing.assert_array_equal(records[valid], bb._valid_with_clearances(q)[1][valid])
    qa, qb = random_edges(bb, rng, 1500)
    ra, rb = bb.check_configs(qa)[1], bb.check_configs(qb)[1]
    assert np.array_equal(bb.check_edges(qa, qb, ra, rb), bb.edge_validity_checker(qa, qb))
    with pytest.raises(ValueError, match=r"records must be two \(1500, 17\) arrays"):
        bb.check_edges(qa, qb, ra[:, :11], rb)


def test_box_clearance_of_links_on_one_side_is_the_exact_distance(bb):
    # Links wholly left, right, below or above a box: the distance to the box, checked against
    # shapely on arms outside the obstacles' bounding box (every link on one side of it).
    rng = np.random.default_rng(14)
    q = mixed_configurations(rng, 60000)
    pos, unit = bb._joints(q)
    far = ~bb._near_obstacles(pos)
    pos, unit = pos[far][:4000], unit[far][:4000]
    box = bb._obstacle_box
    got = chain_box_clearance(pos, unit, bb.links, box)
    rect = shapely.box(*box.ravel())
    want = np.array(
        [[shapely.LineString(arm[j : j + 2]).distance(rect) for j in range(4)] for arm in pos]
    )
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
    assert (want[:, 3] < 20).sum() > 100  # many links come close to the box


def make_steps(n):
    rng = np.random.default_rng(n)
    return Steps(
        np.arange(n) * 10,
        rng.integers(0, 100, n),
        rng.integers(0, 100, n),
        rng.normal(size=(n, 11)),
        rng.random((n, 11)) < 0.5,
    )


FIELDS = ("ia", "ib", "motion", "done")


def test_steps_take_filters_every_field_alike():
    steps = make_steps(6)
    mask = np.array([True, False, True, True, False, False])
    for rows in (mask, np.flatnonzero(mask)):
        kept = steps.take(rows)
        assert len(kept) == 3 and np.array_equal(kept.edge, [0, 20, 30])
        for name in FIELDS:
            np.testing.assert_array_equal(getattr(kept, name), getattr(steps, name)[[0, 2, 3]])
    assert len(steps.take(np.zeros(6, dtype=bool))) == 0


def test_steps_halves_split_each_step_at_its_midpoint():
    steps = make_steps(3)
    im = np.array([200, 201, 202])
    halves = steps.halves(im)
    assert np.array_equal(halves.edge, [0, 10, 20, 0, 10, 20])
    np.testing.assert_array_equal(halves.ia, np.concatenate([steps.ia, im]))
    np.testing.assert_array_equal(halves.ib, np.concatenate([im, steps.ib]))
    # Both halves keep the proven columns and their step's bound (a bound of a part too).
    np.testing.assert_array_equal(halves.motion, np.vstack([steps.motion, steps.motion]))
    np.testing.assert_array_equal(halves.done, np.vstack([steps.done, steps.done]))
    halves.motion *= 0.5  # the halves' arrays are their own
    np.testing.assert_array_equal(steps.motion, make_steps(3).motion)


def test_points_grow_and_keep_what_they_hold():
    points = Points(np.zeros((2, 4)), np.ones((2, 3)))
    rng = np.random.default_rng(0)
    added = [rng.normal(size=(m, 4)) for m in (3, 0, 50, 7)]
    for q in added:
        index = points.add(q, q[:, :3] * 2)
        np.testing.assert_array_equal(points.q[index], q)
        np.testing.assert_array_equal(points.rows[index], q[:, :3] * 2)
    assert points.size == len(points.q) == 2 + 60
    np.testing.assert_array_equal(points.q[2:], np.vstack(added))
    np.testing.assert_array_equal(points.rows[:2], np.ones((2, 3)))


def test_bisection_evaluates_each_end_once_and_stops_at_max_depth(bb):
    calls = []

    def evaluate(q, need):
        calls.append(len(q))
        return bb._valid_with_clearances(q, need)

    qa = np.array([[0.2, 0, 0, 0], [0.2, 0, 0, 0], [0.2, 0, 0, 0]])
    qb = np.array([[1.4, 0, 0, 0], [0.25, 0, 0, 0], [0.2, 0, 0, 0]])  # through the ring, short, 0
    ok, steps = bisect_edges(bb.edge_bounds, evaluate, qa, qb, bb.max_depth)
    assert calls[0] == 3  # three distinct end points for six ends
    assert np.array_equal(ok, [False, True, True]) and steps[2] == 1
    assert np.array_equal(ok, bb.edge_validity_checker(qa, qb))
    # With no halving allowed, only the edges certified in one step remain valid.
    ok0, steps0 = bisect_edges(bb.edge_bounds, bb._valid_with_clearances, qa, qb, 0)
    assert np.array_equal(steps0, [1, 1, 1]) and ok0[2] and not ok0[0]
    assert np.all(ok0 <= ok)


def test_edge_through_the_ring_is_rejected(bb):
    qa, qb = np.array([0.2, 0, 0, 0]), np.array([1.4, 0, 0, 0])
    assert bb.config_validity_checker(qa) and bb.config_validity_checker(qb)
    assert not bb.config_validity_checker(0.5 * (qa + qb))  # the straight arm hits the ring
    assert not bb.edge_validity_checker(qa, qb)


def spike_map(tmp_path, depth):
    """A thin triangle whose tip lies ``depth`` inside the circle of radius 230 (the straight
    arm's reach) at polar angle 0.513731 rad; negative depth leaves it outside."""
    r, a = 230 - depth, 0.513731
    tri = [[r * math.cos(a), r * math.sin(a)]]
    tri += [[260 * math.cos(a + d), 260 * math.sin(a + d)] for d in (-0.05, 0.05)]
    path = tmp_path / "spike.json"
    path.write_text(json.dumps({"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [tri]}))
    return BuildingBlocks2D(MapEnvironment(path))


def test_edge_grazing_a_spike_is_rejected(tmp_path):
    # The straight arm sweeps q1 from 0.4 to 0.6 rad; only near q1 = 0.513731 does link 4 touch
    # the spike, 1e-4 deep: a window of about 1e-6 rad that sampled checks at any usual
    # resolution step over.
    bb = spike_map(tmp_path, 1e-4)
    qa, qb = np.array([0.4, 0, 0, 0]), np.array([0.6, 0, 0, 0])
    assert bb.config_validity_checker(qa) and bb.config_validity_checker(qb)
    assert not bb.config_validity_checker([0.513731, 0, 0, 0])
    ts = np.linspace(0, 1, 2001)[:, None]
    assert bb.config_validity_checker(qa + ts * (qb - qa)).all()  # a fine grid sees nothing
    assert not bb.edge_validity_checker(qa, qb)


def test_edge_passing_near_a_spike_is_accepted(tmp_path):
    # 1e-3 outside the arm's reach the sweep is free, and the checker proves it.
    bb = spike_map(tmp_path, -1e-3)
    assert bb.edge_validity_checker([0.4, 0, 0, 0], [0.6, 0, 0, 0])


def test_start_goal_edge_is_rejected(bb, env):
    ts = np.linspace(0, 1, 201)[:, None]
    middle = bb.config_validity_checker(env.start + ts * (env.goal - env.start))
    assert middle[0] and middle[-1] and not middle.all()
    assert not bb.edge_validity_checker(env.start, env.goal)


def random_edges(bb, rng, n):
    """Pairs of valid configurations at joint-space distances from 0.05 to 1.5 rad."""
    qa = np.empty((0, 4))
    while len(qa) < n:
        q = mixed_configurations(rng, 20 * n)
        qa = np.vstack([qa, q[bb.config_validity_checker(q)]])
    qa = qa[:n]
    qb = np.empty_like(qa)
    todo = np.arange(n)
    while len(todo):
        step = rng.normal(size=(len(todo), 4))
        step *= rng.uniform(0.05, 1.5, (len(todo), 1)) / np.linalg.norm(step, axis=1, keepdims=True)
        cand = qa[todo] + step
        ok = bb.config_validity_checker(cand)
        qb[todo[ok]] = cand[ok]
        todo = todo[~ok]
    return qa, qb


def test_accepted_edges_survive_a_five_times_finer_recheck(bb):
    rng = np.random.default_rng(7)
    qa, qb = random_edges(bb, rng, 2000)
    ok, steps = bb.edge_check_steps(qa, qb)
    np.testing.assert_array_equal(ok, bb.edge_validity_checker(qa, qb))
    assert 0.3 < ok.mean() < 0.95  # both answers well represented
    # Re-check every accepted edge at 5 times the number of its finest certified steps (at
    # least 100 samples), and every edge on a fixed fine grid.
    fine = 5 * np.maximum(steps, 20)
    for i in np.flatnonzero(ok):
        t = np.linspace(0, 1, min(int(fine[i]), 20000) + 1)[:, None]
        assert bb.config_validity_checker(qa[i] + t * (qb[i] - qa[i])).all(), i
    t = np.linspace(0, 1, 201)
    grid = qa[:, None] + t[None, :, None] * (qb - qa)[:, None]
    dense_ok = bb.config_validity_checker(grid.reshape(-1, 4)).reshape(len(qa), -1).all(axis=1)
    assert not np.any(ok & ~dense_ok)
    # Edges with valid end points whose middle collides: there are many, all rejected.
    assert (~dense_ok).sum() > 200


def test_edge_validity_batch_equals_single(bb):
    # Known answers first: staying at the start (valid), the straight start -> goal (link 2
    # sweeps through the ring's bottom-left corner), a small turn of the first joint (valid).
    start, goal = np.array([0.78, -0.78, 0, 0]), np.array([0.8, 0.8, 0.3, 0.5])
    qa, qb = random_edges(bb, np.random.default_rng(8), 150)
    qa = np.vstack([start, start, start, qa])
    qb = np.vstack([start, goal, start + [0.05, 0, 0, 0], qb])
    batch = bb.edge_validity_checker(qa, qb)
    assert batch[:3].tolist() == [True, False, True]
    assert batch.dtype == bool and 0 < batch.sum() < len(batch)
    assert all(batch[i] == bb.edge_validity_checker(qa[i], qb[i]) for i in range(len(qa)))


def test_edge_special_cases(bb, env):
    assert bb.edge_validity_checker(env.start, env.start)
    assert not bb.edge_validity_checker([0.78, 0, 0, 0], [0.78, 0, 0, 0])
    assert not bb.edge_validity_checker(env.start, [0.78, -0.78, 0, 4.0])  # beyond the limits
    with pytest.raises(ValueError, match="same shape"):
        bb.edge_validity_checker(np.zeros((3, 4)), np.zeros((2, 4)))


def test_bad_arguments_are_value_errors_naming_them(bb):
    env = bb.env
    for links, message in (
        ([80, 70, 40], "link_lengths must be 4 numbers"),
        ([80, 70, 0, 40], "link_lengths must be positive"),
        ([80, 70, "40", 40], "link_lengths must be a list of numbers"),
    ):
        with pytest.raises(ValueError, match=message):
            BuildingBlocks2D(env, links)
    with pytest.raises(ValueError, match=r"q must be one configuration of shape \(4,\)"):
        bb.invalidity_reasons(np.zeros((0, 4)))
    with pytest.raises(ValueError, match="config must be real joint angles"):
        bb.config_validity_checker(np.array([0.78 + 1j, -0.78, 0, 0]))  # not truncated
    with pytest.raises(ValueError, match="config must be real joint angles"):
        bb.config_validity_checker(config=[True, False, 0.0, 0.0])
    with pytest.raises(ValueError, match="must be finite"):
        bb.compute_forward_kinematics([np.nan, 0, 0, 0])


# --- certified edges on an empty map: only the self-collision and border clearances decide ------


@pytest.fixture(scope="module")
def empty_bb(tmp_path_factory):
    path = tmp_path_factory.mktemp("empty") / "empty.json"
    path.write_text(json.dumps({"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": []}))
    return BuildingBlocks2D(MapEnvironment(path))


# Short edges whose end configurations are valid while the middle of the motion folds the arm
# onto itself (the named pair of links crosses; found by search, the collision checked below).
FOLDS = [
    ((0, 3), [0.394686, 1.955797, 1.814038, 1.058262],
             [0.394686, 1.909293, 2.082858, 1.182637]),
    ((0, 3), [1.040871, -2.145387, -2.30172, -1.392574],
             [1.040871, -1.939159, -2.163107, -1.235075]),
    ((1, 3), [0.974381, 0.794725, -2.780848, -0.769135],
             [0.974381, 0.794725, -2.633788, -1.015219]),
]  # fmt: skip


@pytest.mark.parametrize("pair, a, b", FOLDS)
def test_an_edge_folding_the_arm_onto_itself_in_the_middle_is_invalid(empty_bb, pair, a, b):
    bb = empty_bb
    a, b = np.array(a), np.array(b)
    assert bb.config_validity_checker(a) and bb.config_validity_checker(b)
    dense = a + np.linspace(0, 1, 2001)[:, None] * (b - a)
    pos, unit = bb._joints(dense)
    crossing = chain_self_tests(pos, unit, bb.links, (pair,), bb.tol, False)[0]
    assert crossing.any() and not crossing[[0, -1]].any()  # only in the middle
    assert np.all(crossing == ~bb.config_validity_checker(dense))  # nothing else is hit
    assert bb.edge_validity_checker(a, b) is False
    assert not bb.edge_validity_checker(np.vstack([a, b]), np.vstack([b, a])).any()


def swing(height: float, half: float) -> tuple[np.ndarray, np.ndarray]:
    """An edge that holds link 1 with joint 1 at ``height`` and swings link 2 (70 long) through
    straight down by +-``half`` rad; links 3 and 4 point away to the right (0.3 rad)."""
    q1 = math.asin(height / 80)
    down = -math.pi / 2 - q1  # q2 that points link 2 straight down
    a = np.array([q1, down - half, 0.3 - (q1 + down), 0.0])
    b = np.array([q1, down + half, 0.3 - (q1 + down), 0.0])
    return a, b


def test_an_edge_whose_joint_dips_out_of_the_map_in_the_middle_is_invalid(empty_bb):
    # Joint 2 is at height 69.9 - 70 cos(0.06) = 0.026 at both ends and dips to 69.9 - 70 = -0.1,
    # below the border y = 0, in the middle; the links stay far apart, so only the border
    # clearance can reject this short edge.
    bb = empty_bb
    a, b = swing(69.9, 0.06)
    assert bb.config_validity_checker(a) and bb.config_validity_checker(b)
    middle = 0.5 * (a + b)
    assert bb.compute_forward_kinematics(middle)[1, 1] == pytest.approx(-0.1)
    assert bb.invalidity_reasons(middle) == ["out of bounds"]
    assert bb.edge_validity_checker(a, b) is False
    # The same swing from higher up keeps joint 2 above the border (at 0.1): valid.
    a, b = swing(70.1, 0.06)
    assert bb.compute_forward_kinematics(0.5 * (a + b))[1, 1] == pytest.approx(0.1)
    assert bb.edge_validity_checker(a, b) is True


def border_map(tmp_path_factory, width: int, height: int) -> BuildingBlocks2D:
    path = tmp_path_factory.mktemp("border") / f"empty_{width}x{height}.json"
    path.write_text(json.dumps({"WIDTH": width, "HEIGHT": height, "OBSTACLES": []}))
    return BuildingBlocks2D(MapEnvironment(path))


def swing_through(direction: float, reach: float, half: float, away: float, side: int):
    """An edge that holds link 1 with joint 1 at distance ``reach`` from the base along
    ``direction`` (rad), on the ``side`` (+1 counterclockwise, -1 clockwise) of it, and swings
    link 2 (70 long) through ``direction`` by +-``half`` rad; links 3 and 4 keep the absolute
    angle ``away``. Returns the two end configurations."""
    q1 = direction + side * math.acos(reach / 80)  # joint 1 projects ``reach`` on ``direction``
    q2 = direction - q1  # link 2 along ``direction``
    a = np.array([q1, q2 - half, away - direction, 0.0])
    b = np.array([q1, q2 + half, away - direction, 0.0])
    return a, b


@pytest.mark.parametrize(
    ("width", "height", "direction", "side", "away", "axis"),
    [(300, 121, math.pi / 2, -1, -0.3, 1), (121, 300, 0.0, 1, math.pi / 2 + 0.3, 0)],
    ids=["top", "right"],
)
def test_an_edge_whose_joint_leaves_the_top_or_right_border_in_the_middle_is_invalid(
    tmp_path_factory, width, height, direction, side, away, axis
):
    # The twins of the bottom-border test: joint 2 is 120 - 0.026 from the base along the
    # border's normal at both ends and 120.1 in the middle, beyond the border at 120; only the
    # clearance to that border can reject the edge.
    bb = border_map(tmp_path_factory, width, height)
    a, b = swing_through(direction, 50.1, 0.06, away, side)
    assert bb.config_validity_checker(a) and bb.config_validity_checker(b)
    assert bb.compute_forward_kinematics(a)[1, axis] == pytest.approx(50.1 + 70 * math.cos(0.06))
    middle = 0.5 * (a + b)
    assert bb.compute_forward_kinematics(middle)[1, axis] == pytest.approx(120.1)
    assert bb.invalidity_reasons(middle) == ["out of bounds"]
    assert bb.edge_validity_checker(a, b) is False
    # From 0.2 closer in, joint 2 stays inside (at 119.9): valid.
    a, b = swing_through(direction, 49.9, 0.06, away, side)
    assert bb.compute_forward_kinematics(0.5 * (a + b))[1, axis] == pytest.approx(119.9)
    assert bb.edge_validity_checker(a, b) is True


def test_the_edge_check_is_a_strategy_certified_by_default_sampled_on_request(bb):
    # The certified check (the default) never accepts an edge that a sampled check at a fine
    # resolution refuses; the sampled one counts the spec's local-planner configurations.
    from twoD.edge_checks import CertifiedEdges, SampledEdges

    rng = np.random.default_rng(15)
    qa, qb = random_edges(bb, rng, 600)
    assert isinstance(bb.edge_check, CertifiedEdges) and bb.edge_check is bb.certified_check
    certified = bb.edge_validity_checker(qa, qb)
    sampled = BuildingBlocks2D(bb.env)
    sampled.edge_check = SampledEdges(resolution=0.005)
    fine, counts = sampled.edge_check_steps(qa, qb)
    assert not np.any(certified & ~fine)
    assert certified.sum() >= 0.95 * fine.sum() and fine.sum() < len(qa)
    lengths = np.linalg.norm(qb - qa, axis=1)
    np.testing.assert_array_equal(counts, np.maximum(np.ceil(lengths / 0.005) + 1, 2))
    # Through the ring: its middle collides, both checks see it; a coarse sampling does not.
    a, b = np.array([[0.2, 0, 0, 0]]), np.array([[1.4, 0, 0, 0]])
    assert not bb.edge_validity_checker(a, b)[0] and not sampled.edge_validity_checker(a, b)[0]
    sampled.edge_check = SampledEdges(resolution=10.0)
    assert sampled.edge_validity_checker(a, b)[0]  # two configurations only: blind between
    with pytest.raises(ValueError, match="resolution"):
        SampledEdges(resolution=0)
