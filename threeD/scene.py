"""The UR5e sphere model as a picture: a ``Scene`` (spheres and polylines, with a legend of
their colours) and ``render``, the one renderer behind every 3-D figure (``threeD.visualizer``).

All spheres (arm, obstacles) and the floor tiles go into one polygon collection, so matplotlib's
depth sorting orders them against each other; faces are shaded by a fixed light for depth cues,
and obstacles are translucent so that links behind or inside them show.
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from threeD.kinematics import as_conf_batch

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
