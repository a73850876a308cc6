"""Which spheres of one UR5e configuration collide, and how near the arm comes to obstacles.

The rules are those of ``threeD.collision.collision_report`` (and so of the checker), applied
sphere by sphere, for the pictures that mark the colliding spheres and the least gap.
"""

from __future__ import annotations

import numpy as np

from threeD.collision import SphereCollisionChecker, spheres_overlap
from threeD.kinematics import Transform


def sphere_contacts(transform: Transform, checker: SphereCollisionChecker, pairs, q) -> dict:
    """The colliding spheres of configuration ``q`` and the arm's least gap to the obstacles.

    Parameters
    ----------
    transform : Transform
        The arm's spheres.
    checker : SphereCollisionChecker
        Supplies the obstacles (``obstacles``, ``obstacle_radius``).
    pairs : sequence of (str, str)
        The link pairs checked for self-collision.
    q : ndarray, shape (6,)
        Joint angles, radians.

    Returns
    -------
    dict
        ``arm``: (S,) bool, the arm's spheres (``Transform.sphere_centres`` order) that meet a
        sphere of the other link of a checked pair, the floor (links but the shoulder) or an
        obstacle sphere; ``obstacles``: (M,) bool, the obstacle spheres that meet an arm
        sphere; ``gap_m``: the least gap [m] between an arm sphere and an obstacle sphere
        (centre distance minus both radii; negative when they intersect), None without
        obstacles; ``gap_spheres``: [arm sphere, obstacle sphere] indices of that gap, or None.
    """
    centres = transform.sphere_centres(q)
    radius = transform.sphere_radii
    arm = np.zeros(len(centres), dtype=bool)
    for link_a, link_b in pairs:
        sa, sb = transform.link_slices[link_a], transform.link_slices[link_b]
        hits = spheres_overlap(
            centres[sa, None], radius[sa, None], centres[None, sb], radius[None, sb]
        )
        arm[sa] |= hits.any(axis=1)
        arm[sb] |= hits.any(axis=0)
    for link in transform.frame_list:
        if link != "shoulder_link":
            sl = transform.link_slices[link]
            arm[sl] |= centres[sl, 2] < radius[sl]
    obstacles = np.zeros(len(checker.obstacles), dtype=bool)
    out = {"arm": arm, "obstacles": obstacles, "gap_m": None, "gap_spheres": None}
    if len(checker.obstacles):
        hits = spheres_overlap(
            centres[:, None], radius[:, None], checker.obstacles[None], checker.obstacle_radius
        )
        arm |= hits.any(axis=1)
        obstacles |= hits.any(axis=0)
        gaps = (
            np.linalg.norm(centres[:, None] - checker.obstacles[None], axis=2)
            - radius[:, None]
            - checker.obstacle_radius
        )
        i, j = np.unravel_index(np.argmin(gaps), gaps.shape)
        out["gap_m"], out["gap_spheres"] = float(gaps[i, j]), [int(i), int(j)]
    return out
