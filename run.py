"""Command line for the homework: ``python run.py <subcommand> [options]``.

Every subcommand writes its files into ``--out`` (default ``out/``) and prints where they went.
Bad input is reported as one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from outputs import OneLineParser

ROOT = Path(__file__).resolve().parent
DEFAULT_OUT = Path("out")


def _add_out(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help="output folder (default out/)"
    )


def _add_k(parser: argparse.ArgumentParser, default: str) -> None:
    parser.add_argument(
        "--k",
        default=default,
        help=f"neighbours: a number or 5, 10, logn, 10logn, n/10, kprm (default {default}; "
        "logarithms natural, rounded up)",
    )


def _done(*paths) -> None:
    for path in paths:
        print(f"wrote {path}")


# --- subcommand handlers ------------------------------------------------------------------------
# Each handler takes the parsed arguments and returns an exit status (None means 0).


def cmd_ball_volume(args) -> int:
    """eta_d(eps) near the unit ball's surface, Monte-Carlo check, PRM* radius material."""
    from exercises import ball_volume

    print(f"ball volume: formula and {args.samples} Monte-Carlo samples per d ...", flush=True)
    study = ball_volume.compute(n_samples=args.samples, seed=args.seed)
    figure, connection = args.out / "ball_volume.png", args.out / "ball_volume_connection.png"
    ball_volume.draw(study, figure)
    ball_volume.draw_connection(study, connection)
    ball_volume.write(study, args.out / "ball_volume.json")
    _done(figure, connection, args.out / "ball_volume.json")
    return 0


def cmd_tether(args) -> int:
    """Tethered robot: G_h and a query on a map (PNG, GIF), sizes and times on a second map."""
    from outputs import write_json
    from twoD import tether, tether_visualizer

    summaries, solved = {}, {}
    for name, map_path, L in (("example", args.map, args.L), ("many", args.many, None)):
        tmap = tether.load_tether_map(map_path)
        print(f"tether: {map_path.name}: building G_h, L = {L or tmap.L:g} ...", flush=True)
        planner, result, summary = tether.solve_map(tmap, L)
        summaries[name] = summary
        print(
            f"tether: {map_path.name}: visibility graph {planner.n_visibility_vertices} vertices, "
            f"{planner.n_visibility_edges} edges; G_h {planner.n_gh_nodes} nodes in "
            f"{planner.build_seconds:.3f} s; query {result.seconds * 1e3:.1f} ms"
        )
        print(f"tether: {map_path.name}: {summary['classes_at_target']} classes at the target")
        if result.reachable:
            print(
                f"tether: {map_path.name}: answer {result.length:.3f} through "
                f"{len(result.path)} points, target word {list(result.target_word)}, "
                f"cable {result.target.length:.3f}, retracting {result.retract} cable segments"
            )
        else:
            print(f"tether: {map_path.name}: {result.reason}")
        solved[name] = (tmap, planner, result)
    tmap = solved["many"][0]
    lengths = [0.75 * tmap.L, 0.875 * tmap.L, tmap.L]
    print(f"tether: {tmap.path.name}: G_h for L = {lengths} ...", flush=True)
    summaries["many"]["gh_nodes_by_L"] = tether.gh_growth(tmap, lengths)
    written = []
    for name, stem in (("example", "tether"), ("many", "tether_many")):
        tmap, planner, result = solved[name]
        bounds = (tmap.env.xlimit, tmap.env.ylimit)
        png = args.out / f"{stem}.png"
        written.append(tether_visualizer.draw_tether_query(planner, result, png, bounds))
    tmap, planner, result = solved["example"]
    bounds = (tmap.env.xlimit, tmap.env.ylimit)
    if result.reachable:
        print("tether: animating the motion ...", flush=True)
        gif = args.out / "tether.gif"
        written.append(tether_visualizer.animate_tether_query(planner, result, gif, bounds=bounds))
    written.append(write_json(args.out / "tether.json", summaries))
    _done(*written)
    return 0


