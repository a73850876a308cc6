"""The UR5e sphere model as a picture: a ``Scene`` (spheres and polylines, with a legend of
their colours) and ``render``, the one renderer behind every 3-D figure (``threeD.visualizer``).

All spheres (arm, obstacles) and the floor tiles go into one polygon collection, so matplotlib's
depth sorting orders them against each other; faces are shaded by a fixed light for depth cues,
and obstacles are translucent so that links behind or inside them show.
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.colors import to_rgba
from matplotlib.patches import Circle, Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from threeD.kinematics import as_conf_batch

OBSTACLE_COLOUR = "tab:cyan"
OBSTACLE_ALPHA = 0.45  # translucent, so that links inside or behind a wall of spheres show
HIT_COLOUR, HIT_LABEL = "red", "in collision"  # spheres that collide (``sphere_contacts``)
HIT_OBSTACLE_ALPHA = 0.8
GAP_COLOUR = "magenta"  # the least gap to the obstacles: no link or obstacle has this colour
LINE_COLOUR = "tab:orange"
FLOOR_COLOUR = "0.85"
LIGHT = np.array([0.4, -0.5, 0.8]) / np.linalg.norm([0.4, -0.5, 0.8])
VIEW = {"elev": 20.0, "azim": -35.0}
TOP_VIEW = {"elev": 89.0, "azim": -90.0}
BEHIND_VIEW = {"elev": 20.0, "azim": 145.0}  # the perspective's opposite side
LIMITS = ((-0.75, 0.75), (-0.75, 0.75), (0.0, 1.0))
BOUNDS = ((-1.2, 1.2), (-1.2, 1.2), (0.0, 1.4))  # metres, the most ``scene_limits`` gives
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
        What each colour shows (link names, "obstacle", ``HIT_LABEL``), in the order added.
    obstacles : ndarray (M, 3)
        The obstacle spheres' centres [m] (``add_obstacles``), and ``obstacle_radius`` [m].
    gaps : list of (ndarray (3,), ndarray (3,), str)
        Gaps to mark: two points [m] and the label of the segment between them.
    """

    def __init__(self):
        self.centres, self.radii, self.colours, self.lines = [], [], [], []
        self.layers: list[np.ndarray] = []  # per sphere: 0 obstacle, 1 hit obstacle, 2 arm
        self.legend: dict[str, object] = {}
        self.obstacles, self.obstacle_radius = np.zeros((0, 3)), 0.0
        self.gaps: list[tuple[np.ndarray, np.ndarray, str]] = []

    def add_spheres(
        self,
        centres,
        radii,
        colour,
        label: str | None = None,
        hit=None,
        hit_colour=HIT_COLOUR,
        obstacle: bool = False,
    ) -> None:
        """Spheres at ``centres`` (k, 3) [m] with radii (k,) or one radius [m], one colour;
        ``label`` names them in the legend. ``hit`` (k,) bool marks spheres in collision: they
        get ``hit_colour`` and the legend an entry ``HIT_LABEL``. ``obstacle`` spheres lie
        under the arm's in orthographic views (``render_projection``)."""
        centres = np.asarray(centres, dtype=float).reshape(-1, 3)
        self.centres.append(centres)
        self.radii.append(np.broadcast_to(np.asarray(radii, dtype=float), len(centres)))
        hit = np.zeros(len(centres), bool) if hit is None else np.asarray(hit, bool).reshape(-1)
        if len(hit) != len(centres):
            raise ValueError(f"hit must hold one flag per sphere ({len(centres)}), got {len(hit)}")
        self.colours.append([hit_colour if h else colour for h in hit])
        self.layers.append(np.where(hit, 1, 0) if obstacle else np.full(len(hit), 2))
        if label is not None and len(centres):
            self.legend.setdefault(label, colour)
        if hit.any():
            self.legend.setdefault(HIT_LABEL, HIT_COLOUR)

    def add_link_spheres(self, params, link_centres: dict, hit: dict | None = None) -> None:
        """Each link's spheres (dict link -> (k, 3) centres [m]) in the link's colour and radius
        (``params.ur_links_color``, ``params.sphere_radius``); ``hit`` (dict link -> (k,) bool)
        marks those in collision (``add_spheres``)."""
        hit = hit or {}
        for link, centres in link_centres.items():
            colour = params.ur_links_color.get(link, "gray")
            radius = params.sphere_radius[link]
            self.add_spheres(centres, radius, colour, link_label(link), hit.get(link))

    def add_obstacles(self, env, hit=None) -> None:
        """The obstacle spheres of ``env`` (``obstacles`` (M, 3), ``radius``, metres),
        translucent (``OBSTACLE_ALPHA``); ``hit`` (M,) bool marks those in collision."""
        self.obstacles = np.asarray(env.obstacles, dtype=float).reshape(-1, 3)
        self.obstacle_radius = float(env.radius)
        colour = to_rgba(OBSTACLE_COLOUR, OBSTACLE_ALPHA)
        hit_colour = to_rgba(HIT_COLOUR, HIT_OBSTACLE_ALPHA)
        self.add_spheres(
            self.obstacles, env.radius, colour, "obstacle", hit, hit_colour, obstacle=True
        )

    def add_gap(self, a, b, label: str) -> None:
        """A gap to mark, from point ``a`` (3,) to ``b`` (3,) [m], labelled ``label``."""
        self.gaps.append((np.asarray(a, dtype=float), np.asarray(b, dtype=float), label))

    def add_line(self, points) -> None:
        """A polyline through ``points`` (k, 3), metres."""
        self.lines.append(np.asarray(points, dtype=float).reshape(-1, 3))

    def clear(self) -> None:
        """Forget everything added."""
        self.__init__()


