"""The link pairs of the UR5e's self-collision check (spec 5.2.3) and why one is left out.

The six links have 15 pairs; 5 are adjacent (they meet at their joint), which leaves 10 that
could touch. The building blocks check 9 of them (``SELF_COLLISION_PAIRS``): wrist 1 - wrist 3
is left out. Of two links one link apart (links i and i + 2) the relative position depends on
the two joints between them only, so a grid over those two joints gives every relative pose;
``pair_gaps`` computes the smallest gap between their spheres (centre distance minus the sum of
the radii, metres) over that grid, at inflation factor f, with the model re-spaced at f.

For wrist 1 - wrist 3 the gap is the same in every pose (wrist 3's spheres lie on joint 6's axis,
and turning joint 5 carries them round that of wrist 1 at a fixed distance): 0.020 m at factor 1,
so the pair can never collide in the model, and checking it would be wasted work. The gap falls
as the radii grow, and from about factor 1.25 on it is negative in every pose: checked, the pair
would put every configuration in collision. Forearm - wrist 2 is checked; its largest gap turns
negative a little below factor 1.8, so from there on every configuration collides, which is what
the inflation study finds and why the factor-3 snapshot of 5.2.2(c) is in collision whatever it
shows. ``always_overlap_from`` finds such a factor: the least factor of a 0.1 grid from which the
largest gap over the poses is negative for every larger factor of the grid, refined on a 0.01
grid below it.
"""

from __future__ import annotations

import itertools

import numpy as np

from threeD.building_blocks import SELF_COLLISION_PAIRS
from threeD.kinematics import Transform, UR5e_PARAMS

TOOL_LENGTH = 0.135  # metres, the gripper
GRID = 73  # poses per joint (5 degree steps over [-pi, pi])
F_MAX = 3.0  # the largest factor examined: 5.2.2(c)'s


def links() -> list[str]:
    """The six links, base to tool."""
    return list(UR5e_PARAMS().ur_links)


def non_adjacent_pairs() -> list[tuple[str, str]]:
    """The 10 pairs of links that do not share a joint, base first."""
    names = links()
    return [(a, b) for (i, a), (j, b) in itertools.combinations(enumerate(names), 2) if j > i + 1]


def pair_gaps(link_a: str, link_b: str, factor: float = 1.0, grid: int = GRID) -> np.ndarray:
    """Smallest sphere gap [m] of two links one link apart in every pose of the joint grid.

    The two joints between the links (the joints of the link between them and of ``link_b``)
    run over ``grid`` values each in [-pi, pi]; the other joints are 0 (they move both links
    together). Returns (grid * grid,) gaps: centre distance minus the sum of the radii, least
    over the sphere pairs; negative means the spheres overlap.
    """
    names = links()
    i, j = names.index(link_a), names.index(link_b)
    if j != i + 2:
        raise ValueError(f"{link_a} and {link_b} are not one link apart")
    t = Transform(UR5e_PARAMS(inflation_factor=factor, tool_length=TOOL_LENGTH))
    values = np.linspace(-np.pi, np.pi, grid)
    a, b = np.meshgrid(values, values, indexing="ij")
    q = np.zeros((a.size, 6))
    q[:, i + 1], q[:, j] = a.ravel(), b.ravel()
    centres = t.sphere_centres(q)
    ca, cb = centres[:, t.link_slices[link_a]], centres[:, t.link_slices[link_b]]
    dist = np.linalg.norm(ca[:, :, None, :] - cb[:, None, :, :], axis=-1).min(axis=(1, 2))
    return dist - (t.sphere_radius[link_a] + t.sphere_radius[link_b])


def always_overlap_from(link_a: str, link_b: str, f_max: float = F_MAX) -> float | None:
    """The least inflation factor from which the two links' spheres overlap in every pose of
    the grid (largest gap < 0) at every larger factor up to ``f_max``; None if there is none."""
    coarse = np.round(np.arange(1.0, f_max + 1e-9, 0.1), 2)
    overlap = [pair_gaps(link_a, link_b, f).max() < 0 for f in coarse]
    if not overlap[-1]:
        return None
    k = len(overlap) - 1
    while k > 0 and overlap[k - 1]:
        k -= 1
    if k == 0:
        return float(coarse[0])
    found = float(coarse[k])
    for f in np.round(np.arange(coarse[k] - 0.01, coarse[k - 1], -0.01), 2):
        if pair_gaps(link_a, link_b, float(f)).max() >= 0:
            break
        found = float(f)
    return found


def analysis() -> dict:
    """What the writeup states of the pairs: the 10 non-adjacent pairs, the checked ones, those
    left out, and for each pair one link apart its gap range at factor 1 (metres, over the
    poses), whether it is checked and the factor from which it always overlaps."""
    checked = {tuple(p) for p in SELF_COLLISION_PAIRS}
    pairs = non_adjacent_pairs()
    names = links()
    apart = []
    for a, b in pairs:
        if names.index(b) != names.index(a) + 2:
            continue
        gaps = pair_gaps(a, b)
        apart.append(
            {
                "pair": [a, b],
                "checked": (a, b) in checked,
                "gap_min_m": float(gaps.min()),
                "gap_max_m": float(gaps.max()),
                "always_overlap_from": always_overlap_from(a, b),
            }
        )
    return {
        "non_adjacent": [list(p) for p in pairs],
        "checked": [list(p) for p in pairs if p in checked],
        "left_out": [list(p) for p in pairs if p not in checked],
        "one_link_apart": apart,
        "grid_poses": GRID * GRID,
        "f_max": F_MAX,
    }