def cmd_arm(args) -> int:
    """Validity of one planar-arm configuration and why not; PNG of the arm on the map."""
    import math

    from outputs import atomic_path, write_json
    from twoD import visualizer
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    q = [args.q1, args.q2, args.q3, args.q4]
    if not all(math.isfinite(v) for v in q):
        raise ValueError(f"joint angles must be finite numbers in radians, got {q}")
    env = MapEnvironment(args.map)
    bb = BuildingBlocks2D(env)
    reasons = bb.invalidity_reasons(q)
    joints = bb.compute_forward_kinematics(q)
    verdict = "valid" if not reasons else "invalid: " + ", ".join(reasons)
    print(f"arm: q = {q} rad on {args.map}: {verdict}")
    x, y = joints[-1]
    print(f"arm: end effector at ({x:.2f}, {y:.2f})")
    png = args.out / "arm.png"
    with atomic_path(png) as tmp:
        shown = ", ".join(f"{v:.3f}" for v in q)
        visualizer.plot_arm(env, bb, q, tmp, title=f"q = [{shown}]: {verdict}")
    data = {
        "map": str(args.map),
        "q_rad": q,
        "valid": not reasons,
        "reasons": reasons,
        "joints": joints.tolist(),
        "file": png.name,
    }
    _done(png, write_json(args.out / "arm.json", data))
    return 0


def cmd_prm(args) -> int:
    """PRM on the planar arm between the map's start and goal; PNG and GIF of the path."""
    from outputs import atomic_path, write_json
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment
    from twoD.prm import PRMController, resolve_k

    env = MapEnvironment(args.map)
    if env.start is None or env.goal is None:
        raise ValueError(f"{args.map}: the map needs START and GOAL for the PRM")
    bb = BuildingBlocks2D(env)
    k = resolve_k(args.k, args.n, bb.dof)
    print(f"prm: n = {args.n}, k = {k} (rule {args.k}), seed {args.seed} ...", flush=True)
    plan = PRMController(env.start, env.goal, bb, seed=args.seed).plan(args.n, k)
    path = plan.path
    print(f"prm: {plan.nodes} nodes, {plan.edges} edges, {plan.runtime_s:.2f} s")
    result = {
        "map": str(args.map),
        "n": args.n,
        "k_rule": str(args.k),
        "k": k,
        "seed": args.seed,
        "success": plan.success,
        "cost": plan.cost,
        "nodes": plan.nodes,
        "edges": plan.edges,
        "runtime_s": plan.runtime_s,
        "path": None if path is None else path.tolist(),
    }
    json_path = write_json(args.out / "prm.json", result)
    if path is None:
        _done(json_path)
        print("prm: no path found; try a larger --n or --k", file=sys.stderr)
        return 1
    print(f"prm: path cost {plan.cost:.4f} rad through {len(path)} configurations")
    from twoD import visualizer

    png, gif = args.out / "prm_path.png", args.out / "prm_path.gif"
    with atomic_path(png) as tmp:
        visualizer.plot_path(env, bb, path, tmp)
    print("prm: animating the path ...", flush=True)
    with atomic_path(gif) as tmp:
        visualizer.animate_path(env, bb, path, tmp)
    _done(json_path, png, gif)
    return 0


def cmd_prm_study(args) -> int:
    """P1/P2: PRM path cost against n and against runtime, every k rule, several seeds."""
    from exercises import prm_study
    from outputs import write_json
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    if args.seeds <= 0:
        raise ValueError(f"--seeds must be a positive integer, got {args.seeds}")
    bb = BuildingBlocks2D(MapEnvironment(args.map))
    print(
        f"prm-study: n = {prm_study.NS[0]}..{prm_study.NS[-1]}, k rules "
        f"{', '.join(prm_study.RULES)}, seeds 0..{args.seeds - 1} ...",
        flush=True,
    )
    runs = prm_study.run_study(
        bb,
        seeds=range(args.seeds),
        progress=lambda line: print(f"prm-study: {line}", flush=True),
    )
    data = prm_study.study_json(runs, dof=bb.dof)
    json_path = write_json(args.out / "prm_study.json", data)
    pngs = prm_study.plot_study(data["summary"], args.out)
    median = prm_study.median_cost(data["summary"])
    shown = "no path" if median is None else f"{median:.3f} rad"
    print(f"prm-study: median cost at n = 700, k = ceil(10 ln n): {shown}")
    _done(json_path, *pngs)
    return 0


def cmd_sphere_cover(args) -> int:
    """Optimal covers of a cylindrical link by k = 1, 2, 5, 10 equal spheres, verified."""
    from exercises import sphere_cover

    print(f"sphere cover: k = 1, 2, 5, 10, {args.samples} check points each ...", flush=True)
    results = sphere_cover.compute(n_points=args.samples, seed=args.seed)
    figure, data = args.out / "sphere_cover.png", args.out / "sphere_cover.json"
    sphere_cover.draw(results, figure)
    sphere_cover.write(results, data, seed=args.seed)
    _done(figure, data)
    return 0


