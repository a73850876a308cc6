"""Output files written whole or not at all: text, JSON, figures (PNG, through ``save_figure``)
and GIFs (``save_gif``); the output folder's checks and lock.

An unfinished file is a temporary one in the hidden folder ``.partial/`` of its destination,
named after the writing process; it is renamed onto its real name when whole. A temporary file
whose process has died (killed mid-write) is removed by the next write into the same folder, so
no fragment outlives its run for long and none ever carries a real name. Nothing outside the
destination folder is ever removed or written: a ``.partial`` that is a symbolic link, not a
folder, or another user's is refused, never followed.

An output folder's lock is the file ``.lock`` holding the running process's id, locked with
``fcntl.flock``: the kernel releases it when the process ends however it ends, so a lock left by
a killed run (or naming an unrelated process) never blocks, and two runs can never both hold it.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import stat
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
    except OverflowError:  # no process has such an id
        return False
    return True


def _owner(name: str) -> int | None:
    """The process id that names a temporary entry ``<pid>-...``, or None."""
    head = name.split("-", 1)[0]
    return int(head) if head.isdigit() and len(head) <= 10 else None


def _kind(mode: int) -> str:
    """What a file-system entry of ``mode`` (an lstat's st_mode) is, for a message."""
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISREG(mode):
        return "a file"
    return "a special file"


def _partial(folder: str | os.PathLike, create: bool) -> Path | None:
    """``folder/.partial`` when it is this package's folder of unfinished files: a real folder
    (not a link) of this user. Made when ``create`` and absent; None when absent otherwise.

    Raises
    ------
    ValueError
        When ``.partial`` is a link, a file or another user's folder: nothing in it, or where it
        points, may be touched.
    """
    partial = Path(folder) / PARTIAL
    for _ in range(10):  # another process may remove an empty .partial meanwhile
        try:
            info = os.lstat(partial)
        except FileNotFoundError:
            if not create:
                return None
            with suppress(FileExistsError):
                os.mkdir(partial)
            continue
        if not stat.S_ISDIR(info.st_mode):  # lstat: a link to a folder is a link
            raise ValueError(
                f"{partial} is {_kind(info.st_mode)}, not the folder of unfinished files this "
                "package makes; remove it or choose another --out"
            )
        if info.st_uid != os.geteuid():
            raise ValueError(
                f"{partial} belongs to another user, not to this run; remove it or choose "
                "another --out"
            )
        return partial
    raise OSError(f"cannot make the folder of unfinished files {partial}")


def clear_stale(folder: str | os.PathLike) -> int:
    """Remove the temporary files and folders of dead processes from ``folder/.partial``.

    Returns how many entries were removed; an empty ``.partial`` folder is removed too. The
    folder is opened without following links and its entries are removed through it, so
    nothing outside it is touched (``_partial`` refuses a ``.partial`` that is not ours).
    """
    partial = _partial(folder, create=False)
    if partial is None:
        return 0
    try:
        fd = os.open(partial, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except FileNotFoundError:  # removed by another process meanwhile
        return 0
    removed = 0
    try:
        with os.scandir(fd) as entries:
            names = [(e.name, e.is_dir(follow_symlinks=False)) for e in entries]
        for name, is_dir in names:
            pid = _owner(name)
            if pid is not None and _alive(pid):
                continue
            if is_dir:  # a real folder (a link is unlinked below); rmtree follows no link
                shutil.rmtree(partial / name, ignore_errors=True)
            else:
                with suppress(FileNotFoundError):
                    os.unlink(name, dir_fd=fd)
            removed += 1
    finally:
        os.close(fd)
    with suppress(OSError):  # not empty: another process is writing
        os.rmdir(partial)
    return removed


@contextmanager
def partial_dir(folder: str | os.PathLike, prefix: str) -> Iterator[Path]:
    """A temporary folder ``folder/.partial/<pid>-<prefix>...`` for work files (a LaTeX build),
    removed at the end of the block, or by ``clear_stale`` after a kill."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    partial = _partial(folder, create=True)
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
    for _ in range(10):  # another process may remove an empty .partial between the two calls
        partial = _partial(path.parent, create=True)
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
        for name in (PARTIAL, LOCK):
            if name in path.parts or name in resolved.parts:
                raise ValueError(
                    f"{option} {path}: a folder named {name} is this package's own (unfinished "
                    "files, the lock) and is cleared by the next run; choose another folder"
                )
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


def _take_lock(lock: Path) -> int:
    """Open ``lock`` (made if absent) and take its ``flock``; the open descriptor.

    The file must be a regular file of this user, opened without following a link. A lock
    file removed or replaced by its last holder between the open and the lock is opened again,
    so that two runs never hold locks of two different files.

    Raises
    ------
    ValueError
        If ``lock`` is not such a file, or another process holds the lock (naming it).
    """
    flags = os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC
    for _ in range(100):
        try:
            fd = os.open(lock, flags, 0o644)
        except OSError as exc:
            if exc.errno not in (errno.ELOOP, errno.EISDIR, errno.ENXIO):
                raise
            kind = _kind(os.lstat(lock).st_mode)
            raise ValueError(
                f"{lock} is {kind}, not the lock file this package makes; remove it or choose "
                "another --out"
            ) from None
        try:
            info = os.fstat(fd)
            if not stat.S_ISREG(info.st_mode) or info.st_uid != os.geteuid():
                whose = "another user's file" if stat.S_ISREG(info.st_mode) else "a special file"
                raise ValueError(f"{lock} is {whose}, not this run's lock; remove it")
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise ValueError(
                    f"{lock.parent} is in use by another run{_holder(fd)}; wait for it to end "
                    "or choose another --out"
                ) from None
            try:
                same = os.stat(lock, follow_symlinks=False).st_ino == info.st_ino
            except FileNotFoundError:
                same = False
        except BaseException:
            os.close(fd)
            raise
        if same:
            return fd
        os.close(fd)  # the holder removed it as we opened it: take the new one
    raise ValueError(f"cannot take the lock {lock}")


def _holder(fd: int) -> str:
    """`` (process N)`` from the lock file open at ``fd``, or '' when it names none."""
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return ""
    return f" (process {text})" if text.isdigit() and len(text) <= 10 else ""


def _write_pid(fd: int) -> None:
    """The lock file at ``fd`` holds this process's id and nothing else."""
    data = f"{os.getpid()}\n".encode()
    os.ftruncate(fd, 0)
    if os.pwrite(fd, data, 0) != len(data):
        raise OSError(errno.ENOSPC, "No space left on device")


@contextmanager
def out_lock(folder: str | os.PathLike) -> Iterator[Path]:
    """Hold ``folder``'s lock while writing into it, so that two runs never mix their files.

    The folder is made if needed (and removed again at the end if it was made here and holds
    nothing). The lock is the file ``.lock``, locked with ``fcntl.flock`` (``_take_lock``) and
    holding the process id for the message of a refused run; the kernel drops the lock when
    the process ends, so a lock file left by a killed run is taken over, whatever it holds. The
    lock file is removed at the end, and when its process id cannot be written (a full disk).
    Stale temporary files are cleared once the lock is held.

    Raises
    ------
    ValueError
        If another running process holds the lock, or ``.lock`` or ``.partial`` is not this
        package's (a link, a folder, another user's).
    OSError
        If the folder cannot be made or the lock file written.
    """
    folder = Path(folder)
    made = not folder.exists()
    folder.mkdir(parents=True, exist_ok=True)
    lock = folder / LOCK
    try:
        fd = _take_lock(lock)
    except BaseException:
        if made:
            with suppress(OSError):
                folder.rmdir()
        raise
    try:
        try:
            _write_pid(fd)
        except OSError:
            lock.unlink(missing_ok=True)  # held by this process: no other run is using it
            raise
        clear_stale(folder)
        yield folder
    finally:
        with suppress(OSError):
            if os.stat(lock, follow_symlinks=False).st_ino == os.fstat(fd).st_ino:
                lock.unlink()
        os.close(fd)  # releases the flock, after the file is gone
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

    # Encoded in memory, then written as one plain file: a write error (a full disk) is raised
    # here once, instead of again by the encoder's handle when it is collected.
    data = iio.imwrite(
        "<bytes>", np.stack(frames), extension=".gif", duration=duration_ms, loop=loop
    )
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
