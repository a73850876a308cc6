"""Command line for the homework: ``python run.py <subcommand> [options]``.

Every subcommand writes its files into ``--out`` (default ``out/``), holding the folder's lock,
and prints where they went. Bad input, a request over a work bound (``--force`` lifts it) and
errors of the file system are one line on stderr with exit status 2; an interrupt is one line
with status 130. No file is left half-written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cli
from cli import OneLineParser
from outputs import check_out_dir, out_lock

ROOT = Path(__file__).resolve().parent
DEFAULT_OUT = "out"


def _file(text: str) -> Path:
    """A file argument as a Path; an empty one is refused (Path('') would be the folder '.')."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a file, got an empty path")
    return Path(text)


def _done(*paths) -> None:
    for path in paths:
        print(f"wrote {path}")


# --- subcommand handlers ------------------------------------------------------------------------
# Each handler takes the parsed arguments, makes one call into exercises/ and prints the files
# written; it returns an exit status (None means 0).


def _progress(command: str):
    """A progress callback printing ``<command>: <line>`` at once."""
    return lambda line: print(f"{command}: {line}", flush=True)


def _planar_arm(map_path):
    """The planar arm's building blocks on the map ``map_path``."""
    from twoD.building_blocks import BuildingBlocks2D
    from twoD.environment import MapEnvironment

    return BuildingBlocks2D(MapEnvironment(map_path))


def cmd_ball_volume(args) -> int:
    """eta_d(eps) near the unit ball's surface, Monte-Carlo check, PRM* radius material."""
    from exercises import ball_volume

    print(f"ball volume: formula and {args.samples} Monte-Carlo samples per d ...", flush=True)
    study = ball_volume.compute(n_samples=args.samples, seed=args.seed)
    _done(*ball_volume.save(study, args.out))
    return 0


def cmd_tether(args) -> int:
    """Tethered robot: G_h and a query on a map (PNG, GIF), sizes and times on a second map."""
    from exercises import tether_study
    from exercises.bounds import CEILING

    say = _progress("tether")
    max_nodes = tether_study.GH_MAX_NODES * (CEILING if args.force else 1)
    study = tether_study.compute(args.map, args.L, args.many, say, max_nodes)
    _done(*tether_study.save(study, args.out, progress=say))
    return 0


def cmd_arm(args) -> int:
    """Validity of one planar-arm configuration and why not; PNG of the arm on the map."""
    from exercises import arm_check

    q = [args.q1, args.q2, args.q3, args.q4]
    if any(v is None for v in q) and any(v is not None for v in q):
        missing = ", ".join(f"Q{i}" for i, v in enumerate(q, 1) if v is None)
        raise ValueError(
            f"give all four joint angles or none (the map's START); "
            f"the following arguments are required: {missing}"
        )
    check = arm_check.compute(None if q[0] is None else q, args.map)
    print(f"arm: q = {check.q} rad on {args.map}: {check.verdict}")
    x, y = check.joints[-1]
    print(f"arm: end effector at ({x:.2f}, {y:.2f})")
    _done(*arm_check.save(check, args.out))
    return 0


def cmd_prm(args) -> int:
    """PRM on the planar arm between the map's start and goal; PNG and GIF of the path."""
    from exercises import planar_prm

    say = _progress("prm")
    reference = planar_prm.REFERENCE_N if args.reference else None
    plan = planar_prm.compute(args.map, args.n, args.k, args.seed, say, args.shortcut, reference)
    result = plan.result
    if result.success:
        say(f"path cost {result.cost:.4f} rad through {len(result.path)} configurations")
    _done(*planar_prm.save(plan, args.out, progress=say))
    if not result.success:
        print("prm: no path found; try a larger --n or --k", file=sys.stderr)
        return 1
    return 0


def cmd_prm_study(args) -> int:
    """P1/P2: PRM path cost against n and against runtime, every k rule, several seeds."""
    from exercises import prm_study

    if args.seeds <= 0:
        raise ValueError(f"--seeds must be a positive integer, got {args.seeds}")
    say = _progress("prm-study")
    study = prm_study.compute(_planar_arm(args.map), seeds=range(args.seeds), progress=say)
    written = prm_study.save(study, args.out)
    say(prm_study.headline(study))
    _done(*written)
    return 0


def cmd_sphere_cover(args) -> int:
    """Optimal covers of a cylindrical link by k = 1, 2, 5, 10 equal spheres, verified."""
    from exercises import sphere_cover

    print(f"sphere cover: k = 1, 2, 5, 10, {args.samples} check points each ...", flush=True)
    study = sphere_cover.compute(n_points=args.samples, seed=args.seed)
    _done(*sphere_cover.save(study, args.out))
    return 0