def _ur5e_blocks(env_idx: int, inflation: float = 1.0, **kwargs):
    """Building blocks of the UR5e in environment ``env_idx`` at ``inflation``."""
    from threeD.building_blocks import BuildingBlocks3D

    return BuildingBlocks3D.for_env(env_idx, inflation, **kwargs)


def _describe_collisions(report: dict) -> list[str]:
    """One line per kind of contact in a ``BuildingBlocks3D.collision_report``."""
    lines = [f"self: {a} - {b}" for a, b in report["self"]]
    lines += [f"floor: {link}" for link in report["floor"]]
    by_link: dict[str, list[int]] = {}
    for hit in report["obstacles"]:
        by_link.setdefault(hit["link"], []).append(hit["obstacle"])
    lines += [f"obstacles: {link} - spheres {ids}" for link, ids in by_link.items()]
    return lines


def cmd_ur5e(args) -> int:
    """Collision verdict of one UR5e configuration, what collides, and a snapshot."""
    import numpy as np

    from outputs import write_json
    from threeD import visualizer

    conf = np.deg2rad(args.q) if args.deg else np.asarray(args.q, dtype=float)
    bb = _ur5e_blocks(args.env, args.inflation)
    colliding = bb.is_in_collision(conf)
    report = bb.collision_report(conf)
    within = bb.within_limits(conf)
    verdict = "in collision" if colliding else "collision free"
    if not within:
        verdict += ", outside the joint limits [-pi, pi]"
    print(f"ur5e: {np.round(conf, 4).tolist()} rad, env {args.env}, inflation {args.inflation:g}:")
    print(f"ur5e: {verdict}")
    for line in _describe_collisions(report):
        print(f"ur5e:   {line}")
    title = f"env {args.env}, inflation {args.inflation:g}: {verdict}"
    png = visualizer.save_snapshot(args.out / "ur5e.png", bb.transform, bb.env, conf, title)
    data = {
        "configuration_rad": conf.tolist(),
        "env": args.env,
        "inflation": args.inflation,
        "in_collision": colliding,
        "within_limits": within,
        "collisions": report,
        "file": png.name,
    }
    _done(png, write_json(args.out / "ur5e.json", data))
    return 0


# Snapshots of sections 5.2.2c, 5.2.3a and 5.2.3b: name, configuration [rad], env, inflation.
COLLISION_DEMO = [
    ("inflation_1", [-0.694, -1.376, -2.212, -1.122, 1.570, -2.26], 0, 1.0),
    ("inflation_3", [-0.694, -1.376, -2.212, -1.122, 1.570, -2.26], 0, 3.0),
    ("self_free", [0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0], 0, 1.0),
    ("self_collision", [0.0, -1.5708, 2.9, 0.6, 0.0, 0.0], 0, 1.0),
    # Reaching in front of the wall (+x side); the midpoint of 5.2.4's conf1 -> conf2, in it.
    ("env1_free", [1.9, -1.2, 1.4, -1.8, -1.5708, 0.0], 1, 1.0),
    ("env1_wall", [0.872665, -1.413717, 1.666789, -1.832596, -1.570796, -0.174533], 1, 1.0),
]


def cmd_collision_demo(args) -> int:
    """Snapshots of the spec's collision examples, with their verdicts in collision_demo.json."""
    from outputs import write_json
    from threeD import visualizer

    rows, written = [], []
    for name, conf, env_idx, inflation in COLLISION_DEMO:
        bb = _ur5e_blocks(env_idx, inflation)
        colliding = bb.is_in_collision(conf)
        report = bb.collision_report(conf)
        verdict = "in collision" if colliding else "collision free"
        print(f"collision-demo: {name}: env {env_idx}, inflation {inflation:g}: {verdict}")
        for line in _describe_collisions(report):
            print(f"collision-demo:   {line}")
        title = f"{name}: env {env_idx}, inflation {inflation:g}, {verdict}"
        png = args.out / f"collision_{name}.png"
        visualizer.save_snapshot(png, bb.transform, bb.env, conf, title)
        written.append(png)
        rows.append(
            {
                "name": name,
                "configuration_rad": conf,
                "env": env_idx,
                "inflation": inflation,
                "in_collision": colliding,
                "collisions": report,
                "file": png.name,
            }
        )
    written.append(write_json(args.out / "collision_demo.json", {"snapshots": rows}))
    _done(*written)
    return 0


