"""Plain stand-ins for the course's own UR5e objects (not our classes), for the course-face tests.

The numbers are those of ur5e.md, written out here independently of the package.
"""

import math

import numpy as np

PI = math.pi
LINKS = [
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
]
DH = [
    [0, 0, 0.1625, 0],
    [PI / 2, 0, 0, 0],
    [0, -0.425, 0, 0],
    [0, -0.3922, 0.133, 0],
    [PI / 2, 0, 0.0997, 0],
    [-PI / 2, 0, 0.0996, 0],
]
GEOMETRY = [
    ("shoulder_link", (0, 0, -0.1625), "z"),
    ("upper_arm_link", (-0.425, 0, 0.135), "x"),
    ("upper_arm_link", (0, 0, 0.135), "z"),
    ("forearm_link", (0, 0, 0.135), "z"),
    ("forearm_link", (-0.392, 0, 0.015), "x"),
    ("wrist_1_link", (0, 0, -0.109), "z"),
    ("wrist_1_link", (0, -0.11, 0), "y"),
    ("wrist_1_link", (0, 0.05, 0), "y"),
    ("wrist_2_link", (0, 0.0825, 0), "y"),
    ("wrist_2_link", (0, -0.05, 0), "y"),
    ("wrist_3_link", (0, 0, 0.135), "z"),
]
MIN_RADIUS = dict(zip(LINKS, [0.06, 0.05, 0.05, 0.04, 0.04, 0.04], strict=True))
# The link pairs the facts' self-collision check tests (adjacent links are left out).
SELF_PAIRS = [
    ("shoulder_link", "forearm_link"),
    ("shoulder_link", "wrist_1_link"),
    ("shoulder_link", "wrist_2_link"),
    ("shoulder_link", "wrist_3_link"),
    ("upper_arm_link", "wrist_1_link"),
    ("upper_arm_link", "wrist_2_link"),
    ("upper_arm_link", "wrist_3_link"),
    ("forearm_link", "wrist_2_link"),
    ("forearm_link", "wrist_3_link"),
]
CONF1 = np.deg2rad([80, -72, 101, -120, -90, -10])
CONF2 = np.deg2rad([20, -90, 90, -90, -90, -10])
SELF_COLLIDING = np.array([0.0, -1.5708, 2.9, 0.6, 0.0, 0.0])  # forearm folded onto the shoulder


class CourseParams:
    """A parameters object as the course's own module makes it: its fields only."""

    def __init__(self, inflation_factor=1.0, limit=PI):
        self.ur_DH = [list(row) for row in DH]
        self.ur_dim = 6
        self.tool_lenght = 0.135
        self.inflation_factor = inflation_factor
        self.ur_geometry = [
            [name, np.array(end, dtype=float), axis] for name, end, axis in GEOMETRY
        ]
        self.ur_links = list(LINKS)
        self.ur_links_color = {"base_link": "white", "base_link_inertia": "white"}
        self.mechamical_limits = {link: [-limit, limit] for link in LINKS}
        self.min_sphere_radius = dict(MIN_RADIUS)
        self.sphere_radius = {k: v * inflation_factor for k, v in MIN_RADIUS.items()}


class CourseTransform:
    """The course's Transform: only ``ur`` matters to ours (the rest is the course's own)."""

    def __init__(self, ur_params):
        self.ur = ur_params
        self.frame_list = list(ur_params.ur_links)


def course_local_spheres(params):
    """link -> (k, 3) centres by the course's formula, plain floating point."""
    out = {link: [] for link in LINKS}
    for link, end, axis in params.ur_geometry:
        i = "xyz".index(axis)
        radius = params.sphere_radius[link]
        count = max(int(math.ceil(abs(end[i] / radius))) + 1, 3)
        for value in np.linspace(0, end[i], count):
            centre = np.array(end, dtype=float)
            centre[i] = value
            out[link].append(centre)
    return {link: np.array(c) for link, c in out.items()}
