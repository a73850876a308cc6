"""The values of the P1/P2 study (prm_study.json) for the writeup, formatted, under ``prm.``.

Everything here is read from the study's JSON: the per-(rule, n) statistics from ``summary``,
the rule labels from ``k_rule_labels`` and every derived number (failures, cost rises, the rules
at the largest n, the front of P2) from ``analysis`` (``exercises.prm_analysis``). Counts that
the text's conditionals test are plain digits (``count``); which words go with them is decided
in report/sections/planar_discussion.tex.
"""

from __future__ import annotations

from report.values import (
    Malformed,
    Source,
    Values,
    count,
    design_values,
    fixed,
    flag,
    integer,
    need,
    or_dash,
    percent,
    seconds,
    sig,
)


def prm_values(data, src: Source, v: Values) -> None:
    """Define the ``prm.`` values of ``data`` (the content of prm_study.json) in ``v``."""
    a = need(data, "analysis", src)
    if not a:
        raise Malformed(f"{src.file}: no runs")
    labels = need(data, "k_rule_labels", src)
    rules = need(a, "rules", src)
    key = {r: str(need(need(labels, r, src), "key", src)) for r in rules}
    tex = {r: str(need(need(labels, r, src), "tex", src)) for r in rules}
    v["prm.seeds"] = str(need(a, "seeds", src))
    v["prm.runs"] = integer(need(a, "runs", src))
    v["prm.rules"] = str(len(rules))
    v["prm.nmin"], v["prm.nmax"] = str(need(a, "n_min", src)), str(need(a, "n_max", src))
    v["prm.nsteps"] = str(need(a, "n_steps", src))
    _table(data, rules, key, tex, src, v)
    _failures(need(a, "failures", src), tex, src, v)
    _seed_rises(need(a, "seed_rises", src), tex, src, v)
    _mean_rises(need(a, "mean_rises", src), tex, src, v)
    _largest_n(need(a, "at_largest_n", src), tex, src, v)
    _front(need(a, "front", src), need(a, "near_best", src), tex, src, v)
    v["prm.front.points"] = str(need(a, "front_points", src))
    v["prm.points"] = str(need(a, "points", src))
    v["prm.front.all"] = flag(need(a, "front_points", src) == need(a, "points", src))
    v["prm.kprm.constant"] = fixed(need(a, "kprm_constant", src), 2)
    _coinciding(need(a, "coinciding", src), tex, src, v)
    rep = need(a, "repeats", src) or {}  # None: runs without repeated times
    v["prm.repeats.min"] = or_dash(rep.get("repeats_min"), str)
    v["prm.repeats.max"] = or_dash(rep.get("repeats_max"), str)
    v["prm.repeats.spread"] = or_dash(rep.get("spread_median"), lambda x: sig(x, 2))
    v["prm.repeats.spreadmax"] = or_dash(rep.get("spread_max"), lambda x: sig(x, 2))
    v["prm.repeats.unsteady"] = or_dash(rep.get("unsteady"), str)
    agree = need(a, "seed_agreement", src) or {}
    v["prm.seeds.agree"] = or_dash(agree.get("ratio_median"), lambda x: sig(x, 3))
    v["prm.seeds.agreemax"] = or_dash(agree.get("ratio_max"), lambda x: sig(x, 3))
    v["prm.seeds.agree.nmin"] = or_dash(agree.get("n_min"), str)
    design_values(need(data, "timing", src), "prm.timing", v)
    fit = need(a, "runtime_fit", src)
    v["prm.fit.found"] = flag(fit is not None)
    if fit:
        v["prm.fit.peredge"] = seconds(need(fit, "per_checked_edge_s", src))
        v["prm.fit.fixed"] = seconds(need(fit, "fixed_s", src))
        v["prm.fit.r2"] = fixed(need(fit, "r2", src), 3)
        v["prm.fit.runs"] = integer(need(fit, "runs", src))
        v["prm.fit.edgesmin"] = integer(need(fit, "checked_edges_min", src))
        v["prm.fit.edgesmax"] = integer(need(fit, "checked_edges_max", src))
    # Every run by its point (rule, seed, n), for the example run's comparison (extract._combine).
    v.raw["prm.runs"] = {
        (str(need(r, "k_rule", src)), int(need(r, "seed", src)), int(need(r, "n", src))): {
            "runtime_s": float(need(r, "runtime_s", src)),
            "cost": r.get("cost"),
            "edges": r.get("edges"),
        }
        for r in need(data, "runs", src)
    }


