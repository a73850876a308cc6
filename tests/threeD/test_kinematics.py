"""UR5e sphere model and forward kinematics: hand-computed answers and an independent loop."""

import math

import numpy as np
import pytest

from tests.threeD import course_fakes
from threeD.kinematics import Transform, UR5e_PARAMS

LINKS = course_fakes.LINKS


def test_sphere_counts_at_inflation_1():
    # n = max(ceil(|length| / r) + 1, 3) per segment:
    # shoulder 0.1625/0.06 = 2.7 -> 4; upper arm 0.425/0.05 = 8.5 -> 10 and 0.135/0.05 -> 4;
    # forearm 0.135/0.05 -> 4 and 0.392/0.05 = 7.84 -> 9; wrist 1 0.109/0.04 -> 4,
    # 0.11/0.04 -> 4, 0.05/0.04 -> 3; wrist 2 0.0825/0.04 -> 4, 0.05/0.04 -> 3;
    # wrist 3 (tool 0.135) 0.135/0.04 = 3.4 -> 5.
    params = UR5e_PARAMS(inflation_factor=1.0)
    local = Transform(params).local_sphere_coords
    counts = {link: len(local[link]) for link in LINKS}
    assert counts == {
        "shoulder_link": 4,
        "upper_arm_link": 14,
        "forearm_link": 13,
        "wrist_1_link": 11,
        "wrist_2_link": 7,
        "wrist_3_link": 5,
    }
    assert len(Transform(params).local_centres) == 54


def test_sphere_counts_at_inflation_3():
    # Radii 0.18, 0.15, 0.15, 0.12, 0.12, 0.12: shoulder 0.9 -> 2 -> 3 (the minimum);
    # upper arm 2.83 -> 4 and 0.9 -> 3; forearm 0.9 -> 3 and 2.61 -> 4; wrist 1 three
    # segments under one radius -> 3 each; wrist 2 -> 3 + 3; wrist 3 1.125 -> 3.
    params = UR5e_PARAMS(inflation_factor=3.0)
    local = Transform(params).local_sphere_coords
    counts = {link: len(local[link]) for link in LINKS}
    assert counts == {
        "shoulder_link": 3,
        "upper_arm_link": 7,
        "forearm_link": 7,
        "wrist_1_link": 9,
        "wrist_2_link": 6,
        "wrist_3_link": 3,
    }
    assert params.sphere_radius["shoulder_link"] == pytest.approx(0.18)


def test_sphere_spacing_never_exceeds_radius():
    # The covering argument: neighbouring centres of a segment are at most one radius apart.
    for inflation in (1.0, 1.3, 3.0):
        params = UR5e_PARAMS(inflation_factor=inflation)
        for link in LINKS:
            for centres in params.local_sphere_segments(link):
                gaps = np.linalg.norm(np.diff(centres, axis=0), axis=1)
                assert gaps.max() <= params.sphere_radius[link] + 1e-12


def test_upper_arm_spheres_by_hand():
    # Segment (-0.425, 0, 0.135) along x: 10 centres x = 0, -0.425/9, ..., -0.425 at z = 0.135.
    centres = UR5e_PARAMS().local_sphere_segments("upper_arm_link")[0]
    assert np.allclose(centres[:, 0], -0.425 * np.arange(10) / 9)
    assert np.allclose(centres[:, 1:], [0.0, 0.135])


def test_wrist_3_pose_at_zero_by_hand():
    # At q = 0 the arm lies stretched along -x: x = a2 + a3 = -0.425 - 0.3922; the offsets d4
    # (0.133) and d6 (0.0996) point along -y; d5 (0.0997) points down from d1 = 0.1625.
    # The wrist_3 z axis (the tool axis) points along -y.
    pose = Transform(UR5e_PARAMS()).get_trans_matrix(np.zeros(6))["wrist_3_link"]
    assert np.allclose(pose[:3, 3], [-0.8172, -0.2326, 0.0628])
    assert np.allclose(pose[:3, 2], [0.0, -1.0, 0.0])