def cmd_ur5e(args) -> int:
    """Collision verdict of one UR5e configuration, what collides, and a snapshot."""
    import numpy as np

    from exercises import collision_demo

    conf = np.deg2rad(args.q) if args.deg else args.q
    verdict = collision_demo.check(conf, args.env, args.inflation)
    shown = "[" + ", ".join(f"{x:.4g}" for x in verdict.conf) + "]"
    print(f"ur5e: {shown} rad, env {args.env}, inflation {args.inflation:g}:")
    for line in [verdict.text, *(f"  {contact}" for contact in verdict.contacts())]:
        print(f"ur5e: {line}")
    _done(*collision_demo.save_verdict(verdict, args.out))
    return 0


def cmd_collision_demo(args) -> int:
    """Snapshots of the spec's collision examples, with their verdicts in collision_demo.json."""
    from exercises import collision_demo

    demo = collision_demo.compute(progress=_progress("collision-demo"))
    _done(*collision_demo.save(demo, args.out))
    return 0


def cmd_local_planner(args) -> int:
    """The local planner on section 5.2.4's conf1 -> conf2 in env 1, over resolutions."""
    from exercises import local_planner_study

    say = _progress("local-planner")
    study = local_planner_study.compute(args.resolutions, progress=say)
    _done(*local_planner_study.save(study, args.out, gif=args.gif, progress=say))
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


def _ur5e_query(args):
    """The query and edge-check options shared by ur5e-prm and ur5e-rrt."""
    from exercises.ur5e_planning import Query
    from threeD.environment import QUERIES_DEG

    if args.env not in QUERIES_DEG:
        raise ValueError(f"--env must be one of {sorted(QUERIES_DEG)}, got {args.env}")
    if args.resolution is not None and args.edge_check != "local-planner":
        raise ValueError(
            f"--resolution {args.resolution:g} sets the local planner's step: it applies only "
            "with --edge-check local-planner (certified edges check every configuration)"
        )
    options = {o: getattr(args, o) for o in ("env", "seed", "edge_check", "resolution")}
    if options["resolution"] is None:
        del options["resolution"]  # the Query's default
    return Query(start_deg=args.start, goal_deg=args.goal, **options)


def _ur5e_plan_done(args, plan) -> int:
    """Print the path found, write the plan's files (the pictures unless --no-gif)."""
    from exercises import ur5e_planning

    say = _progress(plan.command)
    if plan.success:
        say(ur5e_planning.summary_line(plan))
    _done(*ur5e_planning.save(plan, args.out, figures=not args.no_gif, progress=say))
    if not plan.success:
        print(f"{plan.command}: no path found", file=sys.stderr)
        return 1
    if not plan.path_certified:
        print(
            f"{plan.command}: the path is not certified collision free (a local-planner edge "
            f"is blind between configurations {plan.query.resolution:g} rad apart); "
            "plan with --edge-check certified",
            file=sys.stderr,
        )
        return 1
    return 0


def cmd_ur5e_prm(args) -> int:
    """PRM for the UR5e from start to goal (default: conf1 -> conf2 of 5.2.4 in env 1)."""
    from exercises import ur5e_planning

    say = _progress("ur5e-prm")
    plan = ur5e_planning.compute_prm(_ur5e_query(args), args.n, args.k, say, args.shortcut)
    return _ur5e_plan_done(args, plan)


def cmd_ur5e_rrt(args) -> int:
    """Goal-biased RRT for the UR5e from start to goal (default: conf1 -> conf2 in env 1)."""
    from exercises import ur5e_planning

    query, say = _ur5e_query(args), _progress("ur5e-rrt")
    plan = ur5e_planning.compute_rrt(
        query, args.p_bias, args.max_step, args.max_iterations, say, args.shortcut
    )
    return _ur5e_plan_done(args, plan)


def cmd_report(args) -> int:
    """numbers.tex from the results in --out, and report.pdf when latexmk is installed."""
    from report import build

    print(f"report: numbers and figures from {args.out}, compiling with latexmk ...", flush=True)
    try:
        numbers, pdf = build.build(args.out)
    except RuntimeError as exc:  # LaTeX failed on the results in --out
        raise ValueError(str(exc)) from None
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


def cmd_grade(args) -> int:
    """A submission laid out as the course's skeleton, checked against exact answers."""
    from exercises import grade

    say = _progress("grade")
    result, written = grade.run(args.dir, args.out, args.quick, say)
    print(grade.table(result), flush=True)
    say(grade.summary(result))
    _done(*written)
    return 0