def cmd_local_planner(args) -> int:
    """The local planner on section 5.2.4's conf1 -> conf2 in env 1, over resolutions."""
    import numpy as np

    from outputs import write_json
    from threeD.environment import CONF1_DEG, CONF2_DEG

    conf1, conf2 = np.deg2rad(CONF1_DEG), np.deg2rad(CONF2_DEG)
    bb = _ur5e_blocks(1)
    distance = float(np.linalg.norm(conf2 - conf1))
    print(f"local-planner: conf1 -> conf2 in env 1, joint-space distance {distance:.4f} rad")
    rows = []
    for min_configs in (2, 3):
        bb.min_configs = min_configs
        for resolution in args.resolutions:
            bb.resolution = resolution
            configs = bb.local_planner_configs(conf1, conf2)
            valid = bb.local_planner(conf1, conf2)
            colliding = np.flatnonzero(bb.is_in_collision(configs)).tolist()
            rows.append(
                {
                    "min_configs": min_configs,
                    "resolution": resolution,
                    "configs_checked": len(configs),
                    "valid": valid,
                    "colliding_indices": colliding,
                }
            )
            print(
                f"local-planner: minimum {min_configs}, resolution {resolution:g} rad: "
                f"{len(configs)} configurations checked, "
                f"{'valid (True)' if valid else f'invalid (False), colliding {colliding}'}"
            )
    data = {
        "conf1_deg": list(CONF1_DEG),
        "conf2_deg": list(CONF2_DEG),
        "env": 1,
        "joint_distance_rad": distance,
        "rule": "m = max(min_configs, ceil(||conf2 - conf1|| / resolution) + 1) evenly spaced "
        "configurations, both ends included (Euclidean joint-space norm, radians)",
        "rows": rows,
    }
    written = [write_json(args.out / "local_planner.json", data)]
    if args.gif:
        from threeD import visualizer

        print("local-planner: animating conf1 -> conf2 ...", flush=True)
        gif, path = args.out / "local_planner.gif", np.stack([conf1, conf2])
        check = bb.is_in_collision
        written.append(
            visualizer.save_path_gif(gif, bb.transform, bb.env, path, 0.15, is_in_collision=check)
        )
    _done(*written)
    return 0


def cmd_inflation_study(args) -> int:
    """Time, false negatives and false positives of the UR5e sphere model per inflation factor."""
    from exercises import inflation_study

    samples, source = inflation_study.study_samples(args.samples, args.samples_file)
    print(f"inflation study: {inflation_study.describe_samples(samples, source)}", flush=True)
    print(f"inflation study: envs {args.envs}, 9 factors ...", flush=True)
    study = inflation_study.compute(samples, envs=args.envs, progress=print, samples_source=source)
    print(f"checked everything in {study.total_time_s:.1f} s", flush=True)
    _done(*inflation_study.save(study, args.out))
    return 0


# About how many frames a UR5e path GIF has (rendering sets its run time), and the key frames
# its PNG shows.
UR5E_GIF_FRAMES = 40
UR5E_KEY_FRAMES = 6


def _ur5e_query(args):
    """Start and goal (6,) [rad] of a UR5e planning subcommand: --start/--goal or the example."""
    import numpy as np

    from threeD.environment import QUERIES_DEG, query

    if args.env not in QUERIES_DEG:
        raise ValueError(f"--env must be one of {sorted(QUERIES_DEG)}, got {args.env}")
    start, goal = query(args.env)
    if args.start is not None:
        start = np.deg2rad(args.start)
    if args.goal is not None:
        goal = np.deg2rad(args.goal)
    return start, goal


def _ur5e_edge_options(args) -> dict:
    """Keyword arguments of BuildingBlocks3D for the --edge-check and --resolution options."""
    return {"resolution": args.resolution, "certify_edges": args.edge_check == "certified"}


