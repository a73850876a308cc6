"""Work bounds: the work a command-line request implies, estimated before it is done.

Each subcommand that can be asked for unbounded work has a few bounds, which its module
(``exercises.registry``) declares in ``BOUNDS`` (and ``WHILE_RUNNING``, ``DISTINCT``): what is
counted, its limit, and how a request's amount is estimated from its arguments (milestones,
edge checks, configurations, samples, ...). ``check`` refuses, in one line with the estimate
and the limit, a request over a limit, unless ``--force``; ``describe`` gives the bounds for
``--help``. The limits keep a request within a few minutes and about a gigabyte on a 2-core
machine; the defaults are far below them. ``--force`` lifts a limit up to its ceiling,
``CEILING`` times the limit: a request beyond that could never finish (nor be held in memory),
and is refused even so. Lists of values given on the command line (``DISTINCT``) must not
repeat a value, with or without ``--force``.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable
from dataclasses import dataclass

from exercises import registry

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


def _declared(command: str, name: str, empty):
    """What the module of ``command`` (``exercises.registry``) declares for it in its dict
    ``name``: ``BOUNDS`` (its Bounds), ``WHILE_RUNNING`` (a bound checked while the work is
    done, as text) or ``DISTINCT`` (a list option whose values must differ: (attribute,
    option))."""
    module = importlib.import_module(registry.BY_NAME[command].module)
    return getattr(module, name, {}).get(command, empty)


def describe(command: str) -> str:
    """The bounds of ``command`` as one sentence for its ``--help``, or ''."""
    parts = [f"{b.what} <= {b.limit:,.0f}" for b in _declared(command, "BOUNDS", ())]
    running = _declared(command, "WHILE_RUNNING", None)
    if running:
        parts.append(running)
    if not parts:
        return ""
    return f"Work bounds: {', '.join(parts)}; --force lifts them (up to {CEILING:,} times)."


def has_bounds(command: str) -> bool:
    """Whether ``command`` has work bounds (and so a --force option)."""
    bounds = _declared(command, "BOUNDS", ())
    return bool(bounds) or _declared(command, "WHILE_RUNNING", None) is not None


def check(command: str, args, force: bool = False) -> None:
    """Refuse a request of ``command`` (its parsed ``args``) that exceeds one of its bounds.

    Arguments that are not numbers of the expected kind are left to the subcommand's own
    checks, which name them. A list option of ``DISTINCT`` (the command module's) that repeats
    a value is refused,
    and so is a request over a bound's ceiling, with or without ``force``.

    Raises
    ------
    ValueError
        One line: what is counted, the request's amount, the limit, and that --force lifts it
        (or the ceiling, which it does not); or the option and the value it repeats.
    """
    _check_distinct(command, args)
    for bound in _declared(command, "BOUNDS", ()):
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
    """ValueError naming the option and the value, when a list option of the command's
    ``DISTINCT`` repeats one."""
    distinct = _declared(command, "DISTINCT", None)
    if distinct is None:
        return
    attribute, option = distinct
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
