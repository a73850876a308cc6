"""Output files are written whole or not at all."""

import json

import pytest

from outputs import atomic_path, write_json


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
