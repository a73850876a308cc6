"""Pictures of the UR5e sphere model: PNG snapshots of a configuration and GIFs of a path.

A picture is a ``threeD.scene.Scene`` drawn by ``threeD.scene.render``, the one renderer behind
our snapshots and GIFs and the course's ``Visualize_UR``. The PNG snapshots are drawn for print:
a legend maps each colour to its link (and the obstacles), ticks and labels stay readable when
the figure is scaled to the text width.
"""

from __future__ import annotations

if not __package__:  # imported as a plain module from inside threeD/, as the course's templates do
    import _flat

    _flat.adopt(__name__)

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

import print_size  # noqa: E402
from outputs import figure_saved, save_gif, timestamped_path  # noqa: E402
from threeD.building_blocks import BuildingBlocks3D  # noqa: E402
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch  # noqa: E402
from threeD.scene import (  # noqa: E402, F401  (Scene and render are part of this module's face)
    BEHIND_VIEW,
    LABEL_SIZE,
    TICK_SIZE,
    TITLE_SIZE,
    TOP_VIEW,
    VIEW,
    Scene,
    add_legend,
    arm_scene,
    draw_scene,
    link_label,
    projection_plane,
    render,
    render_projection,
    scene_limits,
)

SNAPSHOT_DPI = 200
SNAPSHOT_WIDTH = 0.49  # of the text width: the snapshots are drawn at their print size
SNAPSHOT_FONT = print_size.SMALL / TICK_SIZE  # render's font scale: ticks of 8 pt
KEY_FRAMES_WIDTH = 0.85  # of the text width: the key frames are drawn at their print size


def save_views(path, scene: Scene, title: str | None = None, dpi: int = SNAPSHOT_DPI, limits=None):
    """Write a PNG of ``scene``: a perspective and an orthographic view side by side, a
    legend of the colours below. The orthographic view (``projection_plane``) looks along a
    wall of obstacles, where the gap between the arm and the wall shows, else down from
    above; it marks ``scene.gaps``, whose labels follow the title. Both views share
    ``limits`` ((x0, x1), (y0, y1), (z0, z1)) [m], by default ``scene_limits(scene)``; pass
    one box to several pictures to draw them at one scale. Drawn at its print size
    (``SNAPSHOT_WIDTH`` of the text width). Returns the path."""
    limits = scene_limits(scene) if limits is None else limits
    title = "; ".join([*([title] if title else []), *(label for _, _, label in scene.gaps)])
    lines = wrap_title(title, 54)
    with plt.rc_context(print_size.RC):
        width = print_size.width(SNAPSHOT_WIDTH)
        head, body = 0.17 * len(lines) + 0.08, 2.25
        height = head + body
        fig = plt.figure(figsize=(width, height))
        with figure_saved(fig, path, dpi=dpi):
            # Left the perspective, its tick labels clear of the foot; right the orthographic
            # view over the legend.
            box = [0.04, 1.0 / height, 0.53, (body - 0.85) / height]
            ax = fig.add_axes(box, projection="3d")
            render(ax, scene, None, VIEW, limits, font_scale=SNAPSHOT_FONT)
            ax.set_box_aspect([hi - lo for lo, hi in limits], zoom=0.88)  # room for the labels
            _ticks_clear_of_the_corner(ax, limits, share=0.4, bins=2)
            ax.yaxis.labelpad = 7
            ax.set_zlabel("")  # z is up, in m as x and y; a label would run into the right view
            flat = fig.add_axes([0.645, 1.05 / height, 0.18, (body - 1.3) / height])
            render_projection(flat, scene, projection_plane(scene), limits)
            flat.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(2))
            flat.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
            flat.yaxis.tick_right()  # clear of the perspective's z labels
            flat.yaxis.set_label_position("right")
            if lines:
                fig.suptitle("\n".join(lines), y=1 - 0.04 / height, va="top")
            add_legend(fig, scene.legend, columns=4, fontsize=print_size.SMALL,
                       handlelength=0.9, columnspacing=0.7, handletextpad=0.4)  # fmt: skip
    return path


