"""What an end effector inspects: inspection points seen within a field of view, batch first.

An end effector at e (map units) with heading theta (radians) inspects the map's point p when

1. p is within the visibility distance: |p - e| <= vis_dist;
2. p is inside the field of view: the direction of p - e lies on the counterclockwise arc from
   theta - fov/2 to theta + fov/2, both ends included (``angles_in_range``);
3. p is not hidden: the segment from e to p crosses no obstacle edge, a crossing being a point
   where the interiors of the two segments meet and pass through each other (shapely's
   ``crosses``). Touching an edge at either end, passing through an obstacle vertex or running
   along an edge does not hide p, so points on an obstacle's boundary (where inspection points
   lie) are seen from outside it. An end within ``tol`` of the other segment's line counts as
   touching it.

A point at the end effector itself (p = e) is inspected. The next homework's
``get_inspected_points``, ``compute_angle_of_vector``, ``check_if_angle_in_range``,
``compute_union_of_points`` and ``compute_coverage`` of ``BuildingBlocks2D`` are thin calls of
the functions here.
"""

from __future__ import annotations

import numpy as np

from twoD import checks
from twoD.sampling import goal_biased_valid_sample

# Candidate (end effector, point) pairs tested against all obstacle edges at once: bounds the
# (pairs, edges) work arrays.
PAIR_CHUNK = 4096


def as_points(points, name: str = "points") -> np.ndarray:
    """``points`` as a finite float (M, 2) array: a list of [x, y], an (M, 2) array, or empty
    ([], an array of shape (0,) as the course's code builds it, or (0, 2))."""
    arr = np.asarray(points)
    if arr.size == 0:
        return np.zeros((0, 2))
    if arr.dtype.kind not in "iuf" or arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(
            f"{name} must be a list of [x, y] points (an (M, 2) array), got {points!r}"
        )
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite map coordinates, got {points!r}")
    return arr


def vector_angles(vec) -> np.ndarray:
    """Direction angles of vectors (..., 2), radians in [-pi, pi): the course's
    ``compute_angle_of_vector`` (arccos of the unit vector's x, negated when y <= 0, so that
    the direction (-1, 0) is -pi), computed as atan2 for accuracy. ValueError for a zero
    vector, which has no direction."""
    vec = np.asarray(vec, dtype=float)
    x, y = vec[..., 0], vec[..., 1]
    if np.any((x == 0) & (y == 0)):
        raise ValueError("a zero vector has no direction angle")
    angle = np.arctan2(y, x)
    return np.where((y == 0) & (x < 0), -np.pi, angle)


def angles_in_range(angle, start, end) -> np.ndarray:
    """True where ``angle`` lies on the counterclockwise arc from ``start`` to ``end`` (ends
    included), radians, broadcast together. For the course's field of view, [theta - fov/2,
    theta + fov/2] with each end wrapped to [-pi, pi], this is its ``check_if_angle_in_range``
    (plain start <= angle <= end, or the arc through pi when the ends wrapped)."""
    turn = 2 * np.pi
    offset = np.mod(np.asarray(angle, dtype=float) - start, turn)
    return offset <= np.mod(np.asarray(end, dtype=float) - start, turn)


def angle_of_vector(vec):
    """``vector_angles`` of one vector (2,) -> float, or of vectors (N, 2) -> (N,)."""
    single = np.ndim(vec) == 1
    angle = vector_angles(as_points([vec] if single else vec, "vec"))
    return float(angle[0]) if single else angle


def angle_in_range(angle, ee_range):
    """``angles_in_range`` of ``angle`` (radians, a number or (N,)) on ``ee_range`` = [start,
    end]: a bool for one angle, else (N,) bool."""
    start, end = checks.vector(ee_range, "ee_range", 2)
    angles = np.asarray(angle)
    if angles.dtype.kind not in "iuf" or not np.all(np.isfinite(angles)):
        raise ValueError(f"angle must be finite angles in radians, got {angle!r}")
    inside = angles_in_range(angles.astype(float), start, end)
    return bool(inside) if inside.ndim == 0 else inside


