"""The values of sections 5 and 6 (the UR5e) for the writeup, formatted: the sphere covers, the
collision snapshots, the local planner, the inflation study and the two UR5e planners.

Each function reads one result file (its content ``data``, its ``Source``) and defines its values
in ``Values``; report/extract.py lists which file each reads.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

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
    or_dash,
    percent,
    seconds,
    shortcut_values,
    sig,
    times_r,
    vector,
)

# --- section 5.2.2 (a) ---------------------------------------------------------------------------


def sphere_cover(data, src: Source, v: Values) -> None:
    """sphere_cover.json: each cover's radius, centres, excess volume and checks (``cover.``)."""
    rows = []
    for k in sorted(data, key=int):
        cover = need(data, k, src)
        centres = np.asarray(need(cover, "centres", src), dtype=float)
        radius = float(need(cover, "radius", src))
        excess = float(need(cover, "excess_volume_ratio", src))
        if centres.shape != (int(k), 3):
            raise Malformed(f"{src.file}: cover {k} must hold {k} centres [x, y, z]")
        xs = ", ".join(times_r(x) for x in centres[:, 0])
        v[f"cover.{k}.radius"] = sig(radius, 4)
        v[f"cover.{k}.centres"] = f"\\ensuremath{{x \\in \\{{{xs}\\}}}}"
        exact = float(need(cover, "excess_volume_ratio_exact", src))
        v[f"cover.{k}.excess.mc"] = sig(excess, 3)
        v[f"cover.{k}.excess.se"] = sig(need(cover, "excess_volume_ratio_stderr", src), 1)
        v[f"cover.{k}.excess"] = v[f"cover.{k}.excess.exact"] = sig(exact, 5 if exact >= 10 else 4)
        v[f"cover.{k}.piece"] = sig(need(cover, "sub_cylinder_length", src), 3)
        v[f"cover.{k}.points"] = integer(need(cover, "n_points_checked", src))
        v[f"cover.{k}.covered"] = flag(need(cover, "all_covered", src) is True)
        v[f"cover.{k}.shrunk"] = integer(need(cover, "shrunk_1pct_uncovered_random_points", src))
        v[f"cover.{k}.lateral"] = fixed(need(cover, "max_lateral_area_ratio", src), 3)
        xs_short = [times_r(x) for x in centres[:, 0]]
        if len(xs_short) > 5:  # first two, dots, last: the spacing is plain
            xs_short = [*xs_short[:2], r"\dots", xs_short[-1]]
        short = f"\\ensuremath{{x \\in \\{{{', '.join(xs_short)}\\}}}}"
        rows.append(
            rf"{k} & {short} & ${sig(radius, 4)}\,r$ & "
            rf"{v.text[f'cover.{k}.excess']} & {sig(excess, 3)} & {v.text[f'cover.{k}.lateral']} & "
            rf"{v.text[f'cover.{k}.shrunk']} \\"
        )
    v["cover.table.body"] = " ".join(rows)
    v["cover.everycovered"] = flag(all(v.text[f"cover.{k}.covered"] == "1" for k in data))
    figure(v, "cover", "sphere_cover.png", src)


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


def _key(link: str) -> str:
    """A link's name as a macro key: ``wrist2`` for wrist_2_link."""
    return link.removesuffix("_link").replace("_", "")


def _pairs(pairs: dict, src: Source, v: Values) -> None:
    """The link pairs of the self-collision check (``link_pairs`` of collision_demo.json)."""
    v["demo.pairs.nonadjacent"] = str(len(need(pairs, "non_adjacent", src)))
    v["demo.pairs.checked"] = str(len(need(pairs, "checked", src)))
    left = need(pairs, "left_out", src)
    v["demo.pairs.leftout.count"] = count(len(left))
    v["demo.pairs.leftout"] = ", ".join(f"{_link(a)}--{_link(b)}" for a, b in left) or "--"
    v["demo.pairs.poses"] = integer(need(pairs, "grid_poses", src))
    v["demo.pairs.fmax"] = f"{float(need(pairs, 'f_max', src)):g}"
    for row in need(pairs, "one_link_apart", src):
        a, b = need(row, "pair", src)
        p = f"demo.apart.{_key(a)}-{_key(b)}"
        lo, hi = float(need(row, "gap_min_m", src)), float(need(row, "gap_max_m", src))
        v[f"{p}.gapmin"], v[f"{p}.gapmax"] = fixed(lo, 3), fixed(hi, 3)
        v[f"{p}.checked"] = flag(need(row, "checked", src))
        v[f"{p}.constant"] = flag(abs(hi - lo) < 1e-6)
        f = need(row, "always_overlap_from", src)
        v[f"{p}.from"] = or_dash(f, lambda x: f"{x:.2f}")
        v[f"{p}.overlaps"] = flag(f is not None)
        v[f"{p}.label"] = f"{_link(a)}--{_link(b)}"