def _ticks_clear_of_the_corner(ax, limits, share: float = 0.3, bins: int = 3) -> None:
    """At most ``bins`` ticks per axis of the 3-D axes ``ax`` (drawn in ``VIEW``), none of x or
    y in the ``share`` of the axis next to the corner nearest the viewer (x high, y low), where
    the two axes' tick labels would run into each other; the x label clear of its ticks."""
    locator = matplotlib.ticker.MaxNLocator(bins)
    (x0, x1), (y0, y1), (z0, z1) = limits
    ax.set_xticks([t for t in locator.tick_values(x0, x1) if x0 <= t <= x1 - share * (x1 - x0)])
    ax.set_yticks([t for t in locator.tick_values(y0, y1) if y0 + share * (y1 - y0) <= t <= y1])
    ax.set_zticks([t for t in locator.tick_values(z0, z1) if z0 <= t <= z1])
    ax.xaxis.labelpad = 7


def wrap_title(title: str, width: int) -> list[str]:
    """``title`` in lines of at most ``width`` characters where it can, broken only after
    "; ", ", " or "(" (so that no link's name is split)."""
    lines: list[str] = []
    for piece in re.split(r"(?<=[;,(]) ", title) if title else []:
        if lines and len(lines[-1]) + 1 + len(piece) <= width:
            lines[-1] += " " + piece
        else:
            lines.append(piece)
    return lines


def save_snapshot(
    path,
    transform,
    env,
    conf,
    title: str | None = None,
    dpi: int = SNAPSHOT_DPI,
    limits=None,
    contacts: dict | None = None,
):
    """Write a PNG of the arm at ``conf`` (6,) [rad] in ``env``: perspective and orthographic
    views (``save_views``, with its ``limits``); ``contacts``
    (``threeD.contacts.sphere_contacts`` of ``conf``) marks the colliding spheres and the
    least gap to the obstacles. Returns the path.
    """
    scene = arm_scene(transform, env, conf, contacts)
    return save_views(path, scene, title, dpi, limits)


def save_key_frames(
    path, transform, env, conf_path, title: str | None = None, frames: int = 4, dpi: int = 200
):
    """Write a PNG of the arm at ``frames`` configurations evenly spaced (by joint-space arc
    length) along ``conf_path`` (m, 6) [rad], in one row at one scale (the first panel's axes
    labelled, the others' the same), a legend of the colours below; drawn at its print size
    (``KEY_FRAMES_WIDTH`` of the text width). Returns the path."""
    dense = interpolate_path(conf_path, 0.02)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    picks = np.minimum(np.searchsorted(arc, np.linspace(0, arc[-1], frames)), len(dense) - 1)
    cols = len(picks)
    scenes = [arm_scene(transform, env, dense[j]) for j in picks]
    # One zoomed box for every frame: the union of what the frames show.
    together = Scene()
    for scene in scenes:
        for centres, radii in zip(scene.centres, scene.radii, strict=True):
            together.add_spheres(centres, radii, "gray")
    limits = scene_limits(together)
    with plt.rc_context(print_size.RC):
        width = print_size.width(KEY_FRAMES_WIDTH)
        fig = plt.figure(figsize=(width, 1.85))
        with figure_saved(fig, path, dpi=dpi):
            legend = {}
            for i, (j, scene) in enumerate(zip(picks, scenes, strict=True)):
                ax = fig.add_subplot(1, cols, i + 1, projection="3d")
                share = arc[j] / arc[-1] if arc[-1] > 0 else 0.0
                render(ax, scene, f"{share:.0%} of the way", limits=limits,
                       font_scale=SNAPSHOT_FONT)  # fmt: skip
                ax.title.set_fontsize(print_size.FONT)
                ax.patch.set_alpha(0.0)  # no panel's background hides its neighbour's labels
                ax.set_box_aspect([hi - lo for lo, hi in limits], zoom=1.05)
                _ticks_clear_of_the_corner(ax, limits, share=0.4, bins=2)
                # Axis names in the title, the first panel's ticks for every panel (one box).
                ax.set_xlabel("")
                ax.set_ylabel("")
                ax.set_zlabel("")
                if i:
                    ax.set_xticklabels([])
                    ax.set_yticklabels([])
                    ax.set_zticklabels([])
                legend.update(scene.legend)
            note = "axes in m, one scale"
            fig.suptitle(f"{title} ({note})" if title else note, y=0.995, va="top")
            add_legend(fig, legend, fontsize=print_size.SMALL)
            fig.subplots_adjust(left=0.04, right=0.99, bottom=0.17, top=0.8, wspace=0.22)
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
    save_gif(path, images, duration_ms=1000 / fps)
    return path


