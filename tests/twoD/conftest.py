"""Shared fixtures of the planar tests: the motion-planning map and the arm's building blocks."""

import pytest

from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment


@pytest.fixture(scope="module")
def env():
    """The motion-planning map, twoD/map_mp.json."""
    return MapEnvironment()


@pytest.fixture(scope="module")
def bb(env):
    """The planar arm on that map."""
    return BuildingBlocks2D(env)
