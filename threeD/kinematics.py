"""UR5e geometry (UR5e_PARAMS) and base-frame link transforms and sphere centres (Transform).

Frames follow the modified Denavit-Hartenberg convention (Craig, *Introduction to Robotics*,
section 3.4): the transform from frame i-1 to frame i is Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i)
Tz(d_i). The base_link frame is the world frame (z up, floor at z = 0); lengths are in metres and
angles in radians.
"""

from __future__ import annotations

import math

import numpy as np

LINKS = (
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
)

# Pairs of links that can touch; adjacent links always meet at their joint and are not checked.
SELF_COLLISION_PAIRS = (
    ("shoulder_link", "forearm_link"),
    ("shoulder_link", "wrist_1_link"),
    ("shoulder_link", "wrist_2_link"),
    ("shoulder_link", "wrist_3_link"),
    ("upper_arm_link", "wrist_1_link"),
    ("upper_arm_link", "wrist_2_link"),
    ("upper_arm_link", "wrist_3_link"),
    ("forearm_link", "wrist_2_link"),
    ("forearm_link", "wrist_3_link"),
)

_AXIS = {"x": 0, "y": 1, "z": 2}


def as_conf_batch(conf, dof: int = 6, name: str = "conf") -> tuple[np.ndarray, bool]:
    """Check joint angles and return them as an (N, dof) float array.

    Parameters
    ----------
    conf : array_like, shape (dof,) or (N, dof)
        Joint angles in radians.

    Returns
    -------
    q : ndarray, shape (N, dof)
    single : bool
        True when ``conf`` was one configuration, so the caller can answer in kind.

    Raises
    ------
    ValueError
        If the shape is not (dof,) or (N, dof), or a value is not finite.
    """
    try:
        q = np.asarray(conf, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers of shape ({dof},) or (N, {dof})") from None
    single = q.ndim == 1
    if single:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != dof:
        raise ValueError(
            f"{name} must have shape ({dof},) or (N, {dof}), got shape {np.shape(conf)}"
        )
    if not np.all(np.isfinite(q)):
        bad = q[~np.isfinite(q)][0]
        raise ValueError(f"{name} must be finite joint angles in radians, got {bad}")
    return q, single


def sphere_count(length: float, radius: float) -> int:
    """Number of equal spheres covering a segment: max(ceil(|length| / radius) + 1, 3).

    The ratio is rounded to 9 decimals first so that an exact multiple is not pushed to the next
    integer by floating-point error.
    """
    return max(math.ceil(round(abs(length) / radius, 9)) + 1, 3)


class UR5e_PARAMS:
    """Geometry of the UR5e and its sphere model.

    Parameters
    ----------
    inflation_factor : float
        Sphere radius used = minimum radius x inflation_factor; must be positive (default 1.0).
    tool_length : float
        Length of the tool along the wrist_3 z axis, in metres (default 0.135, a gripper).

    Attributes
    ----------
    ur_links : tuple of str
        Link names, base to tool.
    ur_dh : ndarray, shape (6, 4)
        Modified DH rows (alpha_{i-1} [rad], a_{i-1} [m], d_i [m], theta offset [rad]).
    ur_geometry : dict str -> list of (ndarray (3,), str)
        Per link, the segments covered by spheres: end point in the link frame [m] and the axis
        the segment runs along from the frame origin.
    min_sphere_radius, sphere_radius : dict str -> float
        Minimum and used sphere radius per link, in metres.
    ur_links_color : dict str -> str
        Matplotlib colour of each link in drawings.
    mechanical_limits : ndarray, shape (6, 2)
        [low, high] of each joint, radians.
    self_collision_pairs : tuple of (str, str)
        The link pairs checked for self-collision.
    metric_weights : ndarray, shape (6,)
        Weights w of the configuration distance sqrt(sum_i w_i (q1_i - q2_i)^2).
    """

    def __init__(self, inflation_factor: float = 1.0, tool_length: float = 0.135):
        for name, value in (("inflation_factor", inflation_factor), ("tool_length", tool_length)):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"{name} must be a number, got {value!r}")
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be a positive finite number, got {value!r}")
        self.inflation_factor = float(inflation_factor)
        self.tool_length = float(tool_length)
        self.ur_links = LINKS
        half_pi = np.pi / 2
        self.ur_dh = np.array(
            [
                [0.0, 0.0, 0.1625, 0.0],
                [half_pi, 0.0, 0.0, 0.0],
                [0.0, -0.425, 0.0, 0.0],
                [0.0, -0.3922, 0.133, 0.0],
                [half_pi, 0.0, 0.0997, 0.0],
                [-half_pi, 0.0, 0.0996, 0.0],
            ]
        )
        segments = {
            "shoulder_link": [((0, 0, -0.1625), "z")],
            "upper_arm_link": [((-0.425, 0, 0.135), "x"), ((0, 0, 0.135), "z")],
            "forearm_link": [((0, 0, 0.135), "z"), ((-0.392, 0, 0.015), "x")],
            "wrist_1_link": [((0, 0, -0.109), "z"), ((0, -0.11, 0), "y"), ((0, 0.05, 0), "y")],
            "wrist_2_link": [((0, 0.0825, 0), "y"), ((0, -0.05, 0), "y")],
            "wrist_3_link": [((0, 0, self.tool_length), "z")],
        }
        self.ur_geometry = {
            link: [(np.array(end, dtype=float), axis) for end, axis in segs]
            for link, segs in segments.items()
        }
        self.min_sphere_radius = {
            "shoulder_link": 0.06,
            "upper_arm_link": 0.05,
            "forearm_link": 0.05,
            "wrist_1_link": 0.04,
            "wrist_2_link": 0.04,
            "wrist_3_link": 0.04,
        }
        self.sphere_radius = {
            link: r * self.inflation_factor for link, r in self.min_sphere_radius.items()
        }
        self.ur_links_color = {
            "shoulder_link": "gray",
            "upper_arm_link": "yellow",
            "forearm_link": "green",
            "wrist_1_link": "purple",
            "wrist_2_link": "black",
            "wrist_3_link": "blue",
        }
        self.mechanical_limits = np.tile([-np.pi, np.pi], (6, 1))
        self.self_collision_pairs = SELF_COLLISION_PAIRS
        self.metric_weights = np.array([0.4, 0.3, 0.2, 0.1, 0.07, 0.05])

    def local_sphere_segments(self, link: str) -> list[np.ndarray]:
        """Sphere centres of each segment of ``link`` in the link's own frame.

        Along a segment the centres are evenly spaced from 0 to the end point's coordinate on
        the segment's axis, the other two coordinates held at the end point's values.

        Returns
        -------
        list of ndarray, each shape (n, 3)
            One array per segment, metres, link frame.
        """
        radius = self.sphere_radius[link]
        out = []
        for end, axis in self.ur_geometry[link]:
            k = _AXIS[axis]
            n = sphere_count(end[k], radius)
            centres = np.tile(end, (n, 1))
            centres[:, k] = np.linspace(0.0, end[k], n)
            out.append(centres)
        return out

    def local_sphere_coords(self, link: str) -> np.ndarray:
        """All sphere centres of ``link`` in its own frame, shape (n_link, 3), metres."""
        return np.concatenate(self.local_sphere_segments(link))


