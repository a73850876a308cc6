"""Environment(env_idx): the obstacle spheres around the UR5e, in the base_link frame (metres).

Walls are grids of equal spheres: along each extent [lo, hi] of a wall the number of centres is
ceil(|hi - lo| / (2 r)) + 2, evenly spaced including both ends, evaluated in plain floating point
exactly as the course's code does (its environment is the reference).
"""

from __future__ import annotations

if not __package__:  # imported as a plain module from inside threeD/, as the course's templates do
    import _flat

    _flat.adopt(__name__)

import math
import warnings

import numpy as np

from twoD import checks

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


# The most obstacle spheres of one environment, and so of one wall (the homework's have at most
# 278; a million centres are 24 MB): a wall or box metres wide of centimetre spheres is refused
# before any centre is made.
MAX_OBSTACLE_SPHERES = 1_000_000

BOX_FACES = ("-x", "+x", "-y", "+y", "top")
# Other names of the same faces in ``box``'s skip list.
FACE_ALIASES = {"x": "+x", "y": "+y", "z": "top", "+z": "top"}


class Environment:
    """Obstacle spheres of one of the homework's environments, built as the course builds them.

    Walls are grids of equal spheres (``wall_x_const`` and its siblings); ``box`` puts up an
    open box. The arithmetic is the course's, in plain floating point: where two faces share an
    edge their centres are kept twice, and floating-point error gives some extents one more row
    than the exact count (env 3: 278 centres, 224 distinct).

    Parameters
    ----------
    env_idx : int
        1 (a wall at x = -0.17), 2 (a wall at x = 0), 3 (two open boxes); 0 and any other integer
        have no obstacles (an index other than 0..3 is warned about).

    Attributes
    ----------
    env_idx : int
    obstacles : ndarray, shape (M, 3)
        Obstacle sphere centres in the base_link frame, metres (M = 0 without obstacles).
    radius : float
        Radius of every obstacle sphere, metres.

    Raises
    ------
    ValueError
        If ``env_idx`` is not an integer (a bool is not).
    """

    def __init__(self, env_idx: int = 1):
        env_idx = checks.integer(
            env_idx,
            "env_idx",
            expected=f"an integer, one of {list(ENV_IDS)} (any other integer has no obstacles)",
        )
        if env_idx not in ENV_IDS:
            warnings.warn(
                f"env_idx {env_idx} is none of the homework's environments {list(ENV_IDS)}; "
                "only 1, 2 and 3 have obstacles, so this one has none",
                stacklevel=2,
            )
        self.env_idx = int(env_idx)
        self.radius = 0.025 if env_idx == 3 else 0.05
        obstacles: list = []
        if env_idx == 1:
            obstacles += self.wall_x_const(-0.17, -0.58, 0, 0, 0.45)
        elif env_idx == 2:
            obstacles += self.wall_x_const(0, -0.65, -0.3, 0, 0.5)
        elif env_idx == 3:
            self.box(-0.3, -0.3, 0.15, 0.30, 0.15, obstacles, skip=["-x"])
            self.box(0.0, -0.6, 0.3, 0.15, 0.15, obstacles, skip=["-y"])
        self.obstacles = np.array(obstacles, dtype=float).reshape(-1, 3)

    # --- the course's wall builders (their names and argument order) ----------------------------

    def sphere_num(self, min_coord: float, max_coord: float) -> int:
        """Centres along an extent [min_coord, max_coord] [m]: ceil(|max - min| / (2 r)) + 2."""
        return int(np.ceil(abs(max_coord - min_coord) / (self.radius * 2)) + 2)

    def _axis(self, lo: float, hi: float) -> np.ndarray:
        return np.linspace(lo, hi, self.sphere_num(lo, hi))

    def _grid(self, const, a_min, a_max, b_min, b_max) -> tuple[np.ndarray, np.ndarray]:
        """The two axes of a wall's grid, after checking its size (``_wall_size``)."""
        self._wall_size(const, a_min, a_max, b_min, b_max)
        return self._axis(a_min, a_max), self._axis(b_min, b_max)

    def _wall_count(self, const, a_min, a_max, b_min, b_max) -> float:
        """Number of centres of a wall over extents [a_min, a_max] x [b_min, b_max] [m] (finite
        numbers), computed without building it."""
        for c in (const, a_min, a_max, b_min, b_max):
            checks.number(c, "a wall coordinate", "a finite number of metres")
        return self._count(a_min, a_max) * self._count(b_min, b_max)

    def _wall_size(self, const, a_min, a_max, b_min, b_max) -> int:
        """``_wall_count``; ValueError over ``MAX_OBSTACLE_SPHERES``."""
        count = self._wall_count(const, a_min, a_max, b_min, b_max)
        if count > MAX_OBSTACLE_SPHERES:
            raise ValueError(
                f"a wall over [{a_min:g}, {a_max:g}] x [{b_min:g}, {b_max:g}] m of spheres of "
                f"radius {self.radius:g} m would hold {count:.3g} spheres; at most "
                f"{MAX_OBSTACLE_SPHERES:,} in an environment"
            )
        return int(count)

    def _count(self, lo: float, hi: float) -> float:
        """``sphere_num`` as a number, without building anything (it may be astronomically big,
        or infinite for extents beyond float range)."""
        steps = abs(hi - lo) / (self.radius * 2)
        return math.ceil(steps) + 2 if math.isfinite(steps) else math.inf

    def wall_x_const(self, x_const, y_min, y_max, z_min, z_max) -> list:
        """Centres [x, y, z] of a wall at x = x_const over y and z extents [m]; y outer, z inner.

        A wall of more than ``MAX_OBSTACLE_SPHERES`` centres is a ValueError."""
        ys, zs = self._grid(x_const, y_min, y_max, z_min, z_max)
        return [[x_const, y, z] for y in ys for z in zs]

    def wall_y_const(self, y_const, x_min, x_max, z_min, z_max) -> list:
        """Centres [x, y, z] of a wall at y = y_const over x and z extents [m]; x outer, z inner.

        A wall of more than ``MAX_OBSTACLE_SPHERES`` centres is a ValueError."""
        xs, zs = self._grid(y_const, x_min, x_max, z_min, z_max)
        return [[x, y_const, z] for x in xs for z in zs]

    def wall_z_const(self, z_const, x_min, x_max, y_min, y_max) -> list:
        """Centres [x, y, z] of a face at z = z_const over x and y extents [m]; x outer, y inner.

        A face of more than ``MAX_OBSTACLE_SPHERES`` centres is a ValueError."""
        xs, ys = self._grid(z_const, x_min, x_max, y_min, y_max)
        return [[x, y, z_const] for x in xs for y in ys]

    def box(self, x, y, dx, dy, dz, obstacles: list, skip=()) -> None:
        """Append to the list ``obstacles`` the faces of a box standing on the floor.

        The box is centred at (x, y) with sizes dx, dy, dz [m]: walls '-x' and '+x' at x -+ dx/2
        spanning y -+ dy/2, walls '-y' and '+y' likewise, all from z = 0 to dz, and the 'top'
        face at z = dz, in that order; the faces named in ``skip`` are left out ('x', 'y', 'z'
        and '+z' are other names of '+x', '+y' and 'top').
        """
        skip = {FACE_ALIASES.get(name, name) for name in skip}
        unknown = skip - set(BOX_FACES)
        if unknown:
            raise ValueError(f"skip must name faces among {list(BOX_FACES)}, got {sorted(unknown)}")
        x, y, dx, dy, dz = (
            checks.number(v, name, "a finite number of metres")
            for v, name in zip((x, y, dx, dy, dz), ("x", "y", "dx", "dy", "dz"), strict=True)
        )
        extents = {  # the walls' arguments, checked before any is built
            "-x": (x - dx / 2, y - dy / 2, y + dy / 2, 0, dz),
            "+x": (x + dx / 2, y - dy / 2, y + dy / 2, 0, dz),
            "-y": (y - dy / 2, x - dx / 2, x + dx / 2, 0, dz),
            "+y": (y + dy / 2, x - dx / 2, x + dx / 2, 0, dz),
            "top": (dz, x - dx / 2, x + dx / 2, y - dy / 2, y + dy / 2),
        }
        total = sum(self._wall_count(*extents[name]) for name in BOX_FACES if name not in skip)
        if len(obstacles) + total > MAX_OBSTACLE_SPHERES:
            raise ValueError(
                f"a box of {dx:g} x {dy:g} x {dz:g} m of spheres of radius {self.radius:g} m "
                f"would make {len(obstacles) + total:.3g} obstacle spheres; at most "
                f"{MAX_OBSTACLE_SPHERES:,} in an environment"
            )
        faces = {
            "-x": lambda: self.wall_x_const(x - dx / 2, y - dy / 2, y + dy / 2, 0, dz),
            "+x": lambda: self.wall_x_const(x + dx / 2, y - dy / 2, y + dy / 2, 0, dz),
            "-y": lambda: self.wall_y_const(y - dy / 2, x - dx / 2, x + dx / 2, 0, dz),
            "+y": lambda: self.wall_y_const(y + dy / 2, x - dx / 2, x + dx / 2, 0, dz),
            "top": lambda: self.wall_z_const(dz, x - dx / 2, x + dx / 2, y - dy / 2, y + dy / 2),
        }
        for name in BOX_FACES:
            if name not in skip:
                obstacles += faces[name]()

    @classmethod
    def from_spheres(cls, obstacles, radius: float) -> Environment:
        """An environment with the given obstacle centres [m], one (3,) or (M, 3) with M at most
        ``MAX_OBSTACLE_SPHERES``, and ``radius`` [m], a positive number.

        Raises
        ------
        ValueError
            Naming the centres' shape or the radius given, when they are not of that kind.
        """
        expected = "centres [x, y, z] in metres, of shape (3,) or (M, 3)"
        obstacles = checks.reals(obstacles, "obstacles", expected)
        if obstacles.shape == (3,) or obstacles.size == 0:
            obstacles = obstacles.reshape(-1, 3)
        if obstacles.ndim != 2 or obstacles.shape[1] != 3:
            raise ValueError(f"obstacles must be {expected}, got shape {obstacles.shape}")
        if len(obstacles) > MAX_OBSTACLE_SPHERES:
            raise ValueError(
                f"obstacles holds {len(obstacles):,} centres; at most {MAX_OBSTACLE_SPHERES:,} "
                "obstacle spheres in an environment"
            )
        radius = checks.positive(radius, "radius", "a positive number of metres")
        env = cls.__new__(cls)
        env.env_idx, env.obstacles, env.radius = None, obstacles, float(radius)
        return env
