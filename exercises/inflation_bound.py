"""When the inflated sphere model cannot miss a collision of the factor-1 model (spec 5.2.5).

Every link of the UR5e model is a chain of straight segments; a segment of length L carries
m = max(ceil(L / R) + 1, 3) spheres of radius R = f rho (rho the link's minimum radius, f the
inflation factor), centres evenly spaced from one end to the other, so the spacing is
h = L / (m - 1) <= R and both models have centres at the two ends of every segment.

Lemma (the capsule). The union of the coarse spheres (radius R, spacing h <= R) contains every
point within t = sqrt(R^2 - (h / 2)^2) of its segment. A point at axial position s in the segment
and distance delta <= t from it has a centre within h / 2 along the axis, so its distance to that
centre is at most sqrt((h / 2)^2 + delta^2) <= R; a point beyond an end is at most t from that end,
which is a centre. Since h <= R, t >= sqrt(R^2 - R^2 / 4) = (sqrt(3) / 2) R.

Theorem. If f >= 2 / sqrt(3) (about 1.1547), every sphere of the factor-1 model lies inside the
union of the inflated model's spheres of the same segment: its centre lies on the segment and its
radius rho is at most (sqrt(3) / 2) f rho <= t. (Strictly inside: a point less than rho from the
fine centre is less than t from the segment, hence less than R from a coarse centre.) So a
collision of the factor-1 model, two open balls of different bodies meeting (or a ball reaching
below the floor), is one of the inflated model too: the point where they meet lies in an open
coarse ball of each body (obstacle spheres are not inflated), and the checked link pairs and the
floor rule are the same. No false negatives are possible at factors 1.2, ..., 1.8.

Below 2 / sqrt(3) the lemma gives nothing and containment can fail: at factor 1.1 the upper arm's
x segment (L = 0.425 m) gets 9 spheres 0.0531 m apart instead of 10, and a fine sphere centred
between two coarse ones pokes out of their union (by about 1.7 mm, ``cover_analysis``).
``containment`` decides containment exactly: coarse and fine spheres of a segment are coaxial
balls, the union's cross-section at axial position s is the disk of its nearest centre c, and
rho^2 - (s - s0)^2 <= R^2 - (s - c)^2 is linear in s on each such piece, so checking the ends of
the pieces decides it; the escape depth (metres) is measured on a grid of s. Lengths are metres.
"""

from __future__ import annotations

import math

import numpy as np

F_MIN = 2.0 / math.sqrt(3.0)  # the smallest factor of the theorem
GRID = 801  # points of s per fine sphere at which the escape depth is measured


def segment_axis(centres: np.ndarray) -> np.ndarray:
    """Axial positions (k,) [m] of a segment's sphere centres (k, 3), from its first centre."""
    centres = np.asarray(centres, dtype=float)
    return np.linalg.norm(centres - centres[0], axis=1)


def capsule_radius(radius: float, spacing: float) -> float:
    """t = sqrt(R^2 - (h / 2)^2) [m] of the lemma: the union of spheres of radius ``radius``
    [m] spaced ``spacing`` [m] apart contains every point this close to their segment."""
    return math.sqrt(max(radius**2 - (spacing / 2) ** 2, 0.0))


def _pieces(coarse: np.ndarray) -> np.ndarray:
    """Borders (k + 1,) of the axial pieces on which each coarse centre is the nearest."""
    return np.concatenate([[-np.inf], (coarse[1:] + coarse[:-1]) / 2, [np.inf]])


