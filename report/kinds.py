"""The kinds of value a result file may hold, and the walk that checks a file's content against
its schema (``report.schema``): numbers finite and in a plausible range, flags, texts of a known
form (TeX labels of a safe form among them), lists, keyed objects and optional values, each
refused in one line naming the file, the key and the value (``report.values.Malformed``).
"""

from __future__ import annotations

import math
import re
import reprlib
from dataclasses import dataclass

from report.ur5e_values import LINK_NAMES
from report.values import Malformed, Source

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxdict, _REPR.maxstring, _REPR.maxlong = 2, 4, 3, 50, 30


def shown(value, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters, for a message."""
    text = _REPR.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _fail(src: Source, where: str, expected: str, value) -> Malformed:
    return Malformed(
        f"{src.file}: {where or 'the file'} must be {expected}, got {shown(value)}; rerun "
        f"`python run.py {src.command}`"
    )


class Kind:
    """A kind of value: ``check`` raises Malformed unless ``value`` is one."""

    def check(self, value, where: str, src: Source) -> None:
        raise NotImplementedError


@dataclass(frozen=True)
class Num(Kind):
    """A JSON number (not a bool), finite, in [lo, hi] (above lo when ``above``), whole when
    ``whole``."""

    lo: float = -math.inf
    hi: float = math.inf
    whole: bool = False
    above: bool = False

    def expected(self) -> str:
        what = "a whole number" if self.whole else "a number"
        low = f"above {self.lo:g}" if self.above else f"at least {self.lo:g}"
        if math.isinf(self.lo) and math.isinf(self.hi):
            return f"{what} (finite)"
        if math.isinf(self.hi):
            return f"{what} {low}"
        if math.isinf(self.lo):
            return f"{what} at most {self.hi:g}"
        if self.above:
            return f"{what} above {self.lo:g} and at most {self.hi:g}"
        return f"{what} in [{self.lo:g}, {self.hi:g}]"

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if ok:
            try:
                x = float(value)
            except OverflowError:
                x = math.inf
            ok = math.isfinite(x) and (x > self.lo if self.above else x >= self.lo)
            ok = ok and x <= self.hi and (not self.whole or x == int(x))
        if not ok:
            raise _fail(src, where, self.expected(), value)


@dataclass(frozen=True)
class Flag(Kind):
    """true or false."""

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, bool):
            raise _fail(src, where, "true or false", value)


@dataclass(frozen=True)
class Text(Kind):
    """A string, one of ``choices`` or matching ``pattern`` whole."""

    choices: tuple[str, ...] = ()
    pattern: str = ""
    what: str = "a string"

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, str) and (
            value in self.choices if self.choices else re.fullmatch(self.pattern, value)
        )
        if not ok:
            expected = f"one of {list(self.choices)}" if self.choices else self.what
            raise _fail(src, where, expected, value)


# The TeX of a label: these tokens only (control words among a few of math and typewriter).
_TEX_TOKEN = re.compile(r"\\(?:lceil|rceil|ln|log|texttt)(?![A-Za-z])|[A-Za-z0-9 =/*^+,.()$-]|[{}]")


@dataclass(frozen=True)
class TexLabel(Kind):
    r"""A short TeX label such as ``$k=\lceil 10\ln n\rceil$`` or ``\texttt{k17}``: only the
    tokens of ``_TEX_TOKEN``, braces balanced, math shifts paired."""

    def check(self, value, where: str, src: Source) -> None:
        ok = isinstance(value, str) and 0 < len(value) <= 80
        if ok:
            tokens = _TEX_TOKEN.findall(value)
            ok = "".join(tokens) == value and value.count("$") % 2 == 0
            depth = 0
            for token in tokens if ok else ():
                depth += {"{": 1, "}": -1}.get(token, 0)
                ok = ok and depth >= 0
            ok = ok and depth == 0
        if not ok:
            expected = r"a TeX label of letters, digits, $, \lceil, \rceil, \ln, \texttt, {}"
            raise _fail(src, where, expected, value)


@dataclass(frozen=True)
class Each(Kind):
    """A list of at most ``most`` (at least ``least``) values of one kind; ``length`` exactly
    when given."""

    item: object
    least: int = 0
    most: int = 10_000_000
    length: int | None = None

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, list):
            raise _fail(src, where, "a list", value)
        if self.length is not None and len(value) != self.length:
            raise _fail(src, where, f"a list of {self.length}", value)
        if not self.least <= len(value) <= self.most:
            raise _fail(src, where, f"a list of {self.least} to {self.most:,} values", value)
        for i, item in enumerate(value):
            walk(self.item, item, f"{where}[{i}]", src)


@dataclass(frozen=True)
class Keyed(Kind):
    """An object whose keys match ``keys`` (at most ``most`` of them), each value of one kind."""

    item: object
    keys: str
    most: int = 10_000

    def check(self, value, where: str, src: Source) -> None:
        if not isinstance(value, dict) or len(value) > self.most:
            raise _fail(src, where, f"an object of at most {self.most:,} entries", value)
        for key, item in value.items():
            if not re.fullmatch(self.keys, key):
                raise _fail(src, where, f"an object keyed by {self.keys}", key)
            walk(self.item, item, f"{where}.{key}" if where else key, src)


@dataclass(frozen=True)
class Maybe(Kind):
    """``spec``, or one of ``empty`` (null; false where the study writes false for none)."""

    spec: object
    empty: tuple = (None,)

    def check(self, value, where: str, src: Source) -> None:
        if any(value is e for e in self.empty):
            return
        walk(self.spec, value, where, src)


def walk(spec, value, where: str, src: Source) -> None:
    """Check ``value`` against ``spec``: a Kind, or a dict (an object whose listed keys, where
    present, hold their kinds; other keys are not read by the writeup and not looked at)."""
    if isinstance(spec, Kind):
        spec.check(value, where, src)
        return
    if not isinstance(value, dict):
        raise _fail(src, where, "an object", value)
    for key, sub in spec.items():
        if key in value:
            walk(sub, value[key], f"{where}.{key}" if where else key, src)


# --- the kinds of the studies' values -------------------------------------------------------------

COUNT = Num(0, 1e12, whole=True)
POSITIVE_COUNT = Num(1, 1e12, whole=True)
SEED = Num(0, 2**64, whole=True)
FRACTION = Num(0, 1)
NONNEGATIVE = Num(0, 1e12)
POSITIVE = Num(0, 1e12, above=True)
SIGNED = Num(-1e12, 1e12)
SECONDS = Num(0, 1e6, above=True)  # a measured time: never 0, at most 11 days
SIGNED_SECONDS = Num(-1e6, 1e6)  # a difference of times
COST = Num(0, 1e4, above=True)  # a path's length in joint space (radians)
ANGLE = Num(-2 * math.pi, 2 * math.pi)  # a joint angle of a path or a snapshot (radians)
DEGREES = Num(-360, 360)
METRES = Num(-100, 100)
MAP_UNITS = Num(-1e9, 1e9)  # twoD.environment.MAX_MAP_SIZE
ENV = Num(0, 3, whole=True)
FACTOR = Num(0, 100, above=True)  # an inflation factor (threeD.ur5e_params.MAX_INFLATION)
RATIO = Num(-1e6, 1e6)

K_RULE = Text(pattern=r"[A-Za-z0-9/]{1,32}", what="a k rule (letters, digits and /)")
KEY = Text(pattern=r"[A-Za-z0-9]{1,32}", what="a macro key (letters and digits)")
TEX_LABEL = TexLabel()
LINK = Text(choices=tuple(LINK_NAMES))
LINK_KEY = "|".join(LINK_NAMES)
PAIR = Each(LINK, length=2)
FIGURE = Text(pattern=r"[A-Za-z0-9_.-]{1,100}\.png", what="a figure's file name (.png)")
FILE_NAME = Text(pattern=r"[A-Za-z0-9_.-]{1,100}", what="a file name")
NAME = Text(pattern=r"[a-z0-9_]{1,40}", what="a name of lower-case letters, digits and _")
FACTOR_KEY = r"\d{1,3}\.\d"
SOURCE = Text(
    pattern=r"stand-in: .{0,300}|file (?:.{0,4000}/)?[A-Za-z0-9_.-]{1,100}",
    what="'stand-in: ...' or 'file <path>' whose name is letters, digits, '_', '.' and '-'",
)

# A repeated time, as exercises.timing.summary writes it.
SUMMARY = {
    "median_s": SECONDS,
    "min_s": SECONDS,
    "max_s": SECONDS,
    "repeats": POSITIVE_COUNT,
    "spread": Num(1, 1e12),
    "steady": Flag(),
    "times_s": Each(SECONDS, least=1),
}
# What a study states of its timing, as exercises.timing.design writes it.
DESIGN = {
    "rule": {
        "min_repeats": POSITIVE_COUNT,
        "max_repeats": POSITIVE_COUNT,
        "budget_s": NONNEGATIVE,
        "steady_ratio": Num(1, 1e6),
    },
    "units": COUNT,
    "rounds": COUNT,
    "runs": COUNT,
    "unsteady": COUNT,
}

SHORTCUT = {
    "cost_before": COST,
    "cost_after": COST,
    "time_s": SECONDS,
    "time": SUMMARY,
    "vertices_before": POSITIVE_COUNT,
    "vertices_after": POSITIVE_COUNT,
    "dense_step_rad": POSITIVE,
    "dense_valid_after": Flag(),
}

TIMED = {"runtime_s": SECONDS, "runtime": SUMMARY}  # a timed run, its median and repeats