def test_wrist_3_pose_upright_by_hand():
    # q = (0, -pi/2, 0, -pi/2, 0, 0): upper arm and forearm point straight up, so does wrist 2:
    # z = d1 + 0.425 + 0.3922 + d5, x = 0, y = -(d4 + d6); the tool axis still points along -y.
    q = np.array([0.0, -math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0])
    pose = Transform(UR5e_PARAMS()).get_trans_matrix(q)["wrist_3_link"]
    assert np.allclose(pose[:3, 3], [0.0, -0.2326, 0.1625 + 0.425 + 0.3922 + 0.0997])
    assert np.allclose(pose[:3, 2], [0.0, -1.0, 0.0])


def _dh(alpha, a, d, theta):
    # The facts' modified-DH matrix, written out independently of the module.
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -d * sa],
            [st * sa, ct * sa, ca, d * ca],
            [0, 0, 0, 1],
        ]
    )


TABLE = [
    (0, 0, 0.1625),
    (math.pi / 2, 0, 0),
    (0, -0.425, 0),
    (0, -0.3922, 0.133),
    (math.pi / 2, 0, 0.0997),
    (-math.pi / 2, 0, 0.0996),
]


def test_batch_sphere_centres_match_a_per_configuration_loop():
    params = UR5e_PARAMS()
    transform = Transform(params)
    q = np.random.default_rng(1).uniform(-math.pi, math.pi, size=(300, 6))
    batch = transform.sphere_centres(q)
    for n, conf in enumerate(q):
        pose = np.eye(4)
        expected = []
        for (alpha, a, d), theta, link in zip(TABLE, conf, LINKS, strict=True):
            pose = pose @ _dh(alpha, a, d, theta)
            local = np.concatenate(params.local_sphere_segments(link))
            expected.append(local @ pose[:3, :3].T + pose[:3, 3])
        assert np.allclose(batch[n], np.concatenate(expected), atol=1e-12)
        single = transform.conf2sphere_coords(conf)
        assert np.allclose(np.concatenate([single[link] for link in LINKS]), batch[n])


def test_link_transforms_batch_equals_single():
    transform = Transform(UR5e_PARAMS())
    q = np.random.default_rng(2).uniform(-math.pi, math.pi, size=(50, 6))
    batch = transform.link_transforms(q)
    for n, conf in enumerate(q):
        mats = transform.get_trans_matrix(conf)
        assert np.array_equal(np.stack([mats[link] for link in LINKS]), batch[n])


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), "2"])
def test_bad_inflation_factor_is_a_value_error(value):
    with pytest.raises(ValueError, match="inflation_factor"):
        UR5e_PARAMS(inflation_factor=value)


@pytest.mark.parametrize("conf", [np.zeros(5), np.zeros((2, 7)), [0, 0, 0, 0, 0, np.nan]])
def test_bad_configuration_is_a_value_error(conf):
    with pytest.raises(ValueError, match="conf"):
        Transform(UR5e_PARAMS()).sphere_centres(conf)


def test_joint_reach_bounds_sphere_motion():
    # Along a straight joint-space step dq a centre moves at most sum_i reach[s, i] |dq_i|.
    transform = Transform(UR5e_PARAMS())
    rng = np.random.default_rng(3)
    q = rng.uniform(-math.pi, math.pi, size=(5000, 6))
    dq = rng.normal(size=(5000, 6)) * rng.uniform(0, 0.5, size=(5000, 1))
    moved = np.linalg.norm(transform.sphere_centres(q + dq) - transform.sphere_centres(q), axis=2)
    assert np.all(moved <= np.abs(dq) @ transform.sphere_joint_reach.T + 1e-12)
    # Turning only the base moves a sphere by the chord 2 rho sin(dq / 2) <= rho dq; at
    # q = 0 the tool tip is 0.8172^2 + 0.3676^2 from the base axis (hand: 0.8961 m).
    tip = transform.link_slices["wrist_3_link"].stop - 1
    assert transform.sphere_joint_reach[tip, 0] >= math.hypot(0.8172, 0.3676)
    # Joints after a sphere's link do not move it.
    shoulder = transform.link_slices["shoulder_link"]
    assert np.all(transform.sphere_joint_reach[shoulder, 1:] == 0)


@pytest.mark.parametrize("kwargs", [{"tool_length": 1e6}, {"inflation_factor": 1e-9}])
def test_sphere_counts_are_bounded(kwargs):
    with pytest.raises(ValueError, match="spheres; at most 1,000"):
        UR5e_PARAMS(**kwargs)
