"""Output files written whole or not at all (a temporary sibling, then a rename): text, JSON,
figures (PNG, through ``save_figure``) and GIFs (``save_gif``); the command lines' one-line
errors."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    The temporary name keeps the suffix of ``path`` so that writers which pick a format from
    the file name (matplotlib, imageio) behave as for the real name. If the block raises,
    the temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    tmp = Path(tmp)
    # mkstemp creates the file private (0600); give it the mode a plain open() would.
    umask = os.umask(0)
    os.umask(umask)
    tmp.chmod(0o666 & ~umask)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def timestamped_path(folder: str | os.PathLike, prefix: str, suffix: str) -> Path:
    """``folder/<prefix>_<day-month-year_hour-minute-second><suffix>``, the course's naming of
    saved figures, with ``_2``, ``_3``, ... added when that name exists, so that no earlier file
    is overwritten. The folder is created if needed."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"{prefix}_{datetime.now().strftime('%d-%m-%Y_%H-%M-%S')}"
    path, number = folder / f"{stem}{suffix}", 1
    while path.exists():
        number += 1
        path = folder / f"{stem}_{number}{suffix}"
    return path


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_json(path: str | os.PathLike, data) -> Path:
    """Write ``data`` as indented JSON to ``path`` atomically; return the path."""
    return write_text(path, json.dumps(data, indent=2) + "\n")


def save_figure(fig, path: str | os.PathLike, **savefig_kwargs) -> Path:
    """Save a matplotlib figure to ``path`` atomically and close it, even on failure.

    The one way the package writes a figure. ``savefig_kwargs`` go to ``Figure.savefig`` (for
    example ``dpi``). Returns the path.
    """
    import matplotlib.pyplot as plt  # only callers that draw pay for matplotlib

    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, **savefig_kwargs)
    finally:
        plt.close(fig)
    return Path(path)


@contextmanager
def figure_saved(fig, path: str | os.PathLike, **savefig_kwargs) -> Iterator:
    """Draw on ``fig`` inside the block; at its end the figure goes to ``save_figure``.

    When the drawing raises, the figure is closed and nothing is written, so that a failed
    picture neither leaves a file nor keeps the figure open. Yields ``fig``.
    """
    import matplotlib.pyplot as plt

    try:
        yield fig
    except BaseException:
        plt.close(fig)
        raise
    save_figure(fig, path, **savefig_kwargs)


def save_gif(path: str | os.PathLike, frames, duration_ms: float, loop: int = 0) -> Path:
    """Write ``frames`` (a sequence of (H, W, 3) uint8 images) to ``path`` as a GIF, atomically.

    ``duration_ms`` is the display time of each frame in milliseconds; ``loop`` 0 repeats
    forever. Returns the path.
    """
    import imageio.v3 as iio
    import numpy as np

    with atomic_path(path) as tmp:
        iio.imwrite(tmp, np.stack(frames), extension=".gif", duration=duration_ms, loop=loop)
    return Path(path)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are a single line on stderr and exit status 2 (the
    convention of ``run.py`` and ``threeD/exercise_5_graph.py``)."""

    def error(self, message: str):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)
