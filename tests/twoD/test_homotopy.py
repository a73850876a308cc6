"""h-signatures: word reduction, ray crossings and visibility vs hand values and shapely."""

import numpy as np
import shapely

from twoD.homotopy import (
    concat,
    invert,
    polyline_word,
    reduce_word,
    reference_points,
    segment_free,
    segment_word,
    segment_words,
    segments_free,
)
from twoD.tether import HERE, load_tether_map


def random_reduced(rng, n_letters, length):
    return reduce_word(rng.choice([-1, 1]) * rng.integers(1, n_letters + 1, size=length))


# --- words --------------------------------------------------------------------------------------


def test_reduction_cancels_inverse_pairs_only():
    assert reduce_word([1, -1, 2]) == (2,)
    assert reduce_word([1, 2, -2, -1]) == ()
    assert reduce_word([1, 1]) == (1, 1)  # circling twice is not circling once
    assert reduce_word([1, 2, 1, -1, -2, 3]) == (1, 3)
    assert reduce_word([2, 1, 2]) == (2, 1, 2)  # repeated letters are allowed


def test_concat_and_invert_agree_with_full_reduction():
    rng = np.random.default_rng(0)
    for _ in range(2000):
        w, c = random_reduced(rng, 3, 6), random_reduced(rng, 3, 6)
        assert concat(w, c) == reduce_word(w + c)
        assert concat(w, invert(w)) == ()
        assert invert(concat(w, c)) == concat(invert(c), invert(w))


# --- crossings ----------------------------------------------------------------------------------


def reference_crossings(a, b, refs):
    """Slow reference: shapely intersection with each ray, ordered by distance from a."""
    seg = shapely.LineString([a, b])
    hits = []
    for i, (x, y) in enumerate(refs):
        hit = seg.intersection(shapely.LineString([(x, y), (x, 1e6)]))
        if not hit.is_empty:
            hits.append((seg.project(hit), (i + 1) * (1 if b[0] > a[0] else -1)))
    return tuple(letter for _, letter in sorted(hits))


def test_segment_words_match_shapely_reference_and_single():
    rng = np.random.default_rng(1)
    refs = np.column_stack([rng.permutation(np.linspace(-8, 8, 7)), rng.uniform(-5, 5, 7)])
    a, b = rng.uniform(-10, 10, (3000, 2)), rng.uniform(-10, 10, (3000, 2))
    words = segment_words(a, b, refs)
    assert sum(len(w) > 1 for w in words) > 300  # the ordering along a segment is exercised
    for k in range(len(a)):
        assert words[k] == reference_crossings(a[k], b[k], refs)
    for k in range(0, len(a), 100):
        assert segment_word(a[k], b[k], refs) == words[k]


def test_loop_through_a_point_on_the_ray_crosses_once():
    # the corner (2, 3) lies exactly on the ray of (2, 1): it counts as left of the ray
    refs = np.array([[2.0, 1.0]])
    loop = np.array([[2, 3], [5, 3], [5, -1], [-1, -1], [-1, 3], [2, 3]], dtype=float)
    assert polyline_word(loop, refs) == (1,)
    assert polyline_word(loop[::-1], refs) == (-1,)
    assert polyline_word(np.array([[1, 5], [2, 5], [3, 5]], float), refs) == (1,)
    assert segment_word((1, 5), (2, 5), refs) == ()  # ends on the line: still left
    assert segment_word((2, 5), (3, 5), refs) == (1,)


def test_reference_points_are_inside_with_distinct_x_off_vertices():
    tmap = load_tether_map(HERE / "map_tether_many.json")
    notch = np.array([[20, 90], [30, 90], [30, 92], [22, 92], [22, 99], [20, 99]], float)
    obstacles = [*tmap.env.obstacle_vertices, notch]
    refs = reference_points(obstacles, avoid_x=[tmap.base[0]])
    vertex_x = np.concatenate([p[:, 0] for p in obstacles] + [[tmap.base[0]]])
    for pts, ref in zip(obstacles, refs, strict=True):
        assert shapely.Polygon(pts).contains(shapely.Point(ref))
    assert len(np.unique(refs[:, 0])) == len(refs)
    assert not np.isin(refs[:, 0], vertex_x).any()


# --- visibility ---------------------------------------------------------------------------------


def test_visibility_by_hand():
    square = [shapely.Polygon([(0, 0), (2, 0), (2, 2), (0, 2)])]
    assert segment_free((0, 0), (2, 0), square)  # along an edge
    assert segment_free((-1, -1), (1, -1), square)
    assert segment_free((-1, 1), (1, 3), square)  # through the corner (0, 2) only
    assert not segment_free((0, 0), (2, 2), square)  # the diagonal
    assert not segment_free((-1, 1), (3, 1), square)
    assert not segment_free((1, 1), (1, 1), square)  # a point inside
    assert segment_free((0, 1), (0, 1), square)  # a point on the boundary


def test_visibility_matches_relate_reference():
    tmap = load_tether_map(HERE / "map_tether_many.json")
    polygons = [shapely.Polygon(p) for p in tmap.env.obstacle_vertices]
    rng = np.random.default_rng(2)
    pts = np.vstack([*tmap.env.obstacle_vertices, rng.uniform(0, 100, (40, 2))])
    i, j = np.triu_indices(len(pts), k=1)
    free = segments_free(pts[i], pts[j], polygons)
    expected = [
        not any(
            shapely.LineString([pts[u], pts[v]]).relate_pattern(p, "T********") for p in polygons
        )
        for u, v in zip(i, j, strict=True)
    ]
    assert free.tolist() == expected
    assert segments_free(pts[i], pts[j], shapely.STRtree(polygons)).tolist() == expected
    for k in range(0, len(i), 97):
        assert segment_free(pts[i[k]], pts[j[k]], polygons) == free[k]
    assert 0.1 < free.mean() < 0.9
