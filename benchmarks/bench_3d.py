"""UR5e collision checking: the batch ``is_in_collision`` on 100,000 random configurations.

Figures per environment (0: floor and self-collision only; 1: a wall of 56 spheres):
- the batch checker on all 100,000 configurations (wall time, best of 3 runs; its CPU time,
  which a busy machine disturbs less) and its peak memory;
- next to it, in the same run, a straightforward per-configuration loop (each configuration's
  spheres from ``conf2sphere_coords``, every checked link pair and every obstacle by numpy
  broadcasting), timed on the first LOOP_SAMPLES configurations and scaled to 100,000;
  both give the same verdicts on those configurations.
The configurations are numpy.random.default_rng(0).uniform(-pi, pi, (100000, 6)), radians.

Edge checks, env 1: EDGES edges between valid configurations, each a fifth of the way from one
random valid configuration towards another (numpy.random.default_rng(1)), checked in the same run
by ``edge_validity_checker`` in the local planner's mode (resolution 0.1, blind between its
configurations) and by ``certified_edge_validity_checker`` (whole edges proven free), alternating,
REPEATS times each: the median rate of each, their ratio, the configurations each evaluates per
edge, the share of edges each accepts, and whether every certified edge is local-planner valid.
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np

from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.kinematics import SELF_COLLISION_PAIRS, Transform, UR5e_PARAMS

N_SAMPLES = 100_000
LOOP_SAMPLES = 2_000
EDGES = 5_000
REPEATS = 3


def loop_in_collision(transform: Transform, env: Environment, conf: np.ndarray) -> bool:
    """One configuration, checked link pair by link pair (the per-configuration reference)."""
    spheres = transform.conf2sphere_coords(conf)
    radius = transform.sphere_radius
    for link_a, link_b in SELF_COLLISION_PAIRS:
        gap = np.linalg.norm(spheres[link_a][:, None] - spheres[link_b][None], axis=-1)
        if np.any(gap < radius[link_a] + radius[link_b]):
            return True
    for link, centres in spheres.items():
        if link != "shoulder_link" and np.any(centres[:, 2] < radius[link]):
            return True
        if len(env.obstacles):
            gap = np.linalg.norm(centres[:, None] - env.obstacles[None], axis=-1)
            if np.any(gap < radius[link] + env.radius):
                return True
    return False


def main() -> None:
    bench_collision()
    bench_edges()


def bench_collision() -> None:
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(N_SAMPLES, 6))
    params = UR5e_PARAMS()
    transform = Transform(params)
    print(f"is_in_collision, {N_SAMPLES} random configurations, inflation 1.0")
    for env_idx in (0, 1):
        env = Environment(env_idx)
        bb = BuildingBlocks3D(transform, params, env)
        bb.is_in_collision(q[:1000])  # warm up
        times, cpu = [], []
        for _ in range(3):
            t0, c0 = time.perf_counter(), time.process_time()
            verdicts = bb.is_in_collision(q)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        tracemalloc.start()
        bb.is_in_collision(q)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        t0 = time.perf_counter()
        looped = [loop_in_collision(transform, env, conf) for conf in q[:LOOP_SAMPLES]]
        loop_s = (time.perf_counter() - t0) * N_SAMPLES / LOOP_SAMPLES
        agree = np.array_equal(looped, verdicts[:LOOP_SAMPLES])
        print(
            f"env {env_idx} ({len(env.obstacles)} obstacle spheres): batch {min(times):.3f} s "
            f"(best of 3; runs {', '.join(f'{t:.3f}' for t in times)}; "
            f"CPU {min(cpu):.3f} s), peak memory "
            f"{peak / 2**20:.0f} MiB, {verdicts.mean():.1%} colliding; "
            f"per-configuration loop {loop_s:.1f} s (timed on {LOOP_SAMPLES}, scaled), "
            f"speed-up {loop_s / min(times):.0f}x, verdicts agree: {agree}"
        )


def bench_edges() -> None:
    params = UR5e_PARAMS()
    transform = Transform(params)
    bb = BuildingBlocks3D(transform, params, Environment(1), resolution=0.1, certify_edges=False)
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, size=(20 * EDGES, 6))
    free = q[bb.config_validity_checker(q)][: 2 * EDGES]
    a = free[:EDGES]
    b = a + 0.2 * (free[EDGES:] - a)
    length = np.linalg.norm(b - a, axis=1).mean()
    print(f"edge checks, env 1, {EDGES} edges between valid configurations, mean {length:.2f} rad")
    certified = bb.certified_check
    evaluations = [0]
    evaluate = certified.evaluate

    def counting(checker, configs):
        evaluations[0] += len(configs)
        return evaluate(checker, configs)

    certified.evaluate = counting  # counts the configurations the bisection evaluates
    bb.edge_validity_checker(a[:100], b[:100])  # warm up both
    bb.certified_edge_validity_checker(a[:100], b[:100])
    rates = {"local": [], "certified": []}
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        local = bb.edge_validity_checker(a, b)
        rates["local"].append(EDGES / (time.perf_counter() - t0))
        evaluations[0] = 0
        t0 = time.perf_counter()
        proven = bb.certified_edge_validity_checker(a, b)
        rates["certified"].append(EDGES / (time.perf_counter() - t0))
    local_rate, proven_rate = np.median(rates["local"]), np.median(rates["certified"])
    runs = ", ".join(f"{r / 1000:.1f}" for r in rates["local"])
    print(
        f"edge_validity_checker, local planner mode: {local_rate / 1000:.1f} k edges/s (median of "
        f"{REPEATS}: {runs} k), {bb.local_check.counts(a, b).mean():.1f} configurations per edge, "
        f"{local.mean():.1%} valid"
    )
    runs = ", ".join(f"{r / 1000:.1f}" for r in rates["certified"])
    print(
        f"certified_edge_validity_checker, the same edges: {proven_rate / 1000:.1f} k edges/s "
        f"(median of {REPEATS}: {runs} k), {proven_rate / local_rate:.2f} x the local planner's; "
        f"{evaluations[0] / EDGES:.2f} configurations evaluated per edge, {proven.mean():.1%} "
        f"certified valid, all of them local-planner valid: {bool(np.all(local[proven]))}"
    )
