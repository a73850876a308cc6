"""Pictures of the planar arm: the map, the arm at a configuration, paths as PNG and GIF.

The only module of ``twoD`` (with ``tether_visualizer``) that imports matplotlib (Agg backend:
files only, no window). Coordinates are map units; configurations are joint angles in radians,
shape (4,) or (m, 4). ``Visualizer`` is the course's interface over the same drawing functions;
where the course shows a window it saves a file (the working directory by default).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle, Wedge  # noqa: E402

import print_size  # noqa: E402
from outputs import figure_saved, save_figure, save_gif, timestamped_path  # noqa: E402

PYPLOT = plt  # the module, for methods whose argument ``plt`` may be None
LINK_COLOR = "tab:blue"
OBSTACLE_COLOR = "0.55"
POINT_COLOR = "tab:orange"
TRACE_COLOR = "tab:red"
SEEN_COLOR = "tab:green"  # inspection points already inspected
# Joint-space step of the course's interpolate_plan (and of the frames of its GIF), radians.
PLAN_STEP = 0.05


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


def draw_bounds(ax, env) -> None:
    """The map's border, axis limits (a small margin around it), equal aspect and labels."""
    (x0, x1), (y0, y1) = env.xlimit, env.ylimit
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="black", lw=1))
    margin = 0.03 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def draw_obstacles(ax, env) -> None:
    """Obstacles (filled grey) and inspection points (orange dots) of ``env`` on ``ax``."""
    for poly in env.obstacle_vertices:
        ax.add_patch(Polygon(poly, closed=True, facecolor=OBSTACLE_COLOR, edgecolor="0.3", lw=1))
    pts = env.inspection_points
    if len(pts):
        ax.scatter(pts[:, 0], pts[:, 1], s=18, color=POINT_COLOR, zorder=4, label="inspection")


def draw_map(ax, env) -> None:
    """Map bounds, obstacles and inspection points on ``ax``."""
    draw_bounds(ax, env)
    draw_obstacles(ax, env)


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


def plot_arm(env, bb, q, out_png: str | os.PathLike, title: str | None = None) -> Path:
    """Save a PNG of the map with the arm at configuration q (4,) and, when the map has
    inspection points, the end effector's field of view; return its path."""
    fig, ax = plt.subplots(figsize=(6, 6))
    with figure_saved(fig, out_png, dpi=100, bbox_inches="tight"):
        draw_map(ax, env)
        if len(env.inspection_points):
            draw_view(ax, bb, q)
        draw_arm(ax, bb, q)
        ax.set_title(title or "q = [" + ", ".join(f"{v:.3f}" for v in np.ravel(q)) + "]")
    return Path(out_png)


ARM_STYLES = (("tab:green", "o"), ("tab:red", "*"), ("tab:purple", "D"))  # colour, end marker
ARMS_WIDTH = 0.46  # of the text width: ``plot_arms`` and ``plot_path`` draw at their print size


def plot_arms(env, bb, arms, out_png: str | os.PathLike, title: str | None = None) -> Path:
    """Save a PNG of the map with the arm at several configurations, told apart by colour and
    by the marker of the end effector (``ARM_STYLES`` in turn), named in a legend under the map.

    ``arms`` is a sequence of (label, q (4,) [rad]); the first is drawn on top. The figure is
    drawn at its print size (``ARMS_WIDTH`` of the text width). Returns the PNG's path.
    """
    arms = list(arms)
    if not 1 <= len(arms) <= len(ARM_STYLES):
        raise ValueError(f"arms must hold 1 to {len(ARM_STYLES)} configurations, got {len(arms)}")
    with plt.rc_context(print_size.RC):
        width = print_size.width(ARMS_WIDTH)
        height = width - 0.05 + 0.17 * len(arms) + 0.2 * bool(title)  # a legend row per arm
        fig, ax = plt.subplots(figsize=(width, height), layout="constrained")
        with figure_saved(fig, out_png, dpi=200):
            draw_map(ax, env)
            ax.set_xlabel("x (map units)")
            ax.set_ylabel("y (map units)")
            for i, (label, q) in reversed(list(enumerate(arms))):
                colour, marker = ARM_STYLES[i]
                pts = arm_points(bb, q)
                z = 5 + 2 * (len(arms) - i)  # the first on top
                ax.plot(pts[:, 0], pts[:, 1], "-", color=colour, lw=2.2, alpha=0.9, zorder=z)
                ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color="black", ms=3, zorder=z + 1)
                ax.plot(pts[-1, 0], pts[-1, 1], marker, color=colour, mec="black", mew=0.6,
                        ms=9 if marker == "*" else 6, zorder=z + 1, label=label)  # fmt: skip
            handles, labels = ax.get_legend_handles_labels()
            fig.legend(handles[::-1], labels[::-1], loc="outside lower center", frameon=False,
                       handlelength=1.2)  # fmt: skip
            if title:
                ax.set_title(title)
    return Path(out_png)


