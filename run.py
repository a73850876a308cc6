"""Command line for the homework: ``python run.py <subcommand> [options]``.

Every subcommand writes its files into ``--out`` (default ``out/``) and prints where they went.
Bad input is reported as one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
DEFAULT_OUT = Path("out")


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are a single line on stderr and exit status 2."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _add_out(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help="output folder (default out/)"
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
    """A zip of the tracked code and the PDF writeup."""
    from report import submission

    path, count = submission.pack(args.out)
    print(f"submission: {count} tracked files and report.pdf")
    _done(path)
    return 0


# Steps of `run.py all`, in order: each is the argument list of one subcommand (without --out).
ALL_STEPS: list[list[str]] = []


def cmd_all(args) -> int:
    """Run every step the writeup needs into one output folder."""
    parser = build_parser()
    for step in ALL_STEPS:
        print(f"== run.py {' '.join(step)}", flush=True)
        step_args = parser.parse_args([*step, "--out", str(args.out)])
        status = step_args.func(step_args)
        if status:
            return status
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
    try:
        return args.func(args) or 0
    except (ValueError, FileNotFoundError) as exc:
        print(f"run.py {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
