"""UR5e_PARAMS: the UR5e's kinematic table, sphere model, limits and colours (the course's fields).

Lengths are in metres and angles in radians. ``threeD.kinematics`` re-exports everything here, so
``from threeD.kinematics import UR5e_PARAMS`` is the usual import.
"""

from __future__ import annotations

import math

import numpy as np

from twoD import checks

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

# Weights w of the configuration distance sqrt(sum_i w_i (q1_i - q2_i)^2), base joint first.
COST_WEIGHTS = (0.4, 0.3, 0.2, 0.1, 0.07, 0.05)

DEFAULT_TOOL_LENGTH = 0.135  # metres, a gripper
# Most spheres on one segment (the model has 3 to 10; a 1 m tool at inflation 1 needs 26).
MAX_SEGMENT_SPHERES = 1000
AXES = {"x": 0, "y": 1, "z": 2}
# The fields a parameters object must carry to describe the arm (the course's names).
REQUIRED_FIELDS = ("ur_DH", "ur_geometry", "ur_links", "sphere_radius")


def sphere_count(length: float, radius: float) -> int:
    """Number of equal spheres covering a segment: max(ceil(|length / radius|) + 1, 3).

    Evaluated in plain floating point, exactly as the course's code does, so that every sphere
    model agrees with the course's, centre for centre.
    """
    return max(int(math.ceil(abs(length / radius))) + 1, 3)


def segment_spheres(offset, axis: str, radius: float) -> np.ndarray:
    """Sphere centres of one segment in its link's frame, shape (n, 3), metres.

    The segment runs from the frame origin along ``axis`` to ``offset`` (3,): the n =
    ``sphere_count(offset[axis], radius)`` centres are ``np.linspace(0, offset[axis], n)`` on
    that axis, the other two coordinates held at the offset's values.
    """
    offset = np.asarray(offset, dtype=float)
    k = AXES[axis]
    n = sphere_count(offset[k], radius)
    centres = np.tile(offset, (n, 1))
    centres[:, k] = np.linspace(0, offset[k], n)
    return centres


def _positive(value, name: str) -> float:
    return checks.positive(value, name, "a positive finite number")


# The largest inflation factor: spheres 100 times the links' minimum radii are metres wide, far
# past any model of the arm (the model collides with itself everywhere from about 1.8 on).
MAX_INFLATION = 100.0