def draw_path(ax, bb, path, snapshots: int = 8, color=TRACE_COLOR) -> None:
    """A (m, 4) path on ``ax``: the end effector's trace (``color``) and arm snapshots along
    the path (light to dark, the start and goal drawn fully; none if ``snapshots`` is 0)."""
    path = np.atleast_2d(np.asarray(path, dtype=float))
    dense = interpolate_path(path, 400)
    trace = bb.compute_forward_kinematics(dense)[:, -1]
    ax.plot(trace[:, 0], trace[:, 1], "-", color=color, lw=1.5, zorder=7, label="trace")
    if snapshots <= 0:
        return
    picks = np.linspace(0, len(dense) - 1, max(snapshots, 2)).round().astype(int)
    cmap = plt.get_cmap("viridis")
    for i, idx in enumerate(picks):
        frac = i / (len(picks) - 1)
        ends = i in (0, len(picks) - 1)
        draw_arm(ax, bb, dense[idx], color=cmap(frac), alpha=1.0 if ends else 0.45, lw=2.5)


def draw_ends(
    ax, bb, path, marker_size: float = 15, font_size: float = 11, legend: bool = True
) -> None:
    """Mark the end effector at the path's start (circle) and goal (star), ``marker_size``
    points, named in ``font_size`` bold and, with ``legend``, in a legend at the upper right;
    nothing for an empty path."""
    if len(path) == 0:
        return
    ends = bb.compute_forward_kinematics(np.atleast_2d(np.asarray(path, dtype=float))[[0, -1]])
    for (x, y), marker, colour, name in (
        (ends[0, -1], "o", "tab:green", "start"),
        (ends[1, -1], "*", "tab:red", "goal"),
    ):
        ax.plot(x, y, marker, ms=marker_size, mfc=colour, mec="black", zorder=9, label=name)
        ax.annotate(name, (x, y), xytext=(8, 8), textcoords="offset points", fontsize=font_size,
                    fontweight="bold", zorder=9)  # fmt: skip
    if legend:
        ax.legend(loc="upper right", fontsize=10)


def plan_rows(plan, dof: int) -> tuple[np.ndarray, bool]:
    """A plan as an array and whether its rows are configurations: (N, dof) configurations
    (radians) -> True, (N, 2) workspace points (map units, as the course's drivers pass the end
    effector's positions) -> False; any other shape is a ValueError."""
    try:
        rows = np.asarray(plan, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"plan must be a list of configurations or points, got {plan!r}") from None
    if rows.ndim != 2 or rows.shape[1] not in (dof, 2) or not np.all(np.isfinite(rows)):
        raise ValueError(
            f"plan must be (N, {dof}) configurations or (N, 2) workspace points (finite), got "
            f"shape {rows.shape}"
        )
    return rows, rows.shape[1] == dof


def plot_path(env, bb, path, out_png: str | os.PathLike, snapshots: int = 8) -> Path:
    """Save a PNG of a (m, 4) path: the map, arm snapshots along the path (light to dark, the
    start and goal drawn fully), the end effector's trace and its start and goal marked;
    drawn at its print size (``ARMS_WIDTH`` of the text width). Returns its path."""
    path = np.atleast_2d(np.asarray(path, dtype=float))
    with plt.rc_context(print_size.RC):
        width = print_size.width(ARMS_WIDTH)
        fig, ax = plt.subplots(figsize=(width, width + 0.3), layout="constrained")
        with figure_saved(fig, out_png, dpi=200):
            draw_map(ax, env)
            ax.set_xlabel("x (map units)")
            ax.set_ylabel("y (map units)")
            draw_path(ax, bb, path, snapshots)
            draw_ends(ax, bb, path, marker_size=10, font_size=print_size.FONT, legend=False)
            fig.legend(loc="outside lower center", ncol=3, frameon=False)
            cost = bb.compute_path_cost(path)
            ax.set_title(f"path of {len(path)} configurations, cost {cost:.3f} rad")
    return Path(out_png)