class Visualize_UR:
    """The course's UR5e viewer: every "show" saves a picture into ``out_dir`` instead.

    ``show`` and ``show_conf`` write a PNG, ``show_path`` a GIF, named
    ``ur5e_<what>_<timestamp>.png/.gif`` (a counter is added rather than overwrite a file); the
    path is printed and returned. All pictures are drawn by this module's ``render``.

    Parameters
    ----------
    ur_params : UR5e_PARAMS
        Colours (``ur_links_color``) and sphere radii (``sphere_radius``) of the links; any
        object with the course's fields will do.
    env : Environment
        Obstacle spheres.
    transform : Transform
        Sphere centres of the arm (the course's Transform is accepted too).
    bb : BuildingBlocks3D or None
        When ours, the frames of ``show_path`` say whether each configuration collides.
    out_dir : path-like, optional
        Folder of the pictures (default: the working directory at the time of saving).

    Attributes
    ----------
    scene : Scene
        What ``draw_spheres``, ``draw_obstacles`` and ``plot_links`` added since the last show.
    end_effectors : list of ndarray (3,)
        End-effector positions [m] tracked by ``draw_spheres(..., track_end_effector=True)``.
    """

    def __init__(self, ur_params, env, transform, bb=None, out_dir=None):
        self.transform = Transform.of(transform)
        self.ur_params = UR5e_PARAMS.from_fields(ur_params)
        self.env = env
        self.bb = bb
        self.out_dir = out_dir
        self.scene = Scene()
        self.end_effectors: list[np.ndarray] = []

    def _folder(self) -> Path:
        return Path.cwd() if self.out_dir is None else Path(self.out_dir)

    def _save(self, what: str, suffix: str, write) -> Path:
        """``write(path)`` (which writes whole or not at all) to a new timestamped name."""
        path = timestamped_path(self._folder(), f"ur5e_{what}", suffix)
        write(path)
        print(f"saved {path}")
        return path

    def draw_spheres(self, global_sphere_coords: dict, track_end_effector: bool = False) -> None:
        """Add the arm's spheres (dict link -> (k, 3) centres [m], as ``conf2sphere_coords``
        gives them) to the scene; with ``track_end_effector`` also record the last wrist_3
        centre in ``end_effectors``."""
        self.scene.add_link_spheres(self.ur_params, global_sphere_coords)
        if track_end_effector:
            tip = np.asarray(global_sphere_coords["wrist_3_link"], dtype=float).reshape(-1, 3)
            self.end_effectors.append(tip[-1].copy())

    def draw_obstacles(self) -> None:
        """Add the obstacle spheres of ``env`` to the scene."""
        self.scene.add_obstacles(self.env)

    def plot_links(self, end_effectors) -> None:
        """Add a polyline through ``end_effectors`` (k, 3) [m] to the scene."""
        self.scene.add_line(end_effectors)

    def show(self, end_effectors=None) -> Path:
        """Save the scene (and a polyline through ``end_effectors`` (k, 3), if given) as a PNG,
        then clear it; return the path."""
        if end_effectors is not None:
            self.plot_links(end_effectors)
        scene, self.scene = self.scene, Scene()
        return self._save("show", ".png", lambda path: save_views(path, scene))

    def show_conf(self, conf) -> Path:
        """Save a PNG of the arm at ``conf`` (6,) or (6, 1) [rad] among the obstacles."""
        scene = arm_scene(self.transform, self.env, conf)
        return self._save("conf", ".png", lambda path: save_views(path, scene))

    def show_path(self, path) -> Path:
        """Save a GIF of the arm moving along ``path`` (m, 6) [rad] (a list of configurations
        will do), drawn at most 0.1 rad apart."""
        if not len(path):
            raise ValueError("path must hold at least one configuration")
        q = np.stack([as_conf_batch(conf, name="path")[0][0] for conf in path])
        check = self.bb.is_in_collision if isinstance(self.bb, BuildingBlocks3D) else None

        def write(out):
            save_path_gif(out, self.transform, self.env, q, is_in_collision=check)

        return self._save("path", ".gif", write)
