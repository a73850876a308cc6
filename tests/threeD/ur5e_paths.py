"""UR5e paths re-checked at a five times finer step than the planners': shared by the planning
tests and the command-line tests."""

import numpy as np

from threeD.building_blocks import BuildingBlocks3D

# Section 5.2.4 of the spec, degrees -> radians.
CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])
RESOLUTION = 0.1  # radians, the planners' local-planner step


def blocks(env_idx, **kwargs):
    return BuildingBlocks3D.for_env(env_idx, **kwargs)


def first_colliding_segment(path, env_idx):
    """Index of the first segment of ``path`` with a colliding configuration at a step of
    RESOLUTION / 5, or None when every configuration along the path is collision free."""
    fine = blocks(env_idx, resolution=RESOLUTION / 5)
    for i, (a, b) in enumerate(zip(path[:-1], path[1:], strict=True)):
        configs = fine.local_planner_configs(a, b)
        # The finer check really is finer: consecutive configurations at most resolution / 5 apart.
        assert np.all(np.linalg.norm(np.diff(configs, axis=0), axis=1) <= RESOLUTION / 5 + 1e-12)
        if np.any(fine.is_in_collision(configs)):
            return i
    return None


def assert_valid_path(path, env_idx, start, goal):
    assert path is not None
    path = np.asarray(path, dtype=float)
    assert path.ndim == 2 and path.shape[1] == 6 and len(path) >= 2
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_array_equal(path[-1], goal)
    assert first_colliding_segment(path, env_idx) is None
