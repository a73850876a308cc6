"""Output files are written whole or not at all."""

import gc
import json
import os
import re
import resource
import signal
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from outputs import (
    LOCK,
    PARTIAL,
    atomic_path,
    check_out_dir,
    clear_stale,
    out_lock,
    write_json,
)


def test_write_json_round_trip(tmp_path):
    path = write_json(tmp_path / "sub" / "a.json", {"x": [1, 2]})
    assert json.loads(path.read_text()) == {"x": [1, 2]}
    assert list(path.parent.iterdir()) == [path]


def test_failed_write_leaves_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(path) as tmp:
        tmp.write_text("half")
        raise RuntimeError("writer failed")
    assert path.read_text() == "old"
    assert list(tmp_path.iterdir()) == [path]


def test_temporary_keeps_suffix(tmp_path):
    with atomic_path(tmp_path / "fig.png") as tmp:
        assert tmp.suffix == ".png"
        tmp.write_bytes(b"x")
    assert (tmp_path / "fig.png").read_bytes() == b"x"


def test_written_file_has_the_mode_of_a_plain_open(tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    path = write_json(tmp_path / "a.json", {})
    assert path.stat().st_mode == plain.stat().st_mode


def test_save_figure_writes_whole_and_closes_the_figure(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from outputs import save_figure

    fig = plt.figure()
    path = save_figure(fig, tmp_path / "f.png", dpi=20)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not plt.fignum_exists(fig.number)
    broken = plt.figure()
    with pytest.raises(ValueError):
        save_figure(broken, tmp_path / "g.png", dpi=20, format="no-such-format")
    assert not plt.fignum_exists(broken.number)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


def test_figure_saved_writes_after_the_block_and_nothing_when_drawing_fails(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from outputs import figure_saved

    fig, ax = plt.subplots()
    with figure_saved(fig, tmp_path / "f.png", dpi=20):
        ax.plot([0, 1], [0, 1])
        assert not (tmp_path / "f.png").exists()  # written only once the drawing is done
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not plt.fignum_exists(fig.number)
    broken = plt.figure()
    with pytest.raises(RuntimeError), figure_saved(broken, tmp_path / "g.png"):
        raise RuntimeError("drawing failed")
    assert not plt.fignum_exists(broken.number)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


def test_save_gif_writes_every_frame_whole(tmp_path):
    import imageio.v3 as iio
    import numpy as np

    from outputs import save_gif

    frames = [np.full((8, 10, 3), v, dtype=np.uint8) for v in (0, 120, 250)]
    path = save_gif(tmp_path / "a.gif", frames, duration_ms=50)
    read = iio.imread(path, index=None)
    assert read.shape[:3] == (3, 8, 10)
    assert [int(f[..., :3].mean()) for f in read] == [0, 120, 250]
    with pytest.raises(ValueError):
        save_gif(tmp_path / "b.gif", [], duration_ms=50)  # nothing to stack
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif"]


# --- nothing outside the output folder: .partial and .lock must be this package's -------------


def dead_pid() -> int:
    """The id of a process that has ended (a child started and waited for)."""
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def elsewhere(tmp_path: Path) -> Path:
    """A folder outside the output folder, with files named as temporaries of a dead run."""
    other = tmp_path / "elsewhere"
    other.mkdir()
    for name in (f"{dead_pid()}-abc-x.json", "notes.txt"):
        (other / name).write_text("keep me")
    return other


def untouched(other: Path) -> bool:
    return sorted(p.read_text() for p in other.iterdir()) == ["keep me", "keep me"]


def test_a_partial_folder_that_is_a_link_is_refused_and_its_target_kept(tmp_path):
    out, other = tmp_path / "out", elsewhere(tmp_path)
    out.mkdir()
    (out / PARTIAL).symlink_to(other)
    for action in (
        lambda: clear_stale(out),
        lambda: write_json(out / "a.json", {}),
        lambda: out_lock(out).__enter__(),
    ):
        with pytest.raises(ValueError, match=r"\.partial is a symbolic link"):
            action()
    assert untouched(other) and not (out / "a.json").exists()
    assert not (out / LOCK).exists()


@pytest.mark.parametrize("kind", ["file", "fifo"])
def test_a_partial_that_is_not_a_folder_is_refused(tmp_path, kind):
    out = tmp_path / "out"
    out.mkdir()
    if kind == "file":
        (out / PARTIAL).write_text("mine")
    else:
        os.mkfifo(out / PARTIAL)
    with pytest.raises(ValueError, match=r"\.partial is a (file|special file), not"):
        write_json(out / "a.json", {})
    assert not (out / "a.json").exists()


@pytest.mark.parametrize("kind", ["link", "folder", "dangling"])
def test_a_lock_that_is_not_ours_is_refused_and_left_alone(tmp_path, kind):
    out, target = tmp_path / "out", tmp_path / "victim.txt"
    out.mkdir()
    target.write_text("keep me")
    lock = out / LOCK
    if kind == "link":
        lock.symlink_to(target)
    elif kind == "dangling":
        lock.symlink_to(tmp_path / "nowhere")
    else:
        lock.mkdir()
    with pytest.raises(ValueError, match=r"\.lock is (a symbolic link|a folder)"), out_lock(out):
        raise AssertionError("the lock was taken")
    assert target.read_text() == "keep me" and not (tmp_path / "nowhere").exists()
    assert lock.is_symlink() or lock.is_dir()


@pytest.mark.parametrize("name", [PARTIAL, LOCK])
def test_an_out_folder_inside_partial_or_named_lock_is_refused(tmp_path, name):
    for out in (tmp_path / name, tmp_path / name / "deeper", tmp_path / "x" / name):
        with pytest.raises(ValueError, match=f"--out .* {re.escape(name)}"):
            check_out_dir(out)


def test_a_lock_left_by_a_dead_run_or_naming_an_unrelated_process_is_taken(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for content in (f"{dead_pid()}\n", "1\n", "9" * 400 + "\n", "", "garbage\n"):
        (out / LOCK).write_text(content)
        with out_lock(out):
            assert (out / LOCK).read_text().split()[0] == str(os.getpid())
        assert not (out / LOCK).exists()


def test_a_held_lock_refuses_a_second_holder_naming_the_first(tmp_path):
    out = tmp_path / "out"
    with out_lock(out):
        with pytest.raises(ValueError, match=f"in use by another run \\(process {os.getpid()}\\)"):
            out_lock(out).__enter__()
        assert (out / LOCK).exists()
    assert not out.exists()  # made by the run, and nothing was written


def race_for_the_lock(out: Path, runs: int = 6) -> tuple[int, list[str]]:
    """``runs`` threads enter ``out_lock(out)`` at once, each holding it 2 ms; the most that
    held it at the same time, and the messages of those refused."""
    holding, most, refused = [0], [0], []
    guard, start = threading.Lock(), threading.Barrier(runs)

    def run():
        start.wait()
        try:
            with out_lock(out):
                with guard:
                    holding[0] += 1
                    most[0] = max(most[0], holding[0])
                time.sleep(0.002)
                with guard:
                    holding[0] -= 1
        except ValueError as exc:
            refused.append(str(exc))

    threads = [threading.Thread(target=run) for _ in range(runs)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return most[0], refused


def test_simultaneous_runs_over_a_stale_lock_have_one_holder(tmp_path):
    # Six runs start at once over a lock left by a dead run: at most one may hold it at a time
    # (two held it in 14 to 70 of 200 trials when a stale lock was broken by unlinking it).
    stale = f"{dead_pid()}\n"
    for trial in range(40):
        out = tmp_path / f"out{trial}"
        out.mkdir()
        (out / LOCK).write_text(stale)
        most, refused = race_for_the_lock(out)
        assert most == 1, (trial, refused)
        assert all("in use by another run" in r for r in refused)
        assert not (out / LOCK).exists()


@contextmanager
def no_room_to_write():
    """Every write to a file fails, as on a full disk (the file-size limit is 0 bytes)."""
    old_handler = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
        signal.signal(signal.SIGXFSZ, old_handler)


def test_a_full_disk_at_lock_time_leaves_no_empty_lock(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(OSError), no_room_to_write(), out_lock(out):
        raise AssertionError("the lock was taken without its process id")
    assert list(out.iterdir()) == []
    with out_lock(out):  # room again: the lock is taken as usual
        pass


def test_a_gif_on_a_full_disk_fails_in_one_error_and_leaves_nothing(tmp_path):
    import imageio.v3 as iio  # noqa: F401  loaded before the disk is full
    import numpy as np

    from outputs import save_gif

    frames = [np.full((64, 64, 3), v, dtype=np.uint8) for v in range(0, 250, 10)]
    unraisable = []
    old_hook = sys.unraisablehook
    sys.unraisablehook = unraisable.append
    try:
        with no_room_to_write():
            try:
                save_gif(tmp_path / "a.gif", frames, duration_ms=50)
            except OSError as exc:
                failed = exc.errno
            else:
                failed = None
            gc.collect()  # while the disk is still full: nothing may be left to flush
    finally:
        sys.unraisablehook = old_hook
    assert failed is not None
    assert unraisable == []  # no "Exception ignored in ..." on the way out
    assert list(tmp_path.iterdir()) == []
