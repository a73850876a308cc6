"""Batched planar segment geometry: chains of segments (arms) against polygon edges and
against themselves, contact and distance.

The contact rule (closed segments ab and cd; touching counts). With g1, g2 the signed distances
of c and d to the line of ab, and g3, g4 those of a and b to the line of cd: segments that meet
cannot have c and d strictly on one side of line ab, nor a and b strictly on one side of line cd.
"Strictly" means beyond a tolerance ``tol`` (a distance in map units, far above rounding error),
so rounding can only turn near-touching into touching (a false positive closer than ``tol``),
never the reverse. When all four points are within ``tol`` of the other segment's line the
segments are collinear; the side test then says nothing, and they meet exactly when their
positions along the line overlap. This keeps collinear links that do not overlap (the spec's
start configuration has links 2, 3 and 4 on one line) free of collision.
"""

from __future__ import annotations

import functools

import numpy as np


def dot2(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Dot product over the last axis (size 2)."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1]


def points_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd rule: (P, 2) points, (V, 2) polygon vertices -> (P,) True inside.

    Points on the boundary may go either way; callers test boundary contact separately.
    """
    x, y = points[:, 0:1], points[:, 1:2]
    xa, ya = poly[:, 0], poly[:, 1]
    xb, yb = np.roll(xa, -1), np.roll(ya, -1)
    crosses = (ya > y) != (yb > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = xa + (y - ya) * (xb - xa) / (yb - ya)
    return np.count_nonzero(crosses & (x < x_at), axis=1) % 2 == 1


def chain_box_clearance(
    joints: np.ndarray, unit: np.ndarray, lengths: np.ndarray, box: np.ndarray
) -> np.ndarray:
    """Distance of each segment of chains to an axis-aligned box, for segments that each lie
    wholly on one side of it (both ends left of it, or right, below or above).

    Such a segment and the box are disjoint convex sets, so their distance is reached at a
    vertex of one of them: the least of the segment's end points' distances to the box and the
    distances to the segment of the box corners on the segment's side (the box's nearest
    points lie on that side's edge).

    Parameters
    ----------
    joints : (N, K + 1, 2) chain points, map units; segment j runs from joint j to j + 1.
    unit : (N, K, 2) unit direction of each segment.
    lengths : (K,) segment lengths.
    box : (2, 2) [[x0, y0], [x1, y1]], the box's lower-left and upper-right corners.

    Returns
    -------
    (N, K) distances, exact for segments on one side (the caller's promise).
    """
    (x0, y0), (x1, y1) = box
    x, y = joints[..., 0], joints[..., 1]
    ox = np.maximum(np.maximum(x0 - x, x - x1), 0.0)  # how far each point lies outside
    oy = np.maximum(np.maximum(y0 - y, y - y1), 0.0)
    point2 = ox * ox + oy * oy
    best = np.minimum(point2[:, :-1], point2[:, 1:])  # (N, K) squared, from the end points
    xa, ya, xb, yb = x[:, :-1], y[:, :-1], x[:, 1:], y[:, 1:]
    left, right = (xa < x0) & (xb < x0), (xa > x1) & (xb > x1)
    below = (ya < y0) & (yb < y0)
    # The side's corners: a vertical side has x fixed and both y's, a horizontal one y fixed.
    vertical = left | right
    cx = np.where(left, x0, x1)
    cy = np.where(below, y0, y1)
    ux, uy = unit[..., 0], unit[..., 1]
    for corner in range(2):
        px = np.where(vertical, cx, x0 if corner == 0 else x1) - xa
        py = np.where(vertical, y0 if corner == 0 else y1, cy) - ya
        h = np.clip(px * ux + py * uy, 0.0, lengths)
        ex, ey = px - h * ux, py - h * uy
        np.minimum(best, ex * ex + ey * ey, out=best)
    return np.sqrt(best)


class EdgeSet:
    """The boundary edges of polygons, prepared for batched tests against chains of segments.

    Each edge m runs from vertex C_m to vertex D_m = C_{next[m]}, with unit direction d_m and
    unit normal n_m = (-d_y, d_x). For a point p, n_m . (p - C_m) is its signed distance to the
    edge's line and d_m . (p - C_m) its position along the edge; both come from one matrix
    product for all points and edges, which is what makes the tests fast. Likewise the signed
    distances of the vertices to the lines of the chain's segments.

    Parameters
    ----------
    polygons : list of (V_i, 2) vertex arrays (not repeated at the end), map units.
    tol : distance in map units within which a point counts as on a line (the module's
        contact rule).
    """

    def __init__(self, polygons: list[np.ndarray], tol: float) -> None:
        self.tol = float(tol)
        verts, nxt, base = [], [], 0
        for poly in polygons:
            poly = np.asarray(poly, dtype=float)
            verts.append(poly)
            nxt.append(base + (np.arange(len(poly)) + 1) % len(poly))
            base += len(poly)
        self.vertices = np.concatenate(verts) if verts else np.zeros((0, 2))
        self.next = np.concatenate(nxt) if nxt else np.zeros(0, dtype=int)
        vec = self.vertices[self.next] - self.vertices
        self.length = np.hypot(vec[:, 0], vec[:, 1])
        unit = vec / self.length[:, None]
        normal = np.stack([-unit[:, 1], unit[:, 0]], axis=1)
        self._normal, self._unit = normal, unit  # (M, 2)
        self._normal_off = np.sum(normal * self.vertices, axis=1)  # (M,)
        self._unit_off = np.sum(unit * self.vertices, axis=1)

    def __len__(self) -> int:
        return len(self.vertices)

    def chain_tests(
        self, joints: np.ndarray, unit: np.ndarray, lengths: np.ndarray, clearance: bool
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """Contact and clearance of chains of segments (arms) against all edges.

        Parameters
        ----------
        joints : (N, K + 1, 2) chain points in map units; segment j runs from joint j to j + 1.
        unit : (N, K, 2) unit direction of each segment.
        lengths : (K,) segment lengths, map units.
        clearance : whether to compute distances too.

        Returns
        -------
        hits : (N,) True where some segment touches or crosses some edge (the module's contact
            rule).
        clear : (N, K) distance of each segment to the nearest edge (exact), or None. Only
            meaningful where there is no hit: for disjoint segments the distance is reached at an
            end point of one of them, so it is the least of joint-to-edge and vertex-to-segment
            distances.
        """
        tol = self.tol
        s, t, start = self._signed_distances(joints, unit)
        side_s = (s > tol).view(np.int8) - (s < -tol).view(np.int8)  # -1, 0, +1
        side_t = (t > tol).view(np.int8) - (t < -tol).view(np.int8)
        side_t_next = side_t[self.next]  # the other end of each edge
        apart = side_s[..., :-1] * side_s[..., 1:] > 0  # both ends of segment j on one side of e
        apart |= side_t * side_t_next > 0  # both ends of edge e on one side of segment j
        hit = ~apart  # (M, N, K)
        u = None
        if (side_s == 0).any():  # some joint on an edge's line: resolve collinear pairs
            u = self._positions_along(unit, start)
            collinear = hit & (side_s[..., :-1] == 0) & (side_s[..., 1:] == 0)
            collinear &= (side_t == 0) & (side_t_next == 0)
            ei, ni, ji = np.nonzero(collinear)
            uc, ud = u[ei, ni, ji], u[self.next[ei], ni, ji]
            overlap = (np.maximum(uc, ud) >= -tol) & (np.minimum(uc, ud) <= lengths[ji] + tol)
            hit[ei[~overlap], ni[~overlap], ji[~overlap]] = False
        hits = hit.any(axis=0).any(axis=1)
        if not clearance:
            return hits, None
        return hits, self._distances(joints, unit, lengths, s, t, start, u)

    def chain_clearance(self, joints: np.ndarray, unit: np.ndarray, lengths: np.ndarray):
        """(N, K) distance of each segment to the nearest edge, for chains known to touch no
        edge (``chain_tests``' clearance without its contact test); arguments as there."""
        s, t, start = self._signed_distances(joints, unit)
        return self._distances(joints, unit, lengths, s, t, start, None)

    def _signed_distances(self, joints: np.ndarray, unit: np.ndarray):
        """s (M, N, K + 1): signed distance of each joint to the line of each edge; t (M, N, K):
        signed distance of each vertex to the line of each segment; the segments' starts."""
        n, k1, _ = joints.shape
        m = len(self)
        # Arrays are laid out edges first, (M, N, ...), so that minima and "any" over the edges
        # reduce along the leading axis, which numpy does at full vector speed.
        flat_t = joints.reshape(-1, 2).T  # (2, N * (K + 1))
        s = (self._normal @ flat_t - self._normal_off[:, None]).reshape(m, n, k1)
        normal = np.empty_like(unit)
        normal[..., 0] = -unit[..., 1]
        normal[..., 1] = unit[..., 0]
        start = joints[:, :-1]
        t = (self.vertices @ normal.reshape(-1, 2).T).reshape(m, n, k1 - 1) - dot2(normal, start)
        return s, t, start

    def _positions_along(self, unit: np.ndarray, start: np.ndarray) -> np.ndarray:
        """(M, N, K) position of each vertex along each segment, from the segment's start."""
        n, k, _ = unit.shape
        return (self.vertices @ unit.reshape(-1, 2).T).reshape(len(self), n, k) - dot2(unit, start)

    def _distances(self, joints, unit, lengths, s, t, start, u) -> np.ndarray:
        """(N, K) segment-to-edges distances from the signed distances (see ``chain_tests``)."""
        n, k1, _ = joints.shape
        p = (self._unit @ joints.reshape(-1, 2).T - self._unit_off[:, None]).reshape(-1, n, k1)
        out = p - np.clip(p, 0.0, self.length[:, None, None])  # beyond the edge's ends
        joint2 = np.min(s * s + out * out, axis=0)  # (N, K + 1) squared joint-to-edge distance
        if u is None:
            u = self._positions_along(unit, start)
        out = u - np.clip(u, 0.0, lengths)
        vert2 = np.min(t * t + out * out, axis=0)  # (N, K) squared vertex-to-segment distance
        return np.sqrt(np.minimum(np.minimum(joint2[:, :-1], joint2[:, 1:]), vert2))


@functools.lru_cache(maxsize=16)
def _self_test_rows(k: int, pairs: tuple[tuple[int, int], ...]):
    """The index arrays of ``chain_self_tests`` for chains of k segments and these pairs.

    The (line, joint) entries the tests need: both ends of each paired segment against the
    other's line, and the far end of each next segment against the previous line (folding).
    Returns the pairs' segments a and c, the adjacent segments, the entries' line and joint,
    and the entry rows of: segment c's ends against line a (ac0, ac1), segment a's ends against
    line c (ca0, ca1), and each next segment's far end against the previous line (fold).
    """
    a = [p[0] for p in pairs]
    c = [p[1] for p in pairs]
    adj = list(range(k - 1))
    needed: dict[tuple[int, int], int] = {}
    for x, y in pairs:
        for entry in ((x, y), (x, y + 1), (y, x), (y, x + 1)):
            needed.setdefault(entry, len(needed))
    for x in adj:
        needed.setdefault((x, x + 2), len(needed))

    def rows(entries):
        return np.array([needed[e] for e in entries], dtype=np.int64)

    return (
        np.array(a, dtype=np.int64),
        np.array(c, dtype=np.int64),
        np.array(adj, dtype=np.int64),
        np.array([e[0] for e in needed], dtype=np.int64),
        np.array([e[1] for e in needed], dtype=np.int64),
        rows([(x, y) for x, y in pairs]),
        rows([(x, y + 1) for x, y in pairs]),
        rows([(y, x) for x, y in pairs]),
        rows([(y, x + 1) for x, y in pairs]),
        rows([(x, x + 2) for x in adj]),
    )


def chain_self_tests(
    joints: np.ndarray,
    unit: np.ndarray,
    lengths: np.ndarray,
    pairs: tuple[tuple[int, int], ...],
    tol: float,
    clearance: bool,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Self-contact of chains of segments, and distances between chosen pairs of segments.

    Parameters
    ----------
    joints : (N, K + 1, 2) chain points; segment j runs from joint j to joint j + 1.
    unit : (N, K, 2) unit direction of each segment.
    lengths : (K,) or (N, K) segment lengths, all positive.
    pairs : non-adjacent segment pairs (a, c), a + 1 < c, that must not touch.
    tol : distance within which a point counts as on a line (the module's contact rule).
    clearance : whether to return distances too.

    Returns
    -------
    hits : (N,) True where a pair touches or crosses (the module's contact rule, with signed
        distances g = unit_a x (J_k - J_a)) or where adjacent segments overlap beyond their
        shared joint: folded back, the next segment's end lies on the previous one's line
        (|g| <= tol) and behind the joint (its position along the line h < length).
    clear : (N, len(pairs)) distances between the paired segments, from the four end-point-to-
        segment distances sqrt(g**2 + outside(h)**2); meaningful only where there is no hit.
    """
    n, k1, _ = joints.shape
    k = k1 - 1
    lengths = np.asarray(lengths, dtype=float)
    # (K, 1) or (K, N): one length per segment, or per segment and chain.
    lengths = lengths[:, None] if lengths.ndim == 1 else np.broadcast_to(lengths, (n, k)).T
    a, c, adj, line, joint, ac0, ac1, ca0, ca1, fold = _self_test_rows(k, tuple(map(tuple, pairs)))
    # Entries first, (E, N): gathers of entries are row copies and stay fast.
    jt = joints.transpose(1, 2, 0)  # (K + 1, 2, N)
    ut = unit.transpose(1, 2, 0)  # (K, 2, N)
    rel = jt[joint] - jt[line]  # (E, 2, N): J_joint - J_line
    ux, uy = ut[line, 0], ut[line, 1]
    g = ux * rel[:, 1] - uy * rel[:, 0]  # signed distance to the line, (E, N)
    side = (g > tol).view(np.int8) - (g < -tol).view(np.int8)
    apart = (side[ac0] * side[ac1] > 0) | (side[ca0] * side[ca1] > 0)
    hit = ~apart  # (P, N)
    h = None
    collinear = hit & (side[ac0] == 0) & (side[ac1] == 0) & (side[ca0] == 0) & (side[ca1] == 0)
    on_line = side[fold] == 0
    if collinear.any() or on_line.any() or clearance:
        h = ux * rel[:, 0] + uy * rel[:, 1]  # position along the line, (E, N)
    if collinear.any():
        h0, h1 = h[ac0], h[ac1]
        overlap = (np.maximum(h0, h1) >= -tol) & (np.minimum(h0, h1) <= lengths[a] + tol)
        hit &= ~collinear | overlap
    hits = hit.any(axis=0)
    if on_line.any():
        hits |= (on_line & (h[fold] < lengths[adj])).any(axis=0)
    if not clearance:
        return hits, None

    def dist2(rows_, seg):
        out = np.maximum(np.maximum(-h[rows_], h[rows_] - lengths[seg]), 0.0)
        return g[rows_] ** 2 + out**2

    d2 = np.minimum(
        np.minimum(dist2(ac0, a), dist2(ac1, a)), np.minimum(dist2(ca0, c), dist2(ca1, c))
    )
    return hits, np.sqrt(d2).T
