"""Turn the result files of one run into ``numbers.tex``: one LaTeX macro per number in the text.

The writeup never types a result. Each result file in the output folder is read by one extractor
below, which defines values under a key prefix (``ball.``, ``prm.``, ...); ``numbers.tex`` holds one
line ``\\defval{key}{text}`` per value and the text quotes it as ``\\val{key}`` (figures as
``\\includegraphics{\\figval{key}}``). A missing file or key is reported with the subcommand that
writes it, so a stale or partial output folder gives a message saying what to run, never a silently
wrong PDF.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

import numpy as np

from outputs import write_text
from report.values import (
    Malformed,
    Source,
    Values,
    fixed,
    floats,
    integer,
    need,
    percent,
    read_sources,
    seconds,
    sig,
    word,
)

Extractor = Callable[[object, Source, Values], None]
EXTRACTORS: dict[str, tuple[Source, Extractor]] = {}


def extractor(file: str, command: str, prefix: str):
    """Register ``fn(data, src, values)`` as the reader of ``file`` (keys under ``prefix``)."""

    def register(fn: Extractor) -> Extractor:
        EXTRACTORS[file] = (Source(file, command, prefix), fn)
        return fn

    return register


def figure(values: Values, key: str, name: str, src: Source) -> None:
    """Let the text show ``name`` (a file in the output folder, made by ``src``) as ``key``."""
    if not isinstance(name, str) or not name:
        raise Malformed(f"{src.file}: figure file for {key!r} must be a file name, got {name!r}")
    values.figures[Path(name).name] = src
    values[f"fig.{key}"] = Path(name).name


def vector(q, digits: int = 3) -> str:
    """A configuration as ``[a, b, ...]`` for the text."""
    return "$[" + ",\\ ".join(fixed(x, digits).replace("$", "") for x in q) + "]$"


# --- section 2 -----------------------------------------------------------------------------------


@extractor("ball_volume.json", "ball-volume", "ball")
def _ball_volume(data, src: Source, v: Values) -> None:
    d = floats(data, "d", src).astype(int)
    eps_list = [float(e) for e in need(data, "eps", src)]
    eta = need(data, "eta", src)
    table = defaultdict(list)
    for eps in eps_list:
        label = _eps_key(eps, eta, src)
        values = floats(eta, label, src)
        if len(values) != len(d):
            raise Malformed(f"{src.file}: eta[{label!r}] must hold one value per d")
        for dim, value in zip(d, values, strict=True):
            v[f"ball.eta.{label}.d{dim}"] = percent(value)
            v[f"ball.keep.{label}.d{dim}"] = percent(1.0 - value)
            table[dim].append(percent(value))
        v[f"ball.eta.{label}.dmax"] = percent(values[np.argmax(d)])
        v[f"ball.keep.{label}.dmax"] = percent(1.0 - values[np.argmax(d)])
        if math.isclose(eps, 0.1):
            for dim in (2, 9):
                if dim in d:
                    v[f"ball.warmup.d{dim}.option"] = _warmup_option(values[list(d).index(dim)])
    v["ball.dmin"], v["ball.dmax"] = str(d.min()), str(d.max())
    v["ball.eps.list"] = ", ".join(f"{e:g}" for e in eps_list)
    v["ball.table.head"] = " & ".join(rf"$\eta_d({e:g})$" for e in eps_list)
    v["ball.table.cols"] = "r" * len(eps_list)
    v["ball.table.body"] = " ".join(
        f"{dim} & " + " & ".join(cells) + r" \\" for dim, cells in sorted(table.items())
    )
    figure(v, "ball", "ball_volume.png", src)


def _warmup_option(fraction: float) -> str:
    """The warm-up's answer nearest to ``fraction``: (a) 1%, (b) 10%, (c) 20% or (d) 60%."""
    options = {"a": 0.01, "b": 0.10, "c": 0.20, "d": 0.60}
    letter = min(options, key=lambda o: abs(math.log(options[o] / fraction)))
    return f"({letter}), roughly {percent(options[letter], 0)}"


def _eps_key(eps: float, eta: dict, src: Source) -> str:
    """The key of ``eta`` that holds epsilon = ``eps`` (written "0.1" or 0.1 by the study)."""
    for key in eta:
        if math.isclose(float(key), eps):
            return key
    raise Malformed(f"{src.file}: eta has no entry for eps = {eps:g}")


# --- section 5.2.2 (a) ---------------------------------------------------------------------------