def containment(fine: np.ndarray, rho: float, coarse: np.ndarray, radius: float) -> tuple:
    """Whether every fine sphere lies in the union of the coarse spheres, and by how much not.

    Parameters
    ----------
    fine, coarse : ndarray (k,), (j,)
        Axial positions [m] of the fine and the coarse centres on one segment (``segment_axis``).
    rho, radius : float
        Radius [m] of the fine and of the coarse spheres.

    Returns
    -------
    contained : bool
        Every fine sphere is inside the coarse union (exact, up to 1e-12 m^2 of rounding).
    escape : float
        The largest radial shortfall max_s (r_fine(s) - r_union(s)) over the fine spheres [m],
        on ``GRID`` axial points each; <= 0 when contained.
    """
    fine, coarse = np.asarray(fine, dtype=float), np.asarray(coarse, dtype=float)
    borders = _pieces(coarse)
    contained = True
    for s0 in fine:
        lo, hi = np.maximum(borders[:-1], s0 - rho), np.minimum(borders[1:], s0 + rho)
        keep = lo <= hi
        c, ends = coarse[keep], np.stack([lo[keep], hi[keep]])
        # rho^2 - (s - s0)^2 <= R^2 - (s - c)^2  <=>  (s0 - c)(2 s - c - s0) <= R^2 - rho^2.
        lhs = (s0 - c) * (2 * ends - c - s0)
        if np.any(lhs > radius**2 - rho**2 + 1e-12):
            contained = False
    s = fine[:, None] + np.linspace(-rho, rho, GRID)[None, :]
    r_fine = np.sqrt(np.maximum(rho**2 - (s - fine[:, None]) ** 2, 0.0))
    gap = np.abs(s[..., None] - coarse[None, None, :]).min(axis=2)
    r_union = np.sqrt(np.maximum(radius**2 - gap**2, 0.0))
    return contained, float((r_fine - r_union).max())


def model_segments(factor: float, tool_length: float) -> list[dict]:
    """The segments of the UR5e model at ``factor``: link, length, radius, spheres, spacing [m]
    and the axial positions of the centres, in the order of ``UR5e_PARAMS.ur_geometry``."""
    from threeD.kinematics import UR5e_PARAMS

    params = UR5e_PARAMS(inflation_factor=factor, tool_length=tool_length)
    out = []
    for link in params.ur_links:
        for centres in params.local_sphere_segments(link):
            axis = segment_axis(centres)
            out.append(
                {
                    "link": link,
                    "length_m": float(axis[-1]),
                    "radius_m": float(params.sphere_radius[link]),
                    "spheres": len(axis),
                    "spacing_m": float(axis[-1] / (len(axis) - 1)),
                    "axis": axis,
                }
            )
    return out


def cover_analysis(factors, tool_length: float) -> dict:
    """Per factor (keys "1.1", ...): does the inflated model contain the factor-1 model?

    For each factor: ``theorem`` (f >= 2 / sqrt(3)), ``capsule_ratio_min`` (the least t / rho
    over the segments), ``contained`` (every fine sphere inside the coarse union, exact),
    ``escape_m`` (the largest shortfall, metres; <= 0 when contained) and the segment where it
    is largest (``worst_link``, ``worst_length_m``). Also ``f_min`` = 2 / sqrt(3) and the factors
    at which containment fails.
    """
    fine = model_segments(1.0, tool_length)
    per = {}
    for f in factors:
        if math.isclose(f, 1.0):
            continue
        coarse = model_segments(float(f), tool_length)
        rows = []
        for a, b in zip(fine, coarse, strict=True):
            inside, escape = containment(a["axis"], a["radius_m"], b["axis"], b["radius_m"])
            ratio = capsule_radius(b["radius_m"], b["spacing_m"]) / a["radius_m"]
            rows.append((escape, inside, ratio, b))
        worst = max(rows, key=lambda r: r[0])
        per[f"{f:.1f}"] = {
            "theorem": bool(f >= F_MIN),
            "capsule_ratio_min": min(r[2] for r in rows),
            "contained": all(r[1] for r in rows),
            "escape_m": worst[0],
            "worst_link": worst[3]["link"],
            "worst_length_m": worst[3]["length_m"],
            "worst_spheres": worst[3]["spheres"],
            "worst_spacing_m": worst[3]["spacing_m"],
        }
    return {
        "f_min": F_MIN,
        "per_factor": per,
        "not_contained": [float(f) for f, row in per.items() if not row["contained"]],
    }