def collision_demo(data, src: Source, v: Values) -> None:
    """collision_demo.json: per snapshot its configuration, verdict and collisions (``demo.``),
    and the link pairs of the self-collision check (``demo.pairs.``, ``demo.apart.``)."""
    _pairs(need(data, "link_pairs", src), src, v)
    for snap in need(data, "snapshots", src):
        name = str(need(snap, "name", src)).replace("_", "-")
        p = f"demo.{name}"
        v[f"{p}.conf"] = vector(need(snap, "configuration_rad", src), 3)
        v[f"{p}.env"] = str(need(snap, "env", src))
        v[f"{p}.inflation"] = f"{float(need(snap, 'inflation', src)):g}"
        v[f"{p}.colliding"] = flag(need(snap, "in_collision", src))
        # The collision report as a list of its parts (link pairs; floor; obstacle spheres).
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
        v[f"{p}.what"] = "; ".join(what) if what else "--"
        figure(v, f"demo-{name}", need(snap, "file", src), src)


def local_planner(data, src: Source, v: Values) -> None:
    """local_planner.json: configurations checked and verdicts per minimum and resolution
    (``lp.``)."""
    v["lp.dist"] = fixed(need(data, "joint_distance_rad", src), 4)
    v["lp.conf1"] = vector(need(data, "conf1_deg", src), 0)
    v["lp.conf2"] = vector(need(data, "conf2_deg", src), 0)
    rows = need(data, "rows", src)
    minimums = sorted({int(need(r, "min_configs", src)) for r in rows})
    resolutions = sorted({float(need(r, "resolution", src)) for r in rows})
    for minimum in minimums:
        mine = sorted(
            (r for r in rows if int(r["min_configs"]) == minimum),
            key=lambda r: float(r["resolution"]),
        )
        for r in mine:
            q = f"lp.m{minimum}.r{float(r['resolution']):g}"
            v[f"{q}.count"] = integer(need(r, "configs_checked", src))
            v[f"{q}.valid"] = r"\texttt{True}" if need(r, "valid", src) else r"\texttt{False}"
            v[f"{q}.colliding"] = integer(len(need(r, "colliding_indices", src)))
        valid = [r for r in mine if r["valid"]]
        invalid = [r for r in mine if not r["valid"]]
        p = f"lp.m{minimum}"
        v[f"{p}.valid.count"] = count(len(valid))
        if valid:
            v[f"{p}.true.res"] = f"{float(valid[0]['resolution']):g}"
            v[f"{p}.true.count"] = integer(valid[0]["configs_checked"])
        if invalid:
            v[f"{p}.false.coarse.res"] = f"{float(invalid[-1]['resolution']):g}"
            v[f"{p}.false.coarse.count"] = integer(invalid[-1]["configs_checked"])
        v[f"{p}.res.min"] = f"{float(mine[0]['resolution']):g}"
        v[f"{p}.res.max"] = f"{float(mine[-1]['resolution']):g}"
    # One row per resolution, one column pair (checked, verdict) per minimum.
    body = []
    for res in resolutions:
        cells = [f"{res:g}"]
        for minimum in minimums:
            q = f"lp.m{minimum}.r{res:g}"
            cells += [v.text.get(f"{q}.count", "--"), v.text.get(f"{q}.valid", "--")]
        body.append(" & ".join(cells) + r" \\")
    v["lp.table.body"] = " ".join(body)
    c = need(data, "colliding", src)
    v["lp.stretch.count"] = count(need(c, "count", src))
    if need(c, "count", src):
        v["lp.stretch.start"] = fixed(need(c, "longest_start", src), 3)
        v["lp.stretch.end"] = fixed(need(c, "longest_end", src), 3)
        v["lp.stretch.frac"] = percent(need(c, "longest_fraction", src), 0)
        v["lp.stretch.rad"] = fixed(need(c, "longest_rad", src), 3)
    v["lp.stretch.half"] = flag(need(c, "longer_than_half", src))
    v["lp.stretch.scan"] = integer(need(c, "scan_points", src))
    evens = need(c, "even_counts_min3", src)
    v["lp.m3.even.count"] = count(len(evens))
    v["lp.m3.even"] = ", ".join(str(m) for m in evens) or "--"


