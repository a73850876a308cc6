"""Figures of the tethered robot: a query's cables and motion (PNG) and the motion as a GIF."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from outputs import figure_saved, save_gif  # noqa: E402
from twoD.tether import TetherPlanner, TetherQuery  # noqa: E402

START_COLOUR, TARGET_COLOUR, PATH_COLOUR, CABLE_COLOUR = "tab:blue", "tab:green", "k", "tab:orange"


def _scene(ax, planner: TetherPlanner, xlim, ylim) -> None:
    """Obstacles with their numbers (the letters of words), reference rays and the base."""
    for i, (pts, ref) in enumerate(zip(planner.obstacles, planner.refs, strict=True)):
        ax.fill(pts[:, 0], pts[:, 1], color="0.75", ec="0.35", lw=0.8, zorder=1)
        ax.plot([ref[0], ref[0]], [ref[1], ylim[1]], ls=":", lw=0.8, color="tab:red", zorder=2)
        ax.annotate(str(i + 1), ref, ha="center", va="top", fontsize=7, color="tab:red")
    ax.plot(*planner.base, marker="s", ms=7, color="tab:purple", zorder=6, label="base $p_b$")
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")


def _limits(planner: TetherPlanner, bounds, extra) -> tuple[tuple, tuple]:
    if bounds is not None:
        return tuple(bounds[0]), tuple(bounds[1])
    pts = np.vstack([planner.vertices, *extra])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.05 * (hi - lo).max()
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


def _word(word) -> str:
    return "(" + ", ".join(f"{x:+d}" for x in word) + ")"


def draw_tether_query(
    planner: TetherPlanner, result: TetherQuery, path: str | Path, bounds=None
) -> Path:
    """Save a PNG of a query: obstacles, rays, base, start cable, robot path, target cable.

    ``bounds`` is ((xmin, xmax), (ymin, ymax)) in map units, or None to fit the scene.
    """
    xlim, ylim = _limits(planner, bounds, [result.start_cable])
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    with figure_saved(fig, path, dpi=120, bbox_inches="tight"):
        _scene(ax, planner, xlim, ylim)
        s = result.start
        ax.plot(*s.cable.T, color=START_COLOUR, lw=2, zorder=3,
                label=f"start cable {_word(s.word)}, {s.length:.1f}")  # fmt: skip
        if result.reachable:
            t = result.target
            ax.plot(*t.cable.T, color=TARGET_COLOUR, lw=2, zorder=3,
                    label=f"target cable {_word(t.word)}, {t.length:.1f}")  # fmt: skip
            back = result.path[: result.retract + 1]
            ax.plot(*result.path.T, color=PATH_COLOUR, lw=1.6, ls="--", zorder=4,
                    label=f"robot path, {result.length:.1f}")  # fmt: skip
            if result.retract:
                ax.plot(*back.T, color=PATH_COLOUR, lw=3.5, alpha=0.35, zorder=4,
                        label="retraction along the cable")  # fmt: skip
        ax.plot(*result.p_s, "o", color=START_COLOUR, ms=7, zorder=6, label="$p_s$")
        ax.plot(*result.p_t, "*", color=TARGET_COLOUR, ms=11, zorder=6, label="$p_t$")
        verdict = "" if result.reachable else " (unreachable)"
        ax.set_title(f"Tethered robot, L = {planner.L:g}{verdict}")
        ax.legend(loc="best", fontsize=7, framealpha=0.9)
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
