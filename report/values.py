"""Values quoted by the writeup: their container, number formatting, checked reading of JSON."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Source:
    """A result file, the ``run.py`` subcommand that writes it, and its key prefix."""

    file: str
    command: str
    prefix: str


@dataclass
class Values:
    """Macro values by key, plus the figure files (in the output folder) they refer to."""

    text: dict[str, str] = field(default_factory=dict)
    figures: dict[str, Source] = field(default_factory=dict)
    # Unformatted values (numbers, the P1/P2 study's runs by point) that values combining
    # several files are computed from (report.extract._combine).
    raw: dict[str, object] = field(default_factory=dict)

    def __setitem__(self, key: str, value: str) -> None:
        if not all(c.isalnum() or c in ".-" for c in key):
            raise ValueError(f"macro key {key!r} may hold only letters, digits, '.' and '-'")
        self.text[key] = value


class Missing(FileNotFoundError):
    """Result files absent from the output folder (the message names the subcommands to run)."""


class Malformed(ValueError):
    """A result file lacks a key or holds a value of the wrong kind."""


# --- number formatting ---------------------------------------------------------------------------


def fixed(x: float, digits: int = 2) -> str:
    """``x`` with ``digits`` decimals; a minus sign that works in text and math."""
    text = f"{float(x):.{digits}f}"
    return text.replace("-", r"\ensuremath{-}", 1) if text.startswith("-") else text


def sig(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant figures, never in exponent notation."""
    x = float(x)
    if x == 0 or not math.isfinite(x):
        return fixed(x, digits - 1)
    decimals = max(digits - 1 - math.floor(math.log10(abs(x))), 0)
    return fixed(round(x, decimals), decimals)


def sci(x: float, digits: int = 2) -> str:
    """``x`` in math mode as ``a\\times 10^{b}`` with ``digits`` significant figures; plain
    below 10^4."""
    x = float(x)
    if abs(x) < 1e4:
        return sig(x, digits)
    exponent = math.floor(math.log10(abs(x)))
    mantissa = round(x / 10**exponent, digits - 1)
    if abs(mantissa) >= 10:
        mantissa, exponent = mantissa / 10, exponent + 1
    if mantissa == 1:
        return f"\\ensuremath{{10^{{{exponent}}}}}"
    return f"\\ensuremath{{{mantissa:.{digits - 1}f}\\times 10^{{{exponent}}}}}"


def integer(n: float) -> str:
    """An integer with thin-spaced thousands (``100{,}000``)."""
    n = int(round(float(n)))
    return f"{n:,}".replace(",", "{,}")


def percent(fraction: float, digits: int = 1) -> str:
    """A fraction in [0, 1] as a percentage with a LaTeX percent sign."""
    return fixed(100.0 * float(fraction), digits) + r"\%"


def seconds(t: float) -> str:
    """A duration in seconds, with the unit, to a precision that suits its size."""
    t = float(t)
    if t < 1e-3:
        return sig(t * 1e6, 2) + r"\,\ensuremath{\mu}s"
    if t < 1.0:
        return sig(t * 1e3, 3) + r"\,ms"
    return sig(t, 3) + r"\,s"


def word(letters: Iterable[int]) -> str:
    """An h-signature word (signed obstacle indices) in math mode, e.g. ``$o_1 o_2^{-1}$``."""
    letters = list(letters)
    if not letters:
        return r"\ensuremath{\varepsilon}"
    parts = [f"o_{{{abs(a)}}}" + ("^{-1}" if a < 0 else "") for a in letters]
    return r"\ensuremath{" + r"\,".join(parts) + "}"


def vector(q, digits: int = 3) -> str:
    """A configuration as ``[a, b, ...]`` for the text."""
    # \allowbreak: a long configuration may wrap after a comma.
    return r"\ensuremath{[" + r",\allowbreak\ ".join(f"{x:.{digits}f}" for x in q) + "]}"


def point(p) -> str:
    """A point of the plane, ``(x, y)``, in math mode."""
    return f"\\ensuremath{{({float(p[0]):g}, {float(p[1]):g})}}"


def plain_word(w) -> str:
    """A word as the figures print it, e.g. ``(+4, +1)``."""
    return "(" + ", ".join(f"{int(x):+d}" for x in w) + ")"


def times_r(x: float) -> str:
    """A length in units of r, e.g. ``0.5r``; ``0`` stays ``0``."""
    if abs(x) < 1e-12:
        return "0"
    return "r" if abs(x - 1) < 1e-12 else f"{x:g}r"


def flag(x) -> str:
    """A yes/no result as ``1`` or ``0``, for the text's conditionals (``\\ifvalone``)."""
    return "1" if x else "0"


def count(n) -> str:
    """A count as plain digits, for the text's conditionals (``\\ifvalzero``, ``\\ifnum``)."""
    return str(int(n))


def or_dash(x, fmt) -> str:
    """``fmt(x)``, or ``--`` where the study found no such value (``x`` is None)."""
    return "--" if x is None else fmt(x)


# --- reading result files ------------------------------------------------------------------------