# --- beyond the spec: planning for the UR5e ------------------------------------------------------


def _ur5e_plan(data, src: Source, v: Values, p: str) -> None:
    """The values both UR5e planners' files give, under prefix ``p``."""
    if not need(data, "success", src):
        raise Malformed(f"{src.file}: no path was found; rerun `python run.py {src.command}`")
    v[f"{p}.env"] = str(need(data, "env", src))
    v[f"{p}.seed"] = str(need(data, "seed", src))
    v[f"{p}.cost"] = fixed(need(data, "cost", src), 3)
    v[f"{p}.straight"] = fixed(need(data, "straight_cost", src), 3)
    v[f"{p}.detour"] = sig(need(data, "detour_ratio", src), 2)
    v[f"{p}.time"] = seconds(need(data, "runtime_s", src))
    runtime = need(data, "runtime", src)
    v[f"{p}.tmin"] = seconds(need(runtime, "min_s", src))
    v[f"{p}.tmax"] = seconds(need(runtime, "max_s", src))
    v[f"{p}.repeats"] = str(need(runtime, "repeats", src))
    v.raw[f"{p}.cost"] = float(need(data, "cost", src))
    v.raw[f"{p}.time"] = float(need(data, "runtime_s", src))
    v[f"{p}.nodes"] = integer(need(data, "nodes", src))
    v[f"{p}.edges"] = integer(need(data, "edges", src))
    v[f"{p}.waypoints"] = str(len(need(data, "path", src)))
    if data.get("path_certified") is False:
        raise Malformed(
            f"{src.file}: its path is not certified collision free; rerun python run.py "
            f"{src.command} with certified edges"
        )
    v[f"{p}.resolution"] = or_dash(need(data, "resolution", src), lambda r: f"{float(r):g}")
    check = str(data.get("edge_check", "local-planner"))
    known = check in ("certified", "local-planner")
    v[f"{p}.edgecheck"] = check if known else rf"\texttt{{{check}}}"
    shortcut_values(data, src, v, p)
    figure(v, p, Path(src.file).with_suffix(".png").name, src)


def ur5e_prm(data, src: Source, v: Values) -> None:
    """ur5e_prm.json: the UR5e PRM's query, settings, path and sizes (``urprm.``)."""
    _ur5e_plan(data, src, v, "urprm")
    v["urprm.n"] = integer(need(data, "n", src))
    v["urprm.k"] = integer(need(data, "k", src))
    v["urprm.rule"] = str(need(data, "k_rule_tex", src))


def ur5e_rrt(data, src: Source, v: Values) -> None:
    """ur5e_rrt.json: the UR5e RRT's query, settings, path and sizes (``urrrt.``)."""
    _ur5e_plan(data, src, v, "urrrt")
    v["urrrt.pbias"] = f"{float(need(data, 'p_bias', src)):g}"
    v["urrrt.step"] = f"{float(need(data, 'max_step', src)):g}"
    v["urrrt.iterations"] = integer(need(data, "iterations", src))


# --- section 5.2.5 -------------------------------------------------------------------------------


def _ms(t: float) -> str:
    """A time in milliseconds without its unit, three significant figures (table cells)."""
    return sig(1e3 * float(t), 3)


