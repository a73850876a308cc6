"""Command line for the homework: ``python run.py <subcommand> [options]``.

Every subcommand writes its files into ``--out`` (default ``out/``), holding the folder's lock,
and prints where they went. Bad input, a request over a work bound (``--force`` lifts it) and
errors of the file system are one line on stderr with exit status 2; an interrupt is one line
with status 130. No file is left half-written.

The subcommands are those of ``exercises.registry``: this file only parses and dispatches.
Each one's options come from its module (``arguments``), imported when that subcommand is asked
for, and its module runs it (``main``).
"""

from __future__ import annotations

import argparse
import importlib
import sys

import cli
from cli import OneLineParser
from exercises import registry
from outputs import check_out_dir, out_lock

DEFAULT_OUT = "out"


def cmd_all(args) -> int:
    """Run every step the writeup needs into one output folder, in the spec's order."""
    import time

    t0 = time.perf_counter()
    steps = registry.ALL_STEPS
    for number, command in enumerate(steps, 1):
        step = command.rerun.split()
        print(f"== [{number}/{len(steps)}] run.py {' '.join(step)}", flush=True)
        step_args = build_parser(command.name).parse_args(step)
        step_args.out = args.out  # checked and locked by main
        started = time.perf_counter()
        status = step_args.func(step_args)
        print(f"== run.py {' '.join(step)}: {time.perf_counter() - started:.1f} s", flush=True)
        if status:
            print(f"run.py all: step {' '.join(step)} failed", file=sys.stderr)
            return status
    print(f"all: done in {time.perf_counter() - t0:.0f} s; everything is in {args.out}/")
    return 0


def build_parser(command: str | None = None) -> OneLineParser:
    """The parser of ``run.py``: every subcommand, with the options of ``command`` (all of
    them when None); the other subcommands' modules are not imported."""
    from exercises import bounds

    parser = OneLineParser(prog="run.py", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="subcommand")
    for entry in registry.COMMANDS:
        p = sub.add_parser(entry.name, help=entry.help)
        if command in (None, entry.name):
            module = importlib.import_module(entry.module)
            module.arguments(p, entry.name)
            p.set_defaults(func=module.main)
            _common(p, entry.name, bounds)
    p = sub.add_parser("all", help="run every study and build the report")
    p.set_defaults(func=cmd_all)
    _common(p, "all", bounds)
    return parser


def _common(p: argparse.ArgumentParser, name: str, bounds) -> None:
    """The options every subcommand has, last in its help: --out, and --force where it has work
    bounds (listed in its help's epilog)."""
    cli.option(p, "--out", str, DEFAULT_OUT, "output folder (default out/)")
    if name != "all" and bounds.has_bounds(name):
        p.add_argument(
            "--force", action="store_true", help="run a request over the work bounds anyway"
        )
        p.epilog = bounds.describe(name)


def _command(argv: list[str]) -> str | None:
    """The subcommand named in ``argv`` (its first word that is not an option), or None."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in registry.BY_NAME or word == "all" else None
    return None


def main(argv: list[str] | None = None) -> int:
    """Parse, check the output folder and the work bounds, run the subcommand under the
    folder's lock; the exit status (0, 1 for a run that found no path, 2 for an error, 130 for
    an interrupt; ``cli.guarded``)."""
    name = ["run.py"]
    argv = sys.argv[1:] if argv is None else list(argv)

    def body() -> int:
        from exercises import bounds

        args = build_parser(_command(argv)).parse_args(argv)
        name[0] = f"run.py {args.command}"
        args.out = out = check_out_dir(args.out)
        if args.command != "all":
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