# Steps of `run.py all`, in order: each is the argument list of one subcommand (without --out);
# `arm` checks the map's START.
ALL_STEPS: list[list[str]] = [
    step.split()
    for step in (
        "ball-volume", "tether", "arm", "prm --shortcut", "prm-study", "sphere-cover",
        "collision-demo",
        "local-planner --gif", "inflation-study", "ur5e-prm --shortcut", "ur5e-rrt --shortcut",
        "report",
    )
]  # fmt: skip


def cmd_all(args) -> int:
    """Run every step the writeup needs into one output folder, in the spec's order."""
    import time

    parser = build_parser()
    t0 = time.perf_counter()
    for number, step in enumerate(ALL_STEPS, 1):
        print(f"== [{number}/{len(ALL_STEPS)}] run.py {' '.join(step)}", flush=True)
        step_args = parser.parse_args(step)
        step_args.out = args.out  # checked and locked by main
        started = time.perf_counter()
        status = step_args.func(step_args)
        print(f"== run.py {' '.join(step)}: {time.perf_counter() - started:.1f} s", flush=True)
        if status:
            print(f"run.py all: step {' '.join(step)} failed", file=sys.stderr)
            return status
    print(f"all: done in {time.perf_counter() - t0:.0f} s; everything is in {args.out}/")
    return 0


# --- parser -------------------------------------------------------------------------------------


