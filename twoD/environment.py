"""MapEnvironment: a planar map from JSON (bounds, obstacles, start/goal, inspection points).

Map files are JSON objects with upper-case keys::

    WIDTH, HEIGHT         map size in map units, whole numbers; valid points satisfy
                          0 <= x <= WIDTH - 1, 0 <= y <= HEIGHT - 1
    OBSTACLES             list of polygons, each a list of [x, y] vertices (open or closed)
    START, GOAL           optional configurations (C-space, radians); the course's maps have none
    INSPECTION_POINTS     list of [x, y] workspace points; optional, required by task "ip"

Other keys (for example the tethered robot's BASE and L) are kept in ``MapEnvironment.data`` and
can be checked with the validators below, so every map goes through the same checks.

A map made by the course's own ``MapEnvironment`` is read through ``twoD.course_map``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import LineString

from twoD import checks

HERE = Path(__file__).resolve().parent


# Largest map file read (bytes): a map is a few kilobytes; this refuses a device or a huge file.
MAX_MAP_BYTES = 2**20
# Most obstacles and obstacle vertices of a map (the course's maps have a handful; every
# validity check works through every obstacle edge, so 1,000 triangles already make a check of
# 20,000 configurations take seconds).
MAX_OBSTACLES = 1_000
MAX_OBSTACLE_VERTICES = 10_000
# Most digits of a whole number in a map (Python refuses to read more than 4,300; a map's
# numbers have a few).
MAX_DIGITS = 300
# Largest WIDTH and HEIGHT (map units): whole numbers far below float's exact-integer range.
MAX_MAP_SIZE = 1e9
# The course's task names: motion planning, inspection planning.
TASKS = ("mp", "ip")


def read_json(path: str | Path) -> dict:
    """Parse the JSON object in ``path``.

    Raises FileNotFoundError naming the path when it does not exist, and ValueError when it is
    not a regular file (a folder, a device such as /dev/zero), is larger than MAX_MAP_BYTES, is
    not UTF-8 JSON (with line and column), is nested too deeply, gives a key twice in one object,
    or is not an object.
    """
    path = Path(path)
    if not path.exists():
        if path.is_symlink():
            raise FileNotFoundError(f"map file not found: {path} is a broken link or a link loop")
        raise FileNotFoundError(f"map file not found: {path}")
    if not path.is_file():
        raise ValueError(f"{path} is not a regular file; expected a JSON map")
    size = path.stat().st_size
    if size > MAX_MAP_BYTES:
        raise ValueError(f"{path} has {size:,} bytes; a map file has at most {MAX_MAP_BYTES:,}")
    try:
        data = json.loads(
            path.read_text(encoding="utf-8"), object_pairs_hook=_unique_keys, parse_int=_whole
        )
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"{path}: invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not UTF-8 text; expected a JSON map") from None
    except RecursionError:
        raise ValueError(f"{path}: JSON nested too deeply to be a map") from None
    except ValueError as exc:  # a key given twice (_unique_keys)
        raise ValueError(f"{path}: {exc}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object with keys WIDTH, HEIGHT, OBSTACLES")
    return data


def _unique_keys(pairs: list) -> dict:
    """A JSON object's pairs as a dict; ValueError on a key given twice (which would else
    silently keep the last value)."""
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {checks.shown(key)} appears twice in one JSON object")
        out[key] = value
    return out


class Digits(str):
    """A whole number of a map too long to be read as one (``MAX_DIGITS``): kept as its text,
    which no check takes for a number, so the key that holds it is named in the error."""

    def __repr__(self) -> str:
        return str(self)


def _whole(text: str) -> int | Digits:
    """A JSON integer as an int, or as ``Digits`` when it has more than ``MAX_DIGITS`` digits."""
    return int(text) if len(text) <= MAX_DIGITS else Digits(text)


def as_number(value, name: str, positive: bool = False) -> float:
    """``value`` as a finite float (strictly positive if asked); ValueError naming ``name``."""
    out = checks.number(value, name)
    if positive and out <= 0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return out


# A map's points and configurations: finite float vectors (``twoD.checks.vector``).
as_vector = checks.vector


def as_points(value, name: str) -> np.ndarray:
    """``value`` as an (N, 2) array of finite points (N may be 0); ValueError naming ``name``."""
    if not isinstance(value, list):
        raise ValueError(f"{name} must be a list of [x, y] points, got {checks.shown(value)}")
    if not value:
        return np.zeros((0, 2))
    return np.array([as_vector(p, f"{name}[{i}]", 2) for i, p in enumerate(value)])


def as_polygon(value, name: str) -> np.ndarray:
    """``value`` as a simple polygon: (V, 2) vertices, V >= 3, closing vertex dropped.

    Repeated consecutive vertices are dropped. Raises ValueError naming ``name`` when fewer than 3
    vertices remain or the boundary intersects itself.
    """
    pts = as_points(value, name)
    # Repeated consecutive vertices (the closing one included) add nothing but zero-length
    # edges, which have no direction; drop them.
    if len(pts) >= 2:
        keep = np.any(pts != np.roll(pts, 1, axis=0), axis=1)
        keep[0] = True
        pts = pts[keep]
        if len(pts) >= 2 and np.array_equal(pts[0], pts[-1]):
            pts = pts[:-1]
    if len(pts) < 3:
        raise ValueError(f"{name} has {len(pts)} vertices; a polygon needs at least 3")
    poly = shapely.Polygon(pts)
    if not poly.is_valid or poly.area <= 0:
        reason = shapely.is_valid_reason(poly)
        raise ValueError(f"{name} is not a simple polygon ({reason})")
    return pts


class MapEnvironment:
    """A planar map read from JSON.

    Parameters
    ----------
    json_file : str or Path
        The map, a path taken relative to the working directory (default: ``map_mp.json``
        beside this module).
    task : {"mp", "ip"}
        The course's task: motion planning, or inspection planning, whose map must have
        INSPECTION_POINTS (with "mp" they are loaded too when the map has them).
    dof : int
        Length of the START and GOAL configurations (4 for the arm, 2 for a point robot).

    Attributes
    ----------
    xlimit, ylimit : list of two ints, the valid range of x and y in map units, [0, WIDTH - 1]
        and [0, HEIGHT - 1] (the course's visualizer sizes an image by them).
    obstacles : list of closed polygons, each a list of [x, y] vertices (map units) whose last
        vertex repeats the first, as the course's code keeps them.
    obstacles_edges : list, per obstacle, of one shapely ``LineString`` per polygon edge.
    obstacle_vertices : list of (V_i, 2) arrays, the same polygons without the repeated vertex;
        the geometry of ``twoD`` works on these.
    obstacle_polygons : list of shapely Polygons of the same obstacles.
    revision : int, incremented by every ``load_obstacles``, so that building blocks made on
        this map notice new obstacles.
    start, goal : (dof,) arrays in radians, or None when the map has none.
    inspection_points : (P, 2) array of workspace points (P may be 0; P >= 1 for task "ip").
    task : the task given.
    data : the parsed JSON object, for keys this class does not interpret.
    """

    def __init__(
        self, json_file: str | Path = HERE / "map_mp.json", task: str = "mp", dof: int = 4
    ):
        if not isinstance(json_file, (str, os.PathLike)):
            raise ValueError(
                f"json_file must be a path to a JSON map, got {checks.shown(json_file)}"
            )
        if not isinstance(task, str) or task not in TASKS:
            raise ValueError(
                f"task must be 'mp' (motion planning) or 'ip' (inspection planning), got {task!r}"
            )
        self.task = task
        self.path = Path(json_file)
        data = read_json(self.path)
        self.data = data
        where = str(self.path)

        for key in ("WIDTH", "HEIGHT", "OBSTACLES"):
            if key not in data:
                raise ValueError(f"{where}: missing key {key}")
        width = as_number(data["WIDTH"], f"{where}: WIDTH", positive=True)
        height = as_number(data["HEIGHT"], f"{where}: HEIGHT", positive=True)
        if width <= 1 or height <= 1:
            raise ValueError(f"{where}: WIDTH and HEIGHT must exceed 1, got {width}, {height}")
        if max(width, height) > MAX_MAP_SIZE:
            raise ValueError(
                f"{where}: WIDTH and HEIGHT must be at most {MAX_MAP_SIZE:g} map units, got "
                f"{width:g}, {height:g}"
            )
        for key, value in (("WIDTH", width), ("HEIGHT", height)):
            if not value.is_integer():
                raise ValueError(f"{where}: {key} must be a whole number of map units, got {value}")
        self.xlimit = [0, int(width) - 1]
        self.ylimit = [0, int(height) - 1]
        self.revision = 0
        if not isinstance(data["OBSTACLES"], list):
            raise ValueError(f"{where}: OBSTACLES must be a list of polygons")
        self.load_obstacles(data["OBSTACLES"], where=f"{where}: ")

        self.start = self._optional_vector("START", dof)
        self.goal = self._optional_vector("GOAL", dof)
        if task == "ip" and not data.get("INSPECTION_POINTS"):
            raise ValueError(f"{where}: task 'ip' needs a non-empty list INSPECTION_POINTS")
        raw = data.get("INSPECTION_POINTS", [])
        self.inspection_points = as_points(raw, f"{where}: INSPECTION_POINTS")

    def load_obstacles(self, obstacles, where: str = "") -> None:
        """(Re)load the obstacles: a list of polygons, each a list of [x, y] (open or closed).

        Every polygon is checked (``as_polygon``) and must lie inside the map bounds; on any
        error nothing changes. Sets ``obstacles`` (closed lists), ``obstacles_edges``,
        ``obstacle_vertices`` and ``obstacle_polygons``, and increments ``revision``.

        Raises
        ------
        ValueError
            Naming the obstacle and its vertex outside the limits, or what is wrong with it.
        """
        if not isinstance(obstacles, (list, tuple)):
            raise ValueError(
                f"{where}OBSTACLES must be a list of polygons, got {checks.shown(obstacles)}"
            )
        if len(obstacles) > MAX_OBSTACLES:
            raise ValueError(
                f"{where}OBSTACLES has {len(obstacles):,} obstacles; a map has at most "
                f"{MAX_OBSTACLES:,}"
            )
        vertices = sum(len(raw) if isinstance(raw, (list, tuple)) else 0 for raw in obstacles)
        if vertices > MAX_OBSTACLE_VERTICES:
            raise ValueError(
                f"{where}OBSTACLES has {vertices:,} vertices in all; a map has at most "
                f"{MAX_OBSTACLE_VERTICES:,}"
            )
        polygons = []
        for i, raw in enumerate(obstacles):
            name = f"{where}OBSTACLES[{i}]"
            poly = as_polygon(raw, name)
            outside = ~self.contains_points(poly)
            if outside.any():
                x, y = poly[np.argmax(outside)]
                raise ValueError(
                    f"{name} has vertex ({x:g}, {y:g}) outside the map "
                    f"[0, {self.xlimit[1]}] x [0, {self.ylimit[1]}]"
                )
            polygons.append(poly)
        self.obstacle_vertices = polygons
        self.obstacles = [[*poly.tolist(), poly[0].tolist()] for poly in polygons]
        self.obstacles_edges = [
            [LineString([a, b]) for a, b in zip(closed[:-1], closed[1:], strict=True)]
            for closed in self.obstacles
        ]
        self.obstacle_polygons = [shapely.Polygon(p) for p in polygons]
        self.revision += 1

    def _optional_vector(self, key: str, length: int) -> np.ndarray | None:
        if key not in self.data:
            return None
        return as_vector(self.data[key], f"{self.path}: {key}", length)

    def contains_points(self, points: np.ndarray) -> np.ndarray:
        """True where points, shape (..., 2), lie inside the map bounds (boundary included).

        A float array is taken as it is (NaN lies nowhere); anything else must be numbers
        (``checks.reals``)."""
        if not (isinstance(points, np.ndarray) and points.dtype.kind == "f"):
            points = checks.reals(points, "points", "[x, y] map coordinates (numbers)")
        if points.ndim == 0 or points.shape[-1] != 2:
            raise ValueError(f"points must be of shape (..., 2), got shape {points.shape}")
        x, y = points[..., 0], points[..., 1]
        return (
            (x >= self.xlimit[0])
            & (x <= self.xlimit[1])
            & (y >= self.ylimit[0])
            & (y <= self.ylimit[1])
        )

    @classmethod
    def from_fields(cls, xlimit, ylimit, obstacles, inspection_points=(), where: str = ""):
        """A map from its fields instead of a file, checked as a file's are.

        ``xlimit``, ``ylimit``: [low, high] of x and y, map units (low < high); ``obstacles``:
        polygons as ``load_obstacles`` takes them; ``inspection_points``: [x, y] points. The
        map has no START, GOAL, path or other keys; its task is "ip" when it has inspection
        points. ``where`` prefixes the error messages.
        """
        env = cls.__new__(cls)
        env.path, env.data, env.start, env.goal = None, {}, None, None
        env.xlimit = _limit(xlimit, f"{where}xlimit")
        env.ylimit = _limit(ylimit, f"{where}ylimit")
        env.revision = 0
        env.load_obstacles(_as_list(obstacles, f"{where}obstacles"), where=where)
        points = _as_list(inspection_points, f"{where}inspection_points")
        env.inspection_points = as_points(points, f"{where}inspection_points")
        env.task = "ip" if len(env.inspection_points) else "mp"
        return env


def _as_list(value, name: str) -> list:
    """A list or tuple (an array: its rows) as a list; ValueError naming ``name`` otherwise."""
    if isinstance(value, np.ndarray):
        value = [row.tolist() if isinstance(row, np.ndarray) else row for row in value]
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"{name} must be a list, got {value!r}")
    return [v.tolist() if isinstance(v, np.ndarray) else v for v in value]


def _limit(value, name: str) -> list:
    """[low, high] of a map's coordinate: two finite numbers, low < high (ints stay ints)."""
    pair = as_vector(value, name, 2)
    if not pair[0] < pair[1]:
        raise ValueError(f"{name} must be [low, high] with low < high, got {value!r}")
    return [int(v) if isinstance(v, (int, np.integer)) else float(v) for v in value]