def polygon_edges(polygons) -> np.ndarray:
    """(E, 2, 2) edges [a, b] of polygons given as (V_i, 2) vertex arrays (not closed)."""
    edges = [np.stack([p, np.roll(p, -1, axis=0)], axis=1) for p in map(np.asarray, polygons)]
    return np.concatenate(edges) if edges else np.zeros((0, 2, 2))


def crossings(a: np.ndarray, b: np.ndarray, edges: np.ndarray, tol: float) -> np.ndarray:
    """(M, 2) segments a -> b (non-degenerate), (E, 2, 2) edges -> (M,) True where a segment
    crosses an edge: each segment's ends lie strictly (by more than ``tol``) on opposite sides
    of the other's line."""
    hit = np.zeros(len(a), dtype=bool)
    if not len(edges):
        return hit
    c, d = edges[None, :, 0], edges[None, :, 1]
    a, b = a[:, None], b[:, None]

    def sides(p, q, r, s):
        """Signed distances of r and s from the line p -> q."""
        u = q - p
        length = np.hypot(u[..., 0], u[..., 1])
        cross_r = u[..., 0] * (r - p)[..., 1] - u[..., 1] * (r - p)[..., 0]
        cross_s = u[..., 0] * (s - p)[..., 1] - u[..., 1] * (s - p)[..., 0]
        return cross_r / length, cross_s / length

    def apart(s1, s2):
        return ((s1 > tol) & (s2 < -tol)) | ((s1 < -tol) & (s2 > tol))

    return np.any(apart(*sides(c, d, a, b)) & apart(*sides(a, b, c, d)), axis=1)


def inspected(ee_pos, view_start, view_end, points, edges, vis_dist: float, tol: float = 0.0):
    """Which points each end effector inspects (the module docstring's three conditions).

    Parameters
    ----------
    ee_pos : (N, 2) end-effector positions, map units.
    view_start, view_end : (N,) ends of each field of view, radians: the counterclockwise arc
        from heading - fov/2 to heading + fov/2 (``angles_in_range``).
    points : (P, 2) inspection points, map units.
    edges : (E, 2, 2) obstacle edges (``polygon_edges``), map units.
    vis_dist : visibility distance, map units.
    tol : an end of a segment within ``tol`` map units of the other's line touches it.

    Returns
    -------
    (N, P) bool
        Row i: the points inspected from ee_pos[i].
    """
    ee_pos = np.asarray(ee_pos, dtype=float).reshape(-1, 2)
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    rel = points[None, :, :] - ee_pos[:, None, :]
    dist = np.hypot(rel[..., 0], rel[..., 1])
    seen = dist <= vis_dist
    away = seen & (dist > 0)
    start = np.asarray(view_start, dtype=float).reshape(-1, 1)
    end = np.asarray(view_end, dtype=float).reshape(-1, 1)
    angles = np.zeros_like(dist)
    angles[away] = vector_angles(rel[away])
    seen &= ~away | angles_in_range(angles, start, end)
    rows, cols = np.nonzero(seen & (dist > 0))
    for lo in range(0, len(rows), PAIR_CHUNK):
        r, c = rows[lo : lo + PAIR_CHUNK], cols[lo : lo + PAIR_CHUNK]
        hidden = crossings(ee_pos[r], points[c], edges, tol)
        seen[r[hidden], c[hidden]] = False
    return seen


def inspected_mask(bb, config) -> np.ndarray:
    """Which of the map's inspection points (``bb.env.inspection_points``, (P, 2)) the planar
    arm ``bb`` (``BuildingBlocks2D``) inspects: (4,) -> (P,) bool; (N, 4) -> (N, P).

    The end effector is the last row of ``bb.compute_forward_kinematics``; its view is the arc
    from ``compute_link_angle(heading, -ee_fov / 2)`` to ``compute_link_angle(heading,
    ee_fov / 2)``, heading = ``compute_ee_angle`` (the course's range), out to ``vis_dist``;
    hidden points are those behind an edge of ``env.obstacle_vertices`` (``inspected``).
    """
    batch, single = checks.configurations(config, bb.dof, "config")
    heading = np.atleast_1d(bb.compute_ee_angle(batch))
    mask = inspected(
        bb.compute_forward_kinematics(batch)[:, -1],
        bb.compute_link_angle(heading, -bb.ee_fov / 2),
        bb.compute_link_angle(heading, bb.ee_fov / 2),
        bb.env.inspection_points,
        polygon_edges(bb.env.obstacle_vertices),
        bb.vis_dist,
        bb.tol,
    )
    return mask[0] if single else mask