def arm_scene(transform, env, conf, contacts: dict | None = None) -> Scene:
    """The scene of the arm at ``conf`` (6,) [rad] among the obstacles of ``env``.

    ``contacts`` (``threeD.contacts.sphere_contacts`` of ``conf``) marks the spheres in
    collision and, when the arm clears the obstacles, their least gap (``Scene.add_gap``).
    """
    q, single = as_conf_batch(conf)
    if not single:
        raise ValueError(f"conf must have shape (6,), got {np.shape(conf)}")
    scene = Scene()
    arm_hit, obstacle_hit = None, None
    if contacts is not None:
        arm_hit = {link: contacts["arm"][sl] for link, sl in transform.link_slices.items()}
        obstacle_hit = contacts["obstacles"]
    scene.add_obstacles(env, obstacle_hit)
    scene.add_link_spheres(transform.ur, transform.conf2sphere_coords(q[0]), arm_hit)
    if contacts is not None and contacts["gap_m"] is not None and contacts["gap_m"] > 0:
        i, j = contacts["gap_spheres"]
        centre, radius = transform.sphere_centres(q[0])[i], transform.sphere_radii[i]
        obstacle = scene.obstacles[j]
        u = (obstacle - centre) / np.linalg.norm(obstacle - centre)
        link = next(k for k, sl in transform.link_slices.items() if sl.start <= i < sl.stop)
        scene.add_gap(
            centre + radius * u,
            obstacle - scene.obstacle_radius * u,
            f"least gap {contacts['gap_m']:.3f} m ({link_label(link)})",
        )
    return scene


def scene_limits(scene: Scene, margin: float = 0.06, least: float = 0.5) -> tuple:
    """Drawing limits [m] that hold every sphere of ``scene`` and the floor: a square in x, y
    (so the top view keeps its scale) at least ``least`` wide, z from the floor, with
    ``margin`` around; never beyond ``BOUNDS``, the arm's reach with room to spare."""
    centres = np.concatenate([np.zeros((0, 3)), *scene.centres])
    if not len(centres):
        return LIMITS
    radii = np.concatenate([np.zeros(0), *scene.radii])[:, None]
    lo, hi = (centres - radii).min(axis=0) - margin, (centres + radii).max(axis=0) + margin
    half = max(least, hi[0] - lo[0], hi[1] - lo[1]) / 2
    out = []
    for k in (0, 1):
        mid = (lo[k] + hi[k]) / 2
        out.append((max(mid - half, BOUNDS[k][0]), min(mid + half, BOUNDS[k][1])))
    out.append((0.0, float(min(max(hi[2], least), BOUNDS[2][1]))))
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


