"""P1/P2 of spec 4.3: PRM path cost against the number of milestones n and against runtime.

Every point (n, k rule, seed), n = 100, 200, ..., 700, is a fresh PRM run between the map's START
and GOAL (twoD/map_mp.json: the spec's start and goal): a run of the course's P1/P2 sweep
(``twoD.prm_sweep.sweep_point``), whose n milestones are the seed's first n, drawn in chunks of
100 as the spec's TIP suggests, connected into the symmetric k(n)-nearest-neighbour roadmap
``run_PRM`` builds, and queried.

Timing. A point's time (``runtime_s``) is the whole run: sampling its n milestones (the chunks
of 100 up to n), resetting and connecting the roadmap, and the query; nothing is prepared
outside it, so each repeat draws its milestones afresh (the same ones: a seed's milestones are
the same however they are drawn). All points of the study are timed units of one
``exercises.timing.repeat_each``: in rounds, every point that needs a run once per round, in an
order shuffled each round, so that a slow spell of the machine falls on points of every seed,
rule and n alike. ``runtime_s`` is the median of the point's repeats and ``runtime`` their
``timing.summary`` (spread and steadiness included).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import cli
from exercises import timing
from exercises.bounds import Bound
from exercises.prm_analysis import analyse, rule_labels
from outputs import write_json
from twoD.environment import HERE
from twoD.prm import K_RULE_DOC, K_RULES, PRMController, check_ns, resolve_k
from twoD.prm_sweep import sweep_point

MAP = HERE / "map_mp.json"
NS = tuple(range(100, 701, 100))
RULES = K_RULES
TIMING_INCLUDES = (
    "runtime_s of (n, k_rule, seed) = sampling its n milestones (the chunks of 100 up to n) + "
    "resetting the roadmap and connecting those n milestones in one add_to_graph call (the "
    "symmetric k(n)-nearest-neighbour graph run_PRM builds) + its query; every repeat is a "
    "fresh controller of the seed, which draws the same milestones; runtime_s is the median "
    "of the point's repeats"
)
# Seed of the order in which each round runs the points.
ORDER_SEED = 0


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
        One per (seed, k rule, n): n, k_rule, k, seed, cost (None when no path), success,
        edges, checked_edges, runtime_s (the median of the repeats, seconds) and runtime (their
        ``timing.summary``).
    timing : dict or None
        ``timing.design`` of the study's repeats (None for runs timed once).
    """

    start: np.ndarray
    goal: np.ndarray
    dof: int
    runs: list[dict]
    timing: dict | None = None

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

    Parameters
    ----------
    bb : building blocks (the planner interface of ``twoD.prm``)
    start, goal : (dof,) array_like, query configurations (radians); default the START and GOAL
        of ``bb.env``, the map
    ns : increasing positive ints, the milestone counts; each is a fresh run on the first n
        milestones of its seed
    rules : k rules understood by ``twoD.prm.resolve_k``
    seeds : seeds of the milestone samples, one independent repetition each
    progress : called with one line of text before the work and one per rule at the end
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
    seeds = [int(s) for s in seeds]
    points = [(seed, str(r), n) for seed in seeds for r in rules for n in ns]
    if progress and seeds:
        progress(
            f"n = {ns[0]}..{ns[-1]}, k rules {', '.join(map(str, rules))}, seeds "
            f"{seeds[0]}..{seeds[-1]}: {len(points)} runs, timed in interleaved rounds ..."
        )

    def run(seed: int, rule: str, n: int) -> dict:
        return sweep_point(PRMController(start, goal, bb, seed=seed), ns, n, rule)

    timed = time_points(points, run, timing_rule)
    runs = []
    for (seed, _, _), unit in zip(points, timed, strict=True):
        row = {key: value for key, value in unit.answer.items() if key not in SINGLE_RUN}
        runs.append({**row, "seed": seed, "runtime_s": unit.median, "runtime": unit.summary()})
    study = PRMStudy(
        np.asarray(start, dtype=float),
        np.asarray(goal, dtype=float),
        bb.dof,
        runs,
        timing.design(timed, timing_rule, TIMING_INCLUDES, ORDER_SEED),
    )
    if progress:
        for line in progress_lines(study):
            progress(line)
    return study


