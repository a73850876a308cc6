"""h-signatures of planar curves among polygonal obstacles: rays, crossing words, visibility.

The h-signature of a curve in the plane minus n obstacles is a word over the obstacles. Each
obstacle ``i`` gets a reference point inside it and a ray from that point straight up (+y). The
curve's word lists the rays it crosses, in the order it meets them: letter ``+(i + 1)`` when it
crosses ray i from left to right (x increasing), ``-(i + 1)`` from right to left. Letters are
1-based so that the sign of obstacle 0 is never lost. Adjacent inverse pairs ``x, -x`` cancel
(free-group reduction); equal neighbours do not merge: ``(1, 1)`` circles obstacle 0 twice. Two
curves with the same end points are homotopic exactly when their reduced words are equal: the
free space minus the rays is simply connected, so a closed curve is determined up to homotopy by
its crossings, and the fundamental group is free on the n loops "once around obstacle i". The word
of a concatenation is the reduced product of the words; the reversed curve has the inverse word.

Conventions. The rays have pairwise distinct x and pass through no obstacle vertex
(`reference_points` chooses them so). A point on a ray's line counts as left of it (``x <= X``),
the same as moving the ray right by an infinitesimal, so a curve through a point on a ray's line
needs no nudging. Coordinates are in map units; words are tuples of nonzero ints. Cost: O(n) per
straight segment for n obstacles.

Visibility (`segments_free`) is the other half of the plane geometry a visibility graph needs: a
segment is free when it misses every obstacle interior; grazing a boundary is free.
"""

from __future__ import annotations

import functools

import numpy as np
import shapely

from twoD import checks

Word = tuple[int, ...]


# --- words ---------------------------------------------------------------------------------------


def reduce_word(word) -> Word:
    """Free-group reduction of ``word`` (signed obstacle numbers): cancel adjacent ``x, -x``."""
    out: list[int] = []
    for letter in word:
        if out and out[-1] == -letter:
            out.pop()
        else:
            out.append(letter)
    return tuple(out)


def concat(w: Word, c: Word) -> Word:
    """Reduced product ``w + c`` of two reduced words (only the seam can cancel)."""
    k, n = 0, min(len(w), len(c))
    while k < n and w[-1 - k] == -c[k]:
        k += 1
    return w[: len(w) - k] + c[k:]


def invert(w: Word) -> Word:
    """The inverse word: the same curve walked backwards."""
    return tuple(-x for x in reversed(w))


# Most letters of a word read from a map (a start cable's class winds a few times at most).
MAX_WORD_LETTERS = 1_000


def as_word(value, name: str, n_obstacles: int) -> Word:
    """``value`` as a reduced word over obstacles ``1..n_obstacles``, of at most
    ``MAX_WORD_LETTERS`` letters; ValueError naming ``name`` and the bad letter."""
    if not isinstance(value, (list, tuple)):
        raise ValueError(
            f"{name} must be a list of signed obstacle numbers, got {checks.shown(value)}"
        )
    if len(value) > MAX_WORD_LETTERS:
        raise ValueError(
            f"{name} has {len(value):,} letters ({checks.shown(value)}); a word has at most "
            f"{MAX_WORD_LETTERS:,}"
        )
    for i, x in enumerate(value):
        if checks.integer(x, f"each letter of {name}", expected="a nonzero integer") == 0:
            raise ValueError(f"each letter of {name} must be a nonzero integer, got 0 (letter {i})")
        if abs(x) > n_obstacles:
            raise ValueError(
                f"{name} has letter {x}; expected +-1..+-{n_obstacles} (one per obstacle)"
            )
    return reduce_word(int(x) for x in value)


# --- rays and crossings --------------------------------------------------------------------------


