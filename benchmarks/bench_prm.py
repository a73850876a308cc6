"""PRM on the planar arm: ``run_PRM(700, ceil(10 ln n))`` per seed, its paths shortened by
``twoD.shortcut.shortcut``, the study's points at the same n and k, and the whole P1/P2 study.

The shortcut figures: per seed, ``shortcut(path, bb, seed=seed)`` with its default settings on
the seed's ``run_PRM`` path; median cost before and after, median added time (wall clock, next to
the PRM's own), and a dense re-check of every shortened path (every configuration
DENSE_STEP rad apart along it valid).

``run_PRM`` samples its 700 milestones in one call; the study's points use milestones sampled in
chunks of 100 (the spec's TIP) and build the same kind of roadmap on them, so their median cost is
the study's (the two sets of milestones differ, hence so do the costs).
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from exercises import prm_study
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import PRMController, resolve_k
from twoD.shortcut import shortcut

SEEDS = range(5)
N = 700
RULE = "10logn"
DENSE_STEP = 0.002  # radians


def dense_recheck(bb: BuildingBlocks2D, path: np.ndarray) -> bool:
    """Whether every configuration along ``path``, at most DENSE_STEP apart, is valid."""
    for a, b in zip(path[:-1], path[1:], strict=True):
        s = np.linspace(0.0, 1.0, max(2, math.ceil(np.linalg.norm(b - a) / DENSE_STEP) + 1))
        if not np.all(bb.config_validity_checker((1 - s)[:, None] * a + s[:, None] * b)):
            return False
    return True


def _print_summary(label: str, times: list[float], costs: list) -> None:
    """One line: median and best time over the seeds, median cost of those that found a path."""
    found = [c for c in costs if c is not None]
    quality = f"median cost {statistics.median(found):.3f} rad" if found else "no path"
    print(
        f"{label}: median {statistics.median(times):.3f} s, best {min(times):.3f} s over "
        f"{len(times)} seeds; {quality} ({len(found)}/{len(costs)} found)"
    )


def main() -> None:
    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    k = resolve_k(RULE, N, bb.dof)
    times, costs, short = [], [], []
    for seed in SEEDS:
        plan = PRMController(env.start, env.goal, bb, seed=seed).plan(N, k)
        times.append(plan.runtime_s)
        costs.append(plan.cost)
        shown = "no path" if plan.path is None else f"cost {plan.cost:.3f} rad"
        if plan.path is not None:
            path, result = shortcut(plan.path, bb, seed=seed)
            short.append((result, dense_recheck(bb, path)))
            shown += (
                f"; shortcut {result.cost_after:.3f} rad in {result.seconds * 1000:.0f} ms "
                f"({result.edges_checked} edges checked)"
            )
        print(
            f"run_PRM({N}, k={k}) seed {seed}: {plan.runtime_s:.3f} s, {plan.nodes} nodes, "
            f"{plan.edges} edges, {shown}",
            flush=True,
        )
    _print_summary(f"run_PRM({N}, k=ceil(10 ln n)={k})", times, costs)
    if short:
        results = [r for r, _ in short]
        before = statistics.median(r.cost_before for r in results)
        print(
            f"shortcut of those paths: median cost {before:.3f}"
            f" -> {statistics.median(r.cost_after for r in results):.3f} rad, median added time "
            f"{statistics.median(r.seconds for r in results) * 1000:.0f} ms (the PRM's "
            f"{statistics.median(times) * 1000:.0f} ms), dense re-check at {DENSE_STEP} rad: "
            f"{sum(ok for _, ok in short)}/{len(short)} paths pass"
        )

    times, costs = [], []
    for seed in SEEDS:
        prm = PRMController(env.start, env.goal, bb, seed=seed)
        milestones, sample_s = prm.sample_milestones(prm_study.NS)
        plan = prm.plan(N, k, milestones)
        runtime = sample_s[:, 1].sum() + plan.runtime_s
        times.append(runtime)
        costs.append(plan.cost)
        shown = "no path" if plan.cost is None else f"cost {plan.cost:.3f} rad"
        print(
            f"study point n = {N}, k = {k} seed {seed}: {runtime:.3f} s "
            f"(sampling {sample_s[:, 1].sum():.3f} s), {plan.nodes} nodes, {plan.edges} edges, "
            f"{shown}",
            flush=True,
        )
    _print_summary(f"study points n = {N}, k = ceil(10 ln n)", times, costs)

    t0 = time.perf_counter()
    study = prm_study.compute(bb, seeds=SEEDS)
    total = time.perf_counter() - t0
    runs, summary = study.runs, study.summary
    median = prm_study.median_cost(summary, RULE, N)
    shown = "no path" if median is None else f"{median:.3f} rad"
    ok = sum(r["success"] for r in runs)
    print(
        f"prm study ({len(prm_study.NS)} n x {len(prm_study.RULES)} k rules x {len(SEEDS)} seeds "
        f"= {len(runs)} fresh runs, {ok} found a path): {total:.1f} s; median cost at n = {N}, "
        f"k = ceil(10 ln n): {shown}"
    )
