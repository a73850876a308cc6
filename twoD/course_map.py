"""CourseMap: a map made by the course's own ``MapEnvironment``, read through its public
attributes.

The course's map class has only ``xlimit``, ``ylimit``, ``obstacles`` (closed polygons),
``obstacles_edges`` (shapely LineStrings) and, in the next homework, ``inspection_points``;
graders may build the map with it. ``as_map`` passes a map of this package through and wraps any
other in ``CourseMap``, which derives the rest from those attributes.
"""

from __future__ import annotations

import numpy as np

from twoD.environment import MapEnvironment

# The attributes of MapEnvironment that the package's geometry reads beyond the course's own.
OWN_ATTRIBUTES = ("revision", "obstacle_vertices", "obstacle_polygons", "contains_points")
# The course's MapEnvironment's attributes that a map must have to be read at all.
COURSE_ATTRIBUTES = ("xlimit", "ylimit", "obstacles")


class CourseMap:
    """A map made by the course's own ``MapEnvironment``, read through its public attributes.

    The course's map has ``xlimit``, ``ylimit``, ``obstacles`` (closed polygons),
    ``obstacles_edges`` (shapely LineStrings) and, for inspection, ``inspection_points``, but
    not this package's ``revision``, ``obstacle_vertices``, ``obstacle_polygons`` or
    ``contains_points``. Those are derived here from ``xlimit``, ``ylimit``, ``obstacles`` and
    ``inspection_points`` (``MapEnvironment.from_fields``: checked as a map file is) and derived
    again whenever the source's values change (``revision`` then increases), so building blocks
    made on the map notice new obstacles. ``obstacles_edges`` is not read: the course's class
    builds it from ``obstacles``, which it repeats edge by edge. Every other attribute
    (``obstacles``, ``obstacles_edges``, ``load_obstacles``, ...) is the source's own.

    Parameters
    ----------
    source : any object with ``xlimit``, ``ylimit`` and ``obstacles`` as the course's map has
        them; ``inspection_points`` optional.

    Raises
    ------
    ValueError
        When ``source`` lacks one of those attributes or a value is not a valid map's.
    """

    def __init__(self, source):
        missing = [name for name in COURSE_ATTRIBUTES if not hasattr(source, name)]
        if missing:
            raise ValueError(
                "env must be a MapEnvironment: a map with xlimit, ylimit, obstacles and "
                f"obstacles_edges; got {type(source).__name__} without {', '.join(missing)}"
            )
        self.source = source
        self._seen = None
        self._revision = 0
        self._sync()

    def _fields(self):
        s = self.source
        return s.xlimit, s.ylimit, s.obstacles, getattr(s, "inspection_points", ())

    def _sync(self) -> None:
        """Derive the map again when the source's limits, obstacles or points changed."""
        fields = self._fields()
        key = _fingerprint(fields)
        if key is not None and key == self._seen:
            return
        self._map = MapEnvironment.from_fields(*fields, where="env.")
        self._seen = key
        self._revision += 1

    @property
    def revision(self) -> int:
        """Increases whenever the source's map has changed since it was last read."""
        self._sync()
        return self._revision

    @property
    def obstacle_vertices(self) -> list:
        """(V_i, 2) vertex arrays of the obstacles, without the closing vertex."""
        self._sync()
        return self._map.obstacle_vertices

    @property
    def obstacle_polygons(self) -> list:
        """shapely Polygons of the obstacles."""
        self._sync()
        return self._map.obstacle_polygons

    @property
    def inspection_points(self) -> np.ndarray:
        """(P, 2) inspection points, map units ((0, 2) when the source has none)."""
        self._sync()
        return self._map.inspection_points

    def contains_points(self, points) -> np.ndarray:
        """``MapEnvironment.contains_points`` within the limits last read (``revision``)."""
        return self._map.contains_points(points)

    def __getattr__(self, name):
        if name.startswith("_") or name == "source":
            raise AttributeError(name)
        return getattr(self.source, name)


def _fingerprint(fields) -> tuple | None:
    """A value equal for equal map fields (xlimit, ylimit, obstacles, inspection points: their
    shapes and float bytes); None when one is not numeric, so that ``from_fields`` reports it."""
    xlimit, ylimit, obstacles, points = fields
    try:
        polygons = tuple(_array_key(p) for p in obstacles)
        return _array_key(xlimit), _array_key(ylimit), polygons, _array_key(points)
    except (TypeError, ValueError):
        return None


def _array_key(value) -> tuple:
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise ValueError("not numeric")
    return arr.shape, arr.dtype.str, arr.tobytes()


def as_map(env):
    """``env`` when it is a map of this package (or has all of its attributes), else the
    ``CourseMap`` view of the course's map ``env``; ValueError for anything else."""
    if all(hasattr(env, name) for name in (*COURSE_ATTRIBUTES, *OWN_ATTRIBUTES)):
        return env
    return CourseMap(env)