def inspected_points(bb, config):
    """The inspection points ``bb`` inspects (``inspected_mask``), in the map's order:
    (4,) -> (M, 2) array, M >= 0; (N, 4) -> a list of N such arrays."""
    points = bb.env.inspection_points
    mask = inspected_mask(bb, config)
    return points[mask] if mask.ndim == 1 else [points[row] for row in mask]


def union_of_points(points1, points2) -> np.ndarray:
    """The set union of two point sets (each as ``as_points`` takes it): the distinct rows of
    both, (K, 2), sorted by x then y."""
    both = np.concatenate([as_points(points1, "points1"), as_points(points2, "points2")])
    return np.unique(both, axis=0)


def coverage(inspected_points, all_points) -> float:
    """Share of ``all_points`` (P, 2), P >= 1, among ``inspected_points`` (rows of
    ``all_points``; repeated rows count once), in [0, 1].

    Raises
    ------
    ValueError
        When the map has no inspection points, or a row of ``inspected_points`` is not one of
        them.
    """
    all_points = as_points(all_points, "inspection_points")
    if not len(all_points):
        raise ValueError("the map has no inspection points: coverage needs some (task 'ip')")
    got = as_points(inspected_points, "inspected_points")
    match = np.all(got[:, None, :] == all_points[None, :, :], axis=2)
    foreign = ~match.any(axis=1)
    if foreign.any():
        x, y = got[np.argmax(foreign)]
        raise ValueError(
            f"inspected point ({x:g}, {y:g}) is not one of the map's inspection points"
        )
    return float(np.count_nonzero(match.any(axis=0)) / len(all_points))


class InspectionBlocks:
    """The next homework's blocks of ``BuildingBlocks2D`` (which inherits them): sampling with a
    goal bias, and what the end effector inspects; thin calls of the functions above. They
    read the arm's ``env``, ``dof``, ``limits``, ``rng`` and ``config_validity_checker``."""

    def sample_random_config(self, goal_prob, goal) -> np.ndarray:
        """``goal`` (4,) with probability ``goal_prob``, else a valid configuration uniform within
        ``limits``, radians, from ``rng`` (``twoD.sampling.goal_biased_valid_sample``)."""
        goal_prob = checks.probability(goal_prob, "goal_prob")
        q = checks.vector(goal, "goal", self.dof)
        return goal_biased_valid_sample(
            self.rng, self.limits, goal_prob, q, self.config_validity_checker
        )

    def inspected_mask(self, config) -> np.ndarray:
        """Which of ``env.inspection_points`` (P) the end effector inspects: (4,) -> (P,) bool,
        (N, 4) -> (N, P) (``twoD.inspected_mask``)."""
        return inspected_mask(self, config)

    def get_inspected_points(self, config):
        """The inspection points the end effector inspects, in the map's order: (4,) -> (M, 2);
        (N, 4) -> a list of N such arrays (``twoD.inspected_points``)."""
        return inspected_points(self, config)

    def compute_angle_of_vector(self, vec):
        """Direction of a vector (2,) -> float, or (N, 2) -> (N,), radians in [-pi, pi)."""
        return angle_of_vector(vec)

    def check_if_angle_in_range(self, angle, ee_range):
        """Whether ``angle`` (radians; a number or (N,)) is on the field of view ``ee_range`` =
        [start, end], the counterclockwise arc from start to end (ends included)."""
        return angle_in_range(angle, ee_range)

    def compute_union_of_points(self, points1, points2) -> np.ndarray:
        """The distinct rows of two sets of points ((M, 2) or lists, may be empty), sorted."""
        return union_of_points(points1, points2)

    def compute_coverage(self, inspected_points) -> float:
        """Share of ``env.inspection_points`` among ``inspected_points``, in [0, 1]."""
        return coverage(inspected_points, self.env.inspection_points)
