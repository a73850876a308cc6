"""Turn the result files of one run into ``numbers.tex``: one LaTeX macro per number in the text.

The writeup never types a result. Each result file in the output folder is read by one extractor
below, which defines values under a key prefix (``ball.``, ``prm.``, ...); ``numbers.tex`` holds one
line ``\\defval{key}{text}`` per value and the text quotes it as ``\\val{key}`` (figures as
``\\includegraphics{\\figval{key}}``). A missing file or key is reported with the subcommand that
writes it, so a stale or partial output folder gives a message saying what to run, never a silently
wrong PDF.
"""

from __future__ import annotations

import itertools
import math
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

import numpy as np

from outputs import write_text
from report.values import (
    Malformed,
    Source,
    Values,
    fixed,
    floats,
    integer,
    need,
    percent,
    read_sources,
    sci,
    seconds,
    sig,
    word,
)

Extractor = Callable[[object, Source, Values], None]
EXTRACTORS: dict[str, tuple[Source, Extractor]] = {}


def extractor(file: str, command: str, prefix: str):
    """Register ``fn(data, src, values)`` as the reader of ``file`` (keys under ``prefix``)."""

    def register(fn: Extractor) -> Extractor:
        EXTRACTORS[file] = (Source(file, command, prefix), fn)
        return fn

    return register


def figure(values: Values, key: str, name: str, src: Source) -> None:
    """Let the text show ``name`` (a file in the output folder, made by ``src``) as ``key``."""
    if not isinstance(name, str) or not name:
        raise Malformed(f"{src.file}: figure file for {key!r} must be a file name, got {name!r}")
    values.figures[Path(name).name] = src
    values[f"fig.{key}"] = Path(name).name


def vector(q, digits: int = 3) -> str:
    """A configuration as ``[a, b, ...]`` for the text."""
    # \allowbreak: a long configuration may wrap after a comma.
    return r"\ensuremath{[" + r",\allowbreak\ ".join(f"{x:.{digits}f}" for x in q) + "]}"


# --- section 2 -----------------------------------------------------------------------------------


@extractor("ball_volume.json", "ball-volume", "ball")
def _ball_volume(data, src: Source, v: Values) -> None:
    d = floats(data, "d", src).astype(int)
    eps_list = [float(e) for e in need(data, "eps", src)]
    eta = need(data, "eta", src)
    table = defaultdict(list)
    for eps in eps_list:
        label = _eps_key(eps, eta, src)
        values = floats(eta, label, src)
        if len(values) != len(d):
            raise Malformed(f"{src.file}: eta[{label!r}] must hold one value per d")
        for dim, value in zip(d, values, strict=True):
            v[f"ball.eta.{label}.d{dim}"] = percent(value)
            v[f"ball.keep.{label}.d{dim}"] = percent(1.0 - value)
            table[dim].append(percent(value))
        v[f"ball.eta.{label}.dmax"] = percent(values[np.argmax(d)])
        v[f"ball.keep.{label}.dmax"] = percent(1.0 - values[np.argmax(d)])
    for dim, answer in need(data, "warmup", src).items():
        v[f"ball.warmup.d{dim}.eta"] = percent(need(answer, "eta", src))
        v[f"ball.warmup.d{dim}.option"] = _warmup_option(need(answer, "option", src))
    mc = need(data, "monte_carlo", src)
    v["ball.mc.samples"] = integer(need(mc, "n_samples_per_d", src))
    v["ball.mc.maxz"] = fixed(need(mc, "max_abs_z", src), 1)
    v["ball.mc.count"] = str(len(d) * len(eps_list))
    _connection(need(data, "connection", src), d, src, v)
    v["ball.dmin"], v["ball.dmax"] = str(d.min()), str(d.max())
    v["ball.eps.list"] = ", ".join(f"{e:g}" for e in eps_list)
    v["ball.table.head"] = " & ".join(rf"$\eta_d({e:g})$" for e in eps_list)
    v["ball.table.cols"] = "r" * len(eps_list)
    v["ball.table.body"] = " ".join(
        f"{dim} & " + " & ".join(cells) + r" \\" for dim, cells in sorted(table.items())
    )
    figure(v, "ball", "ball_volume.png", src)


WARMUP_OPTIONS = {"a": r"1\%", "b": r"10\%", "c": r"20\%", "d": r"60\%"}


def _warmup_option(letter: str) -> str:
    """The warm-up's multiple-choice answer, e.g. ``(c), roughly 20%``."""
    return f"({letter}), roughly {WARMUP_OPTIONS[letter]}"


def _connection(c: dict, d: np.ndarray, src: Source, v: Values) -> None:
    """PRM* radii and neighbour counts against the shells that hold most of a ball's volume."""
    dims = [int(x) for x in d]
    counts = [int(n) for n in need(c, "n", src)]
    v["ball.conn.nmax"] = sci(max(counts))
    v["ball.conn.nmin"] = sci(min(counts))
    per_d = {
        "gamma": need(c, "gamma_star", src),
        "shell50": need(c, "shell_thickness_50", src),
        "shell90": need(c, "shell_thickness_90", src),
        "nshell": need(c, "n_for_radius_below_shell_50", src),
    }
    for dim_i, dim in enumerate(dims):
        for name in ("gamma", "shell50", "shell90"):
            v[f"ball.conn.{name}.d{dim}"] = fixed(per_d[name][dim_i], 3)
        v[f"ball.conn.nshell.d{dim}"] = sci(per_d["nshell"][dim_i])
        for n in counts:
            radius = need(need(c, "prm_star_radius", src), str(n), src)[dim_i]
            near = need(need(c, "expected_neighbours_at_centre", src), str(n), src)[dim_i]
            tag = "nmax" if n == max(counts) else f"n{n}"
            v[f"ball.conn.radius.{tag}.d{dim}"] = fixed(radius, 3)
            v[f"ball.conn.neigh.{tag}.d{dim}"] = integer(near)
    figure(v, "ballconn", "ball_volume_connection.png", src)


