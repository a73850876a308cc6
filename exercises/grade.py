"""``run.py grade DIR``: a submission's building blocks against this package's exact answers.

DIR is laid out as the course's skeleton (``twoD/``, ``threeD/``, ...). Each group of checks
(the planar arm of 4.2, the PRM of 4.3, the UR5e of 5.2) runs the submission's code in a child
process on a copy of DIR (``exercises.grade_sandbox``), through the course's interface only;
the inputs and the exact answers are made here with this package's own code
(``exercises.grade_planar``, ``exercises.grade_ur5e``). A check passes, fails (the figure says
by how much) or is an error (the submission raised, hung or died: its first error line). The
grade goes to ``grade.json`` and a one-page ``grade.md``.
"""

from __future__ import annotations

import contextlib
import json
import os
import time
import zlib
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

import cli
from exercises import grade_planar, grade_ur5e
from exercises.bounds import Bound
from exercises.grade_checks import FP_SHARE, Check
from exercises.grade_sandbox import Limits, Outcome, Sandbox, check_layout
from outputs import partial_dir, write_json, write_text
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE as MAPS
from twoD.environment import MapEnvironment, read_json

SEED = 0  # of the inputs: every grade of a submission asks the same questions


def inputs_rng(check_id: str) -> np.random.Generator:
    """The random source of one check's inputs: the same for every run and selection."""
    return np.random.default_rng([SEED, zlib.crc32(check_id.encode())])


@dataclass(frozen=True)
class Sizes:
    """How much each check asks: inputs per check, PRM milestones and neighbours, local
    planner resolutions [rad], the time a check's loop may use and a check's wall-clock
    timeout (the PRM's apart) [s]."""

    pairs: int = 2000
    configs: int = 2000
    positions: int = 3000
    validity: int = 10000
    edges: int = 400
    prm_n: int = 300
    prm_k: int = 10
    samples: int = 2000
    collisions: int = 3000
    pair_configs: int = 10
    resolutions: tuple = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.3, 2.0)
    budget: float = 8.0
    timeout: float = 30.0
    prm_timeout: float = 90.0


FULL = Sizes()
QUICK = Sizes(
    pairs=200,
    configs=200,
    positions=300,
    validity=1000,
    edges=40,
    prm_n=200,
    samples=300,
    collisions=300,
    pair_configs=2,
    resolutions=(0.1, 0.7, 1.3),
    budget=1.0,
    timeout=8.0,
    prm_timeout=20.0,
)


@dataclass
class Row:
    """One check's line of the grade."""

    section: str
    check: str
    verdict: str  # "pass", "fail" or "error"
    figure: str  # the number behind the verdict ("" for an error)
    error: str  # the first error line ("" unless an error)
    seconds: float


@dataclass
class Grade:
    """The grade of one submission."""

    submission: str
    quick: bool
    sizes: Sizes
    limits: Limits
    rows: list[Row]
    seconds: float

    def counts(self) -> dict[str, int]:
        """{"pass": n, "fail": n, "error": n}."""
        return {v: sum(r.verdict == v for r in self.rows) for v in ("pass", "fail", "error")}


def _map_file(work: Path) -> str:
    """The course's map (bounds and obstacles only) as a file in ``work``; its path."""
    data = read_json(MAPS / "map_mp.json")
    path = work / "map_mp.json"
    keys = ("WIDTH", "HEIGHT", "OBSTACLES")
    path.write_text(json.dumps({k: data[k] for k in keys}), encoding="utf-8")
    return str(path)


def _row(check: Check, outcome: Outcome) -> Row:
    """A check's verdict from the child's outcome."""
    base = {"section": check.section, "check": check.name, "seconds": outcome.seconds}
    if outcome.error is not None:
        return Row(verdict="error", figure="", error=outcome.error, **base)
    try:
        passed, figure = check.judge(outcome.result)
    except (ValueError, TypeError, KeyError, IndexError) as exc:
        passed, figure = False, f"answers of the wrong kind: {exc}"
    return Row(verdict="pass" if passed else "fail", figure=figure, error="", **base)


def grade(
    submission,
    work,
    quick: bool = False,
    only: Iterable[str] | None = None,
    progress: Callable[[str], None] | None = None,
    limits: Limits | None = None,
    avoid=(),
    sizes: Sizes | None = None,
) -> Grade:
    """Grade the submission in folder ``submission``.

    Parameters
    ----------
    submission : the folder, laid out as the course's skeleton (``grade_sandbox.check_layout``).
    work : an empty folder for the copy and the children's files; the caller removes it.
    quick : ``QUICK`` sizes (about 10 s) instead of ``FULL`` (about a minute).
    only : run only the checks whose "<section> <name>" starts with one of these.
    progress : called with one line as each stage and check ends.
    limits : the children's resource limits (``grade_sandbox.Limits``).
    avoid : folders inside the submission not to copy (the output folder).
    sizes : other sizes than ``QUICK`` or ``FULL``.
    """
    t0 = time.monotonic()
    say = progress or (lambda line: None)
    sizes = sizes or (QUICK if quick else FULL)
    path = check_layout(submission)
    work = Path(work).resolve()  # the child runs elsewhere: every path it is given absolute
    sandbox = Sandbox(path, work, limits, avoid)
    say(f"copied {path} to a temporary folder")
    map_path = _map_file(work)
    bb = BuildingBlocks2D(MapEnvironment(map_path))
    prefixes = tuple(only) if only else ("",)

    def wanted(check_id: str) -> bool:
        return check_id.startswith(prefixes)

    say("references of section 4: the planar arm")
    planar = grade_planar.checks(sizes, bb, map_path, wanted, inputs_rng)
    groups = [
        ("4.2 planar arm", [c for c in planar if c.section == "4.2"]),
        ("4.3 PRM", [c for c in planar if c.section == "4.3"]),
        ("5.2 UR5e", grade_ur5e.checks(sizes, wanted, inputs_rng, say)),
    ]
    rows: list[Row] = []
    for title, group in groups:
        if not group:
            continue
        say(f"{title}: {len(group)} checks in one process")
        by_id = {c.task.id: c for c in group}

        def done(task_id, outcome, by_id=by_id):
            row = _row(by_id[task_id], outcome)
            rows.append(row)
            say(f"{row.section} {row.check}: {row.verdict} ({row.seconds:.1f} s)")

        sandbox.run([c.task for c in group], done)
    return Grade(str(path), quick, sizes, sandbox.limits, rows, time.monotonic() - t0)


