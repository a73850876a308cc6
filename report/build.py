"""Build ``report.pdf`` from the LaTeX sources here and the results of one run in an output folder.

The sources (``report.tex`` and ``sections/*.tex``) are copied into a temporary folder together
with the generated ``numbers.tex`` and the figures the text shows, compiled there with latexmk, and
the PDF is copied whole into the output folder. Before compiling, every ``\\val{key}`` the text
uses is checked against the generated values and every figure against the output folder, so a
missing result is reported with the subcommand that makes it instead of as a LaTeX error.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import cli
from outputs import atomic_path, partial_dir
from report.extract import EXTRACTORS, generate, write_numbers
from report.values import Missing, Values

HERE = Path(__file__).resolve().parent
MAIN = "report.tex"
# The Debian packages that hold latexmk and every LaTeX package report.tex loads.
TEX_PACKAGES = "latexmk texlive-latex-recommended"
LATEX_TIMEOUT_S = 180

# \val{key}, \figval{key} and the conditionals \ifvalzero{key}, \ifvalone{key},
# \ifvaleq{key}{key}; a key holding "#" is a macro's parameter (report.tex), not a key.
_VAL = re.compile(r"\\(fig)?val\{([^}#]*)\}")
_IFVAL = re.compile(r"\\ifval(?:zero|one)\{([^}#]*)\}|\\ifvaleq\{([^}#]*)\}\{([^}#]*)\}")
_STATIC_FIGURE = re.compile(r"\\includegraphics(?:\[[^\]]*\])?\{([^\\}][^}]*)\}")


def tex_sources() -> list[Path]:
    """The writeup's LaTeX files: ``report.tex`` first, then the section files."""
    return [HERE / MAIN, *sorted((HERE / "sections").glob("*.tex"))]


def _uncommented(path: Path) -> str:
    """The text of ``path`` with LaTeX comments removed (an escaped ``\\%`` is kept)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    return "\n".join(re.sub(r"(?<!\\)%.*", "", line) for line in lines)


def used_keys(sources: list[Path]) -> set[str]:
    """Every key quoted by ``\\val{...}``, ``\\figval{...}`` or a conditional (``\\ifvalzero``,
    ``\\ifvalone``, ``\\ifvaleq``) in ``sources``."""
    texts = [_uncommented(path) for path in sources]
    found = {f"fig.{key}" if fig else key for text in texts for fig, key in _VAL.findall(text)}
    tested = {key for text in texts for keys in _IFVAL.findall(text) for key in keys if key}
    return found | tested


def static_figures(sources: list[Path]) -> set[str]:
    """Figure files named literally in ``\\includegraphics{...}`` in ``sources``."""
    return {name for path in sources for name in _STATIC_FIGURE.findall(_uncommented(path))}


def check(values: Values, out_dir: Path, sources: list[Path] | None = None) -> None:
    """Raise if the text quotes a key that ``values`` lacks or shows a figure ``out_dir`` lacks."""
    sources = tex_sources() if sources is None else sources
    undefined = sorted(used_keys(sources) - values.text.keys())
    if undefined:
        by_prefix = {src.prefix: src for src, _ in EXTRACTORS.values()}
        hints = {
            f"{by_prefix[p].file} (python run.py {by_prefix[p].command})"
            for p in (k.removeprefix("fig.").split(".")[0] for k in undefined)
            if p in by_prefix
        }
        raise ValueError(
            f"the report quotes values no result file gave: {', '.join(undefined)}"
            + (f"; rerun {', '.join(sorted(hints))}" if hints else "")
        )
    figures = {name: None for name in static_figures(sources)} | values.figures
    absent = sorted(name for name in figures if not (out_dir / name).is_file())
    if absent:
        listed = ", ".join(
            f"{name} (python run.py {figures[name].command})" if figures[name] else name
            for name in absent
        )
        raise Missing(f"missing figures in {out_dir}: {listed}")


def latexmk_available() -> bool:
    """True when latexmk is on the PATH."""
    return shutil.which("latexmk") is not None


def build(out_dir: Path) -> tuple[Path, Path | None]:
    """Write ``out_dir/numbers.tex`` and, when latexmk is installed, ``out_dir/report.pdf``.

    Returns
    -------
    (numbers, pdf) : (Path, Path or None)
        The macros file, and the PDF or None when latexmk is not installed.

    Raises
    ------
    FileNotFoundError
        A result file or figure is missing (the message names the subcommand that makes it).
    ValueError
        A result file lacks a value the text quotes.
    RuntimeError
        LaTeX failed; the message holds its first error and the log is kept as
        ``out_dir/report.log``.
    """
    out_dir = Path(out_dir)
    values = generate(out_dir)
    sources = tex_sources()
    check(values, out_dir, sources)
    numbers = write_numbers(out_dir, values)
    if not latexmk_available():
        return numbers, None
    # The LaTeX build's files live in out_dir/.partial while it runs (a killed build's folder
    # is removed by the next write into out_dir).
    with partial_dir(out_dir, "report-") as work:
        for path in sources:
            target = work / path.relative_to(HERE)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, target)
        shutil.copyfile(numbers, work / "numbers.tex")
        (work / "figures").mkdir()
        for name in static_figures(sources) | values.figures.keys():
            shutil.copyfile(out_dir / name, work / "figures" / name)
        _latexmk(work, out_dir)
        pdf = out_dir / "report.pdf"
        with atomic_path(pdf) as part:
            shutil.copyfile(work / "report.pdf", part)
    (out_dir / "report.log").unlink(missing_ok=True)
    return numbers, pdf


def _latexmk(work: Path, out_dir: Path) -> None:
    """Compile ``work/report.tex``; on failure keep the log in ``out_dir`` and raise."""
    command = [
        "latexmk",
        "-pdf",
        "-interaction=nonstopmode",
        "-halt-on-error",
        "-file-line-error",
        MAIN,
    ]
    try:
        run = subprocess.run(
            command, cwd=work, capture_output=True, text=True, timeout=LATEX_TIMEOUT_S
        )
    except subprocess.TimeoutExpired:
        raise RuntimeError(f"latexmk took longer than {LATEX_TIMEOUT_S} s") from None
    log = work / "report.log"
    if run.returncode != 0 or not (work / "report.pdf").is_file():
        kept = out_dir / "report.log"
        if log.is_file():
            shutil.copyfile(log, kept)
        text = log.read_text(errors="replace") if log.is_file() else run.stdout + run.stderr
        errors = [line for line in text.splitlines() if line.startswith(("!", "./"))]
        first = errors[0] if errors else f"latexmk exit status {run.returncode}"
        raise RuntimeError(f"LaTeX failed: {first} (log: {kept})")


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """``run.py report`` has no options of its own (the results are those in --out)."""


def main(args) -> int:
    """numbers.tex from the results in --out, and report.pdf when latexmk is installed."""
    print(f"report: numbers and figures from {args.out}, compiling with latexmk ...", flush=True)
    try:
        numbers, pdf = build(args.out)
    except RuntimeError as exc:  # LaTeX failed on the results in --out
        raise ValueError(str(exc)) from None
    cli.done(numbers)
    if pdf is None:
        print(f"report: latexmk not found; for the PDF: apt-get install {TEX_PACKAGES}")
    else:
        cli.done(pdf)
    return 0