def _eps_key(eps: float, eta: dict, src: Source) -> str:
    """The key of ``eta`` that holds epsilon = ``eps`` (written "0.1" or 0.1 by the study)."""
    for key in eta:
        if math.isclose(float(key), eps):
            return key
    raise Malformed(f"{src.file}: eta has no entry for eps = {eps:g}")


# --- section 3 -----------------------------------------------------------------------------------


@extractor("tether.json", "tether", "tether")
def _tether(data, src: Source, v: Values) -> None:
    for name, tag in (("example", "ex"), ("many", "many")):
        run = need(data, name, src)
        p = f"tether.{tag}"
        v[f"{p}.map"] = str(need(run, "map", src)).replace("_", r"\_")
        for key in ("obstacles", "visibility_vertices", "visibility_edges", "gh_nodes"):
            v[f"{p}.{key.replace('_', '')}"] = integer(need(run, key, src))
        v[f"{p}.classes"] = integer(need(run, "classes_at_target", src))
        v[f"{p}.L"] = sig(need(run, "L", src), 3)
        for key in ("visibility_time_s", "build_time_s", "query_time_s"):
            v[f"{p}.{key.split('_')[0]}time"] = seconds(need(run, key, src))
        query = need(run, "query", src)
        v[f"{p}.ps"] = _point(need(query, "p_s", src))
        v[f"{p}.pt"] = _point(need(query, "p_t", src))
        v[f"{p}.ws"] = word(need(query, "w_s", src))
        v[f"{p}.wsplain"] = _plain_word(need(query, "w_s", src))
        v[f"{p}.startcable"] = fixed(need(run, "start_cable_length", src), 1)
        lengths = floats(run, "target_class_lengths", src)
        shown = ", ".join(fixed(x, 1) for x in lengths[:5])
        v[f"{p}.lengths"] = shown + (r", \dots" if len(lengths) > 5 else "")
        v[f"{p}.shortestclass"] = fixed(lengths.min(), 1) if len(lengths) else "--"
        v[f"{p}.longestclass"] = fixed(lengths.max(), 1) if len(lengths) else "--"
        if not need(run, "reachable", src):
            raise Malformed(f"{src.file}: the {name} query is unreachable: {run.get('reason')}")
        v[f"{p}.answer"] = fixed(need(run, "answer_length", src), 1)
        v[f"{p}.wt"] = word(need(run, "target_word", src))
        v[f"{p}.wtplain"] = _plain_word(need(run, "target_word", src))
        v[f"{p}.targetcable"] = fixed(need(run, "target_cable_length", src), 1)
        v[f"{p}.retract"] = integer(need(run, "retract_vertices", src))
        v[f"{p}.bends"] = integer(max(len(need(run, "path", src)) - 2, 0))
    figure(v, "tether", "tether.png", src)


def _point(p) -> str:
    return f"\\ensuremath{{({float(p[0]):g}, {float(p[1]):g})}}"


def _plain_word(w) -> str:
    """A word as the figures print it, e.g. ``(+4, +1)``."""
    return "(" + ", ".join(f"{int(x):+d}" for x in w) + ")"


# --- section 4.3 ---------------------------------------------------------------------------------

PRM_RULES = {
    # rule as the study names it: (key part, label in the text)
    "5": ("k5", r"$k=5$"),
    "10": ("k10", r"$k=10$"),
    "logn": ("logn", r"$k=\lceil\ln n\rceil$"),
    "10logn": ("tenlogn", r"$k=\lceil 10\ln n\rceil$"),
    "n/10": ("ntenth", r"$k=\lceil n/10\rceil$"),
    "kprm": ("kprm", r"$k$-PRM$^*$"),
}


def _by_point(runs: list[dict]) -> dict[tuple, dict]:
    """The runs keyed by (k_rule, seed, n)."""
    return {(r["k_rule"], int(r["seed"]), int(r["n"])): r for r in runs}


def _ns_text(ns) -> str:
    return "$n=" + ", ".join(str(n) for n in ns) + "$"


def _later_failures(runs: list[dict], rules: list[str], seeds: list[int], ns: list[int]) -> str:
    """A sentence on the runs beyond the smallest n that found no path."""
    at = _by_point(runs)
    parts, lost = [], 0
    for rule in rules:
        for seed in seeds:
            missed = [n for n in ns[1:] if not at[(rule, seed, n)]["success"]]
            if missed:
                parts.append(f"{_rule_label(rule)}, seed {seed}, at {_ns_text(missed)}")
                lost += sum(
                    any(at[(rule, seed, m)]["success"] for m in ns if m < n) for n in missed
                )
    count = sum(not r["success"] for r in runs if int(r["n"]) != ns[0])
    if not count:
        return f"Every run with more than {ns[0]} milestones found a path."
    text = (
        f"The other {integer(count)} {'is' if count == 1 else 'are'} {'; '.join(parts)}"
        f"{'' if len(parts) == 1 else ' (rule, seed, $n$)'}"
    )
    if not lost:
        return text + ": seeds that had found no path with fewer milestones either."
    which = ("each" if count > 1 else "") if lost == count else f"{integer(lost)} of them"
    which = f", {which} " if which else " "
    return (
        text + f"{which}after the same seed and rule had found a path with fewer milestones. "
        "A fresh roadmap with more milestones need not stay connected: its $k$ nearest "
        "neighbours are nearer, so its edges are shorter, and a link its sparser predecessor had "
        "can be gone."
    )