def link_frames(q: np.ndarray, dh: np.ndarray) -> np.ndarray:
    """Base-frame axes and origin of every link frame, by the product of the DH transforms.

    The joint transform Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i), the matrix
    [[ct, -st, 0, a], [st ca, ct ca, -sa, -d sa], [st sa, ct sa, ca, d ca], [0, 0, 0, 1]],
    is applied as its four factors to the axes of the previous frame (each factor changes only
    two axes or the origin): the chain of matrix products written out for speed.

    Parameters
    ----------
    q : ndarray, shape (N, 6)
        Joint angles, radians.
    dh : ndarray, shape (6, 4)
        Rows (alpha_{i-1}, a_{i-1}, d_i, theta offset).

    Returns
    -------
    ndarray, shape (6, 4, 3, N)
        frames[i, :, :, n] = rows (x axis, y axis, z axis, origin) of link i's frame in the base
        frame for configuration n; axes are unit vectors, the origin in metres. Configurations
        are last so that every operation runs over contiguous memory.
    """
    n = len(q)
    frames = np.empty((len(dh), 4, 3, n))
    ex, ey, ez = np.zeros((3, n)), np.zeros((3, n)), np.zeros((3, n))
    ex[0] = ey[1] = ez[2] = 1.0
    origin = np.zeros((3, n))
    theta = (q + dh[:, 3]).T
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    for i, (alpha, a, d, _) in enumerate(dh):
        if a:
            origin = origin + a * ex
        ca, sa = math.cos(alpha), math.sin(alpha)
        if abs(ca) < 1e-12:  # alpha = +-pi/2, as in the UR5e table: a signed swap of axes
            ey, ez = (ez, -ey) if sa > 0 else (-ez, ey)
        elif alpha:
            ey, ez = ca * ey + sa * ez, ca * ez - sa * ey
        if d:
            origin = origin + d * ez
        c, s = cos_t[i], sin_t[i]
        ex, ey = c * ex + s * ey, c * ey - s * ex
        frames[i, 0], frames[i, 1], frames[i, 2], frames[i, 3] = ex, ey, ez, origin
    return frames


