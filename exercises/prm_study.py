"""P1/P2 of spec 4.3: PRM path cost against the number of milestones n and against runtime.

Every point (n, k rule, seed), n = 100, 200, ..., 700, is a fresh PRM run between the map's START
and GOAL (twoD/map_mp.json: the spec's start and goal), the roadmap
``PRMController.run_PRM(n, k(n))`` builds: the symmetric k-nearest-neighbour graph of n
milestones, made by one ``add_to_graph`` call after ``reset``, then a query. Following the spec's
TIP, the samples are drawn in advance: per seed, the milestones are sampled once, in timed chunks
of 100, and the run at n uses the first n of them (``PRMController.sweep``, whose runs are
``PRMController.plan`` on those milestones), so the runs of one seed are nested in their
milestones (not in their edges: k changes with n for most rules, and every run connects from
scratch).

Timing (``runtime_s``) is the full cost of that one run: the time to sample its n milestones (the
sum of the timed chunks of 100 it uses, so every rule pays for the sampling, although the
study's runs share the samples of their seed), plus the time to reset the roadmap and connect
the n milestones, plus its query. Each run is a timed unit of ``exercises.timing``: repeated
(a fresh controller with the same seed draws the same milestones, and the same roadmap and path
follow), the runs of one seed in rounds; ``runtime_s`` is the median of the repeats, which
``runtime_s_repeats`` keeps.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from exercises import timing  # noqa: E402
from exercises.prm_analysis import analyse, rule_labels  # noqa: E402
from outputs import figure_saved, write_json  # noqa: E402
from twoD.k_rules import K_RULE_BY_NAME  # noqa: E402
from twoD.prm import K_RULE_DOC, K_RULES, PRMController, check_ns, resolve_k  # noqa: E402

NS = tuple(range(100, 701, 100))
RULES = K_RULES
TIMING_DOC = (
    "runtime_s of (n, k_rule, seed) = time to sample its n milestones (sum of the timed chunks of "
    "100 it uses) + time to reset the roadmap and connect those n milestones in one add_to_graph "
    "call (the symmetric k(n)-nearest-neighbour graph run_PRM builds) + time of its query; every "
    "point is a fresh run on the first n milestones of its seed; runtime_s is the median of the "
    "run's repeats (runtime_s_repeats, by the timing rule)"
)


@dataclass
class PRMStudy:
    """The runs of the study and the query they share.

    Attributes
    ----------
    start, goal : ndarray (dof,)
        The query configurations, radians.
    dof : int
        Dimension of the configuration space (for the k rules).
    runs : list of dict
        One per (seed, k rule, n): n, k_rule, k, seed, cost (None when no path), runtime_s (the
        median of runtime_s_repeats, seconds), success, edges, runtime_s_repeats.
    """

    start: np.ndarray
    goal: np.ndarray
    dof: int
    runs: list[dict]
    timing_rule: timing.Rule = timing.RULE

    @property
    def summary(self) -> list[dict]:
        """``summarise`` of the runs: one row per (k rule, n)."""
        return summarise(self.runs)


def compute(
    bb,
    start=None,
    goal=None,
    ns: Sequence[int] = NS,
    rules: Sequence[str] = RULES,
    seeds: Sequence[int] = range(5),
    progress: Callable[[str], None] | None = None,
    timing_rule: timing.Rule = timing.RULE,
) -> PRMStudy:
    """Run the PRM for every seed, k rule and n; see the module docstring for the timing.

    Each seed's runs are those of one ``PRMController.sweep`` (the runs behind the course's
    ``create_graph``), each repeated by the timing rule (``exercises.timing``): a repeat is a
    controller seeded with the seed that samples the first n milestones in chunks of 100 and
    runs ``plan(n, k, milestones)``.

    Parameters
    ----------
    bb : building blocks (the planner interface of ``twoD.prm``)
    start, goal : (dof,) array_like, query configurations (radians); default the START and GOAL
        of ``bb.env``, the map
    ns : increasing positive ints, the milestone counts; each is a fresh run on the first n
        milestones of its seed
    rules : k rules understood by ``twoD.prm.resolve_k``
    seeds : seeds of the milestone samples, one independent repetition each
    progress : called with one line of text before the work and one per (seed, rule)
    timing_rule : the rule of the repeats (``exercises.timing``)
    """
    if start is None or goal is None:
        env = bb.env
        if env.start is None or env.goal is None:
            raise ValueError(f"{env.path}: the map needs START and GOAL for the PRM study")
        start = env.start if start is None else start
        goal = env.goal if goal is None else goal
    ns = check_ns(ns)
    for r in rules:
        resolve_k(r, ns[0], bb.dof)  # reject an unknown rule before any work
    seeds = list(seeds)
    if progress and seeds:
        progress(
            f"n = {ns[0]}..{ns[-1]}, k rules {', '.join(map(str, rules))}, "
            f"seeds {seeds[0]}..{seeds[-1]} ..."
        )
    runs = []
    for seed in seeds:
        if progress:
            progress(f"seed {seed}: {len(rules) * len(ns)} runs, each timed by the timing rule ...")
        units = [(str(r), n, resolve_k(r, n, bb.dof)) for r in rules for n in ns]

        def one_run(n: int, k: int, seed=seed):
            prm = PRMController(start, goal, bb, seed=seed)
            milestones, sample_s = prm.sample_milestones([m for m in ns if m <= n])
            result = prm.plan(n, k, milestones)
            return result, float(sample_s[:, 1].sum()) + result.runtime_s

        timed = timing.repeat_each(
            [lambda n=n, k=k: one_run(n, k) for _, n, k in units],
            seconds=lambda out: out[1],
            rule=timing_rule,
        )
        for (r, n, k), ((result, _), times) in zip(units, timed, strict=True):
            runs.append(
                {
                    "n": int(n),
                    "k_rule": r,
                    "k": k,
                    "seed": int(seed),
                    "cost": result.cost,
                    "runtime_s": float(np.median(times)),
                    "success": result.success,
                    "edges": result.edges,
                    "runtime_s_repeats": times,
                }
            )
        if progress:
            for r in dict.fromkeys(u[0] for u in units):
                rows = [x for x in runs if x["seed"] == seed and x["k_rule"] == r]
                found, last = sum(x["success"] for x in rows), rows[-1]
                progress(
                    f"seed {seed} k {r:>6}: {found}/{len(rows)} paths, n = {last['n']} run "
                    f"{last['runtime_s']:.2f} s (median of {len(last['runtime_s_repeats'])})"
                )
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    return PRMStudy(start, goal, bb.dof, runs, timing_rule)


def summarise(runs: list[dict]) -> list[dict]:
    """Per (k_rule, n): success count, the mean, std, median, min, max of cost and runtime, the
    cost's range (max - min) and the mean number of roadmap edges.

    Cost statistics are over the runs that found a path (None when none did); runtime and edge
    statistics over all runs (edges None unless every run gives them).
    """
    groups: dict[tuple, list[dict]] = {}
    for run in runs:
        groups.setdefault((run["k_rule"], run["n"]), []).append(run)
    out = []
    for (rule, n), group in groups.items():
        costs = np.array([r["cost"] for r in group if r["success"]], dtype=float)
        times = np.array([r["runtime_s"] for r in group])
        row = {"k_rule": rule, "n": n, "k": group[0]["k"], "runs": len(group)}
        row["successes"] = len(costs)
        row["success_rate"] = len(costs) / len(group)
        for name, fn in (
            ("mean", np.mean),
            ("std", np.std),
            ("median", np.median),
            ("min", np.min),
            ("max", np.max),
        ):
            row[f"cost_{name}"] = float(fn(costs)) if len(costs) else None
            row[f"runtime_{name}"] = float(fn(times))
        row["cost_range"] = float(costs.max() - costs.min()) if len(costs) else None
        edges = [r["edges"] for r in group if "edges" in r]
        row["edges_mean"] = float(np.mean(edges)) if len(edges) == len(group) else None
        out.append(row)
    return out


def to_json(study: PRMStudy) -> dict:
    """Content of ``prm_study.json``: settings, k rules with their rounding and their labels in
    the writeup (``k_rule_labels``: tex, key), runs, summary and ``analysis``
    (``exercises.prm_analysis.analyse``; None without runs)."""
    runs = study.runs
    rules = list(dict.fromkeys(r["k_rule"] for r in runs))
    return {
        "start": list(map(float, study.start)),
        "goal": list(map(float, study.goal)),
        "dof": study.dof,
        "ns": sorted({r["n"] for r in runs}),
        "seeds": sorted({r["seed"] for r in runs}),
        "k_rules": {rule: K_RULE_DOC[rule] for rule in rules if rule in K_RULE_DOC},
        "timing": TIMING_DOC,
        "runs": runs,
        "summary": study.summary,
        "k_rule_labels": {rule: rule_labels(rule) for rule in rules},
        "analysis": analyse(runs, study.dof) if runs else None,
        "timing_rule": study.timing_rule.to_json(),
    }


def _draw(summary: list[dict], x_key: str, xlabel: str, title: str, out_png: Path) -> Path:
    fig, (top, bottom) = plt.subplots(
        2, 1, figsize=(6.6, 6.4), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    with figure_saved(fig, out_png, dpi=150):
        rules = list(dict.fromkeys(row["k_rule"] for row in summary))
        for i, rule in enumerate(rules):
            rows = sorted((r for r in summary if r["k_rule"] == rule), key=lambda r: r["n"])
            colour = f"C{i}"
            # On the n axis, rules that coincide (k = 5 and ceil(ln n) at n = 100, say) would hide
            # each other: shift each rule sideways by a few units of n.
            dodge = (i - (len(rules) - 1) / 2) * 4.0 if x_key == "n" else 0.0
            x = np.array([r[x_key] for r in rows], dtype=float) + dodge
            ok = [r for r in rows if r["successes"]]
            xo = np.array([r[x_key] for r in ok], dtype=float) + dodge
            mean = np.array([r["cost_mean"] for r in ok], dtype=float)
            # The spread is the range over the seeds that found a path, shown as asymmetric bars.
            yerr = np.array(
                [[r["cost_mean"] - r["cost_min"], r["cost_max"] - r["cost_mean"]] for r in ok]
            )
            kwargs = {
                "color": colour,
                "marker": "o",
                "capsize": 3,
                "label": K_RULE_BY_NAME[rule].label if rule in K_RULE_BY_NAME else rule,
            }
            if x_key == "runtime_median":
                # The spread over the seeds of the runs' median times, as asymmetric bars.
                kwargs["xerr"] = np.array(
                    [[r["runtime_median"] - r["runtime_min"] for r in ok],
                     [r["runtime_max"] - r["runtime_median"] for r in ok]]
                )  # fmt: skip
            top.errorbar(xo, mean, yerr=yerr.T if len(ok) else None, **kwargs)
            bottom.plot(x, [100 * r["success_rate"] for r in rows], "o-", color=colour, ms=4)
        runs = max((r["runs"] for r in summary), default=0)
        top.set_ylabel("path cost (joint-space length, rad)", fontsize=10)
        fig.suptitle(title, fontsize=11)
        top.grid(alpha=0.3)
        top.legend(fontsize=8.5)
        top.set_title(
            f"mean cost over the seeds that found a path (of {runs}), y bars: min-max of their "
            "costs" + ("; rules shifted sideways by a few n" if x_key == "n" else ""),
            fontsize=8,
        )
        bottom.set_ylabel("success (%)", fontsize=10)
        bottom.set_ylim(-5, 105)
        bottom.set_xlabel(xlabel, fontsize=9.5)
        bottom.grid(alpha=0.3)
        if x_key == "runtime_median":
            bottom.set_xscale("log")
        fig.tight_layout()
    return Path(out_png)


def draw(
    study: PRMStudy, out_dir: str | Path, names: Sequence[str] = ("prm_p1.png", "prm_p2.png")
) -> list[Path]:
    """P1 (cost vs n) and P2 (cost vs runtime) in ``out_dir``, named ``names``."""
    out_dir = Path(out_dir)
    summary = study.summary
    p1 = _draw(summary, "n", "number of milestones n", "P1: PRM path cost vs n", out_dir / names[0])
    p2 = _draw(
        summary,
        "runtime_median",
        "runtime of a run (s, log scale): median over the seeds of each run's median of repeats;"
        "\nx bars: min-max over the seeds",
        "P2: PRM path cost vs runtime",
        out_dir / names[1],
    )
    return [p1, p2]


def save(study: PRMStudy, out_dir: str | Path) -> list[Path]:
    """The figures of :func:`draw`, then prm_study.json (:func:`to_json`), in ``out_dir``."""
    return [*draw(study, out_dir), write_json(Path(out_dir) / "prm_study.json", to_json(study))]


def median_cost(summary: list[dict], rule: str = "10logn", n: int = 700) -> float | None:
    """The median path cost over seeds at (rule, n), as quoted in the writeup."""
    for row in summary:
        if row["k_rule"] == rule and row["n"] == n:
            return row["cost_median"]
    return None


def headline(study: PRMStudy, rule: str = "10logn", n: int = 700) -> str:
    """The median cost at (rule, n), the number the writeup leads with, as a line of text."""
    median = median_cost(study.summary, rule, n)
    shown = "no path" if median is None else f"{median:.3f} rad"
    return f"median cost at n = {n}, {K_RULE_DOC.get(rule, f'k rule {rule}')}: {shown}"
