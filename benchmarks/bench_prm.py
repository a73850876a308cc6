"""PRM on the planar arm: ``run_PRM(700, ceil(10 ln n))`` per seed against an earlier version of
the package, its paths shortened by ``twoD.shortcut.shortcut``, and the whole P1/P2 study.

Side by side. The same runs of this checkout and of ``BASELINE`` (a commit of this repository,
checked out into a temporary work tree that is removed afterwards), interleaved seed by seed:
seed 0 of the baseline, seed 0 of this checkout, seed 1 of the baseline, and so on, each run in a
process of its own, its time measured inside the planner (``PlanResult.runtime_s`` of
``PRMController(start, goal, bb, seed).plan(n, k)``, what ``run_PRM`` runs). A slow spell of
the machine then falls on both alike. Every path of this checkout is re-checked densely
(every configuration ``DENSE_STEP`` rad apart along it valid).

The shortcut figures: per seed, ``shortcut(path, bb, seed=seed)`` with its default settings on
the seed's ``run_PRM`` path; median cost before and after, median added time, and the dense
re-check of every shortened path.
"""

from __future__ import annotations

import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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
ROOT = Path(__file__).resolve().parent.parent
# The commit before the PRM checked each node once and kept proven clearances (the figures the
# README compares with).
BASELINE = "59e4a84"

# One run, in a process of its own, of the tree given as its first argument.
ONE_RUN = """
import json, math, sys
sys.path.insert(0, sys.argv[1])
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.prm import PRMController
env = MapEnvironment(sys.argv[1] + "/twoD/map_mp.json")
bb = BuildingBlocks2D(env)
n, k, seed = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
plan = PRMController(env.start, env.goal, bb, seed=seed).plan(n, k)
path = None if plan.path is None else plan.path.tolist()
print(json.dumps({"runtime_s": plan.runtime_s, "cost": plan.cost, "edges": plan.edges,
                  "path": path}))
"""


def dense_recheck(bb: BuildingBlocks2D, path: np.ndarray) -> bool:
    """Whether every configuration along ``path``, at most DENSE_STEP apart, is valid."""
    for a, b in zip(path[:-1], path[1:], strict=True):
        s = np.linspace(0.0, 1.0, max(2, math.ceil(np.linalg.norm(b - a) / DENSE_STEP) + 1))
        if not np.all(bb.config_validity_checker((1 - s)[:, None] * a + s[:, None] * b)):
            return False
    return True


def one_run(tree: Path, n: int, k: int, seed: int) -> dict:
    """``plan(n, k)`` of seed ``seed`` in a fresh process importing the package at ``tree``."""
    out = subprocess.run(
        [sys.executable, "-c", ONE_RUN, str(tree), str(n), str(k), str(seed)],
        capture_output=True, text=True, check=True, cwd=tree,
    )  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def side_by_side(bb: BuildingBlocks2D, k: int) -> None:
    """The baseline and this checkout, seed by seed in alternation (module docstring)."""
    with tempfile.TemporaryDirectory(prefix="bench-prm-") as tmp:
        baseline = Path(tmp) / "baseline"
        made = subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(baseline), BASELINE],
            capture_output=True, text=True,
        )  # fmt: skip
        if made.returncode:
            print(f"side by side: baseline {BASELINE} not available ({made.stderr.strip()})")
            return
        try:
            rows = []
            for seed in SEEDS:
                old, new = one_run(baseline, N, k, seed), one_run(ROOT, N, k, seed)
                ok = new["path"] is not None and dense_recheck(bb, np.array(new["path"]))
                rows.append((seed, old, new, ok))
                print(
                    f"seed {seed}: {BASELINE} {old['runtime_s']:.3f} s, this checkout "
                    f"{new['runtime_s']:.3f} s (ratio {new['runtime_s'] / old['runtime_s']:.2f}); "
                    f"edges {old['edges']} / {new['edges']}, cost {old['cost']} / {new['cost']}, "
                    f"dense re-check {'passed' if ok else 'FAILED'}",
                    flush=True,
                )
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(baseline)],
                capture_output=True,
            )
    old_t = statistics.median(r[1]["runtime_s"] for r in rows)
    new_t = statistics.median(r[2]["runtime_s"] for r in rows)
    ratios = [r[2]["runtime_s"] / r[1]["runtime_s"] for r in rows]
    costs = [[r[i]["cost"] for r in rows if r[i]["cost"] is not None] for i in (1, 2)]
    print(
        f"run_PRM({N}, k = {k}) side by side, seeds {SEEDS.start}..{SEEDS.stop - 1}: median "
        f"{new_t:.3f} s against {old_t:.3f} s at {BASELINE} (ratio of medians "
        f"{new_t / old_t:.2f}, per seed {min(ratios):.2f}-{max(ratios):.2f}); median cost "
        f"{statistics.median(costs[1]):.3f} against {statistics.median(costs[0]):.3f} rad; "
        f"dense re-check {sum(r[3] for r in rows)}/{len(rows)} paths pass"
    )


def main() -> None:
    env = MapEnvironment()
    bb = BuildingBlocks2D(env)
    k = resolve_k(RULE, N, bb.dof)
    side_by_side(bb, k)

    short, times = [], []
    for seed in SEEDS:
        plan = PRMController(env.start, env.goal, bb, seed=seed).plan(N, k)
        times.append(plan.runtime_s)
        if plan.path is not None:
            path, result = shortcut(plan.path, bb, seed=seed)
            short.append((result, dense_recheck(bb, path)))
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

    t0 = time.perf_counter()
    study = prm_study.compute(bb, seeds=SEEDS)
    total = time.perf_counter() - t0
    runs, summary = study.runs, study.summary
    median = prm_study.median_cost(summary, RULE, N)
    shown = "no path" if median is None else f"{median:.3f} rad"
    ok = sum(r["success"] for r in runs)
    print(
        f"prm study ({len(prm_study.NS)} n x {len(prm_study.RULES)} k rules x {len(SEEDS)} seeds "
        f"= {len(runs)} fresh runs, {ok} found a path, {study.timing['runs']} timed runs in "
        f"{study.timing['rounds']} rounds): {total:.1f} s; median cost at n = {N}, "
        f"k = ceil(10 ln n): {shown}"
    )
