"""Pictures of the UR5e sphere model: PNG snapshots of a configuration and GIFs of a path.

A picture is a ``Scene`` (spheres and polylines) drawn by ``render``, the one renderer behind our
snapshots and GIFs and the course's ``Visualize_UR``. All spheres (arm, obstacles) and the floor
tiles go into one polygon collection, so matplotlib's depth sorting orders them against each
other; faces are shaded by a fixed light for depth cues. The PNG snapshots are drawn for print:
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
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from outputs import figure_saved, save_gif, timestamped_path  # noqa: E402
from threeD.building_blocks import BuildingBlocks3D  # noqa: E402
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch  # noqa: E402

OBSTACLE_COLOUR = "tab:red"
OBSTACLE_ALPHA = 0.45  # translucent, so that links inside or behind a wall of spheres show
LINE_COLOUR = "tab:orange"
FLOOR_COLOUR = "0.85"
LIGHT = np.array([0.4, -0.5, 0.8]) / np.linalg.norm([0.4, -0.5, 0.8])
VIEW = {"elev": 20.0, "azim": -35.0}
TOP_VIEW = {"elev": 89.0, "azim": -90.0}
BEHIND_VIEW = {"elev": 20.0, "azim": 145.0}  # the perspective's opposite side
LIMITS = ((-0.75, 0.75), (-0.75, 0.75), (0.0, 1.0))
TICKS = (-0.5, 0.0, 0.5)  # metres, on the x and y axes
TICK_SIZE, LABEL_SIZE, TITLE_SIZE = 9, 10, 11  # points, for figures about 8 inches wide
SNAPSHOT_DPI = 150
KEY_FRAME_FONT = 1.2  # key frames print at a page's width, four panels in a row


def link_label(link: str) -> str:
    """A link's name as the pictures print it: "upper arm" for upper_arm_link."""
    return link.removesuffix("_link").replace("_", " ")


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
    """Faces (K, 4, 3) and shaded RGBA colours (K, 4) of spheres (M, 3) with radii (M,)."""
    if not len(centres):
        return np.zeros((0, 4, 3)), np.zeros((0, 4))
    faces = centres[:, None, None, :] + radii[:, None, None, None] * _QUADS[None]
    shade = 0.55 + 0.45 * np.clip(_NORMALS @ LIGHT, 0, 1)  # (F,)
    rgba = np.array([to_rgba(c) for c in colours])  # (M, 4)
    # Black stays readable: lift dark colours a little before shading.
    rgb = 0.15 + 0.85 * rgba[:, :3]
    face_rgb = rgb[:, None, :] * shade[None, :, None]
    alpha = np.broadcast_to(rgba[:, None, 3:], (len(rgba), len(shade), 1))
    face_rgba = np.concatenate([face_rgb, alpha], axis=2)
    return faces.reshape(-1, 4, 3), face_rgba.reshape(-1, 4)


def _floor_faces(n: int = 6, limits=LIMITS) -> tuple:
    """Tiles of the floor z = 0 within the drawing ``limits`` ((x0, x1), (y0, y1), (z0, z1))."""
    (x0, x1), (y0, y1), _ = limits
    xs, ys = np.linspace(x0, x1, n + 1), np.linspace(y0, y1, n + 1)
    tiles = [
        [[xs[i], ys[j], 0], [xs[i + 1], ys[j], 0], [xs[i + 1], ys[j + 1], 0], [xs[i], ys[j + 1], 0]]
        for i in range(n)
        for j in range(n)
    ]
    colour = np.tile(to_rgba(FLOOR_COLOUR), (len(tiles), 1))
    colour[[(i + j) % 2 == 0 for i in range(n) for j in range(n)], :3] *= 0.93
    return np.array(tiles, dtype=float), colour


class Scene:
    """What a picture shows besides the floor: spheres and polylines, in the base_link frame.

    Attributes
    ----------
    centres : list of ndarray (k, 3)
        Sphere centres, metres, in the order added.
    radii : list of ndarray (k,)
        Their radii, metres.
    colours : list of list
        Their matplotlib colours.
    lines : list of ndarray (k, 3)
        Polylines through points, metres.
    legend : dict str -> colour
        What each colour shows (link names, "obstacle"), in the order added.
    """

    def __init__(self):
        self.centres, self.radii, self.colours, self.lines = [], [], [], []
        self.legend: dict[str, object] = {}

    def add_spheres(self, centres, radii, colour, label: str | None = None) -> None:
        """Spheres at ``centres`` (k, 3) [m] with radii (k,) or one radius [m], one colour;
        ``label`` names them in the legend."""
        centres = np.asarray(centres, dtype=float).reshape(-1, 3)
        self.centres.append(centres)
        self.radii.append(np.broadcast_to(np.asarray(radii, dtype=float), len(centres)))
        self.colours.append([colour] * len(centres))
        if label is not None and len(centres):
            self.legend.setdefault(label, colour)

    def add_link_spheres(self, params, link_centres: dict) -> None:
        """Each link's spheres (dict link -> (k, 3) centres [m]) in the link's colour and radius
        (``params.ur_links_color``, ``params.sphere_radius``)."""
        for link, centres in link_centres.items():
            colour = params.ur_links_color.get(link, "gray")
            self.add_spheres(centres, params.sphere_radius[link], colour, link_label(link))

    def add_obstacles(self, env) -> None:
        """The obstacle spheres of ``env`` (``obstacles`` (M, 3), ``radius``, metres),
        translucent (``OBSTACLE_ALPHA``)."""
        self.add_spheres(
            env.obstacles, env.radius, to_rgba(OBSTACLE_COLOUR, OBSTACLE_ALPHA), "obstacle"
        )

    def add_line(self, points) -> None:
        """A polyline through ``points`` (k, 3), metres."""
        self.lines.append(np.asarray(points, dtype=float).reshape(-1, 3))

    def clear(self) -> None:
        """Forget everything added."""
        self.__init__()


