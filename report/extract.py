"""Turn the result files of one run into ``numbers.tex``: one LaTeX macro per number in the text.

The writeup never types a result, and this module computes none: each study writes every derived
number the text states into its JSON (``exercises/``), and each result file is read by one
extractor (``EXTRACTORS``: here, in report/prm_values.py or report/ur5e_values.py), which checks it
and formats its values under a key prefix (``ball.``, ``prm.``, ...).
``numbers.tex`` holds one line ``\\defval{key}{text}`` per value; the text quotes it as
``\\val{key}`` (figures as ``\\includegraphics{\\figval{key}}``) and chooses its words with
conditionals on counts and flags (``\\ifvalzero``, ``\\ifvalone``, ``\\ifvaleq`` of report.tex),
whose values are plain digits (``count``, ``flag``). A missing file or key is reported with the
subcommand that writes it, so a stale or partial output folder gives a message saying what to
run, never a silently wrong PDF.
"""

from __future__ import annotations

import importlib
import math
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

import numpy as np

from exercises import registry
from outputs import write_text
from report.prm_values import prm_values
from report.schema import validate
from report.values import (
    Malformed,
    Source,
    Values,
    count,
    design_values,
    figure,
    fixed,
    flag,
    floats,
    integer,
    need,
    percent,
    plain_word,
    point,
    read_sources,
    sci,
    seconds,
    shortcut_values,
    sig,
    vector,
    word,
)

# --- section 2 -----------------------------------------------------------------------------------


def _ball_volume(data, src: Source, v: Values) -> None:
    d = floats(data, "d", src).astype(int)
    eps_list = [float(e) for e in need(data, "eps", src)]
    eta, keep = need(data, "eta", src), need(data, "keep", src)
    table, last = defaultdict(list), int(np.argmax(d))
    for eps in eps_list:
        label = _eps_key(eps, eta, src)
        values, kept = floats(eta, label, src), floats(keep, label, src)
        if len(values) != len(d) or len(kept) != len(d):
            raise Malformed(f"{src.file}: eta and keep [{label!r}] must hold one value per d")
        for i, dim in enumerate(d):
            v[f"ball.eta.{label}.d{dim}"] = percent(values[i])
            v[f"ball.keep.{label}.d{dim}"] = percent(kept[i])
            table[dim].append(percent(values[i]))
        v[f"ball.eta.{label}.dmax"] = percent(values[last])
        v[f"ball.keep.{label}.dmax"] = percent(kept[last])
    for dim, answer in need(data, "warmup", src).items():
        v[f"ball.warmup.d{dim}.eta"] = percent(need(answer, "eta", src))
        v[f"ball.warmup.d{dim}.option"] = _warmup_option(need(answer, "option", src))
    mc = need(data, "monte_carlo", src)
    v["ball.mc.samples"] = integer(need(mc, "n_samples_per_d", src))
    v["ball.mc.maxz"] = fixed(need(mc, "max_abs_z", src), 1)
    v["ball.mc.count"] = integer(need(mc, "comparisons", src))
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
    counts = [int(n) for n in need(c, "n", src)]
    v["ball.conn.nmax"], v["ball.conn.nmin"] = sci(max(counts)), sci(min(counts))
    per_d = {
        "gamma": need(c, "gamma_star", src),
        "shell50": need(c, "shell_thickness_50", src),
        "shell90": need(c, "shell_thickness_90", src),
    }
    nshell = need(c, "n_for_radius_below_shell_50", src)
    rdisc = need(c, "neighbours_per_log_n_rdisc", src)
    knn, ratio = need(c, "neighbours_per_log_n_knn", src), need(c, "rdisc_over_knn", src)
    for i, dim in enumerate(int(x) for x in d):
        for name, values in per_d.items():
            v[f"ball.conn.{name}.d{dim}"] = fixed(values[i], 3)
        v[f"ball.conn.rdisc.d{dim}"] = integer(rdisc[i]) if rdisc[i] >= 100 else sig(rdisc[i], 3)
        v[f"ball.conn.knn.d{dim}"] = fixed(knn[i], 2)
        v[f"ball.conn.ratio.d{dim}"] = integer(ratio[i])
        v[f"ball.conn.nshell.d{dim}"] = sci(nshell[i])
        for n in counts:
            radius = need(need(c, "prm_star_radius", src), str(n), src)[i]
            near = need(need(c, "expected_neighbours_at_centre", src), str(n), src)[i]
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