def _write_ur5e_plan(args, name: str, bb, path, result: dict) -> int:
    """Write ``<name>.json`` and, for a path, ``<name>.png`` (key frames) and ``<name>.gif``."""
    import numpy as np

    from outputs import write_json

    json_path = write_json(args.out / f"{name}.json", result)
    if path is None:
        _done(json_path)
        print(f"{result['command']}: no path found", file=sys.stderr)
        return 1
    print(
        f"{result['command']}: path cost {result['cost']:.4f} through {len(path)} configurations, "
        f"{result['nodes']} nodes, {result['edges']} edges, {result['runtime_s']:.2f} s"
    )
    written = [json_path]
    if not args.no_gif:
        from threeD import visualizer

        title = f"{result['command']}, env {args.env}: cost {result['cost']:.3f}"
        png, gif = args.out / f"{name}.png", args.out / f"{name}.gif"
        print(f"{result['command']}: drawing key frames and the GIF ...", flush=True)
        visualizer.save_key_frames(png, bb.transform, bb.env, path, title, UR5E_KEY_FRAMES)
        length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
        step = max(0.1, length / UR5E_GIF_FRAMES)
        visualizer.save_path_gif(gif, bb.transform, bb.env, path, step=step)
        written += [png, gif]
    _done(*written)
    return 0


def cmd_ur5e_prm(args) -> int:
    """PRM for the UR5e from start to goal (default: conf1 -> conf2 of 5.2.4 in env 1)."""
    from twoD.prm import PRMController, resolve_k

    start, goal = _ur5e_query(args)
    bb = _ur5e_blocks(args.env, **_ur5e_edge_options(args))
    k = resolve_k(args.k, args.n, bb.dof)
    print(
        f"ur5e-prm: env {args.env}, n = {args.n}, k = {k} (rule {args.k}), seed {args.seed} ...",
        flush=True,
    )
    plan = PRMController(start, goal, bb, seed=args.seed).plan(args.n, k)
    path = plan.path
    result = {
        "command": "ur5e-prm",
        "env": args.env,
        "start": start.tolist(),
        "goal": goal.tolist(),
        "n": args.n,
        "k_rule": str(args.k),
        "k": k,
        "seed": args.seed,
        "edge_check": args.edge_check,
        "resolution": args.resolution,
        "success": plan.success,
        "path": None if path is None else path.tolist(),
        "cost": plan.cost,
        "runtime_s": plan.runtime_s,
        "nodes": plan.nodes,
        "edges": plan.edges,
    }
    return _write_ur5e_plan(args, "ur5e_prm", bb, path, result)


def cmd_ur5e_rrt(args) -> int:
    """Goal-biased RRT for the UR5e from start to goal (default: conf1 -> conf2 in env 1)."""
    from twoD.rrt import RRTPlanner

    start, goal = _ur5e_query(args)
    bb = _ur5e_blocks(args.env, p_bias=args.p_bias, seed=args.seed, **_ur5e_edge_options(args))
    print(
        f"ur5e-rrt: env {args.env}, p_bias {args.p_bias:g}, max step {args.max_step:g}, "
        f"seed {args.seed} ...",
        flush=True,
    )
    planner = RRTPlanner(
        bb, start, goal, args.max_step, sampler=bb.sample, max_iterations=args.max_iterations
    )
    res = planner.plan(
        lambda it, nodes: print(f"ur5e-rrt: {it} samples, {nodes} nodes", flush=True)
    )
    result = {
        "command": "ur5e-rrt",
        "env": args.env,
        "start": start.tolist(),
        "goal": goal.tolist(),
        "p_bias": args.p_bias,
        "max_step": args.max_step,
        "max_iterations": args.max_iterations,
        "seed": args.seed,
        "edge_check": args.edge_check,
        "resolution": args.resolution,
        "success": res.success,
        "path": None if res.path is None else res.path.tolist(),
        "cost": res.cost,
        "runtime_s": res.runtime_s,
        "iterations": res.iterations,
        "nodes": res.nodes,
        "edges": res.nodes - 1,
    }
    return _write_ur5e_plan(args, "ur5e_rrt", bb, res.path, result)


def cmd_report(args) -> int:
    """numbers.tex from the results in --out, and report.pdf when latexmk is installed."""
    from report import build

    print(f"report: numbers and figures from {args.out}, compiling with latexmk ...", flush=True)
    try:
        numbers, pdf = build.build(args.out)
    except RuntimeError as exc:
        print(f"run.py report: error: {exc}", file=sys.stderr)
        return 1
    _done(numbers)
    if pdf is None:
        print(f"report: latexmk not found; for the PDF: apt-get install {build.TEX_PACKAGES}")
    else:
        _done(pdf)
    return 0


