"""Environment(env_idx): the obstacle spheres around the UR5e, in the base_link frame (metres).

Walls are grids of equal spheres: along each extent [lo, hi] of a wall the number of centres is
ceil(|hi - lo| / (2 r)) + 2, evenly spaced including both ends.
"""

from __future__ import annotations

import math

import numpy as np

ENV_IDS = (0, 1, 2, 3)

# Section 5.2.4's transition, joint angles in degrees (the spec's "numpy.rad2deg" means deg2rad).
CONF1_DEG = (80, -72, 101, -120, -90, -10)
CONF2_DEG = (20, -90, 90, -90, -90, -10)
# Start and goal of the planning examples per environment, degrees. Env 0 and 1: conf1 -> conf2.
# conf1 collides with the obstacles of env 2 and 3, which get queries of their own: in env 2 the
# arm swings across the wall at x = 0 (base 20 -> 140 deg, the straight motion hits the wall); in
# env 3 the gripper, pointing down, moves from 0.22 m above the first box to 0.22 m above the
# second (the straight motion hits a box).
QUERIES_DEG = {
    0: (CONF1_DEG, CONF2_DEG),
    1: (CONF1_DEG, CONF2_DEG),
    2: ((20, -90, 90, -90, -90, -10), (140, -90, 90, -90, -90, -10)),
    3: ((27, -73, 89, 73, 90, -63), (77, -75, 92, -108, -90, 167)),
}


def query(env_idx: int) -> tuple[np.ndarray, np.ndarray]:
    """Start and goal (6,) of the planning example of environment ``env_idx``, radians."""
    if env_idx not in QUERIES_DEG:
        raise ValueError(f"env_idx must be one of {sorted(QUERIES_DEG)}, got {env_idx!r}")
    start, goal = QUERIES_DEG[env_idx]
    return np.deg2rad(start), np.deg2rad(goal)


def wall_spheres(x, y, z, radius: float) -> np.ndarray:
    """Centres of a wall of spheres of ``radius``.

    Parameters
    ----------
    x, y, z : float or (lo, hi)
        Each coordinate is either fixed (a float) or an extent, metres.
    radius : float
        Obstacle sphere radius, metres.

    Returns
    -------
    ndarray, shape (M, 3)
        Grid of centres spanning every extent, both ends included.
    """
    axes = []
    for value in (x, y, z):
        if np.ndim(value) == 0:
            axes.append(np.array([float(value)]))
        else:
            lo, hi = value
            # Rounding keeps an exact multiple of 2r from gaining a centre by floating-point error.
            n = math.ceil(round(abs(hi - lo) / (2 * radius), 9)) + 2
            axes.append(np.linspace(lo, hi, n))
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], axis=1)


def open_box_spheres(centre_xy, size, missing: str, radius: float) -> np.ndarray:
    """Centres of a box standing on the floor: four walls and a top face, one wall left out.

    Parameters
    ----------
    centre_xy : (float, float)
        Box centre on the floor, metres.
    size : (float, float, float)
        dx, dy, dz, metres; the walls run from z = 0 to dz, the top face is at z = dz.
    missing : {"-x", "+x", "-y", "+y"}
        The wall left open.
    radius : float
        Obstacle sphere radius, metres.

    Returns
    -------
    ndarray, shape (M, 3)
        Centres without duplicates (neighbouring faces share their edge rows).
    """
    cx, cy = centre_xy
    dx, dy, dz = size
    xs, ys, zs = (cx - dx / 2, cx + dx / 2), (cy - dy / 2, cy + dy / 2), (0.0, dz)
    faces = {
        "-x": (xs[0], ys, zs),
        "+x": (xs[1], ys, zs),
        "-y": (xs, ys[0], zs),
        "+y": (xs, ys[1], zs),
        "top": (xs, ys, dz),
    }
    parts = [wall_spheres(*ext, radius) for name, ext in faces.items() if name != missing]
    return np.unique(np.round(np.concatenate(parts), 12), axis=0)


class Environment:
    """Obstacle spheres of one of the homework's environments.

    Parameters
    ----------
    env_idx : int
        0 (no obstacles), 1 (a wall at x = -0.17), 2 (a wall at x = 0) or 3 (two open boxes).

    Attributes
    ----------
    env_idx : int
    obstacles : ndarray, shape (M, 3)
        Obstacle sphere centres in the base_link frame, metres (M = 0 for env 0).
    radius : float
        Radius of every obstacle sphere, metres.
    """

    def __init__(self, env_idx: int = 1):
        if isinstance(env_idx, bool) or not isinstance(env_idx, (int, np.integer)):
            raise ValueError(f"env_idx must be one of {list(ENV_IDS)}, got {env_idx!r}")
        if env_idx not in ENV_IDS:
            raise ValueError(f"env_idx must be one of {list(ENV_IDS)}, got {env_idx}")
        self.env_idx = int(env_idx)
        if env_idx == 0:
            self.radius, self.obstacles = 0.05, np.zeros((0, 3))
        elif env_idx == 1:
            self.radius = 0.05
            self.obstacles = wall_spheres(-0.17, (-0.58, 0.0), (0.0, 0.45), self.radius)
        elif env_idx == 2:
            self.radius = 0.05
            self.obstacles = wall_spheres(0.0, (-0.65, -0.3), (0.0, 0.5), self.radius)
        else:
            self.radius = 0.025
            self.obstacles = np.concatenate(
                [
                    open_box_spheres((-0.3, -0.3), (0.15, 0.30, 0.15), "-x", self.radius),
                    open_box_spheres((0.0, -0.6), (0.3, 0.15, 0.15), "-y", self.radius),
                ]
            )

    @classmethod
    def from_spheres(cls, obstacles, radius: float) -> Environment:
        """An environment with the given obstacle centres (M, 3) [m] and ``radius`` [m]."""
        obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(obstacles)):
            raise ValueError("obstacles must be finite (M, 3) centres in metres")
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(f"radius must be a positive number of metres, got {radius!r}")
        env = cls.__new__(cls)
        env.env_idx, env.obstacles, env.radius = None, obstacles, float(radius)
        return env
