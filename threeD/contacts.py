"""Which spheres of one UR5e configuration collide, and how near the arm comes to obstacles.

The rules are those of the checker, sphere by sphere (``threeD.collision.sphere_hits``, as in
``collision_report``), for the pictures that mark the colliding spheres and the least gap.
"""

from __future__ import annotations

import numpy as np

from threeD.collision import SphereCollisionChecker, sphere_hits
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
    centres, radius, self_hits, floor, obstacle_hits = sphere_hits(transform, checker, pairs, q)
    arm = floor | obstacle_hits.any(axis=1)
    for link_a, link_b, hits in self_hits:
        arm[transform.link_slices[link_a]] |= hits.any(axis=1)
        arm[transform.link_slices[link_b]] |= hits.any(axis=0)
    out = {"arm": arm, "obstacles": obstacle_hits.any(axis=0), "gap_m": None, "gap_spheres": None}
    if len(checker.obstacles):
        gaps = (
            np.linalg.norm(centres[:, None] - checker.obstacles[None], axis=2)
            - radius[:, None]
            - checker.obstacle_radius
        )
        i, j = np.unravel_index(np.argmin(gaps), gaps.shape)
        out["gap_m"], out["gap_spheres"] = float(gaps[i, j]), [int(i), int(j)]
    return out