def _seed_rises(runs: list[dict], rules: list[str], seeds: list[int], ns: list[int]) -> dict:
    """Changes of one seed's cost from n to the next n, where both runs found a path.

    Returns a dict rule -> list of (cost change, seed, n0, n1).
    """
    at = _by_point(runs)
    out = {}
    for rule in rules:
        out[rule] = [
            (at[(rule, s, n1)]["cost"] - at[(rule, s, n0)]["cost"], s, n0, n1)
            for s in seeds
            for n0, n1 in itertools.pairwise(ns)
            if at[(rule, s, n0)]["success"] and at[(rule, s, n1)]["success"]
        ]
    return out


def _rise_groups(steps: dict, runs: list[dict]) -> str:
    """A sentence comparing per-seed rises of the rules with k <= 10 at every n and the others."""
    kmax = defaultdict(int)
    for r in runs:
        kmax[r["k_rule"]] = max(kmax[r["k_rule"]], int(r["k"]))
    groups = [
        ("the rules that never use more than 10 neighbours", [q for q in steps if kmax[q] <= 10]),
        ("the rules with more", [q for q in steps if kmax[q] > 10]),
    ]
    parts, shares = [], []
    for name, members in groups:
        d = np.array([x[0] for q in members for x in steps[q]], dtype=float)
        if not len(d):
            continue
        up = d[d > 1e-9]
        size = rf", by up to {fixed(up.max(), 2)}\,rad" if len(up) else ""
        labels = ", ".join(_rule_label(q) for q in members)
        parts.append(f"for {name} ({labels}) in {len(up)} of {len(d)} steps{size}")
        shares.append((len(up) / len(d), up.max() if len(up) else 0.0))
    if not parts:
        return ""
    parts[0] = parts[0].replace(") in ", ") it rose in ", 1)
    text = "; ".join(parts)
    text = text[0].upper() + text[1:] + "."
    if len(shares) == 2 and shares[1][0] < shares[0][0] and shares[1][1] < shares[0][1]:
        text += " With more neighbours the rises are rarer and smaller."
    return text


def _mean_rises(runs: list[dict], rules: list[str], seeds: list[int], ns: list[int]) -> str:
    """A sentence on the rises of the mean cost with n and the part seeds without a path play."""
    at = _by_point(runs)
    rises = steps = artefacts = 0
    example = None
    for rule in rules:
        for n0, n1 in itertools.pairwise(ns):
            ok0 = [s for s in seeds if at[(rule, s, n0)]["success"]]
            ok1 = [s for s in seeds if at[(rule, s, n1)]["success"]]
            if not ok0 or not ok1:
                continue
            steps += 1
            m0 = np.mean([at[(rule, s, n0)]["cost"] for s in ok0])
            m1 = np.mean([at[(rule, s, n1)]["cost"] for s in ok1])
            if m1 <= m0 + 1e-9:
                continue
            rises += 1
            both = [s for s in ok0 if s in ok1]
            if ok0 == ok1 or not both:
                continue
            c0 = np.mean([at[(rule, s, n0)]["cost"] for s in both])
            c1 = np.mean([at[(rule, s, n1)]["cost"] for s in both])
            if c1 <= c0:  # the seeds present at both n got cheaper: the mean rose by membership
                artefacts += 1
                joined = [at[(rule, s, n1)]["cost"] for s in ok1 if s not in ok0]
                if example is None and joined:
                    example = (rule, n0, n1, m0, m1, ok0, ok1, both, c0, c1, np.mean(joined))
    text = f"The mean cost rose in {rises} of the {steps} steps of $n$ over all rules."
    if example:
        rule, n0, n1, m0, m1, ok0, ok1, both, c0, c1, late = example
        joined = len(ok1) - len(both)
        text += (
            f" In {artefacts} of them a seed without a path is the cause, not a costlier roadmap: "
            f"the mean of {_rule_label(rule)} goes from {fixed(m0, 2)} at $n={n0}$ (over "
            f"{_count(len(ok0), 'seed')}) to {fixed(m1, 2)} at $n={n1}$ (over {len(ok1)}), yet "
            f"over the {_count(len(both), 'seed')} with a path at both it falls from "
            f"{fixed(c0, 2)} to {fixed(c1, 2)}; the {_count(joined, 'seed')} that "
            f"{'joins' if joined == 1 else 'join'} at $n={n1}$ cost {fixed(late, 2)} on average "
            "there. A seed that finds no path leaves the mean"
            + (", and here the seeds that failed were the costly ones." if late > c1 else ".")
        )
    elif artefacts:
        text += (
            f" In {artefacts} of them a seed without a path is the cause, not a costlier roadmap: "
            "the seeds with a path at both $n$ got cheaper."
        )
    own = rises - artefacts
    if own:
        if own == 1:
            subject = "The other is a rise" if artefacts else "It is a rise"
        else:
            subject = f"The other {own} are rises" if artefacts else f"All {own} are rises"
        text += f" {subject} of the seeds' own costs that {len(seeds)} seeds do not average out."
    return text