def inflation(data, src: Source, v: Values) -> None:
    """inflation_study.json: per environment and factor the time (median and range of the
    repeats) and counts, the totals, extremes and trends the study derived, what the obstacles
    add, the no-false-negative bound and the spheres per link (``inflation.``)."""
    envs = sorted(data, key=int)
    factors = [f"{f:.1f}" for f in floats(need(data, envs[0], src), "factor", src)]
    columns = ("time_s", "in_collision", "false_negatives", "false_positives")
    rows = {f: [f] for f in factors}
    for env in envs:
        study = need(data, env, src)
        a = need(study, "analysis", src)
        n = int(need(study, "n_samples", src))
        p = f"inflation.env{env}"
        cols = [floats(study, c, src) for c in columns]
        timed = need(study, "time", src)
        tmin = [float(need(t, "min_s", src)) for t in timed]
        tmax = [float(need(t, "max_s", src)) for t in timed]
        repeats = [int(need(t, "repeats", src)) for t in timed]
        if [f"{f:.1f}" for f in floats(study, "factor", src)] != factors:
            raise Malformed(f"{src.file}: env {env} lacks an inflation factor of {factors}")
        for i, f in enumerate(factors):
            cells = [seconds(cols[0][i]), *(integer(c[i]) for c in cols[1:])]
            for name, cell in zip(("time", "hits", "fn", "fp"), cells, strict=True):
                v[f"{p}.f{f}.{name}"] = cell
            v[f"{p}.f{f}.tmin"], v[f"{p}.f{f}.tmax"] = seconds(tmin[i]), seconds(tmax[i])
            v[f"{p}.f{f}.spheres"] = integer(need(need(a, "spheres_total", src), f, src))
            timed = rf"{_ms(cols[0][i])} {{\scriptsize({_ms(tmin[i])}--{_ms(tmax[i])})}}"
            rows[f] += [timed, *cells[1:]]
        v[f"{p}.table.body"] = " ".join(" & ".join(r[:1] + r[-4:]) + r" \\" for r in rows.values())
        v[f"{p}.repeats.min"] = str(min(repeats))
        v[f"{p}.repeats.max"] = str(max(repeats))
        v[f"{p}.fn.total"] = integer(need(a, "false_negatives_total", src))
        v[f"{p}.fn.max"] = integer(need(a, "false_negatives_max", src))
        v[f"{p}.fp.max"] = integer(need(a, "false_positives_max", src))
        v[f"{p}.time.min"] = seconds(need(a, "time_min_s", src))
        v[f"{p}.time.max"] = seconds(need(a, "time_max_s", src))
        v[f"{p}.time.first"] = seconds(need(a, "time_first_s", src))
        v[f"{p}.time.last"] = seconds(need(a, "time_last_s", src))
        slope, r2 = need(a, "time_slope_s_per_factor", src), need(a, "time_r2", src)
        # The line's change of time per 0.1 of factor, and its R^2 (two decimals).
        v[f"{p}.time.slope"] = or_dash(slope, lambda x: seconds(abs(x) / 10))
        v[f"{p}.time.slope.neg"] = flag(slope is not None and slope < 0)
        v[f"{p}.time.r2"] = or_dash(r2, lambda x: fixed(x, 2))
        # 1 when the line explains at least half of the medians' variation (R^2 >= 0.5).
        v[f"{p}.time.fits"] = flag(r2 is not None and r2 >= 0.5)
        spreads = [float(need(t, "spread", src)) for t in need(study, "time", src)]
        v[f"{p}.spread.max"] = sig(max(spreads), 2)
        design_values(need(study, "timing", src), "inflation.timing", v)
        _obstacle_stage(need(a, "obstacle_stage", src), factors, p, src, v)
        v["inflation.samples"] = integer(n)
        v[f"{p}.hits.base"] = integer(cols[1][0])
        v[f"{p}.free.base"] = integer(need(a, "free_first", src))
        v[f"{p}.hits.base.pct"] = percent(need(a, "in_collision_fraction_first", src), 1)
        v[f"{p}.hits.last.pct"] = percent(need(a, "in_collision_fraction_last", src), 1)
        v[f"{p}.fp.last.pct"] = percent(need(a, "false_positives_fraction_last", src), 1)
        v[f"{p}.fp.last.rel"] = percent(need(a, "false_positives_last_of_free", src), 0)
        v[f"{p}.total"] = seconds(need(study, "total_time_s", src))
        v[f"{p}.allfrom"] = or_dash(need(a, "all_collide_from", src), lambda f: f"{f:.1f}")
        v[f"{p}.fmin"], v[f"{p}.fmax"] = factors[0], factors[-1]
        radii = need(study, "sphere_radius_m", src)
        for f in factors:
            for link, r in need(radii, f, src).items():
                mm = round(1e3 * float(r), 1)
                v[f"inflation.radius.{_key(link)}.f{f}"] = f"{mm:g}"
        v["inflation.fn.all"] = count(need(a, "false_negatives_all_envs", src))
        v["inflation.fn.sum"] = integer(need(a, "false_negatives_all_envs", src))
        _cover(need(study, "cover", src), need(a, "false_negatives_guaranteed_zero", src), src, v)
    # Result files from before the course's samples could be used hold no source: the stand-in.
    source = str(need(data, envs[0], src).get("samples_source", "stand-in"))
    v["inflation.course"] = flag(source.startswith("file "))
    name = Path(source.removeprefix("file ")).name if source.startswith("file ") else ""
    v["inflation.samples.file"] = name.replace("_", r"\_")
    v["inflation.table.both"] = " ".join(" & ".join(r) + r" \\" for r in rows.values())
    v["inflation.table.cols"] = "r" + "rrrr" * len(envs)
    figure(v, "inflation", "inflation_study.png", src)


