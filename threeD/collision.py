"""Exact batch collision checking of the UR5e sphere model against itself, the floor and obstacles.

The rules (every sphere of the arm is checked; two spheres collide when their centres are closer
than the sum of their radii): the link pairs it is given (the building blocks give the nine that
can touch), every link but the shoulder against the floor z = 0, every link against every
obstacle sphere. The checker answers exactly by these rules; cheap exact bounds only decide which
sphere pairs need comparing. ``SphereCollisionChecker.clearances`` gives the same verdicts with
lower bounds of every gap, the clearances of the certified edges (``threeD.edge_checks``).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from scipy.spatial import cKDTree

from threeD.environment import Environment
from threeD.kinematics import Transform
from twoD import checks


def spheres_overlap(a, radius_a, b, radius_b) -> np.ndarray:
    """Whether spheres intersect: centre distance strictly below the sum of the radii.

    Parameters
    ----------
    a, b : array_like, shape (..., 3)
        Sphere centres, metres; broadcast against each other.
    radius_a, radius_b : array_like
        Radii, metres; broadcast against the centres' leading shape.

    Returns
    -------
    ndarray of bool, the broadcast leading shape
        True where the spheres intersect. Spheres that only touch (distance equal to the sum of
        radii) do not intersect. Squared distances are compared, so no square root is taken.
    """
    diff = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    reach = np.asarray(radius_a, dtype=float) + np.asarray(radius_b, dtype=float)
    return squared_norm(diff, axis=-1) < reach * reach


def squared_norm(v: np.ndarray, axis: int) -> np.ndarray:
    """x^2 + y^2 + z^2 of 3-vectors along ``axis``, summed in that order everywhere."""
    x, y, z = np.moveaxis(v, axis, 0)
    return x * x + y * y + z * z


def dot3(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Dot product of 3-vectors on the last axis, summed x, y, z in that order."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1] + u[..., 2] * v[..., 2]


def segment_distance2(p1, d1, p2, d2) -> np.ndarray:
    """Squared distance between segments p1 + s d1 and p2 + t d2, s, t in [0, 1].

    Closest points of two segments after Ericson, *Real-Time Collision Detection* (2005),
    section 5.1.9, vectorised; both segments must have positive length.

    Parameters
    ----------
    p1, d1, p2, d2 : ndarray, shape (..., 3)
        Start points and direction vectors (end - start), metres.

    Returns
    -------
    ndarray, shape (...)
        Squared distance, square metres.
    """
    r = p1 - p2
    a, e, b = dot3(d1, d1), dot3(d2, d2), dot3(d1, d2)
    c, f = dot3(d1, r), dot3(d2, r)
    denom = a * e - b * b
    # Parallel segments (denom ~ 0): every s has a closest t on the lines; start from s = 0.
    parallel = denom <= 1e-12 * a * e
    s = np.where(parallel, 0.0, np.clip((b * f - c * e) / np.where(parallel, 1.0, denom), 0, 1))
    t = (b * s + f) / e
    below, above = t < 0.0, t > 1.0
    s = np.where(below, np.clip(-c / a, 0.0, 1.0), s)
    s = np.where(above, np.clip((b - c) / a, 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    gap = r + s[..., None] * d1 - t[..., None] * d2
    return dot3(gap, gap)


class SphereCollisionChecker:
    """Batch collision verdicts of the UR5e sphere model in one environment.

    Parameters
    ----------
    transform : Transform
        Sphere segments of the arm and their radii.
    env : Environment
        Obstacle spheres.
    pairs : sequence of (str, str)
        The link pairs checked for self-collision (``BuildingBlocks3D.possible_link_collisions``).
    chunk_size : int
        Configurations processed at once; bounds memory.

    Attributes
    ----------
    obstacles : ndarray, shape (M, 3)
        Obstacle centres, metres.
    obstacle_radius : float
        Obstacle radius, metres.
    true_model : SimpleNamespace
        Thresholds with the true radii (``model(0.0)``).
    """

    def __init__(self, transform: Transform, env: Environment, pairs, chunk_size: int = 16384):
        chunk_size = checks.positive_int(chunk_size, "chunk_size")
        self.transform = transform
        self.env = env
        self.chunk_size = chunk_size
        t = self.transform
        shoulder = t.frame_list.index("shoulder_link")
        # The shoulder stands on the floor; every other link's spheres must stay above it.
        self._floor_segments = np.flatnonzero(t.segment_link != shoulder)
        link_of = {link: i for i, link in enumerate(t.frame_list)}
        for pair in pairs:
            if len(pair) != 2 or not all(link in link_of for link in pair):
                raise ValueError(
                    f"link pairs must be [link, link] of the links {t.frame_list}, got {pair!r}"
                )
        pairs = [
            (ga, gb)
            for link_a, link_b in pairs
            for ga in np.flatnonzero(t.segment_link == link_of[link_a])
            for gb in np.flatnonzero(t.segment_link == link_of[link_b])
        ]
        self._pair_a = np.array([ga for ga, _ in pairs], dtype=int)
        self._pair_b = np.array([gb for _, gb in pairs], dtype=int)
        self.obstacles = np.asarray(self.env.obstacles, dtype=float).reshape(-1, 3)
        self.obstacle_radius = float(self.env.radius)
        if len(self.obstacles):
            self._obstacle_tree = cKDTree(self.obstacles)
            self._obstacle_lo = self.obstacles.min(axis=0)[:, None] - self.obstacle_radius
            self._obstacle_hi = self.obstacles.max(axis=0)[:, None] + self.obstacle_radius
        else:
            self._obstacle_tree = None

        self.true_model = self.model(0.0)

    @property
    def floor_segments(self) -> np.ndarray:
        """(F,) the segments that must stay above the floor (all but the shoulder's)."""
        return self._floor_segments

    @property
    def pair_segments(self) -> tuple[np.ndarray, np.ndarray]:
        """(P,) and (P,): the two segments of each checked segment pair, in the order of the
        link pairs the checker was given."""
        return self._pair_a, self._pair_b

    def model(self, margin: float = 0.0) -> SimpleNamespace:
        """Radius-dependent thresholds of the collision rules, every arm sphere grown by margin [m].

        ``radius`` (G,) per segment; ``floor`` (F, 1) for the segments that must clear the floor;
        ``reach`` (P,) sum of radii and ``bound`` (P,) sum of bounding radii (midpoint to
        farthest sphere surface) of each checked segment pair, ``reach2`` and ``bound2`` their
        squares.
        """
        t = self.transform
        radius = t.segment_radius + margin
        reach = radius[self._pair_a] + radius[self._pair_b]
        # A segment's spheres lie within half its length plus their radius of its midpoint.
        length = (t.segment_count - 1) * np.linalg.norm(t.segment_step_local, axis=1)
        bound = 0.5 * length + radius
        return SimpleNamespace(
            margin=margin,
            radius=radius,
            floor=radius[self._floor_segments][:, None],
            reach=reach,
            reach2=reach * reach,
            bound=bound[self._pair_a] + bound[self._pair_b],
            bound2=(bound[self._pair_a] + bound[self._pair_b]) ** 2,
        )

    def _segment_centres(self, start, step, g: int, cols) -> np.ndarray:
        """Centres (n_g, 3, c) of segment g's spheres in the configurations ``cols``."""
        k = np.arange(self.transform.segment_count[g])[:, None, None]
        return start[g][None, :, cols] + k * step[g][None, :, cols]

    def _self_collision(self, model, start, step, end) -> np.ndarray:
        """Self-collision verdicts (n,) from segment starts, steps and ends (G, 3, n).

        Three exact filters, each on what the previous one kept: the bounding spheres of two
        segments (midpoint, half length + radius) overlap; the segments themselves come closer
        than the sum of radii; some pair of their spheres does. A small relative margin keeps
        rounding in the two bounds from ruling out a pair that collides.
        """
        pa, pb = self._pair_a, self._pair_b
        mid = 0.5 * (start + end)
        gap = mid[pa] - mid[pb]  # (P, 3, n)
        pair, col = np.nonzero(squared_norm(gap, axis=1) < model.bound2[:, None] * (1 + 1e-9))
        hit = np.zeros(start.shape[2], dtype=bool)
        if not len(pair):
            return hit
        n = start.shape[2]
        # Rows (segment, configuration) of 3-vectors, gathered with one flat index each.
        start_rows = start.transpose(0, 2, 1).reshape(-1, 3)
        delta_rows = (end - start).transpose(0, 2, 1).reshape(-1, 3)
        ia, ib = pa[pair] * n + col, pb[pair] * n + col
        p1, p2 = start_rows[ia], start_rows[ib]  # (K, 3)
        bound = segment_distance2(p1, delta_rows[ia], p2, delta_rows[ib])
        keep = bound < model.reach2[pair] * (1 + 1e-9) + 1e-12
        pair, col = pair[keep], col[keep]
        for i in np.unique(pair):
            cols = col[pair == i]
            cols = cols[~hit[cols]]
            if not len(cols):
                continue
            ca = self._segment_centres(start, step, pa[i], cols)[:, None]
            cb = self._segment_centres(start, step, pb[i], cols)[None, :]
            d2 = squared_norm(ca - cb, axis=2)  # (n_a, n_b, c)
            hit[cols[np.any(d2 < model.reach2[i], axis=(0, 1))]] = True
        return hit

    def _collide_chunk(self, q: np.ndarray, model) -> np.ndarray:
        """Collision verdicts of a batch (n, 6) of configurations under ``model``; True = colliding.

        Cheap exact bounds decide most configurations; sphere pairs are compared one by one only
        where a bound cannot rule a collision out: a segment's spheres all lie on the segment,
        so they stay apart from another segment's spheres when the segments are further apart
        than the sum of radii, and from the obstacles when the segment's box, grown by its
        radius, misses the obstacles' box. Configurations already found colliding are skipped.
        """
        t = self.transform
        start, step = t.segment_points(q)  # (G, 3, n)
        end = start + (t.segment_count - 1)[:, None, None] * step
        fl = self._floor_segments
        # Centre heights along a segment are linear in k: the lowest is at one of its ends.
        low = np.minimum(start[fl, 2], end[fl, 2])
        hit = np.any(low < model.floor, axis=0)

        for check in (self._self_collision, self._obstacle_collision):
            alive = np.flatnonzero(~hit)
            if len(alive):
                sub = start[:, :, alive], step[:, :, alive], end[:, :, alive]
                hit[alive[check(model, *sub)]] = True
        return hit

    def _obstacle_collision(self, model, start, step, end) -> np.ndarray:
        """Obstacle collision verdicts (n,) from segment starts, steps and ends (G, 3, n).

        A segment's spheres can reach an obstacle only if the segment's box, grown by its radius,
        meets the obstacles' box grown by theirs; for those, each sphere's nearest obstacle
        (KD-tree) decides with the same squared-distance rule as everywhere else.
        """
        hit = np.zeros(start.shape[2], dtype=bool)
        if self._obstacle_tree is None:
            return hit
        r = model.radius[:, None, None]
        lo, hi = np.minimum(start, end) - r, np.maximum(start, end) + r
        near = np.all((lo < self._obstacle_hi) & (hi > self._obstacle_lo), axis=1)  # (G, n)
        for g in np.flatnonzero(near.any(axis=1)):
            cols = np.flatnonzero(near[g] & ~hit)
            if not len(cols):
                continue
            centres = self._segment_centres(start, step, g, cols)  # (n_g, 3, c)
            flat = centres.transpose(0, 2, 1).reshape(-1, 3)  # row k c + j: sphere k, cols[j]
            reach = model.radius[g] + self.obstacle_radius
            # Widened a little so that rounding in the tree cannot drop a colliding obstacle.
            dist, idx = self._obstacle_tree.query(flat, distance_upper_bound=reach * (1 + 1e-9))
            found = np.flatnonzero(np.isfinite(dist))
            d2 = squared_norm(flat[found] - self.obstacles[idx[found]], axis=-1)
            hit[cols[found[d2 < reach * reach] % len(cols)]] = True
        return hit

    def collide(self, q: np.ndarray, model: SimpleNamespace | None = None) -> np.ndarray:
        """Collision verdicts (N,) of configurations q (N, 6) [rad]; True = colliding.

        ``model`` (from ``model(margin)``) sets the radii; default: the true radii. The
        configurations are processed ``chunk_size`` at a time to bound memory.
        """
        model = self.true_model if model is None else model
        out = np.empty(len(q), dtype=bool)
        for start in range(0, len(q), self.chunk_size):
            stop = start + self.chunk_size
            out[start:stop] = self._collide_chunk(q[start:stop], model)
        return out

    def clearances(
        self, start, step, end, exact: float, near: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Collision verdicts and clearances of configurations given by their segment points.

        The verdicts are ``collide``'s (the same rules, the same squared distances). A
        clearance is a lower bound of the smallest gap between spheres (centre distance minus
        the sum of the radii; for the floor, centre height minus radius), metres, per row:

        - floor, one row per ``floor_segments``: exact (the lowest centre of a segment is one
          of its ends);
        - obstacles, one row per segment: the distance of the segment's box to the obstacles'
          bounding box (grown by their radius) where that is ``near`` or more; else the least
          distance of its spheres to that box; exact (nearest obstacle centre, KD-tree) for
          spheres within ``exact`` of the box, ``exact`` when no obstacle is that close;
          +inf without obstacles;
        - pairs, one row per ``pair_segments``: the distance of the two segments' bounding
          spheres (midpoint, half length + radius) where that is ``near`` or more; else of the
          segments themselves (on which the centres lie), exact over the sphere pairs where
          that is below ``exact``.

        Parameters
        ----------
        start, step : ndarray, shape (G, 3, N)
            ``Transform.segment_points``, metres.
        end : ndarray, shape (G, 3, N)
            The last centre of each segment, start + (n_g - 1) step.
        exact, near : float
            Gaps [m] below which clearances are exact, and computed from the segments.

        Returns
        -------
        colliding : ndarray of bool, shape (N,)
        clearance : ndarray, shape (F + G + P, N)
            Meaningful where not colliding (negative somewhere where colliding).
        """
        model = self.true_model
        fl = self._floor_segments
        low = np.minimum(start[fl, 2], end[fl, 2])
        hit = np.any(low < model.floor, axis=0)
        obstacle = self._obstacle_clearance(start, step, end, exact, near, hit)
        pair = self._pair_clearance(start, step, end, exact, near, hit)
        return hit, np.concatenate([low - model.floor, obstacle, pair])

    def _obstacle_clearance(self, start, step, end, exact, near, hit) -> np.ndarray:
        """Obstacle rows of ``clearances`` (G, N); sets ``hit`` where a sphere meets one."""
        t = self.transform
        if self._obstacle_tree is None:
            return np.full((len(t.segment_link), start.shape[2]), np.inf)
        lo, hi = self._obstacle_lo, self._obstacle_hi
        gap = np.maximum(np.maximum(lo - np.maximum(start, end), np.minimum(start, end) - hi), 0)
        clear = np.sqrt(squared_norm(gap, axis=1)) - t.segment_radius[:, None]  # (G, N)
        for g in np.flatnonzero(np.any(clear < near, axis=1)):
            cols = np.flatnonzero(clear[g] < near)
            centres = self._segment_centres(start, step, g, cols)  # (n_g, 3, c)
            gap = np.maximum(np.maximum(lo - centres, centres - hi), 0.0)
            sphere = np.sqrt(squared_norm(gap, axis=1)) - t.segment_radius[g]  # (n_g, c)
            k, j = np.nonzero(sphere < exact)
            if len(k):
                flat = centres[k, :, j]  # (K, 3)
                reach = t.segment_radius[g] + self.obstacle_radius
                dist, idx = self._obstacle_tree.query(flat, distance_upper_bound=reach + exact)
                found = np.flatnonzero(np.isfinite(dist))
                d2 = squared_norm(flat[found] - self.obstacles[idx[found]], axis=-1)
                hit[cols[j[found[d2 < reach * reach]]]] = True
                sphere[k, j] = exact
                sphere[k[found], j[found]] = np.sqrt(d2) - reach
            clear[g, cols] = sphere.min(axis=0)
        return clear

    def _pair_clearance(self, start, step, end, exact, near, hit) -> np.ndarray:
        """Pair rows of ``clearances`` (P, N); sets ``hit`` where two spheres overlap."""
        pa, pb, model = self._pair_a, self._pair_b, self.true_model
        mid = 0.5 * (start + end)
        gap = np.sqrt(squared_norm(mid[pa] - mid[pb], axis=1))
        clear = gap - model.bound[:, None]  # (P, N)
        pair, col = np.nonzero(clear < near)
        if not len(pair):
            return clear
        ga, gb, delta = pa[pair], pb[pair], end - start
        d2 = segment_distance2(
            start[ga, :, col], delta[ga, :, col], start[gb, :, col], delta[gb, :, col]
        )
        clear[pair, col] = np.sqrt(d2) - model.reach[pair]
        close = clear[pair, col] < exact
        pair, col = pair[close], col[close]
        for i in np.unique(pair):
            cols = col[pair == i]
            ca = self._segment_centres(start, step, pa[i], cols)[:, None]
            cb = self._segment_centres(start, step, pb[i], cols)[None, :]
            s2 = squared_norm(ca - cb, axis=2).min(axis=(0, 1))  # (c,)
            hit[cols[s2 < model.reach2[i]]] = True
            clear[i, cols] = np.sqrt(s2) - model.reach[i]
        return clear


def sphere_hits(transform: Transform, checker: SphereCollisionChecker, pairs, q):
    """Every sphere pair of configuration ``q`` (6,) [rad] compared, with no pruning: the one
    statement of the checker's rules sphere by sphere (``collision_report``,
    ``threeD.contacts.sphere_contacts``).

    Returns
    -------
    centres : ndarray (S, 3)
        The arm's sphere centres [m], in ``Transform.sphere_centres`` order; ``radius`` (S,) [m].
    self_hits : list of (str, str, ndarray (a, b) bool)
        Per pair of ``pairs``: which spheres of the first link meet which of the second.
    floor : ndarray (S,) bool
        Spheres of links other than the shoulder that reach below z = 0.
    obstacle_hits : ndarray (S, M) bool
        Which arm sphere meets which of the M obstacle spheres.
    """
    centres = transform.sphere_centres(q)
    radius = transform.sphere_radii
    self_hits = []
    for link_a, link_b in pairs:
        sa, sb = transform.link_slices[link_a], transform.link_slices[link_b]
        hits = spheres_overlap(
            centres[sa, None], radius[sa, None], centres[None, sb], radius[None, sb]
        )
        self_hits.append((link_a, link_b, hits))
    floor = np.zeros(len(centres), dtype=bool)
    for link in transform.frame_list:
        if link != "shoulder_link":  # the shoulder stands on the floor
            sl = transform.link_slices[link]
            floor[sl] = centres[sl, 2] < radius[sl]
    obstacle_hits = spheres_overlap(
        centres[:, None], radius[:, None], checker.obstacles[None], checker.obstacle_radius
    ).reshape(len(centres), len(checker.obstacles))
    return centres, radius, self_hits, floor, obstacle_hits


def collision_report(transform: Transform, checker: SphereCollisionChecker, pairs, q) -> dict:
    """What one configuration collides with: link pairs, links on the floor, obstacles.

    Every sphere pair is compared (``sphere_hits``, no pruning), so this is also an independent
    statement of the rules that ``SphereCollisionChecker`` applies.

    Parameters
    ----------
    transform : Transform
        The arm's spheres.
    checker : SphereCollisionChecker
        Supplies the obstacles (``obstacles``, ``obstacle_radius``).
    pairs : sequence of (str, str)
        The link pairs checked for self-collision.
    q : ndarray, shape (6,)
        Joint angles, radians.

    Returns
    -------
    dict
        ``self``: list of [link_a, link_b] that intersect; ``floor``: links below z = 0 by less
        than their radius; ``obstacles``: list of {"link", "obstacle"} (index into the
        obstacles), one entry per link and obstacle that intersect.
    """
    _, _, self_hits, floor, obstacle_hits = sphere_hits(transform, checker, pairs, q)
    report = {
        "self": [[a, b] for a, b, hits in self_hits if hits.any()],
        "floor": [],
        "obstacles": [],
    }
    for link in transform.frame_list:
        sl = transform.link_slices[link]
        if floor[sl].any():
            report["floor"].append(link)
        for obstacle in np.flatnonzero(obstacle_hits[sl].any(axis=0)):
            report["obstacles"].append({"link": link, "obstacle": int(obstacle)})
    return report
