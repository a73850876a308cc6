"""The P1/P2 sweep of spec 4.3: PRM runs for every k rule and n on milestones drawn in advance.

Following the spec's TIP, the milestones are drawn once, in chunks of 100 (chunks ending at
each n of the sweep), and the run at n uses the first n of them; every run builds its roadmap
from scratch (k changes with n for most rules) and queries it. A run's ``runtime_s`` is its
full cost: the time to sample its n milestones (the sum of the chunks it uses, so that every
rule pays for the sampling although the runs share it), plus the time to reset the roadmap,
connect the n milestones (one ``add_to_graph``: the symmetric k(n)-nearest-neighbour graph of
``run_PRM``) and query it. ``sweep`` runs all of them on one controller (the course's
``create_graph``); ``sweep_point`` is one run, which the P1/P2 study times on a fresh
controller per repeat (a seed's milestones are the same however they are drawn,
``PRMController.sample``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

from twoD.k_rules import SPEC_K_RULES, positive_int, resolve_k
from twoD.prm import MAX_MILESTONES, PRMController, check_ns


def sweep_point(
    prm: PRMController, ns: Sequence[int], n: int, rule, milestones=None, sample_s=None
) -> dict:
    """One run of the sweep: n milestones, k = k_rule(n), a fresh roadmap and its query.

    Parameters
    ----------
    prm : the controller (its start, goal, space and random source).
    ns : increasing ints, the sweep's milestone counts; n is one of them.
    n : the run's number of milestones.
    rule : a k rule or number of ``resolve_k``.
    milestones, sample_s : what ``prm.sample_milestones(ns)`` returned, when drawn already;
        otherwise this run draws the chunks of ``ns`` up to n itself (and times them).

    Returns
    -------
    dict
        n, k_rule, k, cost (None when no path), runtime_s (sampling + planning, seconds),
        sample_s, plan_s (its two parts), success, edges (of the roadmap), checked_edges (the
        candidate edges checked).
    """
    k = resolve_k(rule, n, prm.dof)
    if milestones is None:
        milestones, sample_s = prm.sample_milestones([m for m in ns if m <= n])
    sampling = float(sample_s[sample_s[:, 0] <= n, 1].sum())
    result = prm.plan(n, k, milestones)
    return {
        "n": int(n),
        "k_rule": str(rule),
        "k": k,
        "cost": result.cost,
        "runtime_s": sampling + result.runtime_s,
        "sample_s": sampling,
        "plan_s": result.runtime_s,
        "success": result.success,
        "edges": result.edges,
        "checked_edges": prm.checked_edges,
    }


def sweep(
    prm: PRMController,
    ns: Sequence[int],
    rules: Sequence = SPEC_K_RULES,
    progress: Callable[[str, list[dict]], None] | None = None,
) -> list[dict]:
    """The P1/P2 runs: ``sweep_point`` for every rule and n, on milestones drawn once.

    Parameters
    ----------
    prm : the controller.
    ns : increasing positive ints, the milestone counts.
    rules : k rules or numbers understood by ``resolve_k`` (default the spec's five).
    progress : called with (rule, the rule's runs) after each rule.

    Returns
    -------
    list of dict, one per (rule, n), rule-major (``sweep_point``'s rows).
    """
    ns = check_ns(ns)
    for rule in rules:
        resolve_k(rule, ns[0], prm.dof)  # reject an unknown rule before any work
    milestones, sample_s = prm.sample_milestones(ns)
    runs = []
    for rule in rules:
        rows = [sweep_point(prm, ns, n, rule, milestones, sample_s) for n in ns]
        if progress:
            progress(str(rule), rows)
        runs.extend(rows)
    return runs


def by_rule(runs: list[dict], rules: Sequence = SPEC_K_RULES) -> dict:
    """The course's answer of ``create_graph``: rule -> {"n", "k", "cost", "runtime_s"} lists
    (cost None where no path was found), in the order of ``runs``."""
    out = {str(rule): {"n": [], "k": [], "cost": [], "runtime_s": []} for rule in rules}
    for run in runs:
        for key in ("n", "k", "cost", "runtime_s"):
            out[run["k_rule"]][key].append(run[key])
    return out


def create_graph(prm: PRMController, base_number, how_many_to_add, num_searches, out_dir=None):
    """``PRMController.create_graph``: the sweep of n = base_number, base_number +
    how_many_to_add, ... (num_searches values) over the spec's five k rules on ``prm``'s
    milestones, its P1 and P2 saved under timestamped names in ``out_dir`` (default: the working
    directory, paths printed), and ``by_rule`` of its runs."""
    from outputs import timestamped_path
    from twoD import prm_figures  # drawn with matplotlib: imported only here

    base_number = positive_int(base_number, "base_number")
    how_many_to_add = positive_int(how_many_to_add, "how_many_to_add")
    num_searches = positive_int(num_searches, "num_searches")
    if base_number + (num_searches - 1) * how_many_to_add > MAX_MILESTONES:
        raise ValueError(
            f"create_graph({base_number}, {how_many_to_add}, {num_searches}) would need more "
            f"than {MAX_MILESTONES:,} milestones"
        )
    ns = [base_number + i * how_many_to_add for i in range(num_searches)]
    runs = sweep(prm, ns, SPEC_K_RULES)
    folder = Path.cwd() if out_dir is None else Path(out_dir)
    p1, p2 = (timestamped_path(folder, f"prm_{name}", ".png") for name in ("p1", "p2"))
    for path in prm_figures.draw(runs, p1, p2):
        print(f"saved {path}")
    return by_rule(runs, SPEC_K_RULES)
