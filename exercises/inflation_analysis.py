"""What the writeup states of the inflation study (spec 5.2.5), per environment: the counts'
totals and extremes, the checking time's range and trend against the factor, and what the
obstacles add to it.

Every function takes an ``exercises.inflation_study.EnvStudy`` (``env``: per factor the median
check time ``time_s`` [s], its repeats ``time_s_repeats``, ``in_collision``,
``false_negatives`` and ``false_positives``) and, where the other environments matter, the
``InflationStudy`` (``study``); ``analyse`` is each environment's ``analysis`` in
inflation_study.json.
"""

from __future__ import annotations

import numpy as np

from exercises.fits import line_fit
from exercises.inflation_bound import F_MIN


def trend(env) -> dict:
    """How the checking time changes with the factor: the medians [s] at the first and the last
    factor, their ratio minus 1, whether the two factors' ranges of repeats are apart (the
    change exceeds the spread), how many steps between neighbouring factors fall, and the
    least-squares line of the medians against the factor (``exercises.fits.line_fit``: seconds
    per unit of factor and R^2, near 1 for a steady trend, near 0 for none; None with a single
    factor)."""
    med = np.asarray(env.time_s, dtype=float)
    first, last = env.time_s_repeats[0], env.time_s_repeats[-1]
    apart = max(first) < min(last) or max(last) < min(first)
    fit = line_fit(env.factor, med)
    return {
        "time_first_s": float(med[0]),
        "time_last_s": float(med[-1]),
        "time_change": float(med[-1] / med[0] - 1),
        "time_falls": bool(med[-1] < med[0]),
        "time_ranges_apart": bool(apart),
        "falling_steps": int(np.sum(np.diff(med) < 0)),
        "steps": len(med) - 1,
        "time_slope_s_per_factor": None if fit is None else fit["slope"],
        "time_r2": None if fit is None else fit["r2"],
    }


def obstacle_stage(env, study) -> dict | None:
    """What the obstacles add to the time in ``env`` over the empty environment 0 (None when
    ``env`` is 0 or the study lacks environment 0): per factor the samples that reach the
    obstacle check (those free of the floor and of self-collision: free in environment 0), the
    extra median time [s], and the least-squares line extra = fixed + per_sample * reaching over
    the factors (seconds, with its R^2; None when fewer than two factors differ in reaching
    samples)."""
    empty = next((e for e in study.envs if e.env_idx == 0), None)
    if env.env_idx == 0 or empty is None:
        return None
    reach = study.n_samples - np.asarray(empty.in_collision, dtype=float)
    extra = np.asarray(env.time_s) - np.asarray(empty.time_s)
    fit = line_fit(reach, extra)
    return {
        "reaching_obstacle_check": reach.astype(int).tolist(),
        "reaching_fraction": (reach / study.n_samples).tolist(),
        "extra_time_s": extra.tolist(),
        "extra_time_per_reaching_sample_s": None if fit is None else fit["slope"],
        "extra_time_fixed_s": None if fit is None else fit["intercept"],
        "extra_time_r2": None if fit is None else fit["r2"],
    }


def analyse(env, study) -> dict:
    """What the writeup states of one environment: totals and extremes of the counts, the time's
    range and trend (``trend``), what the obstacles add (``obstacle_stage``), collision and
    false-positive shares, the first factor at which every sample collides (None if none), the
    spheres of the model per factor, and the false negatives of all environments together.

    Fractions are of the ``n_samples`` samples, except ``false_positives_last_of_free``: the
    false positives at the largest factor over the samples free at factor 1.0.
    """
    n = study.n_samples
    hits, fp = env.in_collision, env.false_positives
    every = [float(f) for f, h in zip(env.factor, hits, strict=True) if h == n]
    return {
        "false_negatives_total": int(np.sum(env.false_negatives)),
        "false_negatives_max": int(np.max(env.false_negatives)),
        "false_positives_max": int(np.max(fp)),
        "time_min_s": float(np.min(env.time_s)),
        "time_max_s": float(np.max(env.time_s)),
        "time_ratio": float(np.max(env.time_s) / np.min(env.time_s)),
        **trend(env),
        "obstacle_stage": obstacle_stage(env, study),
        "free_first": int(n - hits[0]),
        "in_collision_fraction_first": float(hits[0] / n),
        "in_collision_fraction_last": float(hits[-1] / n),
        "false_positives_fraction_last": float(fp[-1] / n),
        "false_positives_last_of_free": float(fp[-1] / max(n - hits[0], 1)),
        "all_collide_from": round(every[0], 10) if every else None,
        "spheres_total": {f: sum(links.values()) for f, links in study.spheres.items()},
        "false_negatives_all_envs": int(sum(np.sum(e.false_negatives) for e in study.envs)),
        "false_negatives_guaranteed_zero": [round(float(f), 10) for f in env.factor if f >= F_MIN],
    }
