"""Pack what the homework asks to hand in: the code (the files git tracks) and the PDF writeup."""

from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

from outputs import atomic_path
from report.build import TEX_PACKAGES

ROOT = Path(__file__).resolve().parent.parent
ZIP_NAME = "submission.zip"


def tracked_files(root: Path = ROOT) -> list[str]:
    """Paths (relative to ``root``, sorted) of the files git tracks that exist in the tree.

    Raises
    ------
    FileNotFoundError
        When git is not installed.
    ValueError
        When ``root`` is not inside a git working tree.
    """
    try:
        run = subprocess.run(
            ["git", "ls-files", "-z"], cwd=root, capture_output=True, text=True, check=False
        )
    except FileNotFoundError:
        raise FileNotFoundError("git is not installed; it lists the files to pack") from None
    if run.returncode != 0:
        raise ValueError(f"{root} is not a git working tree: {run.stderr.strip()}")
    # A tracked file deleted from the tree but not yet from the index is not part of the code.
    return sorted(p for p in run.stdout.split("\0") if p and (root / p).is_file())


def pack(out_dir: Path, root: Path = ROOT) -> tuple[Path, int]:
    """Write ``out_dir/submission.zip``: every tracked file under its path, and ``report.pdf``.

    Returns
    -------
    (path, count) : (Path, int)
        The zip file and the number of code files in it.

    Raises
    ------
    FileNotFoundError
        When ``out_dir/report.pdf`` does not exist (it is built by ``python run.py report``).
    """
    out_dir = Path(out_dir)
    pdf = out_dir / "report.pdf"
    if not pdf.is_file():
        raise FileNotFoundError(
            f"{pdf} not found: build it with `python run.py report --out {out_dir}` "
            f"(needs LaTeX: apt-get install {TEX_PACKAGES})"
        )
    files = tracked_files(root)
    target = out_dir / ZIP_NAME
    with atomic_path(target) as part, zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in files:
            zf.write(root / name, name)
        zf.write(pdf, "report.pdf")
    return target, len(files)