class UR5e_PARAMS:
    """Geometry of the UR5e and its sphere model.

    Parameters
    ----------
    inflation_factor : float
        Sphere radius used = minimum radius x inflation_factor; in (0, ``MAX_INFLATION``]
        (default 1.0).
    tool_lenght, tool_length : float, optional
        Length of the tool along the wrist_3 z axis, metres (default 0.135, a gripper). The
        first spelling is the course's; ``tool_length``, when given, is used instead (giving
        both with different values is a ValueError).

    Attributes
    ----------
    ur_DH : list of 6 lists [alpha_{i-1} [rad], a_{i-1} [m], d_i [m], theta offset [rad]]
        Modified DH rows, one per joint (``ur_dh`` is the same table as a (6, 4) array).
    ur_dim : int
        6 joints.
    ur_links : list of str
        Link names, base to tool.
    ur_geometry : list of [str, ndarray (3,), str]
        The 11 segments covered by spheres: link, end point in the link frame [m] and the axis
        ('x', 'y' or 'z') the segment runs along from the frame origin.
    min_sphere_radius, sphere_radius : dict str -> float
        Minimum and used sphere radius per link, metres.
    ur_links_color : dict str -> str
        Matplotlib colour of each link in drawings (also of base_link and base_link_inertia).
    mechamical_limits : dict str -> [float, float]
        [low, high] of each link's joint, radians (the course's spelling; ``mechanical_limits``
        is the same dict and ``joint_limits`` the same numbers as a (6, 2) array).
    inflation_factor, tool_length : float
        As given (``tool_lenght`` is the same number). The tool length is read only: the sphere
        model (``ur_geometry``) and every ``Transform`` made from these parameters are built
        from it, so a new length means new parameters, ``UR5e_PARAMS(tool_lenght=...)``.
    """

    ur_dim = 6

    def __init__(
        self,
        inflation_factor: float = 1.0,
        tool_lenght: float = DEFAULT_TOOL_LENGTH,
        tool_length: float | None = None,
    ):
        if tool_length is not None and tool_lenght not in (DEFAULT_TOOL_LENGTH, tool_length):
            raise ValueError(
                "give the tool length once, as tool_lenght or as tool_length, not both "
                f"(got {checks.shown(tool_lenght)} and {checks.shown(tool_length)})"
            )
        tool = tool_lenght if tool_length is None else tool_length
        self.inflation_factor = checks.number(
            inflation_factor,
            "inflation_factor",
            f"a number in (0, {MAX_INFLATION:g}]",
            lambda f: 0 < f <= MAX_INFLATION,
        )
        self._tool_length = _positive(tool, "tool_length")
        half_pi = np.pi / 2
        self.ur_DH = [
            [0.0, 0.0, 0.1625, 0.0],
            [half_pi, 0.0, 0.0, 0.0],
            [0.0, -0.425, 0.0, 0.0],
            [0.0, -0.3922, 0.133, 0.0],
            [half_pi, 0.0, 0.0997, 0.0],
            [-half_pi, 0.0, 0.0996, 0.0],
        ]
        self.ur_links = list(LINKS)
        self.ur_geometry = [
            ["shoulder_link", np.array([0.0, 0.0, -0.1625]), "z"],
            ["upper_arm_link", np.array([-0.425, 0.0, 0.135]), "x"],
            ["upper_arm_link", np.array([0.0, 0.0, 0.135]), "z"],
            ["forearm_link", np.array([0.0, 0.0, 0.135]), "z"],
            ["forearm_link", np.array([-0.392, 0.0, 0.015]), "x"],
            ["wrist_1_link", np.array([0.0, 0.0, -0.109]), "z"],
            ["wrist_1_link", np.array([0.0, -0.11, 0.0]), "y"],
            ["wrist_1_link", np.array([0.0, 0.05, 0.0]), "y"],
            ["wrist_2_link", np.array([0.0, 0.0825, 0.0]), "y"],
            ["wrist_2_link", np.array([0.0, -0.05, 0.0]), "y"],
            ["wrist_3_link", np.array([0.0, 0.0, self.tool_length]), "z"],
        ]
        self.ur_links_color = {
            "base_link": "silver",
            "base_link_inertia": "silver",
            "shoulder_link": "gray",
            "upper_arm_link": "yellow",
            "forearm_link": "green",
            "wrist_1_link": "purple",
            "wrist_2_link": "black",
            "wrist_3_link": "blue",
        }
        self.mechamical_limits = {link: [-np.pi, np.pi] for link in self.ur_links}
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
        self.check_sphere_counts()

    def check_sphere_counts(self) -> None:
        """ValueError when a segment would get more than ``MAX_SEGMENT_SPHERES`` spheres (a
        tool metres long, or a tiny inflation factor: more spheres than any use needs, and
        work and memory without bound)."""
        for link, offset, axis in self.ur_geometry:
            length, radius = float(offset[AXES[axis]]), self.sphere_radius[link]
            count = abs(length / radius)
            if not count <= MAX_SEGMENT_SPHERES:
                raise ValueError(
                    f"{link}'s segment of {abs(length):g} m with spheres of radius {radius:g} m "
                    f"would need about {count:,.0f} spheres; at most {MAX_SEGMENT_SPHERES:,} "
                    "(check tool_length and inflation_factor)"
                )

    # --- the same numbers under the other names ---------------------------------------------------

    @property
    def tool_length(self) -> float:
        """Length of the tool along the wrist_3 z axis, metres (read only)."""
        return self._tool_length

    @tool_length.setter
    def tool_length(self, value) -> None:
        _fixed_tool(value)

    @property
    def tool_lenght(self) -> float:
        """``tool_length`` under the course's spelling, metres (read only)."""
        return self._tool_length

    @tool_lenght.setter
    def tool_lenght(self, value) -> None:
        _fixed_tool(value)

    @property
    def mechanical_limits(self) -> dict:
        """``mechamical_limits`` (the same dict) under the spelling of the spec's 5.2.1."""
        return self.mechamical_limits

    @mechanical_limits.setter
    def mechanical_limits(self, value: dict) -> None:
        self.mechamical_limits = value

    @property
    def ur_dh(self) -> np.ndarray:
        """``ur_DH`` as a (6, 4) float array: rows (alpha_{i-1}, a_{i-1}, d_i, theta offset)."""
        return np.array(self.ur_DH, dtype=float)

    @property
    def joint_limits(self) -> np.ndarray:
        """``mechamical_limits`` as a (6, 2) array of [low, high] per joint, links in order."""
        return np.array([self.mechamical_limits[link] for link in self.ur_links], dtype=float)

    def local_sphere_segments(self, link: str) -> list[np.ndarray]:
        """Sphere centres of each segment of ``link`` in the link's own frame.

        Returns
        -------
        list of ndarray, each shape (n, 3)
            One array per segment of ``ur_geometry`` (in its order), metres, link frame
            (``segment_spheres``).
        """
        radius = self.sphere_radius[link]
        return [
            segment_spheres(o, axis, radius) for name, o, axis in self.ur_geometry if name == link
        ]

    # --- parameters made elsewhere ----------------------------------------------------------------

    @classmethod
    def from_fields(cls, params) -> UR5e_PARAMS:
        """Our parameters from any object carrying the course's fields (or ``params`` itself).

        A parameters object of the course's own kinematics module is a different class with the
        same fields; its ``ur_DH``, ``ur_geometry``, ``ur_links`` and ``sphere_radius`` are copied
        (and checked), and ``min_sphere_radius``, ``mechamical_limits`` (or
        ``mechanical_limits``), ``ur_links_color``, ``inflation_factor`` and the tool length
        are taken when present, else ours.

        Raises
        ------
        ValueError
            If a required field is missing or does not describe the six UR5e links.
        """
        if isinstance(params, cls):
            return params
        missing = [name for name in REQUIRED_FIELDS if not hasattr(params, name)]
        if missing:
            raise ValueError(
                f"ur_params must be UR5e_PARAMS or carry its fields {list(REQUIRED_FIELDS)}; "
                f"{type(params).__name__} lacks {missing}"
            )
        tool = getattr(params, "tool_length", getattr(params, "tool_lenght", DEFAULT_TOOL_LENGTH))
        out = cls(getattr(params, "inflation_factor", 1.0), tool_length=tool)
        links = [str(link) for link in params.ur_links]
        if links != list(LINKS):
            raise ValueError(f"ur_params.ur_links must be {list(LINKS)}, got {links}")
        dh = np.asarray(params.ur_DH, dtype=float)
        if dh.shape != (6, 4) or not np.all(np.isfinite(dh)):
            raise ValueError(f"ur_params.ur_DH must be 6 finite rows of 4, got shape {dh.shape}")
        out.ur_DH = dh.tolist()
        out.ur_geometry = [_segment(entry) for entry in params.ur_geometry]
        out.sphere_radius = {link: _positive(params.sphere_radius[link], link) for link in links}
        for link in links:
            if not any(name == link for name, _, _ in out.ur_geometry):
                raise ValueError(f"ur_params.ur_geometry has no segment of {link}")
        out.min_sphere_radius = dict(getattr(params, "min_sphere_radius", out.min_sphere_radius))
        limits = getattr(params, "mechamical_limits", getattr(params, "mechanical_limits", None))
        if limits is not None:
            out.mechamical_limits = {link: [float(v) for v in limits[link]] for link in links}
        out.ur_links_color.update(getattr(params, "ur_links_color", {}))
        out.check_sphere_counts()
        return out


def _fixed_tool(value) -> None:
    """Refuse to change a tool length: the sphere model was built from it."""
    raise AttributeError(
        f"the tool length is fixed when the parameters are made (their sphere model is built "
        f"from it), so it cannot become {checks.shown(value)}; make new parameters, "
        "UR5e_PARAMS(tool_lenght=...)"
    )


def _segment(entry) -> list:
    """One ``ur_geometry`` entry [link, offset (3,), axis], checked and copied."""
    try:
        link, offset, axis = entry
        offset = np.asarray(offset, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise ValueError(
            f"ur_geometry entries must be [link, offset (3,), axis], got {entry!r}"
        ) from None
    if link not in LINKS or axis not in AXES or not np.all(np.isfinite(offset)):
        raise ValueError(f"ur_geometry entry must name a UR5e link and an axis x/y/z: {entry!r}")
    if offset[AXES[axis]] == 0:
        raise ValueError(f"ur_geometry segment {entry!r} has zero length along its axis")
    return [str(link), offset, str(axis)]