def build_parser() -> OneLineParser:
    from exercises import bounds

    parser = OneLineParser(prog="run.py", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="subcommand")

    def command(name: str, func, text: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=text)
        p.set_defaults(func=func)
        return p

    def opt(p, flag: str, kind, default, text: str, **kwargs) -> None:
        p.add_argument(flag, type=kind, default=default, help=text, **kwargs)

    def add_map(p, name: str, text: str = "map JSON") -> None:
        opt(p, "--map", _file, ROOT / "twoD" / name, text)

    def add_shortcut(p, more: str = "") -> None:
        text = "also shorten the path by certified shortcuts (cost, time, dense re-check in JSON)"
        p.add_argument("--shortcut", action="store_true", help=text + more)

    def add_k(p, default: str) -> None:
        text = f"neighbours: a number or 5, 10, logn, 10logn, n/10, kprm (default {default}; "
        opt(p, "--k", str, default, text + "logarithms natural, rounded up)")

    p = command("ball-volume", cmd_ball_volume, "volume of a d-ball near its surface (section 2)")
    opt(p, "--samples", int, 200_000, "Monte-Carlo samples per d")
    opt(p, "--seed", int, 0, "Monte-Carlo seed")

    p = command("tether", cmd_tether, "tethered robot: G_h, shortest tethered path (section 3)")
    add_map(p, "map_tether.json", "tether map JSON")
    opt(p, "--L", float, None, "cable length (default: the map's L)")
    text = "second map, for sizes and times (default: 12 obstacles)"
    opt(p, "--many", _file, ROOT / "twoD" / "map_tether_many.json", text)

    p = command("arm", cmd_arm, "is a planar-arm configuration valid, and why not; PNG (4.2)")
    for i in range(1, 5):
        text = f"joint {i} angle, radians (none given: the map's START)"
        opt(p, f"q{i}", float, None, text, nargs="?", metavar=f"Q{i}")
    add_map(p, "map_mp.json")

    p = command("prm", cmd_prm, "PRM path of the planar arm, with PNG and GIF (section 4.3)")
    opt(p, "--n", int, 700, "number of milestones (default 700)")
    add_k(p, "10logn")
    opt(p, "--seed", int, 0, "seed of the milestones (default 0)")
    add_shortcut(p)
    text = "also plan on a denser roadmap of the same query (exercises.planar_prm.REFERENCE_N)"
    p.add_argument("--reference", action="store_true", help=text)
    add_map(p, "map_mp.json")

    p = command("prm-study", cmd_prm_study, "P1/P2: PRM cost vs n and vs runtime (section 4.3)")
    opt(p, "--seeds", int, 5, "number of seeds, 0.. (default 5)")
    add_map(p, "map_mp.json")

    p = command("sphere-cover", cmd_sphere_cover, "cover a cylindrical link with k spheres (5.2.2)")
    opt(p, "--samples", int, 100_000, "random check points per k")
    opt(p, "--seed", int, 0, "seed of the checks")

    p = command("ur5e", cmd_ur5e, "UR5e collision verdict and snapshot of one configuration")
    p.add_argument("q", type=float, nargs=6, metavar="Q", help="six joint angles (radians)")
    p.add_argument("--deg", action="store_true", help="the angles are in degrees")
    opt(p, "--env", int, 0, "environment 0..3 (default 0)")
    opt(p, "--inflation", float, 1.0, "sphere inflation (default 1)")

    command("collision-demo", cmd_collision_demo, "UR5e collision snapshots (5.2.2c, 5.2.3)")

    p = command("local-planner", cmd_local_planner, "UR5e local planner over resolutions (5.2.4)")
    text = "resolutions to try, radians (default 0.05 0.1 0.2 0.3 0.5 0.7 1 1.3 2)"
    opt(p, "--resolutions", float, None, text, nargs="+")
    p.add_argument("--gif", action="store_true", help="also animate conf1 -> conf2")

    p = command(
        "inflation-study", cmd_inflation_study, "inflation factor vs time and errors (5.2.5)"
    )
    opt(p, "--samples", int, None, "first N of the samples (default all)")
    text = "a .npy (N, 6) array of configurations [rad] (default: threeD/random_samples_100k.npy "
    opt(p, "--samples-file", _file, None, text + "when it exists, else the stand-in)")
    opt(p, "--envs", int, [0, 1], "environments among 0 1 2 3 (default 0 1)", nargs="+")

    for name, func, planner in (
        ("ur5e-prm", cmd_ur5e_prm, "PRM"),
        ("ur5e-rrt", cmd_ur5e_rrt, "goal-biased RRT"),
    ):
        text = f"UR5e {planner} path, conf1 -> conf2 of 5.2.4 by default; JSON, PNG, GIF"
        p = command(name, func, text)
        opt(p, "--env", int, 1, "environment 0..3 (default 1)")
        opt(p, "--seed", int, 0, "random seed (default 0)")
        opt(p, "--start", float, None, "start joint angles, degrees", nargs=6, metavar="DEG")
        opt(p, "--goal", float, None, "goal joint angles, degrees", nargs=6, metavar="DEG")
        text = "certified: whole edges proven collision free (default); local-planner: "
        text += "configurations --resolution apart (section 5.2.4)"
        opt(p, "--edge-check", str, "certified", text, choices=("certified", "local-planner"))
        text = "local planner step, radians (default 0.1; with --edge-check local-planner)"
        opt(p, "--resolution", float, None, text)
        p.add_argument("--no-gif", action="store_true", help="skip the PNG and the GIF")
        add_shortcut(p)
        if name == "ur5e-prm":
            opt(p, "--n", int, 200, "number of milestones (default 200)")
            add_k(p, "kprm")
        else:
            opt(p, "--p-bias", float, 0.05, "goal bias of sampling (default 0.05)")
            text = "largest extension, weighted radians of the UR5e metric (default 0.5)"
            opt(p, "--max-step", float, 0.5, text)
            opt(p, "--max-iterations", int, 20000, "samples before giving up")

    command("report", cmd_report, "the LaTeX writeup from the results in --out (report.pdf)")
    command("submission", cmd_submission, "zip of the tracked code and report.pdf")
    command("all", cmd_all, "run every study and build the report")

    p = command("grade", cmd_grade, "check a submission's building blocks against exact answers")
    text = "the submission's folder, laid out as the course's skeleton (twoD/, threeD/, ...)"
    p.add_argument("dir", type=Path, metavar="DIR", help=text)
    text = "smaller checks, about 10 s instead of about a minute"
    p.add_argument("--quick", action="store_true", help=text)

    for name, p in sub.choices.items():  # last in every subcommand's help
        opt(p, "--out", str, DEFAULT_OUT, "output folder (default out/)")
        if bounds.has_bounds(name):
            text = "run a request over the work bounds anyway"
            p.add_argument("--force", action="store_true", help=text)
            p.epilog = bounds.describe(name)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Parse, check the output folder and the work bounds, run the subcommand under the
    folder's lock; the exit status (0, 1 for a run that found no path, 2 for an error, 130 for
    an interrupt; ``cli.guarded``)."""
    name = ["run.py"]

    def body() -> int:
        from exercises import bounds

        args = build_parser().parse_args(argv)
        name[0] = f"run.py {args.command}"
        args.out = out = check_out_dir(args.out)
        bounds.check(args.command, args, getattr(args, "force", False))
        with out_lock(out):
            return args.func(args) or 0

    return cli.guarded(body, lambda: name[0])


def one_blas_thread() -> None:
    """numpy's BLAS on one thread unless the environment says otherwise: the planners'
    matrices are small, one thread computes them fastest, and more only spin on a shared
    machine. Effective before numpy is first imported (nothing above imports it)."""
    import os

    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")


if __name__ == "__main__":
    one_blas_thread()
    cli.run(main)
