"""Base-frame link transforms and sphere centres of the UR5e (Transform); its parameters.

Frames follow the modified Denavit-Hartenberg convention (Craig, *Introduction to Robotics*,
section 3.4): the transform from frame i-1 to frame i is Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i)
Tz(d_i). The base_link frame is the world frame (z up, floor at z = 0); lengths are in metres and
angles in radians. ``UR5e_PARAMS`` lives in ``threeD.ur5e_params`` and is re-exported here.
"""

from __future__ import annotations

if not __package__:  # imported as a plain module from inside threeD/, as the course's templates do
    import _flat

    _flat.adopt(__name__)

import math
from collections.abc import Mapping

import numpy as np

from threeD.ur5e_params import (  # noqa: F401  (re-exported: the course imports them from here)
    COST_WEIGHTS,
    LINKS,
    SELF_COLLISION_PAIRS,
    UR5e_PARAMS,
)
from twoD import checks


def as_conf_batch(conf, dof: int = 6, name: str = "conf") -> tuple[np.ndarray, bool]:
    """Check joint angles and return them as an (N, dof) float array.

    Parameters
    ----------
    conf : array_like, shape (dof,), (dof, 1) or (N, dof)
        Joint angles in radians. A (dof, 1) column (an ``np.matrix`` column too, as the course's
        inverse kinematics returns its solutions) is one configuration.

    Returns
    -------
    q : ndarray, shape (N, dof)
    single : bool
        True when ``conf`` was one configuration, so the caller can answer in kind.

    Raises
    ------
    ValueError
        If the shape is not one of those, a value is not a number, or not finite
        (``twoD.checks.configurations``).
    """
    return checks.configurations(conf, dof, name)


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
    ur_params : UR5e_PARAMS or an object with its fields
        Geometry and sphere model; any object carrying ``ur_DH``, ``ur_geometry``, ``ur_links``
        and ``sphere_radius`` (such as the course's own parameters class) is turned into
        ``UR5e_PARAMS`` by ``UR5e_PARAMS.from_fields``.

    Attributes
    ----------
    ur, ur_params : UR5e_PARAMS
        The parameters (two names of one object: the course's and ours).
    frame_list : list of str
        The link names, the keys of ``get_trans_matrix``.
    sphere_radius : dict str -> float
        Sphere radius of each link, metres (``ur.sphere_radius``).
    robot_geometry : list of [str, ndarray (3,), str]
        ``ur.ur_geometry``.
    local_sphere_coords : dict str -> list of ndarray (4,)
        Each link's sphere centres in its own frame as homogeneous points [x, y, z, 1], metres.
    local_centres : ndarray, shape (S, 3)
        Every sphere centre in its link's frame, links in order base to tool, metres.
    sphere_link : ndarray of int, shape (S,)
        Index into ``ur.ur_links`` of each sphere's link.
    sphere_radii : ndarray, shape (S,)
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
        self.ur = ur = UR5e_PARAMS.from_fields(ur_params)
        self._dh = ur.ur_dh
        self.frame_list = list(ur.ur_links)
        self.sphere_radius = ur.sphere_radius
        self.robot_geometry = ur.ur_geometry
        starts, steps, seg_link, seg_count, seg_radius = [], [], [], [], []
        self.link_slices, self.segment_slices = {}, []
        row = 0
        for i, link in enumerate(ur.ur_links):
            first = row
            for centres in ur.local_sphere_segments(link):
                starts.append(centres[0])
                steps.append((centres[-1] - centres[0]) / (len(centres) - 1))
                seg_link.append(i)
                seg_count.append(len(centres))
                seg_radius.append(ur.sphere_radius[link])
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
        self.sphere_radii = self.segment_radius[self.sphere_segment]
        self.local_centres = (
            self.segment_start_local[self.sphere_segment]
            + self.sphere_step[:, None] * self.segment_step_local[self.sphere_segment]
        )
        # The course's points exactly (np.linspace per segment, joints repeated), homogeneous.
        self.local_sphere_coords = {
            link: [np.append(c, 1.0) for seg in ur.local_sphere_segments(link) for c in seg]
            for link in ur.ur_links
        }
        self.sphere_joint_reach = self._joint_reach()

    @property
    def ur_params(self) -> UR5e_PARAMS:
        """The parameters, ``ur`` under our name."""
        return self.ur

    @classmethod
    def of(cls, transform) -> Transform:
        """Our ``Transform`` for ``transform``: itself when it is ours, else built from fields.

        Accepted: a ``Transform``; any object with the course's Transform field ``ur`` (a
        parameters object), such as the course's own Transform; a parameters object itself.
        """
        if isinstance(transform, cls):
            return transform
        params = getattr(transform, "ur", getattr(transform, "ur_params", None))
        if params is None and hasattr(transform, "ur_DH"):
            params = transform
        if params is None:
            raise ValueError(
                "transform must be a Transform, an object with its field ur (the parameters) "
                f"or a parameters object, got {type(transform).__name__}"
            )
        return cls(params)

    def _joint_reach(self) -> np.ndarray:
        """Bound rho[s, i] [m] on the distance of sphere centre s from joint i's axis.

        Turning joint i by dq moves the centre by at most rho[s, i] |dq|, whatever the other
        joints, so along a joint-space segment it moves at most sum_i rho[s, i] |dq_i|. For the
        sphere's own joint the distance to its z axis is exact; for an earlier joint i the
        distance to frame i's origin (on the axis) is at most the lengths of the frame offsets
        sqrt(a^2 + d^2) from frame i to the sphere's link plus the centre's local distance.
        Joints after the sphere's link do not move it (rho = 0).
        """
        dh = self._dh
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
        frames = link_frames(q, self._dh)  # (6, 4, 3, N)
        out = np.zeros((len(q), 6, 4, 4))
        out[..., :3, :] = frames.transpose(3, 0, 2, 1)
        out[..., 3, 3] = 1.0
        return out[0] if single else out

    def get_trans_matrix(self, conf) -> dict[str, np.ndarray]:
        """Base-frame 4x4 transform of each link (keys ``frame_list``) for one configuration
        ``conf`` (6,) or (6, 1), radians."""
        q, _ = as_conf_batch(conf)
        if len(q) != 1:
            raise ValueError(f"conf must be one configuration of shape (6,), got {q.shape}")
        mats = self.link_transforms(q)[0]
        return {link: mats[i] for i, link in enumerate(self.frame_list)}

    def get_global_sphere_coords(self, trans_matrix) -> dict[str, np.ndarray]:
        """Base-frame sphere centres of each link from the links' poses.

        Parameters
        ----------
        trans_matrix : dict str -> array_like (4, 4)
            Link name -> its pose, as ``get_trans_matrix`` returns (an ``np.matrix`` will do).

        Returns
        -------
        dict str -> ndarray, shape (n_link, 3)
            Each link's ``local_sphere_coords`` mapped by that link's 4x4, metres.
        """
        if not isinstance(trans_matrix, Mapping) or set(self.frame_list) - set(trans_matrix):
            raise ValueError(
                f"trans_matrix must map every link of {self.frame_list} to its 4x4 pose, got "
                f"{type(trans_matrix).__name__}"
                + (
                    f" keys {sorted(map(str, trans_matrix))}"
                    if isinstance(trans_matrix, Mapping)
                    else ""
                )
            )
        out = {}
        for link in self.frame_list:
            try:
                pose = np.asarray(trans_matrix[link], dtype=float)
            except (TypeError, ValueError):
                pose = None
            if pose is None or pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
                raise ValueError(f"trans_matrix[{link!r}] must be a finite 4x4 pose")
            out[link] = (np.array(self.local_sphere_coords[link]) @ pose.T)[:, :3]
        return out

    def frames(self, conf) -> np.ndarray:
        """Base-frame axes and origin of every link frame: ``link_frames`` of configurations
        ``conf`` (N, 6) [rad], shape (6, 4, 3, N) (rows x, y, z axis, origin; metres)."""
        q, _ = as_conf_batch(conf)
        return link_frames(q, self._dh)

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
        return self.segment_points_of(self.frames(conf))

    def segment_points_of(self, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``segment_points`` from link frames (6, 4, 3, N) already computed (``frames``)."""
        n_seg, n = len(self.segment_link), frames.shape[3]
        start, step = np.empty((n_seg, 3, n)), np.empty((n_seg, 3, n))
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
            ``sphere_link`` and ``sphere_radii`` give each sphere's link and radius.
        """
        q, single = as_conf_batch(conf)
        start, step = self.segment_points(q)
        seg = self.sphere_segment
        out = start[seg] + self.sphere_step[:, None, None] * step[seg]  # (S, 3, N)
        out = out.transpose(2, 0, 1)
        return out[0] if single else out

    def conf2sphere_coords(self, conf) -> dict[str, np.ndarray]:
        """Base-frame sphere centres of each link for one configuration.

        The batched evaluation of ``get_global_sphere_coords(get_trans_matrix(conf))``.

        Parameters
        ----------
        conf : array_like, shape (6,) or (6, 1)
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
