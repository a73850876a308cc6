"""Inflation study speed: 9 factors x 2 environments x 100,000 samples (target <= 10 s).

Also times the same checker called one configuration at a time on a subset, for comparison with
the batch call.
"""

from __future__ import annotations

import time

from exercises import inflation_study


def main() -> None:
    samples = inflation_study.random_samples()
    cpu = time.process_time()
    study = inflation_study.compute(samples)
    cpu = time.process_time() - cpu
    once = sum(float(env.time_s.sum()) for env in study.envs)
    runs = sum(len(t) for env in study.envs for t in env.time_s_repeats)
    checking = sum(float(sum(t)) for env in study.envs for t in env.time_s_repeats)
    print(
        f"whole study, {len(study.envs)} envs x {len(inflation_study.FACTORS)} factors x "
        f"{len(samples)} samples: {study.total_time_s:.2f} s wall, {cpu:.2f} s CPU; "
        f"one check of every (env, factor) {once:.2f} s (sum of medians); the timing rule's "
        f"{runs} checks {checking:.2f} s"
    )
    for env in study.envs:
        per = ", ".join(f"{f:.1f}: {t:.3f}" for f, t in zip(env.factor, env.time_s, strict=True))
        print(f"env {env.env_idx} check time per factor (s, median of its repeats): {per}")
    n_loop = 2000
    checker = inflation_study.make_checker(1, 1.0)
    start = time.perf_counter()
    for q in samples[:n_loop]:
        checker.is_in_collision(q)
    per_conf = (time.perf_counter() - start) / n_loop
    batch = study.envs[-1].time_s[0] / len(samples)
    print(
        f"env 1, factor 1.0, one configuration per call: {1e6 * per_conf:.0f} us/conf "
        f"({per_conf * len(samples):.1f} s for {len(samples)}); batch: {1e6 * batch:.1f} us/conf"
    )