def _tether(data, src: Source, v: Values) -> None:
    for name, tag in (("example", "ex"), ("many", "many")):
        run = need(data, name, src)
        p = f"tether.{tag}"
        v[f"{p}.map"] = str(need(run, "map", src)).replace("_", r"\_")
        for key in ("obstacles", "visibility_vertices", "visibility_edges", "gh_nodes"):
            v[f"{p}.{key.replace('_', '')}"] = integer(need(run, key, src))
        v[f"{p}.classes"] = integer(need(run, "classes_at_target", src))
        v[f"{p}.L"] = sig(need(run, "L", src), 3)
        for key in ("visibility_time_s", "gh_time_s", "query_time_s"):
            v[f"{p}.{key.split('_')[0]}time"] = seconds(need(run, key, src))
        for name, stats in need(run, "timing", src).items():
            q = f"{p}.{name}time"
            v[f"{q}.min"] = seconds(need(stats, "min_s", src))
            v[f"{q}.max"] = seconds(need(stats, "max_s", src))
            v[f"{q}.repeats"] = str(need(stats, "repeats", src))
        query = need(run, "query", src)
        v[f"{p}.ps"] = point(need(query, "p_s", src))
        v[f"{p}.pt"] = point(need(query, "p_t", src))
        v[f"{p}.ws"] = word(need(query, "w_s", src))
        v[f"{p}.wsplain"] = plain_word(need(query, "w_s", src))
        v[f"{p}.startcable"] = fixed(need(run, "start_cable_length", src), 1)
        lengths = floats(run, "target_class_lengths", src)
        shown = ", ".join(fixed(x, 1) for x in lengths[:5])
        v[f"{p}.lengths"] = shown + (r", \dots" if len(lengths) > 5 else "")
        # The classes' lengths as the study lists them: the extremes of the list it wrote.
        v[f"{p}.shortestclass"] = fixed(lengths.min(), 1) if len(lengths) else "--"
        v[f"{p}.longestclass"] = fixed(lengths.max(), 1) if len(lengths) else "--"
        if not need(run, "reachable", src):
            raise Malformed(f"{src.file}: the {name} query is unreachable: {run.get('reason')}")
        v[f"{p}.answer"] = fixed(need(run, "answer_length", src), 1)
        v[f"{p}.wt"] = word(need(run, "target_word", src))
        v[f"{p}.wtplain"] = plain_word(need(run, "target_word", src))
        v[f"{p}.targetcable"] = fixed(need(run, "target_cable_length", src), 1)
        v[f"{p}.retract"] = integer(need(run, "retract_vertices", src))
    _tether_growth(need(data, "many", src), src, v)
    design_values(need(data, "timing", src), "tether.timing", v)
    figure(v, "tether", "tether.png", src)


