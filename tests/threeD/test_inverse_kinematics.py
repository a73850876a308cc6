"""UR5e end-effector pose and analytic inverse kinematics."""

import math

import numpy as np
import pytest

from threeD import inverse_kinematics as ik
from threeD.inverse_kinematics import forward_kinematics, inverse_kinematics
from threeD.kinematics import Transform, UR5e_PARAMS


def wrapped_gap(a, b):
    return np.abs((np.asarray(a) - b + math.pi) % (2 * math.pi) - math.pi)


def test_end_effector_at_zero_by_hand():
    # Wrist_3 origin at q = 0 is (a2 + a3, -(d4 + d6), d1 - d5) = (-0.8172, -0.2326, 0.0628) and
    # its z axis points along -y, so the 0.135 m tool ends at y = -0.3676.
    pose = forward_kinematics(np.zeros(6))
    assert np.allclose(pose[:3, 3], [-0.8172, -0.3676, 0.0628])
    assert np.allclose(pose[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    assert np.allclose(
        forward_kinematics(np.zeros(6), tool_length=0.0)[:3, 3], [-0.8172, -0.2326, 0.0628]
    )


def test_end_effector_rotated_base_by_hand():
    # Turning the base by +90 deg maps (x, y) to (-y, x): (0.3676, -0.8172).
    q = np.array([math.pi / 2, 0, 0, 0, 0, 0])
    assert np.allclose(forward_kinematics(q)[:3, 3], [0.3676, -0.8172, 0.0628])


def test_batch_pose_equals_single():
    q = np.random.default_rng(0).uniform(-math.pi, math.pi, size=(30, 6))
    q[0] = [math.pi / 2, 0, 0, 0, 0, 0]  # known: the tool at (0.3676, -0.8172, 0.0628) m
    batch = forward_kinematics(q)
    assert np.allclose(batch[0, :3, 3], [0.3676, -0.8172, 0.0628], atol=1e-4)
    assert np.array_equal(batch, np.stack([forward_kinematics(row) for row in q]))


def test_standard_table_gives_the_modified_chain_pose():
    # The IK works in the standard-DH table it derives from UR5e_PARAMS.ur_DH; its chain of joint
    # transforms must end in the wrist_3 frame of the modified-DH chain (Transform), moved by the
    # tool along its z axis.
    transform = Transform(UR5e_PARAMS())
    table = ik.dh_matrix(0.0)
    tool = np.eye(4)
    tool[2, 3] = 0.135
    for conf in np.random.default_rng(3).uniform(-math.pi, math.pi, size=(200, 6)):
        chain = np.eye(4)
        for n in range(1, 7):
            chain = chain @ np.asarray(ik.mat_transtorm_DH(table, n, conf))
        wrist_3 = transform.get_trans_matrix(conf)["wrist_3_link"]
        np.testing.assert_allclose(chain, wrist_3, atol=1e-12)
        np.testing.assert_allclose(forward_kinematics(conf), wrist_3 @ tool, atol=1e-12)


@pytest.mark.parametrize("tool_length", [0.135, 0.0])
def test_fk_of_ik_is_the_pose_and_the_source_is_found(tool_length):
    rng = np.random.default_rng(1 if tool_length else 2)
    q = rng.uniform(-math.pi, math.pi, size=(1000 if tool_length else 200, 6))
    counts = []
    for conf in q:
        pose = forward_kinematics(conf, tool_length)
        sols = inverse_kinematics(pose, tool_length)
        counts.append(len(sols))
        assert 1 <= len(sols) <= 8
        assert np.all(np.abs(sols) <= math.pi)
        assert np.allclose(forward_kinematics(sols, tool_length), pose, atol=1e-7)
        assert wrapped_gap(sols, conf).max(axis=1).min() < 1e-6
    # Most poses have the full eight solutions.
    assert np.mean(np.array(counts) == 8) > 0.5


def test_unreachable_pose_gives_no_solution():
    pose = np.eye(4)
    pose[:3, 3] = [1.5, 0.0, 0.3]  # beyond the 0.82 m + wrist reach
    assert inverse_kinematics(pose).shape == (0, 6)


def test_singular_pose_keeps_distinct_solutions():
    sols = inverse_kinematics(forward_kinematics(np.zeros(6)))
    assert len(sols) >= 1
    assert np.allclose(forward_kinematics(sols), forward_kinematics(np.zeros(6)), atol=1e-7)
    for i in range(len(sols)):
        for j in range(i):
            assert wrapped_gap(sols[i], sols[j]).max() > 1e-6


@pytest.mark.parametrize(
    "pose", [np.eye(3), np.full((4, 4), np.nan), np.diag([1.0, 1.0, -1.0, 1.0]), "pose"]
)
def test_bad_pose_is_a_value_error(pose):
    with pytest.raises(ValueError, match="pose"):
        inverse_kinematics(pose)


@pytest.mark.parametrize("tol", [-1.0, 0.0, math.nan, "1e-7"])
def test_a_bad_tolerance_is_refused(tol):
    pose = forward_kinematics(np.zeros(6))
    with pytest.raises(ValueError, match="tol must be a positive tolerance"):
        inverse_kinematics(pose, tol=tol)