def need(data, key, src: Source):
    """``data[key]``, or Malformed naming the file, the key and the subcommand to rerun."""
    try:
        return data[key]
    except (KeyError, IndexError, TypeError):
        raise Malformed(
            f"{src.file}: no {key!r} (expected as written by `python run.py {src.command}`; "
            "rerun it)"
        ) from None


def floats(data, key, src: Source) -> np.ndarray:
    """``data[key]`` as a float array (null -> NaN), or Malformed naming the file and key."""
    try:
        return np.array([np.nan if v is None else v for v in need(data, key, src)], dtype=float)
    except (TypeError, ValueError):
        raise Malformed(f"{src.file}: {key!r} must be a list of numbers") from None


def figure(values: Values, key: str, name, src: Source) -> None:
    """Let the text show ``name`` (a file in the output folder, made by ``src``) as ``key``."""
    if not isinstance(name, str) or not name:
        raise Malformed(f"{src.file}: figure file for {key!r} must be a file name, got {name!r}")
    values.figures[Path(name).name] = src
    values[f"fig.{key}"] = Path(name).name


def read_sources(out_dir: Path, sources: Iterable[Source]) -> dict[str, object]:
    """Load every source's JSON from ``out_dir``; Missing lists all absent files at once."""
    sources = list(sources)
    absent = [s for s in sources if not (out_dir / s.file).is_file()]
    if absent:
        listed = ", ".join(f"{s.file} (python run.py {s.command})" for s in absent)
        raise Missing(f"missing in {out_dir}: {listed}")
    loaded = {}
    for s in sources:
        path = out_dir / s.file
        try:
            loaded[s.file] = json.loads(
                path.read_text(encoding="utf-8"), parse_constant=_not_a_number(path, s)
            )
        except (json.JSONDecodeError, UnicodeDecodeError, RecursionError) as exc:
            if isinstance(exc, RecursionError):
                why = "nested too deeply"
            elif isinstance(exc, UnicodeDecodeError):
                why = "not UTF-8"
            else:
                why = f"{exc.msg} at line {exc.lineno}"
            raise Malformed(
                f"{path}: not JSON ({why}); rerun `python run.py {s.command}`"
            ) from None
    return loaded


def _not_a_number(path: Path, src: Source):
    """A ``parse_constant`` for json.loads that refuses NaN and Infinity: the studies write
    neither (missing values are null), so a file holding them is damaged."""

    def refuse(name: str):
        raise Malformed(f"{path}: holds {name}, not a number; rerun `python run.py {src.command}`")

    return refuse


def design_values(design, p: str, v: Values) -> None:
    """A study's ``timing`` (``exercises.timing.design``, None for runs timed once) under ``p``:
    the rule's fewest and most repeats, its budget [s] and steady ratio, the units, rounds,
    runs and unsteady units ("--" where absent)."""
    design = design or {}
    rule = design.get("rule", {})
    v[f"{p}.min"] = or_dash(rule.get("min_repeats"), str)
    v[f"{p}.max"] = or_dash(rule.get("max_repeats"), str)
    v[f"{p}.budget"] = or_dash(rule.get("budget_s"), lambda b: f"{float(b):g}")
    v[f"{p}.steady"] = or_dash(rule.get("steady_ratio"), lambda b: f"{float(b):g}")
    v[f"{p}.units"] = or_dash(design.get("units"), integer)
    v[f"{p}.rounds"] = or_dash(design.get("rounds"), str)
    v[f"{p}.runs"] = or_dash(design.get("runs"), integer)
    v[f"{p}.unsteady"] = or_dash(design.get("unsteady"), str)


def shortcut_values(data, src: Source, v: Values, p: str) -> None:
    """The ``shortcut`` object of a planning file (``exercises.shortcutting``) under ``p.sc``:
    costs before and after, the gain in percent, the median time and its range over the
    repeats, the configurations, the dense re-check's step and outcome (1/0)."""
    sc = need(data, "shortcut", src)
    before, after = float(need(sc, "cost_before", src)), float(need(sc, "cost_after", src))
    v[f"{p}.sc.before"], v[f"{p}.sc.after"] = fixed(before, 3), fixed(after, 3)
    v[f"{p}.sc.gain"] = percent(1 - after / before, 0) if before > 0 else "--"
    v[f"{p}.sc.time"] = seconds(need(sc, "time_s", src))
    timed = need(sc, "time", src)
    v[f"{p}.sc.tmin"] = seconds(need(timed, "min_s", src))
    v[f"{p}.sc.tmax"] = seconds(need(timed, "max_s", src))
    v[f"{p}.sc.repeats"] = str(need(timed, "repeats", src))
    v[f"{p}.sc.vbefore"] = str(need(sc, "vertices_before", src))
    v[f"{p}.sc.vafter"] = str(need(sc, "vertices_after", src))
    v[f"{p}.sc.step"] = f"{float(need(sc, 'dense_step_rad', src)):g}"
    v[f"{p}.sc.dense"] = flag(need(sc, "dense_valid_after", src))
