"""UR5e planning: the generic PRM and the goal-biased RRT, conf1 -> conf2 (section 5.2.4), env 1.

Figures:
- PRM (k by the k-PRM* rule, k = ceil(e (1 + 1/d) ln n)) for a few n over SEEDS seeds, with the
  local planner's edge check (configurations 0.1 rad apart) and with certified edges (whole edges
  proven collision free, the default of ``run.py ur5e-prm``): success rate, median wall time of
  ``run_PRM`` (sampling, connecting, query) and median path cost; for the certified PRM at
  SHORTCUT_N, the paths shortened by ``twoD.shortcut.shortcut`` (default settings, the run's seed):
  median cost before and after, median added time;
- RRT (maximum step 0.5 in the UR5e metric, at most 20,000 samples, certified edges) for p_bias
  0.05 and 0.2 over RRT_SEEDS seeds: success rate, median and worst time, median samples, median
  cost;
- the batched edge check ``edge_validity_checker`` on EDGES random edges 1 rad long (11
  configurations each at resolution 0.1): edges per second, next to ``local_planner`` called edge
  by edge on the first LOOP_EDGES of them (the verdicts agree), and the certified check.
Costs are in the UR5e metric sqrt(sum_i w_i dq_i^2), radians; the straight conf1 -> conf2 (blocked
by the wall) would cost 0.709.
"""

from __future__ import annotations

import time

import numpy as np

from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import query
from twoD.planning import PlanResult
from twoD.prm import PRMController, resolve_k
from twoD.rrt import RRTPlanner
from twoD.shortcut import shortcut

CONF1, CONF2 = query(1)
PRM_NS = {"local planner": (100, 200, 300, 500), "certified": (100, 200, 500)}
SHORTCUT_N = 200
SEEDS = 5
RRT_P_BIAS = (0.05, 0.2)
RRT_SEEDS = 10
EDGES = 5_000
LOOP_EDGES = 500


def blocks(env_idx: int = 1, **kwargs) -> BuildingBlocks3D:
    return BuildingBlocks3D.for_env(env_idx, **kwargs)


def _median(values) -> str:
    return f"{np.median(values):.3f}" if len(values) else "-"


def _times_and_costs(results: list[PlanResult]) -> tuple[list[float], list[float]]:
    """Wall time (s) of every run, and the cost of every run that found a path."""
    return [r.runtime_s for r in results], [r.cost for r in results if r.success]


def bench_prm(edges: str) -> None:
    bb = blocks(certify_edges=edges == "certified")
    print(f"PRM, env 1, conf1 -> conf2, k-PRM* rule, {edges} edges, seeds 0..{SEEDS - 1}:")
    for n in PRM_NS[edges]:
        k = resolve_k("kprm", n, bb.dof)
        plans = [PRMController(CONF1, CONF2, bb, seed=seed).plan(n, k) for seed in range(SEEDS)]
        times, costs = _times_and_costs(plans)
        print(
            f"  n = {n:4d}, k = {k}: success {len(costs)}/{SEEDS}, median time "
            f"{_median(times)} s, median cost {_median(costs)}, median edges "
            f"{np.median([p.edges for p in plans]):.0f}"
        )
        if edges == "certified" and n == SHORTCUT_N:
            short = [shortcut(p.path, bb, seed=s)[1] for s, p in enumerate(plans) if p.success]
            print(
                f"  n = {n:4d}, shortcut: median cost {_median([r.cost_before for r in short])} -> "
                f"{_median([r.cost_after for r in short])}, median added time "
                f"{_median([r.seconds for r in short])} s, median edges checked "
                f"{np.median([r.edges_checked for r in short]):.0f}"
            )


def bench_rrt() -> None:
    print(f"RRT, env 1, conf1 -> conf2, max step 0.5, certified edges, seeds 0..{RRT_SEEDS - 1}:")
    bb = blocks(certify_edges=True)
    for p_bias in RRT_P_BIAS:
        results = [
            RRTPlanner(bb, CONF1, CONF2, max_step=0.5, p_bias=p_bias, seed=seed).plan()
            for seed in range(RRT_SEEDS)
        ]
        times, costs = _times_and_costs(results)
        print(
            f"  p_bias {p_bias:.2f}: success {len(costs)}/{RRT_SEEDS}, median time "
            f"{_median(times)} s (worst {max(times):.3f} s), median samples "
            f"{np.median([r.iterations for r in results]):.0f}, median cost {_median(costs)}"
        )


def bench_edges() -> None:
    bb = blocks(certify_edges=False)  # the local planner's configurations, batched
    rng = np.random.default_rng(0)
    a = rng.uniform(-np.pi, np.pi, size=(EDGES, 6))
    direction = rng.normal(size=(EDGES, 6))
    b = a + direction / np.linalg.norm(direction, axis=1, keepdims=True)
    bb.edge_validity_checker(a[:100], b[:100])  # warm up
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        valid = bb.edge_validity_checker(a, b)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    looped = [bb.local_planner(p, q) for p, q in zip(a[:LOOP_EDGES], b[:LOOP_EDGES], strict=True)]
    loop_rate = LOOP_EDGES / (time.perf_counter() - t0)
    configs = len(bb.local_planner_configs(a[0], b[0]))
    t0 = time.perf_counter()
    certified = bb.certified_edge_validity_checker(a, b)
    certified_rate = EDGES / (time.perf_counter() - t0)
    print(
        f"edge_validity_checker (local planner mode), env 1, {EDGES} random edges 1 rad "
        f"long ({configs} configurations each): {EDGES / min(times):,.0f} edges/s (best of 3), "
        f"{valid.mean():.1%} valid; local_planner edge by edge {loop_rate:,.0f} edges/s; "
        f"verdicts agree: {np.array_equal(looped, valid[:LOOP_EDGES])}"
    )
    print(
        f"certified_edge_validity_checker, the same edges: {certified_rate:,.0f} edges/s, "
        f"{certified.mean():.1%} certified valid (all of them valid above: "
        f"{bool(np.all(valid[certified]))})"
    )


def main() -> None:
    for edges in PRM_NS:
        bench_prm(edges)
    bench_rrt()
    bench_edges()