class Transform:
    """Base-frame transforms of the UR5e links and of the centres of their spheres.

    The spheres of one segment have centres start + k step, k = 0 .. n - 1, so each segment is
    carried as its start and step vectors and the centres follow by broadcasting.

    Parameters
    ----------
    ur_params : UR5e_PARAMS
        Geometry and sphere model.

    Attributes
    ----------
    local_centres : ndarray, shape (S, 3)
        Every sphere centre in its link's frame, links in order base to tool, metres.
    sphere_link : ndarray of int, shape (S,)
        Index into ``ur_params.ur_links`` of each sphere's link.
    sphere_radius : ndarray, shape (S,)
        Radius of each sphere, metres.
    sphere_segment, sphere_step : ndarray of int, shape (S,)
        Segment of each sphere and its position k along the segment.
    link_slices : dict str -> slice
        The rows of each link in the (S, ...) arrays.
    segment_link, segment_count : ndarray of int, shape (G,)
        Link index and number of spheres of each of the G segments.
    segment_radius : ndarray, shape (G,)
        Sphere radius of each segment, metres.
    segment_slices : list of slice
        The rows of each segment in the (S, ...) arrays.
    sphere_joint_reach : ndarray, shape (S, 6)
        Bound on each sphere centre's distance from each joint axis, metres (``_joint_reach``).
    """

    def __init__(self, ur_params: UR5e_PARAMS):
        self.ur_params = ur_params
        starts, steps, seg_link, seg_count, seg_radius = [], [], [], [], []
        self.link_slices, self.segment_slices = {}, []
        row = 0
        for i, link in enumerate(ur_params.ur_links):
            first = row
            for centres in ur_params.local_sphere_segments(link):
                starts.append(centres[0])
                steps.append((centres[-1] - centres[0]) / (len(centres) - 1))
                seg_link.append(i)
                seg_count.append(len(centres))
                seg_radius.append(ur_params.sphere_radius[link])
                self.segment_slices.append(slice(row, row + len(centres)))
                row += len(centres)
            self.link_slices[link] = slice(first, row)
        self.segment_start_local = np.array(starts)
        self.segment_step_local = np.array(steps)
        self.segment_link = np.array(seg_link)
        self.segment_count = np.array(seg_count)
        self.segment_radius = np.array(seg_radius)
        self.sphere_segment = np.repeat(np.arange(len(seg_count)), seg_count)
        self.sphere_step = np.concatenate([np.arange(n) for n in seg_count])
        self.sphere_link = self.segment_link[self.sphere_segment]
        self.sphere_radius = self.segment_radius[self.sphere_segment]
        self.local_centres = (
            self.segment_start_local[self.sphere_segment]
            + self.sphere_step[:, None] * self.segment_step_local[self.sphere_segment]
        )
        self.sphere_joint_reach = self._joint_reach()

    def _joint_reach(self) -> np.ndarray:
        """Bound rho[s, i] [m] on the distance of sphere centre s from joint i's axis.

        Turning joint i by dq moves the centre by at most rho[s, i] |dq|, whatever the other
        joints, so along a joint-space segment it moves at most sum_i rho[s, i] |dq_i|. For the
        sphere's own joint the distance to its z axis is exact; for an earlier joint i the
        distance to frame i's origin (on the axis) is at most the lengths of the frame offsets
        sqrt(a^2 + d^2) from frame i to the sphere's link plus the centre's local distance.
        Joints after the sphere's link do not move it (rho = 0).
        """
        dh = self.ur_params.ur_dh
        offset = np.hypot(dh[:, 1], dh[:, 2])  # |origin_j - origin_{j-1}|, metres
        reach = np.zeros((len(self.local_centres), len(dh)))
        for s, (link, local) in enumerate(zip(self.sphere_link, self.local_centres, strict=True)):
            reach[s, link] = math.hypot(local[0], local[1])
            for i in range(link):
                reach[s, i] = offset[i + 1 : link + 1].sum() + np.linalg.norm(local)
        return reach

    def link_transforms(self, conf) -> np.ndarray:
        """Base-frame pose of every link frame.

        Parameters
        ----------
        conf : array_like, shape (N, 6) or (6,)
            Joint angles, radians.

        Returns
        -------
        ndarray, shape (N, 6, 4, 4) (or (6, 4, 4) for one configuration)
            T[n, i] maps link i's frame to the base_link frame (rotation and origin in metres).
        """
        q, single = as_conf_batch(conf)
        frames = link_frames(q, self.ur_params.ur_dh)  # (6, 4, 3, N)
        out = np.zeros((len(q), 6, 4, 4))
        out[..., :3, :] = frames.transpose(3, 0, 2, 1)
        out[..., 3, 3] = 1.0
        return out[0] if single else out

    def get_trans_matrix(self, conf) -> dict[str, np.ndarray]:
        """Base-frame 4x4 transform of each link for one configuration ``conf`` (6,), radians."""
        q, _ = as_conf_batch(conf)
        if len(q) != 1:
            raise ValueError(f"conf must be one configuration of shape (6,), got {q.shape}")
        mats = self.link_transforms(q)[0]
        return {link: mats[i] for i, link in enumerate(self.ur_params.ur_links)}

    def segment_points(self, conf) -> tuple[np.ndarray, np.ndarray]:
        """Base-frame start and step of every sphere segment, configurations last.

        Parameters
        ----------
        conf : array_like, shape (N, 6)
            Joint angles, radians.

        Returns
        -------
        start, step : ndarray, shape (G, 3, N)
            Centre k of segment g in configuration n is start[g, :, n] + k step[g, :, n],
            metres, base_link frame.
        """
        q, _ = as_conf_batch(conf)
        frames = link_frames(q, self.ur_params.ur_dh)  # (6, 4, 3, N)
        n_seg = len(self.segment_link)
        start, step = np.empty((n_seg, 3, len(q))), np.empty((n_seg, 3, len(q)))
        for g, link in enumerate(self.segment_link):
            # Local coordinates weight the frame's axes; the segments are axis-aligned, so
            # only their few non-zero coordinates cost work (no matrix product needed).
            frame = frames[link]
            start[g] = frame[3]
            step[g] = 0.0
            for k in range(3):
                if self.segment_start_local[g, k]:
                    start[g] += self.segment_start_local[g, k] * frame[k]
                if self.segment_step_local[g, k]:
                    step[g] += self.segment_step_local[g, k] * frame[k]
        return start, step

    def sphere_centres(self, conf) -> np.ndarray:
        """Base-frame centres of all S spheres of the arm.

        Parameters
        ----------
        conf : array_like, shape (N, 6) or (6,)
            Joint angles, radians.

        Returns
        -------
        ndarray, shape (N, S, 3) (or (S, 3) for one configuration)
            Sphere centres in the base_link frame, metres, ordered as ``local_centres``;
            ``sphere_link`` and ``sphere_radius`` give each sphere's link and radius.
        """
        q, single = as_conf_batch(conf)
        start, step = self.segment_points(q)
        seg = self.sphere_segment
        out = start[seg] + self.sphere_step[:, None, None] * step[seg]  # (S, 3, N)
        out = out.transpose(2, 0, 1)
        return out[0] if single else out

    def conf2sphere_coords(self, conf) -> dict[str, np.ndarray]:
        """Base-frame sphere centres of each link for one configuration.

        Parameters
        ----------
        conf : array_like, shape (6,)
            Joint angles, radians.

        Returns
        -------
        dict str -> ndarray, shape (n_link, 3)
            Link name -> its sphere centres in the base_link frame, metres.
        """
        q, _ = as_conf_batch(conf)
        if len(q) != 1:
            raise ValueError(f"conf must be one configuration of shape (6,), got {q.shape}")
        centres = self.sphere_centres(q)[0]
        return {link: centres[sl] for link, sl in self.link_slices.items()}
