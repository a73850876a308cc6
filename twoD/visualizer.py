"""Pictures of the planar arm: the map, the arm at a configuration, paths as PNG and GIF.

The only module of ``twoD`` that imports matplotlib (Agg backend: files only, no window).
Coordinates are map units; configurations are joint angles in radians, shape (4,) or (m, 4).
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")

import imageio.v3 as iio  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon, Rectangle, Wedge  # noqa: E402

LINK_COLOR = "tab:blue"
OBSTACLE_COLOR = "0.55"
POINT_COLOR = "tab:orange"
TRACE_COLOR = "tab:red"


def interpolate_path(path, frames: int) -> np.ndarray:
    """About ``frames`` configurations along a (m, dof) path at even joint-space spacing.

    Every waypoint is kept, each segment gets a share of the frames proportional to its
    joint-space length (at least one step), so the arm moves at a steady pace. Returns (F, dof),
    first and last rows equal to the path's ends.
    """
    path = np.atleast_2d(np.asarray(path, dtype=float))
    if len(path) < 2:
        return path.copy()
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    total = seg.sum()
    share = np.ones(len(seg), dtype=int) if total == 0 else seg / total * max(frames - 1, 1)
    steps = np.maximum(np.ceil(share).astype(int), 1)
    parts = [
        path[i] + np.linspace(0, 1, n, endpoint=False)[:, None] * (path[i + 1] - path[i])
        for i, n in enumerate(steps)
    ]
    return np.vstack([*parts, path[-1:]])


def draw_map(ax, env) -> None:
    """Map bounds, obstacles (filled grey) and inspection points (orange dots) on ``ax``."""
    (x0, x1), (y0, y1) = env.xlimit, env.ylimit
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black", lw=1))
    for poly in env.obstacles:
        ax.add_patch(Polygon(poly, closed=True, facecolor=OBSTACLE_COLOR, edgecolor="0.3", lw=1))
    pts = env.inspection_points
    if len(pts):
        ax.scatter(pts[:, 0], pts[:, 1], s=18, color=POINT_COLOR, zorder=4, label="inspection")
    margin = 0.03 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def arm_points(bb, q) -> np.ndarray:
    """(5, 2) joint positions of configuration q, base (origin) first, map units."""
    return np.vstack([[0.0, 0.0], bb.compute_forward_kinematics(np.asarray(q, dtype=float))])


def draw_arm(ax, bb, q, color=LINK_COLOR, alpha: float = 1.0, lw: float = 3.0) -> list:
    """Links (lines), joints (dots) and end effector (square) of the arm at q; returns artists."""
    pts = arm_points(bb, q)
    (links,) = ax.plot(pts[:, 0], pts[:, 1], "-", color=color, lw=lw, alpha=alpha, zorder=5)
    (joints,) = ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color="black", ms=4, alpha=alpha, zorder=6)
    (ee,) = ax.plot(pts[-1, 0], pts[-1, 1], "s", color=color, ms=6, alpha=alpha, zorder=6)
    return [links, joints, ee]


def draw_view(ax, bb, q, alpha: float = 0.2):
    """The end effector's field of view: a wedge of radius ``bb.vis_dist`` and opening
    ``bb.ee_fov`` around the last link's direction."""
    pts = arm_points(bb, q)
    heading = np.degrees(np.arctan2(*(pts[-1] - pts[-2])[::-1]))
    half = np.degrees(bb.ee_fov) / 2
    wedge = Wedge(
        pts[-1], bb.vis_dist, heading - half, heading + half, color=POINT_COLOR, alpha=alpha
    )
    ax.add_patch(wedge)
    return wedge


def plot_arm(env, bb, q, out_png: str | os.PathLike, title: str | None = None) -> None:
    """Save a PNG of the map with the arm at configuration q (4,) and, when the map has
    inspection points, the end effector's field of view."""
    fig, ax = plt.subplots(figsize=(6, 6))
    try:
        draw_map(ax, env)
        if len(env.inspection_points):
            draw_view(ax, bb, q)
        draw_arm(ax, bb, q)
        ax.set_title(title or "q = [" + ", ".join(f"{v:.3f}" for v in np.ravel(q)) + "]")
        fig.savefig(out_png, dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)


def plot_path(env, bb, path, out_png: str | os.PathLike, snapshots: int = 8) -> None:
    """Save a PNG of a (m, 4) path: the map, arm snapshots along the path (light to dark, the
    start and goal drawn fully) and the end effector's trace."""
    path = np.atleast_2d(np.asarray(path, dtype=float))
    dense = interpolate_path(path, 400)
    trace = bb.compute_forward_kinematics(dense)[:, -1]
    fig, ax = plt.subplots(figsize=(6, 6))
    try:
        draw_map(ax, env)
        ax.plot(trace[:, 0], trace[:, 1], "-", color=TRACE_COLOR, lw=1.5, zorder=7, label="trace")
        picks = np.linspace(0, len(dense) - 1, max(snapshots, 2)).round().astype(int)
        cmap = plt.get_cmap("viridis")
        for i, idx in enumerate(picks):
            frac = i / (len(picks) - 1)
            ends = i in (0, len(picks) - 1)
            draw_arm(ax, bb, dense[idx], color=cmap(frac), alpha=1.0 if ends else 0.45, lw=2.5)
        ax.set_title(f"path of {len(path)} configurations, cost {bb.compute_path_cost(path):.3f}")
        fig.savefig(out_png, dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)


def animate_path(
    env, bb, path, out_gif: str | os.PathLike, frames: int = 90, fps: float = 20.0
) -> int:
    """Save a GIF of the arm moving along a (m, 4) path, interpolated to about ``frames``
    frames at a steady joint-space pace (``interpolate_path``); the end effector leaves a trace.

    Returns the number of frames written.
    """
    qs = interpolate_path(path, frames)
    pts = np.concatenate([np.zeros((len(qs), 1, 2)), bb.compute_forward_kinematics(qs)], axis=1)
    fig, ax = plt.subplots(figsize=(4, 4))
    try:
        draw_map(ax, env)
        ax.set_title(f"cost {bb.compute_path_cost(path):.3f}", fontsize=9)
        fig.tight_layout()
        # Draw the static map once, then per frame only the moving artists (blitting).
        fig.canvas.draw()
        background = fig.canvas.copy_from_bbox(fig.bbox)
        (trace,) = ax.plot([], [], "-", color=TRACE_COLOR, lw=1.2, zorder=7, animated=True)
        artists = [trace, *draw_arm(ax, bb, qs[0])]
        links, joints, ee = artists[1:]
        for artist in artists:
            artist.set_animated(True)
        images = []
        for i in range(len(qs)):
            links.set_data(pts[i, :, 0], pts[i, :, 1])
            joints.set_data(pts[i, :-1, 0], pts[i, :-1, 1])
            ee.set_data(pts[i, -1:, 0], pts[i, -1:, 1])
            trace.set_data(pts[: i + 1, -1, 0], pts[: i + 1, -1, 1])
            fig.canvas.restore_region(background)
            for artist in artists:
                ax.draw_artist(artist)
            images.append(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
    finally:
        plt.close(fig)
    iio.imwrite(out_gif, np.stack(images), extension=".gif", duration=1000 / fps, loop=0)
    return len(images)
