"""Output files written whole or not at all: text, JSON, figures (PNG, through ``save_figure``)
and GIFs (``save_gif``); the output folder's checks and lock.

An unfinished file is a temporary one in the hidden folder ``.partial/`` of its destination,
named after the writing process; it is renamed onto its real name when whole. A temporary file
whose process has died (killed mid-write) is removed by the next write into the same folder, so
no fragment outlives its run for long and none ever carries a real name.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from datetime import datetime
from pathlib import Path

PARTIAL = ".partial"  # the folder of unfinished files, in their destination folder
LOCK = ".lock"  # the lock of an output folder (``out_lock``)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` is running (on this machine)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        return True
    return True


def _owner(name: str) -> int | None:
    """The process id that names a temporary entry ``<pid>-...``, or None."""
    head = name.split("-", 1)[0]
    return int(head) if head.isdigit() else None


def clear_stale(folder: str | os.PathLike) -> int:
    """Remove the temporary files and folders of dead processes from ``folder/.partial``.

    Returns how many entries were removed; an empty ``.partial`` folder is removed too.
    """
    partial = Path(folder) / PARTIAL
    if not partial.is_dir():
        return 0
    removed = 0
    for entry in partial.iterdir():
        pid = _owner(entry.name)
        if pid is not None and _alive(pid):
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            entry.unlink(missing_ok=True)
        removed += 1
    with suppress(OSError):  # not empty: another process is writing
        partial.rmdir()
    return removed


@contextmanager
def partial_dir(folder: str | os.PathLike, prefix: str) -> Iterator[Path]:
    """A temporary folder ``folder/.partial/<pid>-<prefix>...`` for work files (a LaTeX build),
    removed at the end of the block, or by ``clear_stale`` after a kill."""
    partial = Path(folder) / PARTIAL
    partial.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=partial, prefix=f"{os.getpid()}-{prefix}"))
    try:
        yield tmp
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        clear_stale(folder)


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path for ``path``; on success rename it onto ``path``.

    The temporary file lies in ``path``'s folder's ``.partial/`` (the same file system, so the
    rename is atomic), named ``<pid>-<random>-<name>``: it keeps the suffix of ``path``, so
    that writers which pick a format from the file name (matplotlib, imageio) behave as for the
    real name. If the block raises, the temporary file is removed and ``path`` is left as it
    was; stale temporary files of dead processes in that folder are removed first.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"cannot write {path}: a folder of that name is in the way")
    path.parent.mkdir(parents=True, exist_ok=True)
    clear_stale(path.parent)
    partial = path.parent / PARTIAL
    for _ in range(10):  # another process may remove an empty .partial between the two calls
        partial.mkdir(exist_ok=True)
        try:
            fd, tmp = tempfile.mkstemp(
                dir=partial, prefix=f"{os.getpid()}-", suffix=f"-{path.name}"
            )
            break
        except FileNotFoundError:
            continue
    else:
        raise OSError(f"cannot create a temporary file in {partial}")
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
        with suppress(OSError):  # not empty, or gone
            partial.rmdir()


# Folders an output folder may not be in: device, process and kernel file systems.
SPECIAL_ROOTS = (Path("/dev"), Path("/proc"), Path("/sys"))


def check_out_dir(out: str | os.PathLike, option: str = "--out") -> Path:
    """``out`` as a Path when it can be an output folder: a normal, writable directory, or a
    path where one can be made. Nothing is created here.

    Raises
    ------
    ValueError
        In one line, naming ``option`` and the path, when it is empty, names a file or a
        special file system (/dev, /proc, /sys), lies under a file, or is not writable.
    """
    text = os.fspath(out)
    if not text.strip():
        raise ValueError(f"{option} must name a folder, got an empty path")
    path = Path(text)
    try:
        resolved = path.resolve()
        if any(resolved == root or root in resolved.parents for root in SPECIAL_ROOTS):
            raise ValueError(f"{option} {path} is in a special file system; choose a normal folder")
        if path.is_symlink() and not path.exists():
            raise ValueError(f"{option} {path} is a broken symbolic link, not a folder")
        if path.exists():
            if not path.is_dir():
                raise ValueError(f"{option} {path} is a file, not a folder")
            if not os.access(path, os.W_OK | os.X_OK):
                raise ValueError(f"{option} {path} is not a writable folder")
            return path
        parent = next(p for p in resolved.parents if p.exists())
        if not parent.is_dir():
            raise ValueError(f"{option} {path} lies under {parent}, which is a file")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise ValueError(f"{option} {path} cannot be made: {parent} is not writable")
    except (OSError, RuntimeError) as exc:  # a name too long; Path.resolve on a link loop
        shown = text if len(text) <= 80 else text[:77] + "..."
        why = exc.strerror or exc if isinstance(exc, OSError) else "a loop of symbolic links"
        raise ValueError(f"{option} {shown}: {why}; choose a folder") from None
    return path


@contextmanager
def out_lock(folder: str | os.PathLike) -> Iterator[Path]:
    """Hold ``folder``'s lock while writing into it, so that two runs never mix their files.

    The folder is made if needed (and removed again at the end if it was made here and holds
    nothing); the lock is the file ``.lock`` holding the process id. A lock left by a dead
    process is taken over. Stale temporary files are cleared once the lock is held.

    Raises
    ------
    ValueError
        If another running process holds the lock.
    """
    folder = Path(folder)
    made = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    lock = folder / LOCK
    for _ in range(3):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                pid = int(lock.read_text().strip() or "0")
            except (OSError, ValueError):
                pid = 0
            if pid and _alive(pid):
                raise ValueError(
                    f"{folder} is in use by another run (process {pid}); wait for it to end or "
                    "choose another --out"
                ) from None
            lock.unlink(missing_ok=True)  # left by a dead process
            continue
        with os.fdopen(fd, "w") as handle:
            handle.write(f"{os.getpid()}\n")
        break
    else:
        raise ValueError(f"cannot take the lock {lock}")
    try:
        clear_stale(folder)
        yield folder
    finally:
        lock.unlink(missing_ok=True)
        if made:
            with suppress(OSError):  # only when nothing was written
                folder.rmdir()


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
    """Write ``data`` as indented JSON to ``path`` atomically; return the path. NaN and infinity
    are refused (ValueError): JSON has no such numbers, and a result holding one is a bug."""
    return write_text(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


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
