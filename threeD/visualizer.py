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

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from outputs import figure_saved, save_gif, timestamped_path  # noqa: E402
from threeD.building_blocks import BuildingBlocks3D  # noqa: E402
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch  # noqa: E402
from threeD.scene import (  # noqa: E402, F401  (Scene and render are part of this module's face)
    BEHIND_VIEW,
    LABEL_SIZE,
    TITLE_SIZE,
    TOP_VIEW,
    VIEW,
    Scene,
    add_legend,
    arm_scene,
    draw_scene,
    link_label,
    render,
    scene_limits,
)

SNAPSHOT_DPI = 150
KEY_FRAME_FONT = 1.2  # key frames print at a page's width, four panels in a row


def save_views(path, scene: Scene, title: str | None = None, dpi: int = SNAPSHOT_DPI):
    """Write a PNG of ``scene``: two views side by side, a legend of the colours below: a
    perspective and, among obstacles (which may hide links behind them), the perspective from
    the opposite side, else the view from above. Returns the path."""
    fig = plt.figure(figsize=(8.2, 4.7))
    limits = scene_limits(scene)
    other = (BEHIND_VIEW, "from behind") if "obstacle" in scene.legend else (TOP_VIEW, "from above")
    with figure_saved(fig, path, dpi=dpi):
        for i, (view, name) in enumerate(((VIEW, "perspective"), other)):
            ax = fig.add_subplot(1, 2, i + 1, projection="3d")
            render(ax, scene, name, view, limits)
            ax.patch.set_alpha(0.0)  # neither view's background hides the other's labels
            if view is TOP_VIEW:
                ax.set_zticks([])
                ax.set_zlabel("")
                ax.yaxis.labelpad = 10  # clear of the tick labels
        if title:
            fig.suptitle(title, fontsize=TITLE_SIZE + 1)
        add_legend(fig, scene.legend)
        fig.subplots_adjust(left=0.0, right=0.95, bottom=0.12, top=0.9, wspace=0.12)
    return path


def save_snapshot(path, transform, env, conf, title: str | None = None, dpi: int = SNAPSHOT_DPI):
    """Write a PNG of the arm at ``conf`` (6,) [rad] in ``env``: perspective and top views.

    Returns the path.
    """
    return save_views(path, arm_scene(transform, env, conf), title, dpi)


def save_key_frames(
    path, transform, env, conf_path, title: str | None = None, frames: int = 4, dpi: int = 150
):
    """Write a PNG of the arm at ``frames`` configurations evenly spaced (by joint-space arc
    length) along ``conf_path`` (m, 6) [rad], in one row with a legend of the colours below,
    lettered for a page-wide print; return the path."""
    dense = interpolate_path(conf_path, 0.02)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    picks = np.minimum(np.searchsorted(arc, np.linspace(0, arc[-1], frames)), len(dense) - 1)
    cols = len(picks)
    rows = 1
    scenes = [arm_scene(transform, env, dense[j]) for j in picks]
    # One zoomed box for every frame: the union of what the frames show.
    together = Scene()
    for scene in scenes:
        for centres, radii in zip(scene.centres, scene.radii, strict=True):
            together.add_spheres(centres, radii, "gray")
    limits = scene_limits(together)
    fig = plt.figure(figsize=(3.5 * cols, 4.3))
    with figure_saved(fig, path, dpi=dpi):
        legend = {}
        for i, (j, scene) in enumerate(zip(picks, scenes, strict=True)):
            ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
            share = arc[j] / arc[-1] if arc[-1] > 0 else 0.0
            render(ax, scene, f"{share:.0%} of the way", limits=limits, font_scale=KEY_FRAME_FONT)
            ax.set_box_aspect([hi - lo for lo, hi in limits], zoom=1.0)  # room for the labels
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
            legend.update(scene.legend)
        if title:
            fig.suptitle(title, fontsize=KEY_FRAME_FONT * (TITLE_SIZE + 1))
        add_legend(fig, legend, fontsize=KEY_FRAME_FONT * LABEL_SIZE)
        fig.subplots_adjust(left=0.01, right=0.96, bottom=0.17, top=0.85, wspace=0.2)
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