def reference_points(obstacles: list[np.ndarray], avoid_x=()) -> np.ndarray:
    """One point inside each obstacle, shape (n, 2), whose upward rays define the h-signature.

    Each x is the middle of the widest gap between the x coordinates of all vertices, the
    ``avoid_x`` values and the references already chosen, within the obstacle's x range; y is the
    middle of the longest piece of that vertical line inside the obstacle. So no two rays share
    an x and no ray passes through a vertex.
    """
    taken = np.concatenate([p[:, 0] for p in obstacles] + [np.asarray(avoid_x, float)])
    refs = []
    for pts in obstacles:
        lo, hi = pts[:, 0].min(), pts[:, 0].max()
        xs = np.unique(np.concatenate([taken[(taken >= lo) & (taken <= hi)], [lo, hi]]))
        k = int(np.argmax(np.diff(xs)))
        x = 0.5 * (xs[k] + xs[k + 1])
        y0, y1 = pts[:, 1].min() - 1.0, pts[:, 1].max() + 1.0
        cut = shapely.intersection(shapely.Polygon(pts), shapely.LineString([(x, y0), (x, y1)]))
        piece = max(shapely.get_parts(cut), key=lambda g: g.length)
        ys = shapely.get_coordinates(piece)[:, 1]
        refs.append((x, 0.5 * (ys.min() + ys.max())))
        taken = np.append(taken, x)
    return np.array(refs, dtype=float).reshape(-1, 2)


def segment_words(a: np.ndarray, b: np.ndarray, refs: np.ndarray) -> list[Word]:
    """Crossing words of the straight segments a -> b, shape (M, 2) each, with the upward rays.

    ``refs`` (n, 2) holds the rays' reference points. Letters are ordered along each segment.
    A point with x <= X lies left of the ray at X.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    X, Y = refs[:, 0][None], refs[:, 1][None]
    right_a, right_b = a[:, :1] > X, b[:, :1] > X
    cross = right_a != right_b
    dx = b[:, :1] - a[:, :1]  # nonzero wherever a segment crosses a ray's line
    t = np.where(cross, (X - a[:, :1]) / np.where(dx == 0, 1.0, dx), 0.0)
    y = a[:, 1:] + t * (b[:, 1:] - a[:, 1:])
    cross &= y > Y
    letters = np.where(right_b, 1, -1) * np.arange(1, refs.shape[0] + 1)[None]
    order = np.argsort(np.where(cross, t, np.inf), axis=1, kind="stable")
    letters = np.take_along_axis(letters, order, axis=1)
    counts = cross.sum(axis=1)
    return [tuple(row[:k].tolist()) for row, k in zip(letters, counts, strict=True)]


def segment_word(a, b, refs: np.ndarray) -> Word:
    """Crossing word of one segment a -> b; see `segment_words`."""
    return segment_words(np.reshape(a, (1, 2)), np.reshape(b, (1, 2)), refs)[0]


def polyline_word(points: np.ndarray, refs: np.ndarray, start: Word = ()) -> Word:
    """Reduced word of the polyline ``points`` (K, 2), appended to the reduced word ``start``."""
    points = np.asarray(points, dtype=float)
    return functools.reduce(concat, segment_words(points[:-1], points[1:], refs), start)


# --- visibility ----------------------------------------------------------------------------------


def segments_free(a: np.ndarray, b: np.ndarray, polygons) -> np.ndarray:
    """True where the segment a -> b (M, 2 each) misses the interior of every polygon.

    ``polygons`` is a sequence of shapely polygons or a `shapely.STRtree` over them (reused
    across calls). Grazing a boundary (along an edge or through a vertex) is free. A zero-length
    segment is free when its point is not inside a polygon.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    tree = polygons if isinstance(polygons, shapely.STRtree) else shapely.STRtree(polygons)
    free = np.ones(len(a), dtype=bool)
    point = np.all(a == b, axis=1)
    if point.any():
        hit, _ = tree.query(shapely.points(a[point]), predicate="within")
        free[np.flatnonzero(point)[np.unique(hit)]] = False
    idx = np.flatnonzero(~point)
    if idx.size:
        lines = shapely.linestrings(np.stack([a[idx], b[idx]], axis=1))
        li, pi = tree.query(lines, predicate="intersects")
        blocked = ~shapely.touches(lines[li], tree.geometries[pi])
        free[idx[np.unique(li[blocked])]] = False
    return free


def segment_free(a, b, polygons) -> bool:
    """True when one segment a -> b misses every polygon interior; see `segments_free`."""
    return bool(segments_free(np.reshape(a, (1, 2)), np.reshape(b, (1, 2)), polygons)[0])