def cmd_submission(args) -> int:
    """A zip of the committed code and the PDF writeup."""
    from report import submission

    path, count, changes = submission.pack(args.out)
    print(f"submission: {count} committed files and report.pdf")
    if changes:
        print(
            f"submission: warning: {len(changes)} uncommitted changes are not in the zip "
            "(git status shows them); commit them first to include them",
            file=sys.stderr,
        )
    _done(path)
    return 0


# Steps of `run.py all`, in order: each is the argument list of one subcommand (without --out).
ALL_STEPS: list[list[str]] = [
    ["ball-volume"],
    ["tether"],
    ["arm", "0.78", "-0.78", "0", "0"],
    ["prm"],
    ["prm-study"],
    ["sphere-cover"],
    ["collision-demo"],
    ["local-planner", "--gif"],
    ["inflation-study"],
    ["ur5e-prm"],
    ["ur5e-rrt"],
    ["report"],
]


def cmd_all(args) -> int:
    """Run every step the writeup needs into one output folder, in the spec's order."""
    import time

    parser = build_parser()
    t0 = time.perf_counter()
    for number, step in enumerate(ALL_STEPS, 1):
        print(f"== [{number}/{len(ALL_STEPS)}] run.py {' '.join(step)}", flush=True)
        step_args = parser.parse_args([*step, "--out", str(args.out)])
        status = step_args.func(step_args)
        if status:
            print(f"run.py all: step {' '.join(step)} failed", file=sys.stderr)
            return status
    print(f"all: done in {time.perf_counter() - t0:.0f} s; everything is in {args.out}/")
    return 0