def _table(data, rules: list, key: dict, tex: dict, src: Source, v: Values) -> None:
    """Per (rule, n) values and the table of P1/P2: one row per rule, one column per n, each
    cell the mean cost and the median runtime (a superscript: the successes when some seed
    found no path; a dagger: some seed's repeats unsteady)."""
    ns = sorted(int(n) for n in need(data, "ns", src))
    rows = {(r["k_rule"], int(r["n"])): r for r in need(data, "summary", src)}
    body = []
    for rule in rules:
        cells = []
        for n in ns:
            row = need(rows, (rule, n), src)
            p = f"prm.{key[rule]}.n{n}"
            ok, runs = int(need(row, "successes", src)), int(need(row, "runs", src))
            v[f"{p}.k"] = str(int(need(row, "k", src)))
            v[f"{p}.succ"] = f"{ok}/{runs}"
            v[f"{p}.time"] = seconds(need(row, "runtime_median", src))
            v[f"{p}.tmin"] = seconds(need(row, "runtime_min", src))
            v[f"{p}.tmax"] = seconds(need(row, "runtime_max", src))
            if row.get("edges_mean") is not None:
                v[f"{p}.edges"] = integer(row["edges_mean"])
            if ok:
                for name in ("mean", "median", "min", "max", "range"):
                    v[f"{p}.{'cost' if name == 'mean' else name}"] = fixed(
                        need(row, f"cost_{name}", src), 2
                    )
            mark = "" if ok == runs else f"$^{{{ok}/{runs}}}$"
            shaky = r"$^\dagger$" if int(need(row, "unsteady", src)) else ""
            cost = (v.text[f"{p}.cost"] if ok else "--") + mark
            cells.append(rf"{cost}\,/\,{sig(row['runtime_median'], 2)}{shaky}")
        v[f"prm.{key[rule]}.label"] = tex[rule]
        body.append(f"{tex[rule]} & " + " & ".join(cells) + r" \\")
    v["prm.table.cols"] = "r" * len(ns)
    v["prm.table.head"] = " & ".join(f"$n={n}$" for n in ns)
    v["prm.table.body"] = " ".join(body)
    v["prm.table.unsteady"] = count(sum(int(need(r, "unsteady", src)) > 0 for r in rows.values()))


def _coinciding(rows: list, tex: dict, src: Source, v: Values) -> None:
    """The (n, k) at which rules give the same k: ``prm.coincide`` lists them, "k = 5 and
    k = ceil(ln n) (k = 5)"; ``prm.coincide.n`` the n values, ``prm.coincide.count`` how many."""
    v["prm.coincide.count"] = count(len(rows))
    v["prm.coincide"] = (
        "; ".join(
            " and ".join(tex[r] for r in need(row, "rules", src)) + f" ($k={need(row, 'k', src)}$)"
            for row in rows
        )
        or "--"
    )
    ns = sorted({int(need(row, "n", src)) for row in rows})
    v["prm.coincide.n"] = ", ".join(str(n) for n in ns) or "--"
    v["prm.coincide.ns"] = count(len(ns))


def _ns(ns) -> str:
    return "$n=" + ", ".join(str(n) for n in ns) + "$"


def _failures(f: dict, tex: dict, src: Source, v: Values) -> None:
    v["prm.fail"] = integer(need(f, "count", src))
    v["prm.fail.pct"] = percent(need(f, "fraction", src))
    v["prm.fail.where"] = ", ".join(f"$n={n}$" for n in need(f, "at_n", src)) or "--"
    first = need(f, "at_smallest_n", src)
    v["prm.fail.first"] = integer(need(first, "count", src))
    v["prm.fail.kmax"] = str(need(first, "k_max", src))
    v["prm.fail.kok"] = or_dash(need(first, "k_min_connecting_every_seed", src), str)
    later = need(f, "later", src)
    places = need(later, "places", src)
    v["prm.fail.later.count"] = count(need(later, "count", src))
    v["prm.fail.later.lost"] = count(need(later, "lost", src))
    v["prm.fail.later.places"] = "; ".join(
        f"{tex[p['rule']]}, seed {p['seed']}, at {_ns(p['ns'])}" for p in places
    )


