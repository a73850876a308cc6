"""Tethered point robot: the homotopy-augmented visibility graph G_h and shortest queries.

The written answers of section 3 (points 1 to 4 below) are stated here once; the code they
describe is `twoD.tether_planner` (G_h, ``classes_at``, ``query``) and `twoD.tether_map` (map
files, solving a map, the growth of G_h with L), whose names this module re-exports.

A point robot moves in the plane among pairwise disjoint polygonal obstacles; a taut elastic cable
of length at most ``L`` joins it to a fixed base ``p_b``. Obstacle boundaries are free (the robot
and the cable may graze them); obstacle interiors are not. All lengths are in map units.

1. Structure of a path. A placement is (robot position, homotopy class of the cable); the cable
   is the shortest curve from ``p_b`` to the robot in its class, so its length is a function of the
   placement. A motion from (p_s, w_s) is a polyline of the robot that bends only at obstacle
   vertices; its class evolves continuously and the target placement is (p_t, w_t) for some w_t.
   The optimal motion first retracts along the start cable from p_s back to one of its vertices
   (possibly p_s itself, a zero retraction), then follows the taut path from there to p_t in the
   class of ``reverse(start cable) + target cable``. Why: the free space with its path metric is
   locally CAT(0) (near a boundary point it is a convex set, or at a convex obstacle corner a
   Euclidean sector wider than pi), so by Cartan-Hadamard its universal cover is CAT(0). There the
   cable length is the distance to the lifted base, convex along every straight move, and the
   ball "cable <= L" is geodesically convex. Hence the constraint never binds between bends: the
   optimum is the cover's geodesic from the start lift to the nearest target lift whose cable is
   <= L, and checking the constraint at the bend points suffices. The geodesic shares its first
   part with the start cable (the retraction, ``TetherQuery.retract`` segments) up to the cable
   vertex where the two part. The robot may drive over its cable: only placements matter.
2. Encoding (the h-signature). Each obstacle ``i`` gets a reference point inside it (distinct x
   coordinates, none equal to a vertex x) and a ray straight up. A curve's word lists, in the order
   it meets them, the rays it crosses: letter ``+(i + 1)`` when crossing ray i from left to right,
   ``-(i + 1)`` from right to left (1-based so that the sign is never lost). Adjacent inverse pairs
   cancel (free-group reduction); equal neighbours do not merge (``(1, 1)`` circles twice). Two
   curves with the same end points are homotopic exactly when their reduced words are equal, so
   a class is a tuple of signed obstacle numbers. A point on a ray's line counts as left of it,
   so a base or query point on a ray needs no nudging (conventions and code: `twoD.homotopy`).
   Cost: O(n) per straight segment for n obstacles.
3. G_h, the homotopy-augmented visibility graph. G is the visibility graph of the obstacle
   vertices plus ``p_b``; c(u, v) is the word of edge u -> v (c(v, u) is its inverse). A node of
   G_h is (vertex, reduced word). Dijkstra from (p_b, ()) with priority g = cable length: pop
   (v, w), settle it once, push (u, reduce(w + c(v, u))) with g + |vu| for every neighbour u,
   dropping pushes with g > L. A shortest curve in a class bends only at obstacle vertices, so the
   settled g is the taut cable's length and the parent chain is the cable. The search stops when
   the heap is empty; it is finite because a disc of radius L in the cover holds finitely many
   lifts of each vertex. Edges of G_h join (v, w) and (u, reduce(w + c(v, u))) when both are
   nodes. Cost: O(|E_h| log |E_h|) with |E_h| <= |V_h| * max degree of G (O(n^2) edges in G for
   n obstacle vertices). |V_h| grows with L: linearly around a single obstacle (one more class
   each way per loop that fits), exponentially with several (as reduced words of a length do).
4. Queries (p_s, p_t, w_s). New vertices: the start placement (p_s, w_s), and one target
   placement (p_t, w) for every class w whose cable at p_t is <= L (``classes_at``). New edges:
   from (p_s, w_s) to (u, reduce(w_s + c(p_s, u))) for every vertex u that p_s sees, when that
   node is in G_h; from every G_h node (v, w) with v seeing p_t to (p_t, reduce(w + c(v, p_t))) when
   that target placement is admissible; and p_s -> p_t directly when they see each other. The
   start cable is the best (u, w) in G_h with reduce(w + c(u, p_s)) = w_s (rejected when none has
   length <= L). A Dijkstra from (p_s, w_s) over G_h and these new parts, edge cost = robot
   travel, stops at the first target placement popped: that is the optimal motion (by point 1 it
   needs no check between nodes), its word the final class. Cost: O(n m) visibility for the two
   points (n vertices, m obstacle edges), O(|V_h|) for the classes at p_t, plus
   O(|E_h| log |E_h|) for the search, usually far less as it stops at the first target.
"""

from __future__ import annotations

from twoD.environment import HERE
from twoD.tether_map import TetherMap, load_tether_map, planner_for, solve_map
from twoD.tether_planner import Key, TetherClass, TetherPlanner, TetherQuery

__all__ = [
    "HERE",
    "Key",
    "TetherClass",
    "TetherMap",
    "TetherPlanner",
    "TetherQuery",
    "load_tether_map",
    "planner_for",
    "solve_map",
]