@extractor("sphere_cover.json", "sphere-cover", "cover")
def _sphere_cover(data, src: Source, v: Values) -> None:
    rows = []
    for k in sorted(data, key=int):
        cover = need(data, k, src)
        centres = np.asarray(need(cover, "centres", src), dtype=float)
        radius = float(need(cover, "radius", src))
        excess = float(need(cover, "excess_volume_ratio", src))
        if centres.shape != (int(k), 3):
            raise Malformed(f"{src.file}: cover {k} must hold {k} centres [x, y, z]")
        xs = ", ".join(_times_r(x) for x in centres[:, 0])
        v[f"cover.{k}.radius"] = sig(radius, 4)
        v[f"cover.{k}.centres"] = f"$x \\in \\{{{xs}\\}}$"
        v[f"cover.{k}.excess"] = sig(excess, 3)
        rows.append(
            rf"{k} & {v.text[f'cover.{k}.centres']} & ${sig(radius, 4)}\,r$ & "
            rf"{sig(excess, 3)} \\"
        )
    v["cover.table.body"] = " ".join(rows)
    figure(v, "cover", "sphere_cover.png", src)


def _times_r(x: float) -> str:
    """A length in units of r, e.g. ``0.5r``; ``0`` stays ``0``."""
    return "0" if abs(x) < 1e-12 else f"{x:g}r".replace("-", "-")


# --- section 5.2.5 -------------------------------------------------------------------------------


@extractor("inflation_study.json", "inflation-study", "inflation")
def _inflation(data, src: Source, v: Values) -> None:
    for env in sorted(data, key=int):
        study = need(data, env, src)
        factor = floats(study, "factor", src)
        time_s = floats(study, "time_s", src)
        hits = floats(study, "in_collision", src)
        fn = floats(study, "false_negatives", src)
        fp = floats(study, "false_positives", src)
        p = f"inflation.env{env}"
        rows = []
        for i, f in enumerate(factor):
            rows.append(
                f"{f:.1f} & {seconds(time_s[i])} & {integer(hits[i])} & {integer(fn[i])} & "
                rf"{integer(fp[i])} \\"
            )
            v[f"{p}.f{f:.1f}.time"] = seconds(time_s[i])
            v[f"{p}.f{f:.1f}.hits"] = integer(hits[i])
            v[f"{p}.f{f:.1f}.fn"] = integer(fn[i])
            v[f"{p}.f{f:.1f}.fp"] = integer(fp[i])
        v[f"{p}.table.body"] = " ".join(rows)
        v[f"{p}.fn.max"] = integer(fn.max())
        v[f"{p}.fp.max"] = integer(fp.max())
        v[f"{p}.time.min"] = seconds(time_s.min())
        v[f"{p}.time.max"] = seconds(time_s.max())
        v[f"{p}.time.ratio"] = sig(time_s.max() / time_s.min(), 2)
        v[f"{p}.hits.base"] = integer(hits[0])
        v[f"{p}.hits.base.pct"] = percent(hits[0] / 100_000, 1)


def generate(out_dir: Path, files: list[str] | None = None) -> Values:
    """Read the result files in ``out_dir`` and return every macro value the text quotes.

    Parameters
    ----------
    out_dir : Path
        The output folder of one run.
    files : list of str, optional
        The result files to read (default: all that the writeup needs).

    Raises
    ------
    FileNotFoundError
        Listing every missing file with the subcommand that writes it.
    ValueError
        When a file lacks a key the text needs, naming the file, key and subcommand.
    """
    chosen = [EXTRACTORS[f] for f in (files or EXTRACTORS)]
    loaded = read_sources(Path(out_dir), [src for src, _ in chosen])
    values = Values()
    for src, fn in chosen:
        fn(loaded[src.file], src, values)
    return values


def render(values: Values) -> str:
    """The text of ``numbers.tex``: one ``\\defval{key}{value}`` per line, sorted by key."""
    lines = ["% Generated by report/extract.py from the result files of one run; do not edit."]
    lines += [f"\\defval{{{k}}}{{{values.text[k]}}}" for k in sorted(values.text)]
    return "\n".join(lines) + "\n"


def write_numbers(out_dir: Path, values: Values | None = None) -> Path:
    """Write ``out_dir/numbers.tex`` (generated from ``out_dir`` unless ``values`` is given)."""
    values = generate(out_dir) if values is None else values
    return write_text(Path(out_dir) / "numbers.tex", render(values))
