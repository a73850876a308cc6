"""Planar visualizer: path interpolation, and the PNG/GIF files it writes."""

import imageio.v3 as iio
import matplotlib
import numpy as np

from twoD import visualizer
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment

PATH = np.array([[0.78, -0.78, 0.0, 0.0], [0.3, 0.2, 0.5, 0.4], [1.2, 0.2, 0.3, 0.5]])


def test_backend_is_headless():
    assert matplotlib.get_backend().lower() == "agg"


def test_interpolation_keeps_waypoints_and_paces_evenly():
    dense = visualizer.interpolate_path(PATH, 60)
    np.testing.assert_array_equal(dense[0], PATH[0])
    np.testing.assert_array_equal(dense[-1], PATH[-1])
    for waypoint in PATH:
        assert np.any(np.all(dense == waypoint, axis=1))
    assert 60 <= len(dense) <= 63  # rounding up adds at most one step per segment
    steps = np.linalg.norm(np.diff(dense, axis=0), axis=1)
    total = np.linalg.norm(np.diff(PATH, axis=0), axis=1).sum()
    assert steps.max() <= total / 59 + 1e-12  # no step longer than an even share
    assert steps.min() > 0.5 * steps.max()
    # Every dense configuration lies on the path's polyline in joint space.
    a, b = PATH[:-1], PATH[1:]
    t = np.einsum("nsd,sd->ns", dense[:, None] - a, b - a) / np.sum((b - a) ** 2, axis=1)
    closest = a + np.clip(t, 0, 1)[..., None] * (b - a)
    assert np.linalg.norm(dense[:, None] - closest, axis=2).min(axis=1).max() < 1e-12


def test_interpolation_of_degenerate_paths():
    one = visualizer.interpolate_path(PATH[:1], 10)
    np.testing.assert_array_equal(one, PATH[:1])
    still = visualizer.interpolate_path(np.vstack([PATH[0], PATH[0]]), 10)
    assert np.all(still == PATH[0])


def read(path):
    img = iio.imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    return img[..., :3].astype(int)


def red_pixels(img):
    """Pixels close to matplotlib's tab:red (214, 39, 40), the trace colour."""
    return np.sum(np.all(np.abs(img - [214, 39, 40]) < 40, axis=-1))


def test_plot_arm_draws_the_configuration(env, bb, tmp_path):
    visualizer.plot_arm(env, bb, [0.78, -0.78, 0, 0], tmp_path / "a.png", title="t")
    visualizer.plot_arm(env, bb, [1.4, 0, 0, 0], tmp_path / "b.png", title="t")
    a, b = read(tmp_path / "a.png"), read(tmp_path / "b.png")
    assert a.shape == b.shape
    assert np.mean(np.any(a != b, axis=-1)) > 0.002  # the arm moved, the rest did not
    assert np.mean(np.any(a != b, axis=-1)) < 0.2


def test_plot_arm_on_the_inspection_map(bb, tmp_path):
    ip = MapEnvironment(HERE / "map_ip.json")
    bip = BuildingBlocks2D(ip)
    visualizer.plot_arm(ip, bip, ip.start, tmp_path / "ip.png")
    visualizer.plot_arm(MapEnvironment(), bb, ip.start, tmp_path / "mp.png")
    # Same arm, same ring: the inspection map adds points and the field of view.
    assert np.any(read(tmp_path / "ip.png") != read(tmp_path / "mp.png"))


def test_plot_path_has_a_trace(env, bb, tmp_path):
    visualizer.plot_path(env, bb, PATH, tmp_path / "p.png")
    visualizer.plot_arm(env, bb, PATH[0], tmp_path / "a.png")
    assert red_pixels(read(tmp_path / "p.png")) > 200
    assert red_pixels(read(tmp_path / "a.png")) == 0


def test_animation_is_continuous(env, bb, tmp_path):
    out = tmp_path / "p.gif"
    count = visualizer.animate_path(env, bb, PATH, out, frames=24)
    frames = iio.imread(out, index=None)
    assert frames.shape[0] == count >= 24 > len(PATH)
    changed = np.mean(np.any(np.diff(frames.astype(int), axis=0) != 0, axis=-1), axis=(1, 2))
    assert np.all(changed > 0)  # the arm moves in every frame ...
    assert changed.max() < 0.05  # ... by a little: no jumps
    assert np.mean(np.any(frames[0] != frames[-1], axis=-1)) > 0.01
