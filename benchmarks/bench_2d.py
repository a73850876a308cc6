"""Planar arm: configurations and edges checked per second, batch code against a shapely loop.

``python -m benchmarks 2d``. Three workloads on the motion-planning map, each also run through the
straightforward per-configuration loop with shapely objects (on a subset, rate extrapolated):

- uniform: configurations uniform in the joint box [-pi, pi]^4 (about 95% leave the map);
- in bounds: uniform samples whose joints all lie inside the map (obstacle and self-collision
  tests needed for every one);
- edges: the roadmap edges of a PRM with 700 valid milestones, each joined to its k = 20 and
  k = 70 nearest neighbours. The loop checks each edge with shapely at a fixed joint step of
  0.02 rad (stopping at the first collision), which is only approximate; the batch checker is
  certified (see ``twoD.edge_bounds``).
"""

from __future__ import annotations

import math
import time

import numpy as np
import shapely
from scipy.spatial import cKDTree

from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment

SEED = 0
LOOP_STEP = 0.02  # rad, joint-space step of the shapely edge loop


def shapely_config_valid(bb: BuildingBlocks2D, q) -> bool:
    """One configuration, the straightforward way: joint loop, shapely LineStrings."""
    if any(abs(v) > math.pi for v in q):
        return False
    pts, theta = [(0.0, 0.0)], 0.0
    for qi, length in zip(q, bb.links, strict=True):
        theta += qi
        x, y = pts[-1]
        pts.append((x + length * math.cos(theta), y + length * math.sin(theta)))
    (_, x1), (_, y1) = bb.env.xlimit, bb.env.ylimit
    if not all(0 <= x <= x1 and 0 <= y <= y1 for x, y in pts):
        return False
    links = [shapely.LineString(pts[i : i + 2]) for i in range(len(pts) - 1)]
    if any(link.intersects(poly) for link in links for poly in bb.env.obstacle_polygons):
        return False
    if any(abs(abs(v) - math.pi) < 1e-12 for v in q[1:]):
        return False
    return not any(links[a].intersects(links[c]) for a, c in ((0, 2), (0, 3), (1, 3)))


def shapely_edge_valid(bb: BuildingBlocks2D, qa, qb) -> bool:
    steps = max(1, math.ceil(float(np.linalg.norm(qb - qa)) / LOOP_STEP))
    return all(shapely_config_valid(bb, qa + (qb - qa) * (i / steps)) for i in range(steps + 1))


def _rate(fn, items: int, repeats: int = 5) -> float:
    """Items per second, best of ``repeats`` runs (the best run is the least disturbed by other
    work on the machine)."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return items / best


def _compare(name: str, batch_rate: float, loop_rate: float, unit: str) -> None:
    print(
        f"{name}: batch {batch_rate:,.0f} {unit}/s, shapely loop {loop_rate:,.0f} {unit}/s, "
        f"speed-up x{batch_rate / loop_rate:,.0f}",
        flush=True,
    )


def main() -> None:
    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    rng = np.random.default_rng(SEED)

    uniform = rng.uniform(-np.pi, np.pi, (1_000_000, 4))
    batch = _rate(lambda: bb.config_validity_checker(uniform), len(uniform))
    sub = uniform[:5000]
    loop = _rate(lambda: [shapely_config_valid(bb, q) for q in sub], len(sub))
    valid = bb.config_validity_checker(uniform)
    _compare(f"uniform configurations ({valid.mean():.1%} valid)", batch, loop, "configs")

    pos = bb.compute_forward_kinematics(uniform)
    inside = uniform[np.all(env.contains_points(pos), axis=1)][:40_000]
    batch = _rate(lambda: bb.config_validity_checker(inside), len(inside))
    sub = inside[:3000]
    loop = _rate(lambda: [shapely_config_valid(bb, q) for q in sub], len(sub))
    share = bb.config_validity_checker(inside).mean()
    _compare(f"in-bounds configurations ({share:.1%} valid)", batch, loop, "configs")

    nodes = uniform[valid][:700]
    tree = cKDTree(nodes)
    for k in (20, 70):
        _, nn = tree.query(nodes, k=k + 1)
        pairs = {(min(i, j), max(i, j)) for i, row in enumerate(nn) for j in row[1:]}
        idx = np.array(sorted(pairs))
        qa, qb = nodes[idx[:, 0]], nodes[idx[:, 1]]
        ok = bb.edge_validity_checker(qa, qb)
        batch = _rate(lambda qa=qa, qb=qb: bb.edge_validity_checker(qa, qb), len(qa))
        la, lb = qa[:150], qb[:150]
        pairs = list(zip(la, lb, strict=True))
        loop = _rate(lambda p=pairs: [shapely_edge_valid(bb, a, b) for a, b in p], len(la), 1)
        _compare(
            f"PRM edges, 700 nodes, k = {k} ({len(qa)} edges, {ok.mean():.1%} valid)",
            batch,
            loop,
            "edges",
        )
