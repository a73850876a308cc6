"""Pack what the homework asks to hand in: the committed code and the PDF writeup."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import zipfile
from pathlib import Path

import cli
from outputs import atomic_path
from report.build import TEX_PACKAGES

ROOT = Path(__file__).resolve().parent.parent
ZIP_NAME = "submission.zip"


def _git(args: list[str], root: Path) -> str:
    """Output of ``git <args>`` in ``root``; FileNotFoundError without git, ValueError outside a
    repository with commits."""
    try:
        run = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, check=False)
    except FileNotFoundError:
        raise FileNotFoundError("git is not installed; it lists the files to pack") from None
    if run.returncode != 0:
        raise ValueError(f"{root} is not a git repository with commits: {run.stderr.strip()}")
    return run.stdout


def committed_files(root: Path = ROOT) -> list[str]:
    """Paths (relative to ``root``, sorted) of the files of the last commit (HEAD)."""
    return sorted(
        p for p in _git(["ls-tree", "-r", "-z", "--name-only", "HEAD"], root).split("\0") if p
    )


def uncommitted_changes(root: Path = ROOT) -> list[str]:
    """``git status --porcelain`` lines: changes in the tree that the zip does not contain."""
    return [line for line in _git(["status", "--porcelain"], root).splitlines() if line]


def pack(out_dir: Path, root: Path = ROOT) -> tuple[Path, int, list[str]]:
    """Write ``out_dir/submission.zip``: the files of the last commit and ``report.pdf``.

    The code is taken from the commit (``git archive HEAD``), not from the working tree, so the zip
    holds exactly what is committed; uncommitted changes are returned so the caller can warn.

    Returns
    -------
    (path, count, changes) : (Path, int, list of str)
        The zip file, the number of code files in it, and the uncommitted changes left out.

    Raises
    ------
    FileNotFoundError
        When ``out_dir/report.pdf`` does not exist (it is built by ``python run.py report``).
    ValueError
        When it is not a regular file holding a PDF (``read_pdf``).
    """
    out_dir = Path(out_dir)
    content = read_pdf(out_dir)
    files = committed_files(root)
    target = out_dir / ZIP_NAME
    with atomic_path(target) as part:
        _git(["archive", "--format=zip", "-o", str(part.resolve()), "HEAD"], root)
        with zipfile.ZipFile(part, "a", zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("report.pdf", content)
    return target, len(files), uncommitted_changes(root)


PDF_MAGIC = b"%PDF-"  # the first bytes of every PDF file


def read_pdf(out_dir: Path) -> bytes:
    """The bytes of ``out_dir/report.pdf``: a regular file, not a link, starting like a PDF.

    It is opened without following a link (a link could put any file of the system into the
    zip) and without waiting (a FIFO), and checked through the open file, so what is checked is
    what is packed.

    Raises
    ------
    FileNotFoundError
        When there is no such file, saying how to build it.
    ValueError
        When it is a link, a folder or a special file, or does not start with ``%PDF-``.
    """
    pdf = Path(out_dir) / "report.pdf"
    how = (
        f"build it with `python run.py report --out {out_dir}` (needs LaTeX: apt-get install "
        f"{TEX_PACKAGES})"
    )
    try:
        info = os.lstat(pdf)
    except FileNotFoundError:
        raise FileNotFoundError(f"{pdf} not found: {how}") from None
    if stat.S_ISLNK(info.st_mode):
        raise ValueError(f"{pdf} is a symbolic link; the submission packs only a PDF file: {how}")
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "a special file"
        raise ValueError(f"{pdf} is {kind}, not a PDF file: {how}")
    fd = os.open(pdf, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):  # replaced meanwhile
            raise ValueError(f"{pdf} is not a regular file; the submission packs only a PDF file")
        content = handle.read()
    if not content.startswith(PDF_MAGIC):
        raise ValueError(f"{pdf} is not a PDF (it starts with {content[:9]!r}): {how}")
    return content


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """``run.py submission`` has no options of its own (the zip goes to --out)."""


def main(args) -> int:
    """A zip of the committed code and the PDF writeup."""
    path, count, changes = pack(args.out)
    print(f"submission: {count} committed files and report.pdf")
    if changes:
        print(
            f"submission: warning: {len(changes)} uncommitted changes are not in the zip "
            "(git status shows them); commit them first to include them",
            file=sys.stderr,
        )
    cli.done(path)
    return 0