# --- the report -------------------------------------------------------------------------------


def table(grade_: Grade) -> str:
    """The grade as a text table: section, check, verdict, and the figure or the error."""
    lines = [("section", "check", "verdict", "figure / first error line")]
    lines += [(r.section, r.check, r.verdict, r.figure or r.error) for r in grade_.rows]
    widths = [max(len(line[i]) for line in lines) for i in range(3)]
    return "\n".join(
        "  ".join(cell.ljust(w) for cell, w in zip(line[:3], widths, strict=True)) + "  " + line[3]
        for line in lines
    )


def summary(grade_: Grade) -> str:
    """One line: how many checks passed, failed and were errors, and the time taken."""
    c = grade_.counts()
    errors = f"{c['error']} error" + ("" if c["error"] == 1 else "s")
    return (
        f"{c['pass']} passed, {c['fail']} failed, {errors} of {len(grade_.rows)} checks in "
        f"{grade_.seconds:.0f} s{' (--quick)' if grade_.quick else ''}"
    )


def to_json(grade_: Grade) -> dict:
    """The grade as JSON-ready data."""
    return {
        "submission": grade_.submission,
        "quick": grade_.quick,
        "seconds": grade_.seconds,
        "counts": grade_.counts(),
        "sizes": asdict(grade_.sizes),
        "limits": asdict(grade_.limits),
        "checks": [asdict(r) for r in grade_.rows],
    }


def markdown(grade_: Grade) -> str:
    """A one-page grade: the summary, the table, how the checks were made."""

    def cell(text: str) -> str:
        return text.replace("|", "\\|")

    rows = "\n".join(
        f"| {r.section} | `{cell(r.check)}` | **{r.verdict}** | {cell(r.figure or r.error)} |"
        for r in grade_.rows
    )
    return f"""# Grade of `{grade_.submission}`

{summary(grade_)}.

| section | check | verdict | figure / first error line |
|---|---|---|---|
{rows}

Each check calls the submission through the course's interface, in a child process on a copy
of the folder (at most {grade_.limits.memory_mb} MiB, a timeout per check), and compares its
answers with exact ones on the same inputs: forward kinematics and distances, the exact
segment tests of the planar arm, certified edges, a dense re-check of the PRM's path, the UR5e
sphere model at the same inflation factor, and the spec's local-planner rule. A collision
checker fails on any false negative (a collision called free) or on false positives above
{FP_SHARE:.0%} of the free inputs; "error" means the code raised, hung or died, with its first
error line.
"""


def save(grade_: Grade, out) -> list[Path]:
    """Write grade.json and grade.md into ``out``; the paths written."""
    out = Path(out)
    return [
        write_json(out / "grade.json", to_json(grade_)),
        write_text(out / "grade.md", markdown(grade_)),
    ]


def run(submission, out, quick: bool = False, progress=None, only=None) -> tuple[Grade, list]:
    """Grade ``submission`` with a temporary folder in ``out`` (removed afterwards, even on an
    error or an interrupt) and save the grade there; the grade and the files written."""
    with partial_dir(out, "grade-") as work:
        result = grade(submission, work, quick, only, progress, avoid=[out])
    return result, save(result, out)


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py grade``."""
    text = "the submission's folder, laid out as the course's skeleton (twoD/, threeD/, ...)"
    parser.add_argument("dir", type=Path, metavar="DIR", help=text)
    text = "smaller checks, about 10 s instead of about a minute"
    parser.add_argument("--quick", action="store_true", help=text)


def _tree(folder) -> tuple[int, int]:
    """Files and bytes under ``folder`` (links not followed), as ``run.py grade`` copies it."""
    from exercises.grade_sandbox import SKIPPED

    files = size = 0
    for root, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if d not in SKIPPED]
        for name in names:
            with contextlib.suppress(OSError):
                size += os.lstat(os.path.join(root, name)).st_size
        files += len(names)
    return files, size


BOUNDS = {
    "grade": (
        Bound("files in the submission folder (copied)", 2e4, lambda a: _tree(a.dir)[0]),
        Bound("MiB in the submission folder (copied)", 1024, lambda a: _tree(a.dir)[1] / 2**20),
    )
}


def main(args) -> int:
    """A submission laid out as the course's skeleton, checked against exact answers."""
    say = cli.progress("grade")
    result, written = run(args.dir, args.out, args.quick, say)
    print(table(result), flush=True)
    say(summary(result))
    cli.done(*written)
    return 0
