"""The local planner's configuration counts: checked in floating point before conversion,
refused when they cannot be honoured, and long edges checked in windows of bounded size."""

import math

import numpy as np
import pytest

from threeD.building_blocks import BuildingBlocks3D
from threeD.edge_checks import (
    MAX_EDGE_CONFIGS,
    LocalPlannerEdges,
    edge_configs,
    edge_groups,
    local_planner_counts,
)

CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])


def test_counts_by_hand():
    q1 = np.zeros((3, 6))
    q2 = np.array([[0.3, 0, 0, 0, 0, 0], [0.05, 0, 0, 0, 0, 0], [3.0, 4.0, 0, 0, 0, 0]])
    assert local_planner_counts(q1, q2, 0.1, 3).tolist() == [4, 3, 51]  # 0.3 / 0.1 gains none
    assert local_planner_counts(q1, q2, 0.1, 2).dtype == np.int64


@pytest.mark.parametrize("resolution", [1e-300, 1e-9, 5e-324])
def test_a_count_that_cannot_be_honoured_is_refused(resolution):
    # 1e-300 gives ceil(length / resolution) = 1e300 (which an int conversion turns into
    # garbage, leaving 2 or 3 checked configurations); 1e-9 gives 1.1e9, over the bound.
    length = float(np.linalg.norm(CONF2 - CONF1))
    with pytest.raises(ValueError, match="resolution") as err:
        local_planner_counts(CONF1[None], CONF2[None], resolution, 3)
    message = str(err.value)
    assert f"{length:.6g} rad" in message and "configurations" in message
    assert str(resolution) in message or repr(resolution) in message
    bb = BuildingBlocks3D.for_env(1, resolution=resolution, certify_edges=False)
    with pytest.raises(ValueError, match="resolution"):
        bb.local_planner(CONF1, CONF2)
    with pytest.raises(ValueError, match="resolution"):
        bb.edge_validity_checker(CONF1, CONF2)


def test_too_many_configurations_by_min_configs_are_refused():
    with pytest.raises(ValueError, match="min_configs"):
        local_planner_counts(CONF1[None], CONF2[None], 0.1, MAX_EDGE_CONFIGS + 1)


@pytest.mark.parametrize("resolution", [0.0, -0.1, math.nan])
def test_a_resolution_must_be_positive(resolution):
    with pytest.raises(ValueError, match="resolution"):
        local_planner_counts(CONF1[None], CONF2[None], resolution, 3)


class Recording:
    """A checker that records the size of every batch it is given."""

    def __init__(self, checker):
        self.checker, self.sizes = checker, []

    def collide(self, q):
        self.sizes.append(len(q))
        return self.checker.collide(q)


class Keeping:
    """A checker that keeps every batch it is given and finds no collision."""

    def __init__(self):
        self.batches = []

    def collide(self, q):
        self.batches.append(q.copy())
        return np.zeros(len(q), dtype=bool)


def test_a_long_edge_is_checked_in_windows_with_the_same_configurations():
    bb = BuildingBlocks3D.for_env(1, certify_edges=False)
    local = LocalPlannerEdges(resolution=0.002, min_configs=3)
    q1, q2 = np.stack([CONF1, CONF2, CONF2]), np.stack([CONF2, CONF1 + 0.01, CONF2 + 0.001])
    counts = local.counts(q1, q2)
    assert counts[0] > 500
    whole = local.valid(bb.checker, q1, q2, 1 << 18)
    record = Recording(bb.checker)
    windowed = local.valid(record, q1, q2, 64)
    assert np.array_equal(windowed, whole) and not whole[0]  # the wall is found either way
    assert max(record.sizes) <= 64
    # The windows hold exactly the configurations of edge_configs, in order.
    configs, _ = edge_configs(q1[:1], q2[:1], counts[:1])
    keep = Keeping()
    assert local.valid(keep, q1[:1], q2[:1], 64)[0]
    assert max(len(q) for q in keep.batches) <= 64
    np.testing.assert_array_equal(np.concatenate(keep.batches), configs)


def test_edge_groups_cover_the_edges_within_the_bound():
    counts = np.array([5, 5, 70, 3, 3, 3, 64, 1])
    groups = list(edge_groups(counts, 10))
    assert groups[0][0] == 0 and groups[-1][1] == len(counts)
    assert all(b == c for (_, b), (c, _) in zip(groups[:-1], groups[1:], strict=True))
    for start, stop in groups:
        assert stop - start == 1 or counts[start:stop].sum() <= 10
    assert (2, 3) in groups and (6, 7) in groups  # too long for the bound: alone