def _tether_growth(many: dict, src: Source, v: Values) -> None:
    """G_h's growth with L on the second map: the table rows and the fit (``tether.growth.``)."""
    rows = need(many, "gh_nodes_by_L", src)
    v["tether.growth.body"] = " ".join(
        f"{float(need(r, 'L', src)):g} & {integer(need(r, 'gh_nodes', src))} & "
        f"{seconds(need(r, 'gh_time_s', src))} & "
        f"{seconds(need(need(r, 'gh_time', src), 'min_s', src))}--"
        f"{seconds(need(need(r, 'gh_time', src), 'max_s', src))}"
        r" \\"
        for r in rows
    )
    g = need(many, "gh_growth", src)
    v["tether.growth.count"] = str(len(rows))
    v["tether.growth.Lmin"] = f"{float(rows[0]['L']):g}"
    v["tether.growth.Lmax"] = f"{float(rows[-1]['L']):g}"
    v["tether.growth.first"] = integer(rows[0]["gh_nodes"])
    v["tether.growth.last"] = integer(rows[-1]["gh_nodes"])
    v["tether.growth.step"] = f"{float(need(g, 'step_L', src)):g}"
    v["tether.growth.ratio"] = fixed(need(g, "ratio_geomean", src), 2)
    v["tether.growth.ratiomin"] = fixed(need(g, "ratio_min", src), 2)
    v["tether.growth.ratiomax"] = fixed(need(g, "ratio_max", src), 2)
    v["tether.growth.slope"] = fixed(need(g, "log_slope", src), 4)
    v["tether.growth.r2"] = fixed(need(g, "r2", src), 5)
    v["tether.growth.doubling"] = sig(need(g, "doubling_L", src), 2)
    v["tether.growth.pernode.first"] = seconds(need(g, "gh_time_per_node_first_s", src))
    v["tether.growth.pernode.last"] = seconds(need(g, "gh_time_per_node_last_s", src))
    grows = need(g, "time_grows", src) or []  # None: a sweep timed without repeats
    v["tether.growth.timegrows"] = count(sum(bool(x) for x in grows))
    v["tether.growth.timesteps"] = count(len(grows))


# --- section 4 -----------------------------------------------------------------------------------


def _arm(data, src: Source, v: Values) -> None:
    joints = np.asarray(need(data, "joints", src), dtype=float)
    if joints.shape != (4, 2):
        raise Malformed(f"{src.file}: joints must be the 4 link ends [x, y]")
    v["arm.q"] = vector(need(data, "q_rad", src), 2)
    v["arm.joints"] = r",\ ".join(point(np.round(p, 1)) for p in joints)
    v["arm.ee"] = point(np.round(joints[-1], 1))
    v["arm.valid"] = flag(need(data, "valid", src))
    v["arm.reasons"] = ", ".join(need(data, "reasons", src)) or "--"
    figure(v, "arm", need(data, "file", src), src)


def _prm_path(data, src: Source, v: Values) -> None:
    if not need(data, "success", src):
        raise Malformed(f"{src.file}: the example run found no path; rerun `python run.py prm`")
    for key in ("n", "k", "nodes", "edges"):
        v[f"path.{key}"] = integer(need(data, key, src))
    v["path.rule"] = str(need(data, "k_rule_tex", src))
    v["path.seed"] = str(need(data, "seed", src))
    v["path.cost"] = fixed(need(data, "cost", src), 2)
    v["path.time"] = seconds(need(data, "runtime_s", src))
    runtime = need(data, "runtime", src)
    v["path.tmin"] = seconds(need(runtime, "min_s", src))
    v["path.tmax"] = seconds(need(runtime, "max_s", src))
    v["path.repeats"] = str(need(runtime, "repeats", src))
    share = need(data, "valid_share", src)
    v["path.valid.share"] = percent(need(share, "share", src), 1)
    v["path.valid.se"] = percent(need(share, "stderr", src), 2)
    v["path.valid.samples"] = integer(need(share, "samples", src))
    # The point of the P1/P2 study this run is (its rule, seed and n), for _combine.
    v.raw["path.point"] = (str(need(data, "k_rule", src)), int(data["seed"]), int(data["n"]))
    v.raw["path.time"] = float(need(data, "runtime_s", src))
    v.raw["path.cost"] = float(need(data, "cost", src))
    v.raw["path.edges"] = int(need(data, "edges", src))
    path = np.asarray(need(data, "path", src), dtype=float)
    v["path.waypoints"] = str(len(path))
    v["path.start"], v["path.goal"] = vector(path[0], 2), vector(path[-1], 2)
    shortcut_values(data, src, v, "path")
    figure(v, "path", "prm_path.png", src)