def arm_scene(transform, env, conf) -> Scene:
    """The scene of the arm at ``conf`` (6,) [rad] among the obstacles of ``env``."""
    q, single = as_conf_batch(conf)
    if not single:
        raise ValueError(f"conf must have shape (6,), got {np.shape(conf)}")
    scene = Scene()
    scene.add_obstacles(env)
    scene.add_link_spheres(transform.ur, transform.conf2sphere_coords(q[0]))
    return scene


def scene_limits(scene: Scene, margin: float = 0.06, least: float = 0.5) -> tuple:
    """Drawing limits [m] that hold every sphere of ``scene`` and the floor: a square in x, y
    (so the top view keeps its scale) at least ``least`` wide, z from the floor, with
    ``margin`` around; never beyond ``LIMITS``."""
    centres = np.concatenate([np.zeros((0, 3)), *scene.centres])
    if not len(centres):
        return LIMITS
    radii = np.concatenate([np.zeros(0), *scene.radii])[:, None]
    lo, hi = (centres - radii).min(axis=0) - margin, (centres + radii).max(axis=0) + margin
    half = max(least, hi[0] - lo[0], hi[1] - lo[1]) / 2
    out = []
    for k in (0, 1):
        mid = (lo[k] + hi[k]) / 2
        out.append((max(mid - half, LIMITS[k][0]), min(mid + half, LIMITS[k][1])))
    out.append((0.0, float(min(max(hi[2], least), LIMITS[2][1]))))
    return tuple(out)


def render(
    ax, scene: Scene, title: str | None = None, view=None, limits=LIMITS, font_scale: float = 1.0
) -> None:
    """Draw the floor and ``scene`` on the 3-D axes ``ax``: the one renderer of this module.

    ``view`` is a dict of ``elev``/``azim`` in degrees (default: a perspective from +x, -y);
    ``limits`` the drawn box ((x0, x1), (y0, y1), (z0, z1)) in metres, at equal scale;
    ``font_scale`` multiplies the sizes of ticks, labels and title (for figures printed smaller).
    """
    tick, label, title_size = (font_scale * s for s in (TICK_SIZE, LABEL_SIZE, TITLE_SIZE))
    centres = np.concatenate([np.zeros((0, 3)), *scene.centres])
    radii = np.concatenate([np.zeros(0), *scene.radii])
    colours = [c for group in scene.colours for c in group]
    sphere_faces, sphere_rgb = _sphere_faces(centres, radii, colours)
    floor_faces, floor_rgb = _floor_faces(limits=limits)
    faces = np.concatenate([floor_faces, sphere_faces])
    rgb = np.concatenate([floor_rgb, sphere_rgb])
    ax.add_collection3d(Poly3DCollection(faces, facecolors=rgb, edgecolors="none"))
    if scene.lines:  # drawn over the spheres, which would otherwise hide them
        ax.computed_zorder = False
    for line in scene.lines:
        ax.plot(line[:, 0], line[:, 1], line[:, 2], "-o", color=LINE_COLOUR, lw=2, ms=3, zorder=5)
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    ax.set_box_aspect([hi - lo for lo, hi in limits], zoom=1.1)
    ax.view_init(**(view or VIEW))
    if limits == LIMITS:
        ax.set_xticks(TICKS)
        ax.set_yticks(TICKS)
        ax.set_zticks((0.0, 0.5, 1.0))
    else:
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
    ax.set_xlabel("x [m]", fontsize=label, labelpad=2)
    ax.set_ylabel("y [m]", fontsize=label, labelpad=2)
    ax.set_zlabel("z [m]", fontsize=label, labelpad=2)
    ax.tick_params(labelsize=tick, pad=2)  # pad: tick marks clear of the minus signs
    if title:
        ax.set_title(title, fontsize=title_size)


def draw_scene(ax, transform, env, conf, title: str | None = None, view=None) -> None:
    """Draw the arm at ``conf`` (6,) [rad], the obstacles of ``env`` and the floor on ``ax``."""
    render(ax, arm_scene(transform, env, conf), title, view)


def add_legend(fig, legend: dict, rows: int = 1, fontsize: float = LABEL_SIZE) -> None:
    """A legend of colour patches (``Scene.legend``: label -> colour) along the figure's foot,
    in ``fontsize`` points."""
    if not legend:
        return
    handles = [Patch(facecolor=c, edgecolor="0.3", label=name) for name, c in legend.items()]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=-(-len(handles) // rows),
        fontsize=fontsize,
        frameon=False,
        handlelength=1.2,
        columnspacing=1.2,
    )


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