# --- parser -------------------------------------------------------------------------------------


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog="run.py", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="subcommand")

    # Each subcommand: p = sub.add_parser(name, help=...); arguments; _add_out(p);
    # p.set_defaults(func=handler)

    p = sub.add_parser("ball-volume", help="volume of a d-ball near its surface (section 2)")
    p.add_argument("--samples", type=int, default=200_000, help="Monte-Carlo samples per d")
    p.add_argument("--seed", type=int, default=0, help="Monte-Carlo seed")
    _add_out(p)
    p.set_defaults(func=cmd_ball_volume)

    p = sub.add_parser("tether", help="tethered robot: G_h, shortest tethered path (section 3)")
    p.add_argument(
        "--map", type=Path, default=ROOT / "twoD" / "map_tether.json", help="tether map JSON"
    )
    p.add_argument("--L", type=float, default=None, help="cable length (default: the map's L)")
    p.add_argument(
        "--many",
        type=Path,
        default=ROOT / "twoD" / "map_tether_many.json",
        help="second map, for sizes and times (default: 12 obstacles)",
    )
    _add_out(p)
    p.set_defaults(func=cmd_tether)

    p = sub.add_parser("arm", help="is a planar-arm configuration valid, and why not; PNG (4.2)")
    for i in range(1, 5):
        p.add_argument(f"q{i}", type=float, metavar=f"Q{i}", help=f"joint {i} angle, radians")
    p.add_argument("--map", type=Path, default=ROOT / "twoD" / "map_mp.json", help="map JSON")
    _add_out(p)
    p.set_defaults(func=cmd_arm)

    p = sub.add_parser("prm", help="PRM path of the planar arm, with PNG and GIF (section 4.3)")
    p.add_argument("--n", type=int, default=700, help="number of milestones (default 700)")
    _add_k(p, "10logn")
    p.add_argument("--seed", type=int, default=0, help="seed of the milestones (default 0)")
    p.add_argument("--map", type=Path, default=ROOT / "twoD" / "map_mp.json", help="map JSON")
    _add_out(p)
    p.set_defaults(func=cmd_prm)

    p = sub.add_parser("prm-study", help="P1/P2: PRM cost vs n and vs runtime (section 4.3)")
    p.add_argument("--seeds", type=int, default=5, help="number of seeds, 0.. (default 5)")
    p.add_argument("--map", type=Path, default=ROOT / "twoD" / "map_mp.json", help="map JSON")
    _add_out(p)
    p.set_defaults(func=cmd_prm_study)

    p = sub.add_parser("sphere-cover", help="cover a cylindrical link with k spheres (5.2.2)")
    p.add_argument("--samples", type=int, default=100_000, help="random check points per k")
    p.add_argument("--seed", type=int, default=0, help="seed of the checks")
    _add_out(p)
    p.set_defaults(func=cmd_sphere_cover)

    p = sub.add_parser("ur5e", help="UR5e collision verdict and snapshot of one configuration")
    p.add_argument("q", type=float, nargs=6, metavar="Q", help="six joint angles (radians)")
    p.add_argument("--deg", action="store_true", help="the angles are in degrees")
    p.add_argument("--env", type=int, default=0, help="environment 0..3 (default 0)")
    p.add_argument("--inflation", type=float, default=1.0, help="sphere inflation (default 1)")
    _add_out(p)
    p.set_defaults(func=cmd_ur5e)

    p = sub.add_parser("collision-demo", help="UR5e collision snapshots (5.2.2c, 5.2.3)")
    _add_out(p)
    p.set_defaults(func=cmd_collision_demo)

    p = sub.add_parser("local-planner", help="UR5e local planner over resolutions (5.2.4)")
    p.add_argument(
        "--resolutions",
        type=float,
        nargs="+",
        default=[0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.3, 2.0],
        help="resolutions to try, radians",
    )
    p.add_argument("--gif", action="store_true", help="also animate conf1 -> conf2")
    _add_out(p)
    p.set_defaults(func=cmd_local_planner)

    p = sub.add_parser("inflation-study", help="inflation factor vs time and errors (5.2.5)")
    p.add_argument("--samples", type=int, default=None, help="first N of the samples (default all)")
    p.add_argument(
        "--samples-file",
        type=Path,
        default=None,
        help="a .npy (N, 6) array of configurations [rad] (default: threeD/random_samples_100k.npy "
        "when it exists, else the stand-in)",
    )
    p.add_argument("--envs", type=int, nargs="+", default=[0, 1], help="environments (0 1)")
    _add_out(p)
    p.set_defaults(func=cmd_inflation_study)

    for name, planner in (("ur5e-prm", "PRM"), ("ur5e-rrt", "goal-biased RRT")):
        p = sub.add_parser(
            name, help=f"UR5e {planner} path, conf1 -> conf2 of 5.2.4 by default; JSON, PNG, GIF"
        )
        p.add_argument("--env", type=int, default=1, help="environment 0..3 (default 1)")
        p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
        p.add_argument(
            "--start", type=float, nargs=6, metavar="DEG", help="start joint angles, degrees"
        )
        p.add_argument(
            "--goal", type=float, nargs=6, metavar="DEG", help="goal joint angles, degrees"
        )
        p.add_argument(
            "--edge-check",
            choices=("certified", "local-planner"),
            default="certified",
            help="certified: whole edges proven collision free (default); local-planner: "
            "configurations --resolution apart (section 5.2.4)",
        )
        p.add_argument(
            "--resolution",
            type=float,
            default=0.1,
            help="local planner step, radians (default 0.1)",
        )
        p.add_argument("--no-gif", action="store_true", help="skip the PNG and the GIF")
        if name == "ur5e-prm":
            p.add_argument("--n", type=int, default=200, help="number of milestones (default 200)")
            _add_k(p, "kprm")
            p.set_defaults(func=cmd_ur5e_prm)
        else:
            p.add_argument(
                "--p-bias", type=float, default=0.05, help="goal bias of sampling (default 0.05)"
            )
            p.add_argument(
                "--max-step",
                type=float,
                default=0.5,
                help="largest extension, weighted radians of the UR5e metric (default 0.5)",
            )
            p.add_argument(
                "--max-iterations", type=int, default=20000, help="samples before giving up"
            )
            p.set_defaults(func=cmd_ur5e_rrt)
        _add_out(p)

    p = sub.add_parser("report", help="the LaTeX writeup from the results in --out (report.pdf)")
    _add_out(p)
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("submission", help="zip of the tracked code and report.pdf")
    _add_out(p)
    p.set_defaults(func=cmd_submission)

    p = sub.add_parser("all", help="run every study and build the report")
    _add_out(p)
    p.set_defaults(func=cmd_all)

    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    out = getattr(args, "out", None)
    if out is not None and out.exists() and not out.is_dir():
        print(f"run.py {args.command}: error: --out {out} is a file, not a folder", file=sys.stderr)
        return 2
    try:
        return args.func(args) or 0
    except (ValueError, FileNotFoundError) as exc:
        print(f"run.py {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # the output folder cannot be written, the disk is full, ...
        print(f"run.py {args.command}: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