def _prm_study(data, src: Source, v: Values) -> None:
    prm_values(data, src, v)
    figure(v, "prmpone", "prm_p1.png", src)
    figure(v, "prmptwo", "prm_p2.png", src)


# The reader of each result file: the file, the subcommand that writes it, its key prefix, and
# the function that reads it, as ``exercises.registry`` names them.
Extractor = Callable[[object, Source, Values], None]


def _extractors() -> dict[str, tuple[Source, Extractor]]:
    out = {}
    for command in registry.WRITEUP:
        module, function = command.extractor.split(":")
        where = globals() if module == __name__ else vars(importlib.import_module(module))
        source = Source(command.result, command.rerun, command.prefix)
        out[command.result] = (source, where[function])
    return out


EXTRACTORS = _extractors()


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
        When a file lacks a key the text needs or holds a value its schema refuses
        (``report.schema``), naming the file, key and subcommand.
    """
    chosen = [EXTRACTORS[f] for f in (files or EXTRACTORS)]
    loaded = read_sources(Path(out_dir), [src for src, _ in chosen])
    values = Values()
    for src, fn in chosen:
        try:
            validate(src, loaded[src.file])  # report.schema: every value read, before any is used
            fn(loaded[src.file], src, values)
        except (
            TypeError,
            IndexError,
            KeyError,
            AttributeError,
            ValueError,
            ArithmeticError,
        ) as exc:
            if isinstance(exc, ValueError) and src.file in str(exc):
                raise  # already names the file and what is missing
            raise ValueError(
                f"{src.file} is malformed ({type(exc).__name__}: {exc}); "
                f"rerun python run.py {src.command}"
            ) from None
    _combine(values)
    return values


def _combine(v: Values) -> None:
    """The comparisons of two result files, which no single study can write (when both were
    read): the two UR5e planners' costs and times, and the example PRM run of 4.3 against the
    P1/P2 study's run of the same point (rule, seed, n): the study's time, cost and edges,
    whether the two built the same roadmap (1/0: equal edges and cost) and the ratio of the
    slower time to the faster (``path.study.found`` 0 when the study has no such point)."""
    if {"urprm.cost", "urrrt.cost"} <= v.raw.keys():
        prm, rrt = v.raw["urprm.time"], v.raw["urrrt.time"]
        v["plan.costratio"] = sig(v.raw["urrrt.cost"] / v.raw["urprm.cost"], 2)
        v["plan.timeratio"] = sig(max(prm, rrt) / min(prm, rrt), 2)  # the slower over the faster
        v["plan.rrtfaster"] = flag(rrt < prm)
    if "path.point" in v.raw and "prm.runs" in v.raw:
        study = v.raw["prm.runs"].get(v.raw["path.point"])
        v["path.study.found"] = flag(study is not None)
        if study is None:
            return
        t0, t1 = v.raw["path.time"], study["runtime_s"]
        same = study["edges"] == v.raw["path.edges"] and study["cost"] == v.raw["path.cost"]
        v["path.study.same"] = flag(same)
        v["path.study.time"] = seconds(t1)
        v["path.study.cost"] = fixed(study["cost"], 2) if study["cost"] is not None else "--"
        v["path.study.edges"] = integer(study["edges"]) if study["edges"] is not None else "--"
        v["path.study.ratio"] = sig(max(t0, t1) / min(t0, t1), 2)


def render(values: Values) -> str:
    """The text of ``numbers.tex``: one ``\\defval{key}{value}`` per line, sorted by key."""
    lines = ["% Generated by report/extract.py from the result files of one run; do not edit."]
    lines += [f"\\defval{{{k}}}{{{values.text[k]}}}" for k in sorted(values.text)]
    return "\n".join(lines) + "\n"


def write_numbers(out_dir: Path, values: Values | None = None) -> Path:
    """Write ``out_dir/numbers.tex`` (generated from ``out_dir`` unless ``values`` is given)."""
    values = generate(out_dir) if values is None else values
    return write_text(Path(out_dir) / "numbers.tex", render(values))
