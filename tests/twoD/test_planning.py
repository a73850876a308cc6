"""The planning interface: the planar arm, the UR5e and the test point robot all provide it."""

import numpy as np
import pytest

from tests.conftest import PointSpace
from twoD.planning import PlanningSpace, PlanResult


def planar_arm():
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    return BuildingBlocks2D(MapEnvironment())


def ur5e():
    from threeD.building_blocks import BuildingBlocks3D

    return BuildingBlocks3D.for_env(1)


def point_robot():
    return PointSpace.square([(4, 0, 6, 4), (4, 6, 6, 10)], weights=(0.5, 2.0))


@pytest.mark.parametrize("make", [planar_arm, ur5e, point_robot])
def test_every_space_provides_the_interface_batch_and_single(make):
    space = make()
    assert isinstance(space, PlanningSpace)
    dof = space.dof
    assert isinstance(dof, int) and dof > 0
    limits = np.asarray(space.limits, dtype=float)
    assert limits.shape == (dof, 2) and np.all(limits[:, 0] < limits[:, 1])
    weights = np.asarray(space.metric_weights, dtype=float)
    assert weights.shape == (dof,) and np.all(weights > 0)

    rng = np.random.default_rng(0)
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(400, dof))
    r = rng.uniform(limits[:, 0], limits[:, 1], size=(400, dof))
    valid = np.asarray(space.config_validity_checker(q))
    assert valid.shape == (400,) and valid.dtype == bool
    assert 0 < valid.sum() < 400  # random configurations: some collide, some do not
    a, b = q[valid][:8], q[valid][::-1][:8]
    edges = np.asarray(space.edge_validity_checker(a, b))
    assert edges.shape == (len(a),) and edges.dtype == bool
    dist = np.asarray(space.compute_distance(q, r))
    assert dist.shape == (400,)
    np.testing.assert_allclose(dist, np.sqrt(((q - r) ** 2) @ weights), rtol=1e-12)
    for i in range(len(a)):
        assert bool(space.config_validity_checker(q[i])) == valid[i]
        assert bool(space.edge_validity_checker(a[i], b[i])) == edges[i]
        assert float(space.compute_distance(q[i], r[i])) == pytest.approx(dist[i], rel=1e-12)
    # A zero-length edge at a valid configuration is valid.
    assert bool(space.edge_validity_checker(a[0], a[0]))


def test_an_object_without_edge_checks_is_not_a_planning_space():
    class NoEdges:
        dof = 2
        limits = np.array([[0.0, 1.0], [0.0, 1.0]])
        metric_weights = np.ones(2)

        def config_validity_checker(self, q):
            return True

        def compute_distance(self, a, b):
            return 0.0

    assert not isinstance(NoEdges(), PlanningSpace)


def test_plan_result_success_and_optional_fields():
    found = PlanResult(np.zeros((2, 3)), 1.5, nodes=4, edges=3, runtime_s=0.1)
    assert found.success and found.iterations is None and found.tree is None
    missing = PlanResult(None, None, nodes=10, edges=12, runtime_s=0.2, iterations=7)
    assert not missing.success and missing.iterations == 7