def _count(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural unless n is 1."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _rule_key(rule: str) -> str:
    return PRM_RULES[rule][0] if rule in PRM_RULES else "".join(c for c in rule if c.isalnum())


def _rule_label(rule: str) -> str:
    return PRM_RULES[rule][1] if rule in PRM_RULES else rf"\texttt{{{_rule_key(rule)}}}"


@extractor("arm.json", "arm 0.78 -0.78 0 0", "arm")
def _arm(data, src: Source, v: Values) -> None:
    joints = np.asarray(need(data, "joints", src), dtype=float)
    if joints.shape != (4, 2):
        raise Malformed(f"{src.file}: joints must be the 4 link ends [x, y]")
    v["arm.q"] = vector(need(data, "q_rad", src), 2)
    v["arm.joints"] = r",\ ".join(_point(np.round(p, 1)) for p in joints)
    v["arm.ee"] = _point(np.round(joints[-1], 1))
    reasons = need(data, "reasons", src)
    v["arm.verdict"] = (
        "valid" if need(data, "valid", src) else "invalid (" + ", ".join(reasons) + ")"
    )
    figure(v, "arm", need(data, "file", src), src)


@extractor("prm.json", "prm", "path")
def _prm_path(data, src: Source, v: Values) -> None:
    if not need(data, "success", src):
        raise Malformed(f"{src.file}: the example run found no path; rerun `python run.py prm`")
    v["path.n"] = integer(need(data, "n", src))
    v["path.k"] = integer(need(data, "k", src))
    v["path.rule"] = _rule_label(str(need(data, "k_rule", src)))
    v["path.seed"] = str(need(data, "seed", src))
    v["path.cost"] = fixed(need(data, "cost", src), 2)
    v["path.nodes"] = integer(need(data, "nodes", src))
    v["path.edges"] = integer(need(data, "edges", src))
    v["path.time"] = seconds(need(data, "runtime_s", src))
    path = np.asarray(need(data, "path", src), dtype=float)
    v["path.waypoints"] = str(len(path))
    v["path.start"] = vector(path[0], 2)
    v["path.goal"] = vector(path[-1], 2)
    figure(v, "path", "prm_path.png", src)


@extractor("prm_study.json", "prm-study", "prm")
def _prm_study(data, src: Source, v: Values) -> None:
    runs = need(data, "runs", src)
    if not runs:
        raise Malformed(f"{src.file}: no runs")
    rules = list(dict.fromkeys(need(r, "k_rule", src) for r in runs))
    ns = sorted({int(need(r, "n", src)) for r in runs})
    seeds = sorted({int(need(r, "seed", src)) for r in runs})
    v["prm.seeds"] = str(len(seeds))
    v["prm.runs"] = integer(len(runs))
    v["prm.rules"] = str(len(rules))
    v["prm.nmin"], v["prm.nmax"] = str(ns[0]), str(ns[-1])
    v["prm.nsteps"] = str(len(ns) - 1)
    failed = [r for r in runs if not need(r, "success", src)]
    v["prm.fail"] = integer(len(failed))
    v["prm.fail.pct"] = percent(len(failed) / len(runs))
    where = sorted({int(r["n"]) for r in failed})
    v["prm.fail.where"] = ", ".join(f"$n={n}$" for n in where) if where else "no $n$"
    first = [r for r in failed if int(r["n"]) == ns[0]]
    v["prm.fail.first"] = integer(len(first))
    v["prm.fail.kmax"] = str(max((int(r["k"]) for r in first), default=0))
    # Smallest k that connected every seed at the smallest n.
    fine = [
        int(r["k"])
        for r in runs
        if int(r["n"]) == ns[0]
        and all(x["success"] for x in runs if x["k_rule"] == r["k_rule"] and x["n"] == r["n"])
    ]
    v["prm.fail.kok"] = str(min(fine)) if fine else "none"
    if len({(r["k_rule"], int(r["seed"]), int(r["n"])) for r in runs}) != len(runs) or len(
        runs
    ) != len(rules) * len(seeds) * len(ns):
        raise Malformed(f"{src.file}: expected one run per (k_rule, seed, n)")
    v["prm.fail.later"] = _later_failures(runs, rules, seeds, ns)
    cost_rows, time_rows, at_max, points = [], [], {}, []
    for rule in rules:
        key = _rule_key(rule)
        means, cells, tcells = [], [], []
        for n in ns:
            group = [r for r in runs if r["k_rule"] == rule and int(r["n"]) == n]
            costs = np.array([r["cost"] for r in group if r["success"]], dtype=float)
            times = np.array([float(need(r, "runtime_s", src)) for r in group])
            p = f"prm.{key}.n{n}"
            v[f"{p}.k"] = str(int(need(group[0], "k", src)))
            v[f"{p}.succ"] = f"{len(costs)}/{len(group)}"
            v[f"{p}.time"] = seconds(times.mean())
            v[f"{p}.timeval"] = sig(times.mean(), 2)
            if all("edges" in r for r in group):
                v[f"{p}.edges"] = integer(np.mean([r["edges"] for r in group]))
            if len(costs) == len(group):  # the front compares runs that all found a path
                points.append((times.mean(), costs.mean(), rule, n))
            mean = costs.mean() if len(costs) else math.nan
            means.append(mean)
            if len(costs):
                v[f"{p}.cost"] = fixed(mean, 2)
                v[f"{p}.median"] = fixed(np.median(costs), 2)
                v[f"{p}.min"] = fixed(costs.min(), 2)
                v[f"{p}.max"] = fixed(costs.max(), 2)
                v[f"{p}.range"] = fixed(costs.max() - costs.min(), 2)
            mark = "" if len(costs) == len(group) else f"$^{{{len(costs)}/{len(group)}}}$"
            cells.append((fixed(mean, 2) if len(costs) else "--") + mark)
            tcells.append(sig(times.mean(), 2))
            if n == ns[-1]:
                at_max[rule] = (mean, times.mean())
        means = np.array(means)
        ok = means[~np.isnan(means)]
        rises = int(np.sum(np.diff(ok) > 0))
        v[f"prm.{key}.rises"] = str(rises)
        v[f"prm.{key}.label"] = _rule_label(rule)
        if len(ok) >= 2:
            v[f"prm.{key}.gain"] = percent(1 - ok[-1] / ok[0], 0)
            v[f"prm.{key}.spread"] = fixed(ok.max() - ok.min(), 2)
        cost_rows.append(f"{_rule_label(rule)} & " + " & ".join(cells) + r" \\")
        time_rows.append(f"{_rule_label(rule)} & " + " & ".join(tcells) + r" \\")
    # Steps of n at which one seed's path got costlier (fresh roadmaps do not nest).
    seed_steps = _seed_rises(runs, rules, seeds, ns)
    deltas = [x for rule in rules for x in seed_steps[rule]]
    ups = [x for x in deltas if x[0] > 1e-9]
    v["prm.seedrises"] = integer(len(ups))
    v["prm.seedsteps"] = integer(len(deltas))
    v["prm.seedrises.pct"] = percent(len(ups) / len(deltas), 0) if deltas else "none"
    v["prm.rise.max"], v["prm.rise.where"] = fixed(0, 2), "no seed"
    if ups:
        rule = next(q for q in rules for x in seed_steps[q] if x == max(ups))
        d, seed, n0, n1 = max(ups)
        v["prm.rise.max"] = fixed(d, 2)
        v["prm.rise.where"] = f"{_rule_label(rule)}, seed {seed}, $n={n0}\\to{n1}$"
    v["prm.rise.most"] = (
        f", by at most {v.text['prm.rise.max']}\\,rad ({v.text['prm.rise.where']})" if ups else ""
    )
    v["prm.rise.groups"] = _rise_groups(seed_steps, runs)
    v["prm.artefact"] = _mean_rises(runs, rules, seeds, ns)
    v["prm.table.cols"] = "r" * len(ns)
    v["prm.table.head"] = " & ".join(f"$n={n}$" for n in ns)
    v["prm.table.cost.body"] = " ".join(cost_rows)
    v["prm.table.time.body"] = " ".join(time_rows)
    done = {r: c for r, c in at_max.items() if not math.isnan(c[0])}
    if done:
        best = min(done, key=lambda r: done[r][0])
        worst = max(done, key=lambda r: done[r][0])
        fastest = min(done, key=lambda r: done[r][1])
        slowest = max(done, key=lambda r: done[r][1])
        for name, rule in (
            ("best", best),
            ("worst", worst),
            ("fastest", fastest),
            ("slowest", slowest),
        ):
            v[f"prm.{name}.label"] = _rule_label(rule)
            v[f"prm.{name}.cost"] = fixed(done[rule][0], 2)
            v[f"prm.{name}.time"] = seconds(done[rule][1])
        v["prm.timeratio"] = sig(done[slowest][1] / done[fastest][1], 2)
        # The fewest milestones with which the best rule beats the worst rule's largest roadmap.
        worst_cost = done[worst][0]
        for n in ns:
            group = [r for r in runs if r["k_rule"] == best and int(r["n"]) == n]
            costs = [r["cost"] for r in group if r["success"]]
            if len(costs) == len(group) and np.mean(costs) < worst_cost:
                v["prm.beat.n"] = str(n)
                v["prm.beat.cost"] = fixed(np.mean(costs), 2)
                v["prm.beat.time"] = seconds(np.mean([r["runtime_s"] for r in group]))
                break
        v["prm.costratio"] = percent(1 - done[best][0] / done[worst][0], 0)
    # Pareto front of P2: the (rule, n) whose mean cost no faster run matches.
    front, best_cost = [], math.inf
    for t, c, rule, n in sorted(points):
        if c < best_cost:
            front.append(f"{_rule_label(rule)} at $n={n}$ ({fixed(c, 2)} in {seconds(t)})")
            best_cost = c
    v["prm.pareto"] = "; ".join(front)
    if front:
        v["prm.pareto.first"], v["prm.pareto.last"] = front[0], front[-1]
    v["prm.pareto.count"] = str(len(front))
    if points:
        # The fastest run whose mean cost is within 5% of the best mean cost of all runs.
        best = min(c for _, c, _, _ in points)
        t, c, rule, n = min(p for p in points if p[1] <= 1.05 * best)
        v["prm.near.label"] = _rule_label(rule)
        v["prm.near.n"] = str(n)
        v["prm.near.cost"] = fixed(c, 2)
        v["prm.near.time"] = seconds(t)
        v["prm.near.best"] = fixed(best, 2)
        t_best = min(p[0] for p in points if p[1] == best)
        v["prm.near.speedup"] = sig(t_best / t, 2)
    figure(v, "prmpone", "prm_p1.png", src)
    figure(v, "prmptwo", "prm_p2.png", src)


# --- section 5.2.2 (a) ---------------------------------------------------------------------------


@extractor("sphere_cover.json", "sphere-cover", "cover")
def _sphere_cover(data, src: Source, v: Values) -> None:
    rows = []
    for k in sorted(data, key=int):
        cover = need(data, k, src)
        centres = np.asarray(need(cover, "centres", src), dtype=float)
        radius = float(need(cover, "radius", src))
        excess = float(need(cover, "excess_volume_ratio", src))
        if centres.shape != (int(k), 3):
            raise Malformed(f"{src.file}: cover {k} must hold {k} centres [x, y, z]")
        xs = ", ".join(_times_r(x) for x in centres[:, 0])
        v[f"cover.{k}.radius"] = sig(radius, 4)
        v[f"cover.{k}.centres"] = f"\\ensuremath{{x \\in \\{{{xs}\\}}}}"
        v[f"cover.{k}.excess"] = sig(excess, 3)
        v[f"cover.{k}.excess.exact"] = sig(need(cover, "excess_volume_ratio_exact", src), 3)
        v[f"cover.{k}.piece"] = sig(need(cover, "sub_cylinder_length", src), 3)
        v[f"cover.{k}.points"] = integer(need(cover, "n_points_checked", src))
        v[f"cover.{k}.covered"] = "all" if need(cover, "all_covered", src) else "not all"
        v[f"cover.{k}.shrunk"] = integer(need(cover, "shrunk_1pct_uncovered_random_points", src))
        v[f"cover.{k}.lateral"] = fixed(need(cover, "max_lateral_area_ratio", src), 3)
        xs_short = [_times_r(x) for x in centres[:, 0]]
        if len(xs_short) > 5:  # first two, dots, last: the spacing is plain
            xs_short = [*xs_short[:2], r"\dots", xs_short[-1]]
        short = f"\\ensuremath{{x \\in \\{{{', '.join(xs_short)}\\}}}}"
        rows.append(
            rf"{k} & {short} & ${sig(radius, 4)}\,r$ & "
            rf"{sig(excess, 3)} & {v.text[f'cover.{k}.lateral']} & "
            rf"{v.text[f'cover.{k}.shrunk']} \\"
        )
    v["cover.table.body"] = " ".join(rows)
    every = all(need(data, k, src).get("all_covered") is True for k in data)
    v["cover.allcovered"] = "in every cover all are covered" if every else "not all are covered"
    figure(v, "cover", "sphere_cover.png", src)


def _times_r(x: float) -> str:
    """A length in units of r, e.g. ``0.5r``; ``0`` stays ``0``."""
    if abs(x) < 1e-12:
        return "0"
    return "r" if abs(x - 1) < 1e-12 else f"{x:g}r"


# --- sections 5.2.2 (c), 5.2.3 and 5.2.4 ---------------------------------------------------------

LINK_NAMES = {
    "shoulder_link": "shoulder",
    "upper_arm_link": "upper arm",
    "forearm_link": "forearm",
    "wrist_1_link": "wrist 1",
    "wrist_2_link": "wrist 2",
    "wrist_3_link": "wrist 3",
}


def _link(name: str) -> str:
    return LINK_NAMES.get(name, str(name).replace("_", r"\_"))


@extractor("collision_demo.json", "collision-demo", "demo")
def _collision_demo(data, src: Source, v: Values) -> None:
    for snap in need(data, "snapshots", src):
        name = str(need(snap, "name", src)).replace("_", "-")
        p = f"demo.{name}"
        v[f"{p}.conf"] = vector(need(snap, "configuration_rad", src), 3)
        v[f"{p}.env"] = str(need(snap, "env", src))
        v[f"{p}.inflation"] = f"{float(need(snap, 'inflation', src)):g}"
        colliding = bool(need(snap, "in_collision", src))
        v[f"{p}.verdict"] = "in collision" if colliding else "collision free"
        report = need(snap, "collisions", src)
        what = []
        pairs = [f"{_link(a)}--{_link(b)}" for a, b in need(report, "self", src)]
        if pairs:
            what.append("the link pairs " + ", ".join(pairs))
        floor = [_link(x) for x in need(report, "floor", src)]
        if floor:
            what.append("the floor (" + ", ".join(floor) + ")")
        hits = need(report, "obstacles", src)
        if hits:
            links = list(dict.fromkeys(_link(h["link"]) for h in hits))
            spheres = len({h["obstacle"] for h in hits})
            what.append(f"{spheres} obstacle spheres (touching the " + ", ".join(links) + ")")
        v[f"{p}.what"] = "; ".join(what) if what else "nothing"
        figure(v, f"demo-{name}", need(snap, "file", src), src)


@extractor("local_planner.json", "local-planner", "lp")
def _local_planner(data, src: Source, v: Values) -> None:
    v["lp.dist"] = fixed(need(data, "joint_distance_rad", src), 4)
    v["lp.conf1"] = vector(need(data, "conf1_deg", src), 0)
    v["lp.conf2"] = vector(need(data, "conf2_deg", src), 0)
    rows = need(data, "rows", src)
    table = []
    for minimum in sorted({int(need(r, "min_configs", src)) for r in rows}):
        mine = sorted(
            (r for r in rows if int(r["min_configs"]) == minimum),
            key=lambda r: float(need(r, "resolution", src)),
        )
        for r in mine:
            res = f"{float(r['resolution']):g}"
            q = f"lp.m{minimum}.r{res}"
            v[f"{q}.count"] = integer(need(r, "configs_checked", src))
            v[f"{q}.valid"] = r"\texttt{True}" if need(r, "valid", src) else r"\texttt{False}"
            v[f"{q}.colliding"] = integer(len(need(r, "colliding_indices", src)))
        valid = [r for r in mine if r["valid"]]
        invalid = [r for r in mine if not r["valid"]]
        p = f"lp.m{minimum}"
        if valid:
            v[f"{p}.true.res"] = f"{float(valid[0]['resolution']):g}"
            v[f"{p}.true.count"] = integer(valid[0]["configs_checked"])
        v[f"{p}.anytrue"] = "some" if valid else "no"
        if invalid:
            coarse = invalid[-1]
            v[f"{p}.false.coarse.res"] = f"{float(coarse['resolution']):g}"
            v[f"{p}.false.coarse.count"] = integer(coarse["configs_checked"])
        v[f"{p}.res.min"] = f"{float(mine[0]['resolution']):g}"
        v[f"{p}.res.max"] = f"{float(mine[-1]['resolution']):g}"
        table.append(mine)
    # One row per resolution, one column pair (checked, verdict) per minimum.
    resolutions = sorted({float(r["resolution"]) for r in rows})
    minimums = sorted({int(r["min_configs"]) for r in rows})
    body = []
    for res in resolutions:
        cells = [f"{res:g}"]
        for minimum in minimums:
            q = f"lp.m{minimum}.r{res:g}"
            cells += [v.text.get(f"{q}.count", "--"), v.text.get(f"{q}.valid", "--")]
        body.append(" & ".join(cells) + r" \\")
    v["lp.table.body"] = " ".join(body)


# --- beyond the spec: planning for the UR5e ------------------------------------------------------


def _ur5e_plan(data, src: Source, v: Values, p: str) -> None:
    if not need(data, "success", src):
        raise Malformed(f"{src.file}: no path was found; rerun `python run.py {src.command}`")
    from threeD.kinematics import COST_WEIGHTS  # the metric the planner used

    weights = np.asarray(COST_WEIGHTS, dtype=float)
    start = np.asarray(need(data, "start", src), dtype=float)
    goal = np.asarray(need(data, "goal", src), dtype=float)
    path = np.asarray(need(data, "path", src), dtype=float)
    straight = float(np.sqrt(np.sum(weights * (goal - start) ** 2)))
    cost = float(need(data, "cost", src))
    v[f"{p}.env"] = str(need(data, "env", src))
    v[f"{p}.seed"] = str(need(data, "seed", src))
    v[f"{p}.cost"] = fixed(cost, 3)
    v[f"{p}.straight"] = fixed(straight, 3)
    v[f"{p}.detour"] = sig(cost / straight, 2)
    v[f"{p}.time"] = seconds(need(data, "runtime_s", src))
    v.raw[f"{p}.cost"] = cost
    v.raw[f"{p}.time"] = float(need(data, "runtime_s", src))
    v[f"{p}.nodes"] = integer(need(data, "nodes", src))
    v[f"{p}.edges"] = integer(need(data, "edges", src))
    v[f"{p}.waypoints"] = str(len(path))
    v[f"{p}.resolution"] = f"{float(need(data, 'resolution', src)):g}"
    check = str(data.get("edge_check", "local-planner"))
    v[f"{p}.edgecheck"] = {
        "certified": "certified",
        "local-planner": "local-planner",
    }.get(check, rf"\texttt{{{check}}}")
    figure(v, p, Path(src.file).with_suffix(".png").name, src)


@extractor("ur5e_prm.json", "ur5e-prm", "urprm")
def _ur5e_prm(data, src: Source, v: Values) -> None:
    _ur5e_plan(data, src, v, "urprm")
    v["urprm.n"] = integer(need(data, "n", src))
    v["urprm.k"] = integer(need(data, "k", src))
    v["urprm.rule"] = _rule_label(str(need(data, "k_rule", src)))


@extractor("ur5e_rrt.json", "ur5e-rrt", "urrrt")
def _ur5e_rrt(data, src: Source, v: Values) -> None:
    _ur5e_plan(data, src, v, "urrrt")
    v["urrrt.pbias"] = f"{float(need(data, 'p_bias', src)):g}"
    v["urrrt.step"] = f"{float(need(data, 'max_step', src)):g}"
    v["urrrt.iterations"] = integer(need(data, "iterations", src))


# --- section 5.2.5 -------------------------------------------------------------------------------


@extractor("inflation_study.json", "inflation-study", "inflation")
def _inflation(data, src: Source, v: Values) -> None:
    for env in sorted(data, key=int):
        study = need(data, env, src)
        factor = floats(study, "factor", src)
        time_s = floats(study, "time_s", src)
        hits = floats(study, "in_collision", src)
        fn = floats(study, "false_negatives", src)
        fp = floats(study, "false_positives", src)
        p = f"inflation.env{env}"
        rows = []
        for i, f in enumerate(factor):
            rows.append(
                f"{f:.1f} & {seconds(time_s[i])} & {integer(hits[i])} & {integer(fn[i])} & "
                rf"{integer(fp[i])} \\"
            )
            v[f"{p}.f{f:.1f}.time"] = seconds(time_s[i])
            v[f"{p}.f{f:.1f}.hits"] = integer(hits[i])
            v[f"{p}.f{f:.1f}.fn"] = integer(fn[i])
            v[f"{p}.f{f:.1f}.fp"] = integer(fp[i])
        v[f"{p}.table.body"] = " ".join(rows)
        v[f"{p}.fn.total"] = integer(fn.sum())
        v[f"{p}.fn.max"] = integer(fn.max())
        v[f"{p}.fp.max"] = integer(fp.max())
        v[f"{p}.time.min"] = seconds(time_s.min())
        v[f"{p}.time.max"] = seconds(time_s.max())
        v[f"{p}.time.ratio"] = sig(time_s.max() / time_s.min(), 2)
        n = int(need(study, "n_samples", src))
        v["inflation.samples"] = integer(n)
        v[f"{p}.hits.base"] = integer(hits[0])
        v[f"{p}.hits.base.pct"] = percent(hits[0] / n, 1)
        v[f"{p}.hits.last.pct"] = percent(hits[-1] / n, 1)
        v[f"{p}.fp.last.pct"] = percent(fp[-1] / n, 1)
        v[f"{p}.fp.last.rel"] = percent(fp[-1] / max(n - hits[0], 1), 0)
        v[f"{p}.total"] = seconds(need(study, "total_time_s", src))
        every = [f for f, h in zip(factor, hits, strict=True) if h == n]
        v[f"{p}.allfrom"] = f"{every[0]:.1f}" if every else "none"
        v[f"{p}.fmin"], v[f"{p}.fmax"] = f"{factor[0]:.1f}", f"{factor[-1]:.1f}"
        spheres = need(study, "spheres_per_link", src)
        for f in factor:
            counts = need(spheres, f"{f:.1f}", src)
            v[f"{p}.f{f:.1f}.spheres"] = integer(sum(counts.values()))
        first = need(spheres, f"{factor[0]:.1f}", src)
        v["inflation.links.head"] = " & ".join(
            link.removesuffix("_link").replace("_", r"\_") for link in first
        )
        v["inflation.links.cols"] = "r" * len(first)
        v["inflation.links.body"] = " ".join(
            f"{f:.1f} & "
            + " & ".join(str(c) for c in need(spheres, f"{f:.1f}", src).values())
            + r" \\"
            for f in factor
        )
    envs = sorted(data, key=int)
    # Result files from before the course's samples could be used hold no source: the stand-in.
    source = str(need(data, envs[0], src).get("samples_source", "stand-in"))
    v["inflation.course"] = "1" if source.startswith("file ") else "0"
    name = Path(source.removeprefix("file ")).name if source.startswith("file ") else ""
    v["inflation.samples.file"] = name.replace("_", r"\_")
    total_fn = sum(int(np.sum(floats(need(data, e, src), "false_negatives", src))) for e in envs)
    n = int(need(need(data, envs[0], src), "n_samples", src))
    if total_fn == 0:
        v["inflation.fn.head"] = "No false negatives were found"
        v["inflation.fn.rate"] = f"not one of the {integer(n)} samples did, at any factor"
    else:
        v["inflation.fn.head"] = "False negatives were rare"
        v["inflation.fn.rate"] = f"{integer(total_fn)} did, over all factors and environments"
    factors = [f"{f:.1f}" for f in floats(need(data, envs[0], src), "factor", src)]
    rows = []
    for f in factors:
        cells = [f]
        for env in envs:
            p = f"inflation.env{env}.f{f}"
            if f"{p}.time" not in v.text:
                raise Malformed(f"{src.file}: env {env} lacks inflation factor {f}")
            cells += [v.text[f"{p}.{c}"] for c in ("time", "hits", "fn", "fp")]
        rows.append(" & ".join(cells) + r" \\")
    v["inflation.table.both"] = " ".join(rows)
    v["inflation.table.cols"] = "r" + "rrrr" * len(envs)
    figure(v, "inflation", "inflation_study.png", src)


def generate(out_dir: Path, files: list[str] | None = None) -> Values:
    """Read the result files in ``out_dir`` and return every macro value the text quotes.

    Parameters
    ----------
    out_dir : Path
        The output folder of one run.
    files : list of str, optional
        The result files to read (default: all that the writeup needs).

    Raises
    ------
    FileNotFoundError
        Listing every missing file with the subcommand that writes it.
    ValueError
        When a file lacks a key the text needs, naming the file, key and subcommand.
    """
    chosen = [EXTRACTORS[f] for f in (files or EXTRACTORS)]
    loaded = read_sources(Path(out_dir), [src for src, _ in chosen])
    values = Values()
    for src, fn in chosen:
        try:
            fn(loaded[src.file], src, values)
        except (TypeError, IndexError, KeyError, AttributeError, ValueError) as exc:
            if isinstance(exc, ValueError) and src.file in str(exc):
                raise  # already names the file and what is missing
            raise ValueError(
                f"{src.file} is malformed ({type(exc).__name__}: {exc}); "
                f"rerun python run.py {src.command}"
            ) from None
    _combine(values)
    return values


def _combine(v: Values) -> None:
    """Values that compare results of different files (when both were read)."""
    if {"urprm.cost", "urrrt.cost"} <= v.raw.keys():
        v["plan.costratio"] = sig(v.raw["urrrt.cost"] / v.raw["urprm.cost"], 2)
        v["plan.timeratio"] = integer(v.raw["urprm.time"] / v.raw["urrrt.time"])


def render(values: Values) -> str:
    """The text of ``numbers.tex``: one ``\\defval{key}{value}`` per line, sorted by key."""
    lines = ["% Generated by report/extract.py from the result files of one run; do not edit."]
    lines += [f"\\defval{{{k}}}{{{values.text[k]}}}" for k in sorted(values.text)]
    return "\n".join(lines) + "\n"


def write_numbers(out_dir: Path, values: Values | None = None) -> Path:
    """Write ``out_dir/numbers.tex`` (generated from ``out_dir`` unless ``values`` is given)."""
    values = generate(out_dir) if values is None else values
    return write_text(Path(out_dir) / "numbers.tex", render(values))