def _seed_rises(s: dict, tex: dict, src: Source, v: Values) -> None:
    v["prm.seedrises"] = count(need(s, "rises", src))
    v["prm.seedsteps"] = count(need(s, "steps", src))
    v["prm.seedrises.pct"] = or_dash(need(s, "fraction", src), lambda x: percent(x, 0))
    top = need(s, "largest", src)
    v["prm.rise.max"] = fixed(top["rise"] if top else 0, 2)
    v["prm.rise.where"] = (
        f"{tex[top['rule']]}, seed {top['seed']}, $n={top['n0']}\\to{top['n1']}$" if top else "--"
    )
    v["prm.rise.limit"] = str(need(s, "few_neighbours_at_most", src))
    groups = need(s, "groups", src)
    for name, tag in (("few_neighbours", "few"), ("more_neighbours", "more")):
        g = need(groups, name, src)
        p = f"prm.rise.{tag}"
        v[f"{p}.labels"] = ", ".join(tex[r] for r in need(g, "rules", src))
        v[f"{p}.steps"] = count(need(g, "steps", src))
        v[f"{p}.rises"] = count(need(g, "rises", src))
        v[f"{p}.max"] = or_dash(need(g, "max_rise", src), lambda x: fixed(x, 2))
    v["prm.rise.rarer"] = flag(need(s, "rarer_and_smaller_with_more_neighbours", src))


def _mean_rises(m: dict, tex: dict, src: Source, v: Values) -> None:
    for name, key in (
        ("steps", "steps"),
        ("rises", "rises"),
        ("membership", "by_membership"),
        ("own", "own"),
    ):
        v[f"prm.meanrise.{name}"] = count(need(m, key, src))
    ex = need(m, "example", src)
    v["prm.meanrise.example"] = flag(ex)
    p = "prm.meanrise.ex"
    if not ex:  # the text quotes these only with an example; defined so that it always can
        for name in ("label", "n0", "n1", "mean0", "mean1", "both0", "both1", "late"):
            v[f"{p}.{name}"] = "--"
        for name in ("seeds0", "seeds1", "both", "joined", "costlier"):
            v[f"{p}.{name}"] = "0"
        return
    v[f"{p}.label"] = tex[need(ex, "rule", src)]
    v[f"{p}.n0"], v[f"{p}.n1"] = str(need(ex, "n0", src)), str(need(ex, "n1", src))
    for name, key in (
        ("mean0", "mean_n0"),
        ("mean1", "mean_n1"),
        ("both0", "both_mean_n0"),
        ("both1", "both_mean_n1"),
        ("late", "joined_mean_n1"),
    ):
        v[f"{p}.{name}"] = fixed(need(ex, key, src), 2)
    for name, key in (
        ("seeds0", "seeds_n0"),
        ("seeds1", "seeds_n1"),
        ("both", "seeds_both"),
        ("joined", "seeds_joined"),
    ):
        v[f"{p}.{name}"] = count(len(need(ex, key, src)))
    v[f"{p}.costlier"] = flag(need(ex, "joined_costlier", src))


def _largest_n(at: dict | None, tex: dict, src: Source, v: Values) -> None:
    if not at:
        return  # no rule found a path at the largest n: the text's claims have no values
    for name in ("best", "worst", "fastest", "slowest"):
        point = need(at, name, src)
        v[f"prm.{name}.label"] = tex[need(point, "rule", src)]
        v[f"prm.{name}.cost"] = fixed(need(point, "cost", src), 2)
        v[f"prm.{name}.time"] = seconds(need(point, "runtime_s", src))
    ties = need(at, "best_ties", src)
    v["prm.best.ties"] = str(len(ties))
    v["prm.best.tied"] = " and ".join(tex[r] for r in ties) or "--"
    same = need(at, "same_costs", src)
    v["prm.tenlogn.ntenth.same"] = flag(["10logn", "n/10"] in same)
    v["prm.timeratio"] = sig(need(at, "time_ratio", src), 2)
    v["prm.costratio"] = percent(need(at, "cost_gain", src), 0)
    beat = need(at, "beat", src)
    if beat:
        v["prm.beat.n"] = str(need(beat, "n", src))
        v["prm.beat.cost"] = fixed(need(beat, "cost", src), 2)
        v["prm.beat.time"] = seconds(need(beat, "runtime_s", src))


def _front(front: list, near: dict | None, tex: dict, src: Source, v: Values) -> None:
    shown = [
        f"{tex[need(p, 'rule', src)]} at $n={need(p, 'n', src)}$ "
        f"({fixed(need(p, 'cost', src), 2)} in {seconds(need(p, 'runtime_s', src))})"
        for p in front
    ]
    v["prm.pareto"] = "; ".join(shown)
    if shown:
        v["prm.pareto.first"], v["prm.pareto.last"] = shown[0], shown[-1]
    v["prm.pareto.count"] = str(len(shown))
    if near:
        v["prm.near.label"] = tex[need(near, "rule", src)]
        v["prm.near.n"] = str(need(near, "n", src))
        v["prm.near.cost"] = fixed(need(near, "cost", src), 2)
        v["prm.near.time"] = seconds(need(near, "runtime_s", src))
        v["prm.near.best"] = fixed(need(near, "best_cost", src), 2)
        v["prm.near.speedup"] = sig(need(near, "speedup", src), 2)
