"""Work bounds: the work a command-line request implies, estimated before it is done.

Each subcommand that can be asked for unbounded work has a few bounds: what is counted, its
limit, and how a request's amount is estimated from its arguments (milestones, edge checks,
configurations, samples, ...). ``check`` refuses, in one line with the estimate and the limit, a
request over a limit, unless ``--force``; ``describe`` gives the bounds for ``--help``. The
limits keep a request within a few minutes and about a gigabyte on a 2-core machine; the
defaults are far below them. ``--force`` lifts a limit up to its ceiling, ``CEILING`` times the
limit: a request beyond that could never finish (nor be held in memory), and is refused even
so. Lists of values given on the command line (``DISTINCT``) must not repeat a value, with or
without ``--force``.
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from threeD.environment import CONF1_DEG, CONF2_DEG
from twoD.k_rules import resolve_k
from twoD.tether_planner import GH_MAX_NODES

# Joint-space length of section 5.2.4's conf1 -> conf2 (radians), which the local-planner study
# checks at each resolution, for each of its two minimums.
LOCAL_PLANNER_LENGTH = float(np.linalg.norm(np.deg2rad(np.subtract(CONF2_DEG, CONF1_DEG))))


# How far --force lifts a limit.
CEILING = 1000


@dataclass(frozen=True)
class Bound:
    """One bound of a subcommand: ``what`` is counted, at most ``limit`` (``CEILING`` times that
    with --force), estimated by ``amount(args)`` from the parsed arguments."""

    what: str
    limit: float
    amount: Callable[[object], float]

    @property
    def ceiling(self) -> float:
        """The most --force allows."""
        return CEILING * self.limit


def _k(args, dof: int) -> int:
    return resolve_k(args.k, max(int(args.n), 1), dof)


# The longest UR5e edge within the joint limits [-pi, pi]^6 (radians): a local-planner edge is
# checked at up to UR5E_LONGEST_EDGE / resolution configurations.
UR5E_LONGEST_EDGE = 2 * math.pi * math.sqrt(6)


def _edge_configs(args) -> float:
    if args.edge_check != "local-planner":
        return 0.0
    if args.resolution is None:  # the Query's default step
        from exercises.ur5e_planning import Query

        return UR5E_LONGEST_EDGE / Query.resolution
    return UR5E_LONGEST_EDGE / args.resolution if args.resolution > 0 else 0.0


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


BOUNDS: dict[str, tuple[Bound, ...]] = {
    "ball-volume": (Bound("Monte-Carlo samples per d", 2e6, lambda a: a.samples),),
    "sphere-cover": (Bound("check points per cover", 2e6, lambda a: a.samples),),
    "prm": (
        Bound("milestones n", 2e4, lambda a: a.n),
        Bound("edge checks (n k)", 2e6, lambda a: a.n * _k(a, 4)),
    ),
    "prm-study": (Bound("seeds (about 6 s each)", 20, lambda a: a.seeds),),
    "local-planner": (
        Bound("resolutions", 100, lambda a: len(a.resolutions or ())),
        Bound(
            "configurations checked over all resolutions",
            1e6,
            lambda a: (
                2
                * sum(
                    math.ceil(LOCAL_PLANNER_LENGTH / r) + 1 if r > 0 else 0
                    for r in (a.resolutions or ())
                )
            ),
        ),
    ),
    "inflation-study": (
        Bound("samples", 1e6, lambda a: a.samples if a.samples is not None else 0),
    ),
    "ur5e-prm": (
        Bound("milestones n", 5e3, lambda a: a.n),
        Bound("edge checks (n k)", 2e5, lambda a: a.n * _k(a, 6)),
        Bound(
            "configurations per local-planner edge (15.4 rad / --resolution)", 1e5, _edge_configs
        ),
    ),
    "grade": (
        Bound("files in the submission folder (copied)", 2e4, lambda a: _tree(a.dir)[0]),
        Bound("MiB in the submission folder (copied)", 1024, lambda a: _tree(a.dir)[1] / 2**20),
    ),
    "ur5e-rrt": (
        # Up to about 5 ms a sample with certified edges (p_bias near 1, a blocked goal): 4 min.
        Bound("samples (--max-iterations)", 5e4, lambda a: a.max_iterations),
        Bound(
            "configurations per local-planner edge (15.4 rad / --resolution)", 1e5, _edge_configs
        ),
    ),
}


# Bounds that can only be checked while the work is done (its size is not known in advance).
CHECKED_WHILE_RUNNING = {
    "tether": f"G_h nodes <= {GH_MAX_NODES:,} (checked while G_h is built)",
}


# Options holding lists whose values must be distinct (a value twice is a mistake, and repeats
# the work): subcommand -> (attribute, option).
DISTINCT = {
    "local-planner": ("resolutions", "--resolutions"),
    "inflation-study": ("envs", "--envs"),
}


def describe(command: str) -> str:
    """The bounds of ``command`` as one sentence for its ``--help``, or ''."""
    parts = [f"{b.what} <= {b.limit:,.0f}" for b in BOUNDS.get(command, ())]
    if command in CHECKED_WHILE_RUNNING:
        parts.append(CHECKED_WHILE_RUNNING[command])
    if not parts:
        return ""
    return f"Work bounds: {', '.join(parts)}; --force lifts them (up to {CEILING:,} times)."


def has_bounds(command: str) -> bool:
    """Whether ``command`` has work bounds (and so a --force option)."""
    return command in BOUNDS or command in CHECKED_WHILE_RUNNING


def check(command: str, args, force: bool = False) -> None:
    """Refuse a request of ``command`` (its parsed ``args``) that exceeds one of its bounds.

    Arguments that are not numbers of the expected kind are left to the subcommand's own
    checks, which name them. A list option of ``DISTINCT`` that repeats a value is refused,
    and so is a request over a bound's ceiling, with or without ``force``.

    Raises
    ------
    ValueError
        One line: what is counted, the request's amount, the limit, and that --force lifts it
        (or the ceiling, which it does not); or the option and the value it repeats.
    """
    _check_distinct(command, args)
    for bound in BOUNDS.get(command, ()):
        try:
            amount = float(bound.amount(args))
        except OverflowError:  # an int too large for a float
            amount = math.inf
        except (TypeError, ValueError):
            continue
        request = f"the request means {bound.what} = {_count(amount)}"
        beyond = f"{bound.ceiling:,.0f}, the most any run can do even with --force; ask for less"
        if amount > bound.limit and not force:
            if amount > bound.ceiling:
                limit = f"{bound.limit:,.0f}"
                raise ValueError(f"{request}, over the limit {limit} and beyond {beyond}")
            raise ValueError(
                f"{request}, over the limit {bound.limit:,.0f}; ask for less, or add --force to "
                "run it anyway"
            )
        if amount > bound.ceiling:
            raise ValueError(f"{request}, beyond {beyond}")


def _check_distinct(command: str, args) -> None:
    """ValueError naming the option and the value, when a list option of ``DISTINCT`` repeats
    one."""
    if command not in DISTINCT:
        return
    attribute, option = DISTINCT[command]
    values = list(getattr(args, attribute, None) or ())
    seen: dict = {}
    for value in values:
        seen[value] = seen.get(value, 0) + 1
    repeated = [(value, n) for value, n in seen.items() if n > 1]
    if repeated:
        value, n = repeated[0]
        times = "twice" if n == 2 else f"{n:,} times"
        raise ValueError(f"{option} gives {value:g} {times}; give each value once")


def _count(amount: float) -> str:
    """A count for a message: with thousands separators, or as 1.54e+16 when huge."""
    return f"{amount:,.0f}" if amount < 1e9 else f"{amount:.3g}"
