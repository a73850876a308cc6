"""Figures of the tethered robot: a query's cables and motion (PNG) and the motion as a GIF."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import print_size  # noqa: E402
from outputs import figure_saved, save_gif  # noqa: E402
from twoD.tether import TetherPlanner, TetherQuery  # noqa: E402

START_COLOUR, TARGET_COLOUR, PATH_COLOUR, CABLE_COLOUR = "tab:blue", "tab:green", "k", "tab:orange"
RETRACT_COLOUR, RAY_COLOUR = "tab:red", "0.4"
PRINT_WIDTH = 0.46  # of the text width: the PNG is drawn at its print size


def _scene(ax, planner: TetherPlanner, xlim, ylim) -> None:
    """Obstacles with their numbers (the letters of words), reference rays and the base."""
    for i, (pts, ref) in enumerate(zip(planner.obstacles, planner.refs, strict=True)):
        ax.fill(pts[:, 0], pts[:, 1], color="0.8", ec="0.35", lw=0.8, zorder=1)
        ax.plot([ref[0], ref[0]], [ref[1], ylim[1]], ls=":", lw=0.8, color=RAY_COLOUR, zorder=2)
        ax.annotate(str(i + 1), ref, ha="center", va="top", fontsize=print_size.SMALL,
                    color=RAY_COLOUR, zorder=2)  # fmt: skip
    ax.plot(*planner.base, marker="s", ms=6, color="tab:purple", ls="none", zorder=6)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.set_xlabel("x (map units)")
    ax.set_ylabel("y (map units)")


def _limits(planner: TetherPlanner, bounds, extra) -> tuple[tuple, tuple]:
    if bounds is not None:
        return tuple(bounds[0]), tuple(bounds[1])
    pts = np.vstack([planner.vertices, *extra])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.05 * (hi - lo).max()
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


def _word(word) -> str:
    return "(" + ", ".join(f"{x:+d}" for x in word) + ")"


def _label_away(ax, point, near: np.ndarray, name: str) -> None:
    """Write ``name`` next to ``point`` (2,), on the side away from the lines that leave it
    towards the points ``near`` (k, 2), so that the label stays off them; near the left or
    right border of ``ax`` (whose limits are set) above or below the point instead."""
    point = np.asarray(point, dtype=float)
    ways = near - point
    ways = ways[np.linalg.norm(ways, axis=1) > 0]
    way = (ways / np.linalg.norm(ways, axis=1, keepdims=True)).sum(axis=0) if len(ways) else 0
    away = -np.asarray(way, dtype=float) if np.linalg.norm(way) > 1e-9 else np.array([1.0, 1.0])
    away /= np.linalg.norm(away)
    (x0, x1), x = ax.get_xlim(), point[0]
    if (away[0] < -0.3 and x - x0 < 0.15 * (x1 - x0)) or (
        away[0] > 0.3 and x1 - x < 0.15 * (x1 - x0)
    ):
        # Beside the border the label would run over the tick labels: above or below instead.
        away = np.array([0.0, 1.0 if away[1] > 0 else -1.0])
    ha = "left" if away[0] > 0.3 else "right" if away[0] < -0.3 else "center"
    va = "bottom" if away[1] > 0.3 else "top" if away[1] < -0.3 else "center"
    ax.annotate(name, point, xytext=tuple(7 * away), textcoords="offset points", ha=ha, va=va,
                fontsize=print_size.FONT, zorder=7)  # fmt: skip


def _length(points: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def motion_parts(result: TetherQuery) -> tuple[np.ndarray, np.ndarray]:
    """The robot's motion in its two parts, (a, 2) and (b, 2) points in map units: the
    retraction back along the start cable (``path[: retract + 1]``; a single point when there is
    none) and the taut path from its end to p_t."""
    if not result.reachable:
        raise ValueError(f"an unreachable query has no motion: {result.reason}")
    return result.path[: result.retract + 1], result.path[result.retract :]


def draw_tether_query(
    planner: TetherPlanner, result: TetherQuery, path: str | Path, bounds=None
) -> Path:
    """Save a PNG of a query: obstacles, rays, base, start cable, robot path, target cable.

    The motion's two parts (``motion_parts``) are drawn apart: the retraction solid in
    ``RETRACT_COLOUR`` on the start cable (drawn wide and light under it), the taut path to p_t
    dashed in ``PATH_COLOUR``; the legend gives each cable's word and length and each part's
    length. ``bounds`` is ((xmin, xmax), (ymin, ymax)) in map units, or None to fit the scene.
    The figure is drawn at its print size (``PRINT_WIDTH`` of the text width).
    """
    xlim, ylim = _limits(planner, bounds, [result.start_cable])
    with plt.rc_context(print_size.RC):
        width = print_size.width(PRINT_WIDTH)
        fig, ax = plt.subplots(figsize=(width, width + 0.95), layout="constrained")
        with figure_saved(fig, path, dpi=200):
            _scene(ax, planner, xlim, ylim)
            s = result.start
            ax.plot(*s.cable.T, color=START_COLOUR, lw=4.0, alpha=0.45, zorder=3,
                    solid_capstyle="round",
                    label=f"start cable {_word(s.word)}, {s.length:.1f}")  # fmt: skip
            if result.reachable:
                t = result.target
                ax.plot(*t.cable.T, color=TARGET_COLOUR, lw=2, zorder=3,
                        label=f"target cable {_word(t.word)}, {t.length:.1f}")  # fmt: skip
                back, onward = motion_parts(result)
                if len(back) > 1:
                    label = f"motion, 1: retraction along the start cable, {_length(back):.1f}"
                    ax.plot(*back.T, color=RETRACT_COLOUR, lw=1.8, zorder=5, label=label)
                ax.plot(*onward.T, color=PATH_COLOUR, lw=1.5, ls=(0, (4, 2)), zorder=4,
                        label=f"motion{', 2' if len(back) > 1 else ''}: taut path to $p_t$, "
                        f"{_length(onward):.1f}")  # fmt: skip
            ax.plot(*result.p_s, "o", color=START_COLOUR, ms=6, zorder=6)
            ax.plot(*result.p_t, "*", color=TARGET_COLOUR, ms=10, zorder=6)
            s_cable = result.start.cable
            t_cable = result.target.cable if result.reachable else s_cable[:1]
            motion = result.path if result.reachable else np.vstack([result.p_s, result.p_t])
            for point, name, near in (
                (planner.base, "$p_b$", [s_cable[1:2], t_cable[1:2]]),
                (result.p_s, "$p_s$", [s_cable[-2:-1], motion[1:2]]),
                (result.p_t, "$p_t$", [t_cable[-2:-1], motion[-2:-1]]),
            ):
                _label_away(ax, point, np.vstack(near), name)
            if result.reachable:
                title = f"L = {planner.L:g}; motion {result.length:.1f} (map units)"
            else:
                title = f"L = {planner.L:g}: $p_t$ unreachable"
            ax.set_title(title)
            fig.legend(loc="outside lower center", frameon=False, handlelength=2.4)
    return Path(path)


def animate_tether_query(
    planner: TetherPlanner, result: TetherQuery, path: str | Path, frames: int = 24, bounds=None
) -> Path:
    """Save a GIF of the robot moving along ``result.path`` with its taut cable following it."""
    if not result.reachable:
        raise ValueError(f"cannot animate an unreachable query: {result.reason}")
    samples = planner.cables_along(result.path, result.start.word, samples=frames)
    xlim, ylim = _limits(planner, bounds, [result.start_cable, result.target_cable])
    fig, ax = plt.subplots(figsize=(4.8, 4.8))
    images = []
    try:
        for k, (point, word, cable) in enumerate(samples):
            ax.clear()
            _scene(ax, planner, xlim, ylim)
            ax.plot(*result.path.T, color="0.5", lw=1, ls="--", zorder=3)
            ax.plot(*result.p_t, "*", color=TARGET_COLOUR, ms=10, zorder=6)
            if cable is not None:
                ax.plot(*cable.cable.T, color=CABLE_COLOUR, lw=2, zorder=4)
                label = f"cable {cable.length:.1f} / {planner.L:g}  {_word(word)}"
            else:  # not expected: every point of an optimal motion has a cable <= L
                label = f"no cable <= L in {_word(word)}"
            ax.plot(*point, "o", color="k", ms=6, zorder=7)
            ax.set_title(f"step {k + 1}/{len(samples)}: {label}", fontsize=8)
            fig.canvas.draw()
            images.append(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
    finally:
        plt.close(fig)
    return save_gif(path, images, duration_ms=160)