def time_points(points: list[tuple], run: Callable[..., dict], rule: timing.Rule) -> list:
    """The study's timing: every point's ``run(*point)`` (a row with its ``runtime_s``) a unit
    of one ``timing.repeat_each``, all points interleaved in rounds (order seed
    ``ORDER_SEED``); the ``timing.Timed`` of each point, in the order of ``points``."""
    return timing.repeat_each(
        [lambda p=p: run(*p) for p in points],
        seconds=lambda row: row["runtime_s"],
        rule=rule,
        seed=ORDER_SEED,
    )


# Keys of a sweep run that describe its first repeat only, not the point's repeated time.
SINGLE_RUN = ("sample_s", "plan_s")


def progress_lines(study: PRMStudy) -> list[str]:
    """One line per k rule: paths found, and the median time at the largest n."""
    lines = []
    design = study.timing or {}
    if design:
        lines.append(
            f"{design['runs']} timed runs in {design['rounds']} rounds; "
            f"{design['unsteady']} of {design['units']} points unsteady"
        )
    for row in [r for r in study.summary if r["n"] == max(x["n"] for x in study.runs)]:
        lines.append(
            f"k {row['k_rule']:>6}: {row['successes']}/{row['runs']} paths at n = {row['n']}, "
            f"median run {row['runtime_median']:.2f} s"
        )
    return lines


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
        row["unsteady"] = sum(not r["runtime"]["steady"] for r in group if "runtime" in r)
        out.append(row)
    return out


def to_json(study: PRMStudy) -> dict:
    """Content of ``prm_study.json``: settings, k rules with their rounding and their labels in
    the writeup (``k_rule_labels``: tex, key), runs, summary, ``analysis``
    (``exercises.prm_analysis.analyse``; None without runs) and ``timing`` (what a time
    includes, the rule, rounds and repeats)."""
    runs = study.runs
    rules = list(dict.fromkeys(r["k_rule"] for r in runs))
    return {
        "start": list(map(float, study.start)),
        "goal": list(map(float, study.goal)),
        "dof": study.dof,
        "ns": sorted({r["n"] for r in runs}),
        "seeds": sorted({r["seed"] for r in runs}),
        "k_rules": {rule: K_RULE_DOC[rule] for rule in rules if rule in K_RULE_DOC},
        "timing": study.timing,
        "runs": runs,
        "summary": study.summary,
        "k_rule_labels": {rule: rule_labels(rule) for rule in rules},
        "analysis": analyse(runs, study.dof) if runs else None,
    }


def draw(study: PRMStudy, out_dir: str | Path, names=("prm_p1.png", "prm_p2.png")) -> list[Path]:
    """P1 (cost vs n) and P2 (cost vs runtime) in ``out_dir`` (``twoD.prm_figures``), as
    ``names``."""
    from twoD import prm_figures

    out_dir = Path(out_dir)
    return prm_figures.draw(study.runs, out_dir / names[0], out_dir / names[1])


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


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py prm-study``."""
    cli.option(parser, "--seeds", int, 5, "number of seeds, 0.. (default 5)")
    cli.map_option(parser, MAP)


BOUNDS = {"prm-study": (Bound("seeds (about 10 s each)", 20, lambda a: a.seeds),)}


def main(args) -> int:
    """P1/P2: PRM path cost against n and against runtime, every k rule, several seeds."""
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    if args.seeds <= 0:
        raise ValueError(f"--seeds must be a positive integer, got {args.seeds}")
    say = cli.progress("prm-study")
    bb = BuildingBlocks2D(MapEnvironment(args.map))
    study = compute(bb, seeds=range(args.seeds), progress=say)
    written = save(study, args.out)
    say(headline(study))
    cli.done(*written)
    return 0
