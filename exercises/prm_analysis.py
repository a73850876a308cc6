"""What the writeup states about the P1/P2 runs: failures, cost rises, the rules at the largest n,
the cost-runtime front of P2.

Every function takes the study's runs (``prm_study.PRMStudy.runs``: one dict per (k rule, seed,
n) with n, k_rule, k, seed, cost (None without a path), runtime_s, success) and returns plain
JSON data: costs in radians (joint-space length, means over the seeds with a path), times in
seconds (medians over the seeds of the runs' ``runtime_s``, itself the median of a run's repeats).
``analyse`` gathers them into the ``analysis`` object of prm_study.json.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from exercises.prm_runtime import repeat_spread, runtime_fit, seed_agreement
from twoD.k_rules import K_RULE_BY_NAME

# A change of cost smaller than this (radians) is no change: costs are sums of float distances.
TOLERANCE = 1e-9
# The rules that never use more neighbours than this form the first group of the rise counts.
FEW_NEIGHBOURS = 10
# The near-best point of P2: the fastest whose mean cost is within this factor of the best.
NEAR_BEST = 1.05


def rule_labels(rule: str) -> dict:
    """The writeup's TeX label and macro key of a k rule (``twoD.k_rules.K_RULE_TABLE``); a rule
    not in the table (a plain number, say) is shown as its letters and digits in typewriter."""
    if rule in K_RULE_BY_NAME:
        return {"tex": K_RULE_BY_NAME[rule].tex, "key": K_RULE_BY_NAME[rule].key}
    key = "".join(c for c in str(rule) if c.isalnum())
    return {"tex": rf"\texttt{{{key}}}", "key": key}


class Grid:
    """The runs indexed by (rule, seed, n), with the rules (in run order), seeds and ns.

    Raises ValueError unless there is exactly one run per (rule, seed, n).
    """

    def __init__(self, runs: list[dict]):
        if not runs:
            raise ValueError("the study has no runs")
        self.runs = runs
        self.rules = list(dict.fromkeys(r["k_rule"] for r in runs))
        self.seeds = sorted({int(r["seed"]) for r in runs})
        self.ns = sorted({int(r["n"]) for r in runs})
        self.at = {(r["k_rule"], int(r["seed"]), int(r["n"])): r for r in runs}
        if len(self.at) != len(runs) or len(runs) != len(self.rules) * len(self.seeds) * len(
            self.ns
        ):
            raise ValueError("expected one run per (k_rule, seed, n)")

    def ok(self, rule: str, seed: int, n: int) -> bool:
        return bool(self.at[(rule, seed, n)]["success"])

    def cost(self, rule: str, seed: int, n: int) -> float:
        return float(self.at[(rule, seed, n)]["cost"])

    def group(self, rule: str, n: int) -> list[dict]:
        """The runs of ``rule`` at ``n``, one per seed."""
        return [self.at[(rule, s, n)] for s in self.seeds]


def failures(g: Grid) -> dict:
    """The runs without a path: how many, at which n, those at the smallest n and those later.

    ``later.places`` lists, per (rule, seed), the n > smallest n without a path; ``later.lost``
    counts those after the same rule and seed had found a path with fewer milestones.
    """
    failed = [r for r in g.runs if not r["success"]]
    first = [r for r in failed if int(r["n"]) == g.ns[0]]
    # The rules whose every seed found a path with the fewest milestones.
    connected = [
        int(g.group(rule, g.ns[0])[0]["k"])
        for rule in g.rules
        if all(r["success"] for r in g.group(rule, g.ns[0]))
    ]
    places, lost = [], 0
    for rule in g.rules:
        for seed in g.seeds:
            missed = [n for n in g.ns[1:] if not g.ok(rule, seed, n)]
            if missed:
                places.append({"rule": rule, "seed": seed, "ns": missed})
                lost += sum(any(g.ok(rule, seed, m) for m in g.ns if m < n) for n in missed)
    return {
        "count": len(failed),
        "fraction": len(failed) / len(g.runs),
        "at_n": sorted({int(r["n"]) for r in failed}),
        "at_smallest_n": {
            "count": len(first),
            "k_max": max((int(r["k"]) for r in first), default=0),
            "k_min_connecting_every_seed": min(connected) if connected else None,
        },
        "later": {
            "count": sum(len(p["ns"]) for p in places),
            "lost": lost,
            "places": places,
        },
    }


def seed_rises(g: Grid) -> dict:
    """Steps from one n to the next at which one seed's cost rose (both runs found a path).

    The steps are counted over all rules and in two groups, the rules that never use more than
    ``FEW_NEIGHBOURS`` neighbours and the others; ``largest`` is the largest rise (ties: the
    larger seed, n, then the first rule).
    """
    steps = {
        rule: [
            (g.cost(rule, s, n1) - g.cost(rule, s, n0), s, n0, n1)
            for s in g.seeds
            for n0, n1 in itertools.pairwise(g.ns)
            if g.ok(rule, s, n0) and g.ok(rule, s, n1)
        ]
        for rule in g.rules
    }
    ups = [x for rule in g.rules for x in steps[rule] if x[0] > TOLERANCE]
    count = sum(len(v) for v in steps.values())
    largest = None
    if ups:
        top = max(ups)
        rule = next(q for q in g.rules for x in steps[q] if x == top)
        largest = {"rule": rule, "seed": top[1], "n0": top[2], "n1": top[3], "rise": top[0]}
    k_max = {rule: max(int(r["k"]) for r in g.runs if r["k_rule"] == rule) for rule in g.rules}
    groups = {}
    for name, members in (
        ("few_neighbours", [q for q in g.rules if k_max[q] <= FEW_NEIGHBOURS]),
        ("more_neighbours", [q for q in g.rules if k_max[q] > FEW_NEIGHBOURS]),
    ):
        d = np.array([x[0] for q in members for x in steps[q]], dtype=float)
        up = d[d > TOLERANCE]
        groups[name] = {
            "rules": members,
            "steps": len(d),
            "rises": len(up),
            "max_rise": float(up.max()) if len(up) else None,
        }
    few, more = groups["few_neighbours"], groups["more_neighbours"]
    rarer_and_smaller = bool(
        few["steps"]
        and more["steps"]
        and more["rises"] / more["steps"] < few["rises"] / few["steps"]
        and (more["max_rise"] or 0.0) < (few["max_rise"] or 0.0)
    )
    return {
        "steps": count,
        "rises": len(ups),
        "fraction": len(ups) / count if count else None,
        "largest": largest,
        "few_neighbours_at_most": FEW_NEIGHBOURS,
        "groups": groups,
        "rarer_and_smaller_with_more_neighbours": rarer_and_smaller,
    }


def mean_rises(g: Grid) -> dict:
    """Steps of n at which a rule's mean cost (over the seeds with a path) rose, and how many of
    those rises come from which seeds found a path, not from costlier paths.

    A rise is by membership when some seed has a path at both n, the set of seeds differs, and
    the mean over the seeds with a path at both did not rise. ``example`` is the first such rise
    at which a seed joins (None when there is none); ``own`` counts the other rises.
    """
    rises = steps = membership = 0
    example = None
    for rule in g.rules:
        for n0, n1 in itertools.pairwise(g.ns):
            ok0 = [s for s in g.seeds if g.ok(rule, s, n0)]
            ok1 = [s for s in g.seeds if g.ok(rule, s, n1)]
            if not ok0 or not ok1:
                continue
            steps += 1
            m0 = float(np.mean([g.cost(rule, s, n0) for s in ok0]))
            m1 = float(np.mean([g.cost(rule, s, n1) for s in ok1]))
            if m1 <= m0 + TOLERANCE:
                continue
            rises += 1
            both = [s for s in ok0 if s in ok1]
            if ok0 == ok1 or not both:
                continue
            c0 = float(np.mean([g.cost(rule, s, n0) for s in both]))
            c1 = float(np.mean([g.cost(rule, s, n1) for s in both]))
            if c1 > c0:
                continue
            membership += 1
            joined = [s for s in ok1 if s not in ok0]
            if example is None and joined:
                late = float(np.mean([g.cost(rule, s, n1) for s in joined]))
                example = {
                    "rule": rule,
                    "n0": n0,
                    "n1": n1,
                    "mean_n0": m0,
                    "mean_n1": m1,
                    "seeds_n0": ok0,
                    "seeds_n1": ok1,
                    "seeds_both": both,
                    "both_mean_n0": c0,
                    "both_mean_n1": c1,
                    "seeds_joined": joined,
                    "joined_mean_n1": late,
                    "joined_costlier": late > c1,
                }
    return {
        "steps": steps,
        "rises": rises,
        "by_membership": membership,
        "own": rises - membership,
        "example": example,
    }


def _point(rule: str, n: int, cost: float, runtime_s: float) -> dict:
    return {"rule": rule, "n": n, "cost": cost, "runtime_s": runtime_s}


def at_largest_n(g: Grid) -> dict | None:
    """The best, worst, fastest and slowest rule at the largest n (mean costs over the seeds with
    a path, median times over all seeds; ties: the first rule), their ratios, and the fewest
    milestones with which the best rule (every seed with a path) beats the worst rule's cost
    there (``beat``, None if never), the other rules with the best mean cost (``best_ties``),
    and the pairs of rules whose every seed has the same success and cost there
    (``same_costs``).

    None when no rule found a path at the largest n.
    """
    n = g.ns[-1]
    done = {}
    for rule in g.rules:
        group = g.group(rule, n)
        costs = [float(r["cost"]) for r in group if r["success"]]
        if costs:
            done[rule] = (float(np.mean(costs)), _median_time(group))
    if not done:
        return None
    best = min(done, key=lambda r: done[r][0])
    worst = max(done, key=lambda r: done[r][0])
    fastest = min(done, key=lambda r: done[r][1])
    slowest = max(done, key=lambda r: done[r][1])
    out = {
        name: _point(rule, n, *done[rule])
        for name, rule in (
            ("best", best),
            ("worst", worst),
            ("fastest", fastest),
            ("slowest", slowest),
        )
    }
    out["best_ties"] = [r for r in done if r != best and abs(done[r][0] - done[best][0]) < 1e-9]
    per_seed = {
        rule: [(bool(r["success"]), r["cost"]) for r in g.group(rule, n)] for rule in g.rules
    }
    out["same_costs"] = [
        [a, b]
        for i, a in enumerate(g.rules)
        for b in g.rules[i + 1 :]
        if per_seed[a] == per_seed[b]
    ]
    out["time_ratio"] = done[slowest][1] / done[fastest][1]
    out["cost_gain"] = 1 - done[best][0] / done[worst][0]
    out["beat"] = None
    for m in g.ns:
        group = g.group(best, m)
        if all(r["success"] for r in group):
            cost = float(np.mean([r["cost"] for r in group]))
            if cost < done[worst][0]:
                out["beat"] = _point(best, m, cost, _median_time(group))
                break
    return out


def _median_time(group: list[dict]) -> float:
    """The median over a group of runs (one per seed) of their ``runtime_s``, seconds."""
    return float(np.median([r["runtime_s"] for r in group]))


def points(g: Grid) -> list[tuple[float, float, str, int]]:
    """(median runtime, mean cost, rule, n) of every (rule, n) at which every seed found a path:
    a mean over fewer seeds (some without a path) would not compare with the others."""
    out = []
    for rule in g.rules:
        for n in g.ns:
            group = g.group(rule, n)
            if all(r["success"] for r in group):
                cost = float(np.mean([r["cost"] for r in group]))
                out.append((_median_time(group), cost, rule, n))
    return out


def front(pts: list[tuple[float, float, str, int]]) -> list[dict]:
    """The lower-left front of P2: by increasing runtime, the points no faster point matches in
    cost (ties in runtime: the cheaper first)."""
    out, best = [], math.inf
    for t, c, rule, n in sorted(pts):
        if c < best:
            out.append(_point(rule, n, c, t))
            best = c
    return out


def near_best(pts: list[tuple[float, float, str, int]]) -> dict | None:
    """The fastest point whose cost is within ``NEAR_BEST`` of the best cost of all points, the
    best cost, and how many times faster it is than the fastest point with the best cost."""
    if not pts:
        return None
    best = min(c for _, c, _, _ in pts)
    t, c, rule, n = min(p for p in pts if p[1] <= NEAR_BEST * best)
    t_best = min(p[0] for p in pts if p[1] == best)
    return {**_point(rule, n, c, t), "best_cost": best, "speedup": t_best / t}


def coinciding(g: Grid) -> list[dict]:
    """The (n, k) at which several rules give the same k: the same roadmaps, the same runs up to
    their timing. One entry per n and k, rules in run order."""
    out = []
    for n in g.ns:
        by_k: dict[int, list[str]] = {}
        for rule in g.rules:
            by_k.setdefault(int(g.group(rule, n)[0]["k"]), []).append(rule)
        out += [{"n": n, "k": k, "rules": rules} for k, rules in by_k.items() if len(rules) > 1]
    return out


def kprm_constant(dof: int) -> float:
    """e (1 + 1/d), the k-PRM* constant: k_n = k log n is asymptotically optimal for k above it
    (Karaman and Frazzoli 2011)."""
    return math.e * (1 + 1 / dof)


def analyse(runs: list[dict], dof: int = 4) -> dict:
    """The ``analysis`` object of prm_study.json: every derived number the writeup states
    (``dof``: the C-space dimension d of the k-PRM* constant)."""
    g = Grid(runs)
    pts = points(g)
    return {
        "rules": g.rules,
        "seeds": len(g.seeds),
        "runs": len(runs),
        "n_min": g.ns[0],
        "n_max": g.ns[-1],
        "n_steps": len(g.ns) - 1,
        "failures": failures(g),
        "seed_rises": seed_rises(g),
        "mean_rises": mean_rises(g),
        "at_largest_n": at_largest_n(g),
        "front": front(pts),
        "front_points": len(pts),
        "points": len(g.rules) * len(g.ns),
        "near_best": near_best(pts),
        "coinciding": coinciding(g),
        "kprm_constant": kprm_constant(dof),
        "repeats": repeat_spread(runs),
        "seed_agreement": seed_agreement(runs),
        "runtime_fit": runtime_fit(runs),
    }
