"""What the writeup states about the P1/P2 runtimes: how a run's repeats agree, how the seeds of
one point agree, and how much of a run's time its checked candidate edges explain.

Every function takes the study's runs (``prm_study.PRMStudy.runs``: one dict per (k rule, seed,
n) with runtime_s, the median of the run's repeats in seconds, runtime, their
``exercises.timing.summary``, and checked_edges, the candidate edges the run's roadmap checked)
and returns plain JSON data; ``exercises.prm_analysis.analyse`` puts them into the ``analysis``
object of prm_study.json.
"""

from __future__ import annotations

import numpy as np

from exercises.fits import line_fit


def repeat_spread(runs: list[dict]) -> dict | None:
    """How the repeats of the runs (``runtime``, ``exercises.timing.summary``) agree: the
    fewest and most repeats of a run, the median and largest spread (slowest / fastest repeat)
    and the number of unsteady runs; None without repeats."""
    timed = [r["runtime"] for r in runs if r.get("runtime")]
    if not timed:
        return None
    spread = [t["spread"] for t in timed]
    return {
        "repeats_min": min(t["repeats"] for t in timed),
        "repeats_max": max(t["repeats"] for t in timed),
        "spread_median": float(np.median(spread)),
        "spread_max": float(np.max(spread)),
        "unsteady": sum(not t["steady"] for t in timed),
    }


def seed_agreement(runs: list[dict], n_min: int = 300) -> dict | None:
    """How the seeds' runs of one (rule, n) agree in time per checked edge (``runtime_s`` over
    ``checked_edges``), n >= ``n_min``: per point the ratio of the slowest seed's to the
    fastest's, and its median and largest over the points (1 is perfect agreement). The work
    of a run is nearly proportional to its candidate edges, so a machine's slow spell shows
    here as a ratio far above 1. None when the runs do not record their checked edges."""
    groups: dict = {}
    for r in runs:
        if int(r["n"]) >= n_min:
            groups.setdefault((r["k_rule"], int(r["n"])), []).append(r)
    ratios = []
    for group in groups.values():
        if len(group) < 2:
            continue
        if not all(r.get("checked_edges") for r in group):
            return None
        per_edge = [r["runtime_s"] / r["checked_edges"] for r in group]
        ratios.append(max(per_edge) / min(per_edge))
    if not ratios:
        return None
    return {
        "n_min": n_min,
        "points": len(ratios),
        "ratio_median": float(np.median(ratios)),
        "ratio_max": float(np.max(ratios)),
    }


def runtime_fit(runs: list[dict]) -> dict | None:
    """The line runtime_s = fixed_s + per_checked_edge_s * checked_edges through every run
    (``exercises.fits.line_fit``), with its R^2 and the fewest and most checked edges of a run:
    how much of a run's time its candidate edges explain. None when the runs do not record
    their checked edges or all check the same number."""
    if not runs or not all(r.get("checked_edges") for r in runs):
        return None
    edges = [float(r["checked_edges"]) for r in runs]
    fit = line_fit(edges, [float(r["runtime_s"]) for r in runs])
    if fit is None:
        return None
    return {
        "per_checked_edge_s": fit["slope"],
        "fixed_s": fit["intercept"],
        "r2": fit["r2"],
        "runs": fit["points"],
        "checked_edges_min": int(min(edges)),
        "checked_edges_max": int(max(edges)),
    }
