"""Pictures of the UR5e sphere model: PNG snapshots of a configuration and GIFs of a path.

All spheres (arm, obstacles) and the floor tiles go into one polygon collection, so matplotlib's
depth sorting orders them against each other; faces are shaded by a fixed light for depth cues.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import imageio.v2 as imageio  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from outputs import atomic_path  # noqa: E402
from threeD.kinematics import as_conf_batch  # noqa: E402

OBSTACLE_COLOUR = "tab:red"
FLOOR_COLOUR = "0.85"
LIGHT = np.array([0.4, -0.5, 0.8]) / np.linalg.norm([0.4, -0.5, 0.8])
VIEW = {"elev": 20.0, "azim": -35.0}
TOP_VIEW = {"elev": 89.0, "azim": -90.0}
LIMITS = ((-0.75, 0.75), (-0.75, 0.75), (0.0, 1.0))


def _unit_sphere_quads(n_lon: int = 10, n_lat: int = 6) -> np.ndarray:
    """Quadrilateral faces of a unit sphere, shape (F, 4, 3)."""
    lon = np.linspace(0, 2 * np.pi, n_lon + 1)
    lat = np.linspace(-np.pi / 2, np.pi / 2, n_lat + 1)
    lo, la = np.meshgrid(lon, lat, indexing="ij")
    pts = np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], axis=-1)
    quads = np.stack([pts[:-1, :-1], pts[1:, :-1], pts[1:, 1:], pts[:-1, 1:]], axis=2)
    return quads.reshape(-1, 4, 3)


_QUADS = _unit_sphere_quads()
_NORMALS = _QUADS.mean(axis=1) / np.linalg.norm(_QUADS.mean(axis=1), axis=1, keepdims=True)


def _sphere_faces(centres: np.ndarray, radii: np.ndarray, colours: list) -> tuple:
    """Faces (K, 4, 3) and shaded RGB colours (K, 3) of spheres (M, 3) with radii (M,)."""
    if not len(centres):
        return np.zeros((0, 4, 3)), np.zeros((0, 3))
    faces = centres[:, None, None, :] + radii[:, None, None, None] * _QUADS[None]
    shade = 0.55 + 0.45 * np.clip(_NORMALS @ LIGHT, 0, 1)  # (F,)
    rgb = np.array([to_rgb(c) for c in colours])  # (M, 3)
    # Black stays readable: lift dark colours a little before shading.
    rgb = 0.15 + 0.85 * rgb
    face_rgb = rgb[:, None, :] * shade[None, :, None]
    return faces.reshape(-1, 4, 3), face_rgb.reshape(-1, 3)


def _floor_faces(n: int = 6) -> tuple:
    """Tiles of the floor z = 0 within the drawing limits."""
    (x0, x1), (y0, y1), _ = LIMITS
    xs, ys = np.linspace(x0, x1, n + 1), np.linspace(y0, y1, n + 1)
    tiles = [
        [[xs[i], ys[j], 0], [xs[i + 1], ys[j], 0], [xs[i + 1], ys[j + 1], 0], [xs[i], ys[j + 1], 0]]
        for i in range(n)
        for j in range(n)
    ]
    colour = np.tile(to_rgb(FLOOR_COLOUR), (len(tiles), 1))
    colour[[(i + j) % 2 == 0 for i in range(n) for j in range(n)]] *= 0.93
    return np.array(tiles, dtype=float), colour


def draw_scene(ax, transform, env, conf, title: str | None = None, view=None) -> None:
    """Draw the arm at ``conf`` (6,) [rad], the obstacles of ``env`` and the floor on ``ax``.

    ``view`` is a dict of ``elev``/``azim`` in degrees (default: a perspective from +x, -y).
    """
    q, single = as_conf_batch(conf)
    if not single:
        raise ValueError(f"conf must have shape (6,), got {np.shape(conf)}")
    params = transform.ur_params
    centres = transform.sphere_centres(q[0])
    link_colours = [params.ur_links_color[params.ur_links[i]] for i in transform.sphere_link]
    arm_faces, arm_rgb = _sphere_faces(centres, transform.sphere_radius, link_colours)
    obstacles = np.asarray(env.obstacles, dtype=float).reshape(-1, 3)
    obs_faces, obs_rgb = _sphere_faces(
        obstacles, np.full(len(obstacles), env.radius), [OBSTACLE_COLOUR] * len(obstacles)
    )
    floor_faces, floor_rgb = _floor_faces()
    faces = np.concatenate([floor_faces, obs_faces, arm_faces])
    rgb = np.concatenate([floor_rgb, obs_rgb, arm_rgb])
    ax.add_collection3d(Poly3DCollection(faces, facecolors=rgb, edgecolors="none"))
    ax.set_xlim(*LIMITS[0])
    ax.set_ylim(*LIMITS[1])
    ax.set_zlim(*LIMITS[2])
    ax.set_box_aspect([hi - lo for lo, hi in LIMITS], zoom=1.1)
    ax.view_init(**(view or VIEW))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.tick_params(labelsize=7)
    if title:
        ax.set_title(title, fontsize=9)


def save_snapshot(path, transform, env, conf, title: str | None = None, dpi: int = 80):
    """Write a PNG of the arm at ``conf`` (6,) [rad] in ``env``: perspective and top views.

    Returns the path.
    """
    fig = plt.figure(figsize=(10, 5))
    try:
        for i, (view, name) in enumerate(((VIEW, "perspective"), (TOP_VIEW, "from above"))):
            ax = fig.add_subplot(1, 2, i + 1, projection="3d")
            draw_scene(ax, transform, env, conf, name, view)
            if view is TOP_VIEW:
                ax.set_zticks([])
                ax.set_zlabel("")
        if title:
            fig.suptitle(title, fontsize=10)
        fig.subplots_adjust(left=0.0, right=0.97, bottom=0.03, top=0.9, wspace=0.05)
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def save_key_frames(
    path, transform, env, conf_path, title: str | None = None, frames: int = 6, dpi: int = 70
):
    """Write a PNG of the arm at ``frames`` configurations evenly spaced (by joint-space arc
    length) along ``conf_path`` (m, 6) [rad], three to a row; return the path."""
    dense = interpolate_path(conf_path, 0.02)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    picks = np.minimum(np.searchsorted(arc, np.linspace(0, arc[-1], frames)), len(dense) - 1)
    cols = 3
    rows = -(-len(picks) // cols)
    fig = plt.figure(figsize=(4 * cols, 3.8 * rows))
    try:
        for i, j in enumerate(picks):
            ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
            share = arc[j] / arc[-1] if arc[-1] > 0 else 0.0
            draw_scene(ax, transform, env, dense[j], f"{share:.0%} of the way")
        if title:
            fig.suptitle(title, fontsize=10)
        fig.subplots_adjust(left=0.0, right=0.97, bottom=0.03, top=0.92, wspace=0.05)
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def interpolate_path(path, step: float = 0.1) -> np.ndarray:
    """Configurations along a joint-space path (m, 6) [rad], at most ``step`` apart (norm)."""
    q, _ = as_conf_batch(path, name="path")
    out = [q[:1]]
    for a, b in zip(q[:-1], q[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        f = np.linspace(0, 1, n + 1)[1:, None]
        out.append((1 - f) * a + f * b)
    return np.concatenate(out)


def save_path_gif(
    path, transform, env, conf_path, step: float = 0.1, fps: int = 8, dpi=70, is_in_collision=None
):
    """Write a GIF of the arm moving along ``conf_path`` (m, 6) [rad] in ``env``; return path.

    The path is drawn at configurations at most ``step`` radians apart; the title of each frame
    gives its index and, when ``is_in_collision`` (a batch collision checker, (k, 6) -> (k,))
    is given, whether that configuration collides.
    """
    frames_q = interpolate_path(conf_path, step)
    verdicts = None if is_in_collision is None else np.asarray(is_in_collision(frames_q))
    fig = plt.figure(figsize=(5, 4.6))
    images = []
    try:
        for i, conf in enumerate(frames_q):
            fig.clf()
            ax = fig.add_subplot(projection="3d")
            title = f"frame {i + 1}/{len(frames_q)}"
            if verdicts is not None:
                title += ": in collision" if verdicts[i] else ": collision free"
            draw_scene(ax, transform, env, conf, title)
            fig.canvas.draw()
            images.append(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
    finally:
        plt.close(fig)
    with atomic_path(path) as tmp:
        imageio.mimsave(tmp, images, duration=1000 / fps, loop=0)
    return path
