"""The self-collision check's link pairs: ten non-adjacent pairs, wrist 1 - wrist 3 left out."""

import numpy as np
import pytest

from exercises import link_pairs as lp
from threeD.building_blocks import SELF_COLLISION_PAIRS
from threeD.kinematics import Transform, UR5e_PARAMS


def gaps_at_random_poses(link_a, link_b, factor, n=3000, seed=0):
    """Smallest sphere gap of two links in random configurations of all six joints (metres)."""
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 6))
    t = Transform(UR5e_PARAMS(inflation_factor=factor, tool_length=lp.TOOL_LENGTH))
    c = t.sphere_centres(q)
    a, b = c[:, t.link_slices[link_a]], c[:, t.link_slices[link_b]]
    dist = np.linalg.norm(a[:, :, None] - b[:, None], axis=-1).min(axis=(1, 2))
    return dist - t.sphere_radius[link_a] - t.sphere_radius[link_b]


def test_ten_non_adjacent_pairs_and_the_one_left_out():
    pairs = lp.non_adjacent_pairs()
    assert len(pairs) == 10 and len(set(pairs)) == 10
    links = lp.links()
    assert all(links.index(b) > links.index(a) + 1 for a, b in pairs)
    a = lp.analysis()
    assert a["checked"] == [list(p) for p in SELF_COLLISION_PAIRS]
    assert a["left_out"] == [["wrist_1_link", "wrist_3_link"]]


def test_wrist_1_and_wrist_3_keep_a_constant_gap_and_overlap_from_about_1_25():
    # In random configurations of all six joints, not only on the study's grid of two joints.
    gaps = gaps_at_random_poses("wrist_1_link", "wrist_3_link", 1.0)
    assert gaps.min() == pytest.approx(0.020, abs=5e-4) and np.ptp(gaps) < 1e-9
    grid = lp.pair_gaps("wrist_1_link", "wrist_3_link")
    assert grid.min() == pytest.approx(gaps.min(), abs=1e-12)
    assert gaps_at_random_poses("wrist_1_link", "wrist_3_link", 1.25).min() > 0
    assert gaps_at_random_poses("wrist_1_link", "wrist_3_link", 1.26).max() < 0
    assert lp.always_overlap_from("wrist_1_link", "wrist_3_link") == 1.26


def test_forearm_and_wrist_2_overlap_in_every_pose_before_factor_1_8():
    f = lp.always_overlap_from("forearm_link", "wrist_2_link")
    assert 1.7 < f < 1.8
    assert gaps_at_random_poses("forearm_link", "wrist_2_link", 1.8).max() < 0
    assert gaps_at_random_poses("forearm_link", "wrist_2_link", 1.7).max() > 0
    # Pairs further apart can always be separated.
    assert lp.always_overlap_from("shoulder_link", "forearm_link") is None
    with pytest.raises(ValueError, match="one link apart"):
        lp.pair_gaps("shoulder_link", "wrist_3_link")