def animate_path(
    env,
    bb,
    path,
    out_gif: str | os.PathLike,
    frames: int = 90,
    fps: float = 20.0,
    ends=None,
    inspected: bool = False,
) -> int:
    """Save a GIF of the arm moving along a (m, 4) path, interpolated to about ``frames``
    frames at a steady joint-space pace (``interpolate_path``); the end effector leaves a trace.
    The file is written whole or not at all (``outputs.save_gif``).

    ``ends``: (start, goal) configurations whose end effectors are marked (``draw_ends``).
    ``inspected``: on a map with inspection points, the points inspected so far along the path
    (``bb.inspected_mask`` of the frames) are drawn green.

    Returns the number of frames written.
    """
    qs = interpolate_path(path, frames)
    pts = np.concatenate([np.zeros((len(qs), 1, 2)), bb.compute_forward_kinematics(qs)], axis=1)
    targets = env.inspection_points
    seen = None
    if inspected and len(targets):
        seen = np.logical_or.accumulate(bb.inspected_mask(qs), axis=0)
    fig, ax = plt.subplots(figsize=(4, 4))
    try:
        draw_map(ax, env)
        if ends is not None:
            draw_ends(ax, bb, ends)
        ax.set_title(f"cost {bb.compute_path_cost(path):.3f}", fontsize=9)
        fig.tight_layout()
        # Draw the static map once, then per frame only the moving artists (blitting).
        fig.canvas.draw()
        background = fig.canvas.copy_from_bbox(fig.bbox)
        (trace,) = ax.plot([], [], "-", color=TRACE_COLOR, lw=1.2, zorder=7, animated=True)
        (found,) = ax.plot([], [], "o", color=SEEN_COLOR, ms=5, zorder=8, animated=True)
        artists = [trace, found, *draw_arm(ax, bb, qs[0])]
        links, joints, ee = artists[2:]
        for artist in artists:
            artist.set_animated(True)
        images = []
        for i in range(len(qs)):
            links.set_data(pts[i, :, 0], pts[i, :, 1])
            joints.set_data(pts[i, :-1, 0], pts[i, :-1, 1])
            ee.set_data(pts[i, -1:, 0], pts[i, -1:, 1])
            trace.set_data(pts[: i + 1, -1, 0], pts[: i + 1, -1, 1])
            if seen is not None:
                found.set_data(targets[seen[i], 0], targets[seen[i], 1])
            fig.canvas.restore_region(background)
            for artist in artists:
                ax.draw_artist(artist)
            images.append(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
    finally:
        plt.close(fig)
    save_gif(out_gif, images, duration_ms=1000 / fps)
    return len(images)


def _plan_frames(bb, plan) -> int:
    """Number of configurations of ``Visualizer.interpolate_plan``: about one per PLAN_STEP
    radians of joint-space length, plus the ends."""
    plan = np.atleast_2d(np.asarray(plan, dtype=float))
    length = float(np.sum(np.linalg.norm(np.diff(plan, axis=0), axis=1))) if len(plan) > 1 else 0
    return max(2, math.ceil(length / PLAN_STEP) + 1)


class Visualizer:
    """The course's planar visualizer, drawing with this module's pictures.

    Methods take and return the ``matplotlib.pyplot`` module, as the course's do, and draw on
    its current axes. Matplotlib runs headless (Agg), so where the course shows a window the
    figure is saved instead: ``visualize_map`` writes ``map_<timestamp>.png`` and
    ``visualize_plan_as_gif`` writes ``plan_<timestamp>.gif`` into ``out_dir`` (default: the
    working directory), never over an earlier file, and prints where it went.

    Parameters
    ----------
    bb : BuildingBlocks2D
        The arm and its map (``bb.env``).
    out_dir : str or Path, optional
        Folder of the saved figures; default the working directory at the time of saving.
    """

    def __init__(self, bb, out_dir=None):
        self.bb = bb
        self.out_dir = out_dir

    def _folder(self) -> Path:
        return Path.cwd() if self.out_dir is None else Path(self.out_dir)

    def visualize_map(self, config, plan=None, show_map=True):
        """The map, its obstacles, the plan (when given: (N, 2) workspace points or (N, 4)
        configurations, as ``visualize_plan`` draws them) and the arm at ``config`` (4,).

        With ``show_map`` the figure is saved as ``map_<timestamp>.png`` and closed; without,
        it stays open for more drawing. Returns the pyplot module.
        """
        self.create_map_visualization()
        self.visualize_obstacles(plt)
        if plan is not None and len(plan):
            self.visualize_plan(plt, plan, "navy")
        self.visualize_robot(plt, config)
        if show_map:
            path = timestamped_path(self._folder(), "map", ".png")
            save_figure(plt.gcf(), path, dpi=100, bbox_inches="tight")
            print(f"saved {path}")
        return plt

    def create_map_visualization(self):
        """A new figure with the map's bounds; returns the pyplot module."""
        fig, ax = plt.subplots(figsize=(6, 6))
        draw_bounds(ax, self.bb.env)
        return plt

    def visualize_obstacles(self, plt):
        """The map's obstacles (and inspection points) on the current axes."""
        draw_obstacles(plt.gca(), self.bb.env)
        return plt

    def visualize_plan(self, plt=None, plan=None, color=None, start=None, goal=None):
        """Draw a plan (this homework's form), or write its GIF (the next homework's form).

        ``visualize_plan(plt, plan, color)``: on the current axes (of ``plt``, by default the
        pyplot module), in ``color``, ``plan`` as
        ``plan_rows`` reads it: (N, 2) workspace points joined by lines, or (N, 4)
        configurations drawn as the end effector's trace with arm snapshots along it. Returns
        the pyplot module.

        ``visualize_plan(plan=..., start=..., goal=...)`` (also positionally, ``(plan, start,
        goal)``): writes ``plan_<timestamp>.gif`` of the arm along the (N, 4) plan, with the end
        effector at ``start`` and ``goal`` marked and, on a map with inspection points, the
        points inspected so far drawn green; returns the GIF's path.
        """
        if start is not None or goal is not None or not (plt is None or hasattr(plt, "gca")):
            if start is None and goal is None:  # the positional form (plan, start, goal)
                plan, start, goal = plt, plan, color
            return self._plan_gif(plan, start, goal)
        plt = PYPLOT if plt is None else plt
        rows, configs = plan_rows(plan, self.bb.dof)
        if configs:
            draw_path(plt.gca(), self.bb, rows, color=color)
        else:
            plt.gca().plot(rows[:, 0], rows[:, 1], ".-", color=color, lw=1.5, zorder=7)
        return plt

    def visualize_robot(self, plt, config):
        """The arm at ``config`` (4,) and, on a map with inspection points, its field of view."""
        ax = plt.gca()
        if len(self.bb.env.inspection_points):
            draw_view(ax, self.bb, config)
        draw_arm(ax, self.bb, config)
        return plt

    def visualize_point_location(self, plt, config, color):
        """A dot of ``color`` at the end effector of ``config`` (4,)."""
        tip = self.bb.compute_forward_kinematics(np.asarray(config, dtype=float))[-1]
        plt.gca().add_patch(Circle(tip, radius=5, color=color, zorder=8))
        return plt

    def interpolate_plan(self, plan_configs) -> list:
        """Configurations along the plan about PLAN_STEP radians apart (every waypoint kept, as
        ``interpolate_path``): a list of (4,) arrays, first and last the plan's ends."""
        plan = np.atleast_2d(np.asarray(plan_configs, dtype=float))
        return list(interpolate_path(plan, _plan_frames(self.bb, plan)))

    def visualize_plan_as_gif(self, plan) -> Path:
        """Write ``plan_<timestamp>.gif`` of the arm moving along ``plan``, one frame per
        configuration of ``interpolate_plan``; returns its path."""
        return self._plan_gif(plan)

    def _plan_gif(self, plan, start=None, goal=None) -> Path:
        """``plan_<timestamp>.gif`` of the arm along a plan of (4,) configurations; with
        ``start`` and ``goal``, their end effectors marked and the points inspected so far."""
        if plan is None or len(plan) == 0:
            raise ValueError("plan is empty: there is no motion to animate")
        plan, configs = plan_rows(plan, self.bb.dof)
        if not configs:
            raise ValueError(f"plan must be (N, {self.bb.dof}) configurations to animate")
        ends = None
        if start is not None or goal is not None:
            ends = plan_rows(
                [plan[0] if start is None else start, plan[-1] if goal is None else goal],
                self.bb.dof,
            )[0]
        path = timestamped_path(self._folder(), "plan", ".gif")
        frames = _plan_frames(self.bb, plan)
        animate_path(
            self.bb.env, self.bb, plan, path, frames=frames, ends=ends, inspected=ends is not None
        )
        print(f"saved {path}")
        return path