def _obstacle_stage(stage, factors: list, p: str, src: Source, v: Values) -> None:
    """What the obstacles add to the time of one environment over environment 0 (``p.obst.``);
    ``p.obst`` is 1 when the study measured it (not for environment 0 itself)."""
    v[f"{p}.obst"] = flag(stage is not None)
    if stage is None:
        return
    reach = need(stage, "reaching_obstacle_check", src)
    extra = floats(stage, "extra_time_s", src)
    v[f"{p}.obst.reach.first"] = integer(reach[0])
    v[f"{p}.obst.reach.last"] = integer(reach[-1])
    v[f"{p}.obst.reach.first.pct"] = percent(need(stage, "reaching_fraction", src)[0], 0)
    v[f"{p}.obst.extra.first"] = seconds(abs(extra[0]))
    v[f"{p}.obst.extra.last"] = seconds(abs(extra[-1]))
    v[f"{p}.obst.extra.first.neg"] = flag(extra[0] < 0)
    v[f"{p}.obst.extra.last.neg"] = flag(extra[-1] < 0)
    slope = need(stage, "extra_time_per_reaching_sample_s", src)
    v[f"{p}.obst.persample"] = or_dash(slope, lambda x: seconds(abs(x)))
    v[f"{p}.obst.persample.pos"] = flag(slope is not None and slope > 0)
    fixed_s = need(stage, "extra_time_fixed_s", src)
    v[f"{p}.obst.fixed"] = or_dash(fixed_s, lambda x: seconds(abs(x)))
    v[f"{p}.obst.fixed.neg"] = flag(fixed_s is not None and fixed_s < 0)
    r2 = need(stage, "extra_time_r2", src)
    v[f"{p}.obst.r2"] = or_dash(r2, lambda x: fixed(x, 2))
    v[f"{p}.obst.fits"] = flag(r2 is not None and r2 >= 0.5)  # the line explains half or more
    v[f"{p}.obst.fmin"], v[f"{p}.obst.fmax"] = factors[0], factors[-1]


def _cover(cover: dict, guaranteed: list, src: Source, v: Values) -> None:
    """The no-false-negative bound (``exercises.inflation_bound``), ``inflation.cover.``."""
    v["inflation.cover.fmin"] = fixed(need(cover, "f_min", src), 4)
    v["inflation.cover.guaranteed"] = ", ".join(f"{f:.1f}" for f in guaranteed) or "--"
    v["inflation.cover.guaranteed.first"] = f"{guaranteed[0]:.1f}" if guaranteed else "--"
    missing = need(cover, "not_contained", src)
    v["inflation.cover.fails.count"] = count(len(missing))
    v["inflation.cover.fails"] = ", ".join(f"{f:.1f}" for f in missing) or "--"
    per = need(cover, "per_factor", src)
    for f, row in per.items():
        q = f"inflation.cover.f{f}"
        v[f"{q}.contained"] = flag(need(row, "contained", src))
        v[f"{q}.theorem"] = flag(need(row, "theorem", src))
        v[f"{q}.ratio"] = fixed(need(row, "capsule_ratio_min", src), 3)
        v[f"{q}.escape"] = fixed(1e3 * max(float(need(row, "escape_m", src)), 0.0), 1)
        v[f"{q}.link"] = _link(need(row, "worst_link", src))
        v[f"{q}.length"] = fixed(need(row, "worst_length_m", src), 3)
        v[f"{q}.spheres"] = str(need(row, "worst_spheres", src))
        v[f"{q}.spacing"] = fixed(1e3 * float(need(row, "worst_spacing_m", src)), 1)
    if missing:
        q = f"inflation.cover.f{missing[0]:.1f}"
        for name in ("escape", "link", "length", "spheres", "spacing", "ratio"):
            v[f"inflation.cover.fail.{name}"] = v.text[f"{q}.{name}"]
        v["inflation.cover.fail.f"] = f"{missing[0]:.1f}"