def add_legend(
    fig,
    legend: dict,
    rows: int = 1,
    fontsize: float = LABEL_SIZE,
    columns: int | None = None,
    **where,
) -> None:
    """A legend of colour patches (``Scene.legend``: label -> colour, ``HIT_LABEL`` last) along
    the figure's foot in ``rows`` rows (or in ``columns`` columns), in ``fontsize`` points;
    ``where`` (``loc``, ``bbox_to_anchor``, spacings) places it elsewhere or packs it."""
    if not legend:
        return
    last = {HIT_LABEL: legend[HIT_LABEL]} if HIT_LABEL in legend else {}
    legend = {**{k: c for k, c in legend.items() if k != HIT_LABEL}, **last}
    handles = [Patch(facecolor=c, edgecolor="0.3", label=name) for name, c in legend.items()]
    fig.legend(
        handles=handles,
        ncol=columns or -(-len(handles) // rows),
        fontsize=fontsize,
        frameon=False,
        **{"handlelength": 1.2, "columnspacing": 1.2, "loc": "lower center", **where},
    )


# Orthographic views: the two coordinates drawn, the depth coordinate and the side the viewer
# is on (+1: looking from large depth values towards small ones).
PLANES = {
    "top": ((0, 1), 2, +1, "seen from above"),
    "along y": ((0, 2), 1, -1, "seen along +y"),
    "along x": ((1, 2), 0, +1, "seen along -x"),
}
AXIS_NAMES = ("x [m]", "y [m]", "z [m]")


def projection_plane(scene: Scene) -> str:
    """The orthographic view (a key of ``PLANES``) that best shows ``scene``.

    Preferred: along a wall (obstacles whose extent in x or y is at most one sphere wide),
    where the gap between the arm and the wall shows, else from above. When the scene marks a
    gap (``Scene.gaps``), the view must show it nearly at full length: the first preferred
    view whose depth axis is within 0.2 (direction cosine) of square to the gap, else the view
    most square to it.
    """
    order = ["top", "along y", "along x"]
    obstacles = scene.obstacles
    if len(obstacles):
        extent = np.ptp(obstacles[:, :2], axis=0)
        if extent.min() <= 2 * scene.obstacle_radius:
            wall = "along y" if extent[0] <= extent[1] else "along x"
            order = [wall, *(plane for plane in order if plane != wall)]
    if not scene.gaps:
        return order[0]
    a, b, _ = scene.gaps[0]
    direction = (b - a) / max(np.linalg.norm(b - a), 1e-12)
    slant = {plane: abs(direction[PLANES[plane][1]]) for plane in order}
    return next((p for p in order if slant[p] <= 0.2), min(order, key=slant.get))


def render_projection(ax, scene: Scene, plane: str, limits=LIMITS, title: str | None = None):
    """Draw ``scene`` on the 2-D axes ``ax`` as seen orthographically (``PLANES[plane]``):
    each sphere a disc, the nearer drawn over the farther, except that obstacles lie under the
    arm and those in collision over the other obstacles; the floor (in side views) as a band
    under z = 0; the polylines of ``scene.lines``; each of ``scene.gaps`` as a ``GAP_COLOUR``
    segment (its label is the caller's to place). ``limits`` are the scene's ((x0, x1), (y0, y1),
    (z0, z1)) [m]; the axes have equal scale."""
    if plane not in PLANES:
        raise ValueError(f"plane must be one of {sorted(PLANES)}, got {plane!r}")
    (u, v), depth, side, name = PLANES[plane]
    centres = np.concatenate([np.zeros((0, 3)), *scene.centres])
    radii = np.concatenate([np.zeros(0), *scene.radii])
    colours = [to_rgba(c) for group in scene.colours for c in group]
    # Far first, but obstacles (translucent, stacked many deep along a wall) under the arm and
    # those in collision over the others, so that the arm and the contacts show.
    layers = np.concatenate([np.zeros(0, int), *scene.layers])
    order = np.lexsort((side * centres[:, depth], layers))
    discs = [Circle((centres[k, u], centres[k, v]), radii[k]) for k in order]
    faces = np.array([colours[k] for k in order]).reshape(-1, 4)
    edges = faces.copy()
    edges[:, :3] *= 0.6
    edges[:, 3] = np.maximum(edges[:, 3], 0.6)
    ax.add_collection(PatchCollection(discs, facecolors=faces, edgecolors=edges, linewidths=0.4))
    low = limits[v][0]
    if v == 2:  # a side view: the floor, a band under z = 0 (and what lies on it shows)
        low = limits[2][0] - 0.08
        ax.axhspan(low, 0.0, color=FLOOR_COLOUR, zorder=0)
    for line in scene.lines:
        ax.plot(line[:, u], line[:, v], "-o", color=LINE_COLOUR, lw=1.5, ms=2.5, zorder=4)
    for a, b, _ in scene.gaps:
        ax.plot([a[u], b[u]], [a[v], b[v]], "-", color=GAP_COLOUR, lw=2.2, zorder=5)
        ax.plot([a[u], b[u]], [a[v], b[v]], "o", color=GAP_COLOUR, ms=3.5, zorder=5)
    ax.set_xlim(*limits[u])
    ax.set_ylim(low, limits[v][1])
    ax.set_aspect("equal")
    ax.set_xlabel(AXIS_NAMES[u])
    ax.set_ylabel(AXIS_NAMES[v])
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
    ax.set_title(title or name)
