"""The course's study template of section 5.2.5: collision checking time and false negatives of
the UR5e sphere model as functions of the inflation factor (1.0, 1.1, ..., 1.8; 1.0 is the ground
truth), on the course's random_samples_100k.npy when it lies beside this file, else on our
stand-in. The study itself is ``exercises.inflation_study``.

Run from inside threeD/ (``python exercise_5_graph.py``) or from the repository root
(``python threeD/exercise_5_graph.py``); ``--help`` lists the options. Writes
inflation_study.png and inflation_study.json into ``--out`` (default <repository root>/out).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script from threeD/: the packages live one level up
    sys.path.insert(0, str(ROOT))

import cli  # noqa: E402
from cli import OneLineParser  # noqa: E402
from outputs import check_out_dir, out_lock  # noqa: E402

PROG = "exercise_5_graph.py"


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=None, help="first N samples (default all)")
    parser.add_argument(
        "--samples-file",
        type=Path,
        default=None,
        help="a .npy (N, 6) array of configurations [rad] (default: random_samples_100k.npy "
        "beside this file when it exists, else the stand-in)",
    )
    parser.add_argument(
        "--envs", type=int, nargs="+", default=[0, 1], help="environments (default 0 1)"
    )
    parser.add_argument(
        "--out", type=str, default=str(ROOT / "out"), help="output folder (default <root>/out)"
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the study; 0 on success, 2 (one line on stderr) on bad input (``cli.guarded``)."""

    def body() -> int:
        from exercises import inflation_study

        args = build_parser().parse_args(argv)
        out = check_out_dir(args.out)
        samples, source = inflation_study.study_samples(args.samples, args.samples_file)
        print(f"samples: {inflation_study.describe_samples(samples, source)}", flush=True)
        study = inflation_study.compute(
            samples, envs=args.envs, progress=print, samples_source=source
        )
        with out_lock(out):
            for path in inflation_study.save(study, out):
                print(f"wrote {path}")
        return 0

    return cli.guarded(body, lambda: PROG)


if __name__ == "__main__":
    cli.run(main)
