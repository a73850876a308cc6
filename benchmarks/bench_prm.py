"""PRM on the planar arm: run_PRM(700, k = ceil(10 ln n)) per seed, and the whole P1/P2 study."""

from __future__ import annotations

import statistics
import time

from exercises import prm_study
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import PRMController, resolve_k

SEEDS = range(5)
N = 700


def main() -> None:
    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    k = resolve_k("10logn", N, bb.dof)
    times, costs = [], []
    for seed in SEEDS:
        prm = PRMController(env.start, env.goal, bb, seed=seed)
        path = prm.run_PRM(N, k)
        times.append(prm.time)
        costs.append(prm.cost)
        shown = "no path" if path is None else f"cost {prm.cost:.3f} rad"
        print(
            f"run_PRM({N}, k={k}) seed {seed}: {prm.time:.3f} s, "
            f"{prm.nodes} nodes, {prm.edges} edges, {shown}",
            flush=True,
        )
    found = [c for c in costs if c is not None]
    quality = f"median cost {statistics.median(found):.3f} rad" if found else "no path"
    print(
        f"run_PRM({N}, k=ceil(10 ln n)={k}): median {statistics.median(times):.3f} s, "
        f"best {min(times):.3f} s over {len(times)} seeds; {quality} "
        f"({len(found)}/{len(costs)} found)"
    )

    t0 = time.perf_counter()
    runs = prm_study.run_study(bb, seeds=SEEDS)
    total = time.perf_counter() - t0
    summary = prm_study.summarise(runs)
    median = prm_study.median_cost(summary)
    shown = "no path" if median is None else f"{median:.3f} rad"
    ok = sum(r["success"] for r in runs)
    print(
        f"prm study ({len(prm_study.NS)} n x {len(prm_study.RULES)} k rules x {len(SEEDS)} seeds "
        f"= {len(runs)} runs, {ok} found a path): {total:.1f} s; median cost at n = 700, "
        f"k = ceil(10 ln n): {shown}"
    )
