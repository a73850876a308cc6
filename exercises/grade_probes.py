"""Probe obstacles that tell which configurations a local planner checks, from its verdicts.

The course's ``local_planner(prev_conf, current_conf)`` answers only True or False, so the
configurations it checks cannot be counted through its interface. They can be found out: in an
empty environment, one small obstacle sphere is placed so that the tool tip's sphere grazes it
at exactly one fraction t of the motion (penetrating by ``DEPTH`` metres there, and only within
a window of about 1e-3 of the motion around t). A local planner that checks a configuration in
that window answers False, one that does not answers True.

The spec's rule checks m = max(minimum, ceil(d / resolution) + 1) configurations at the
fractions i / (m - 1). Probes at interior fractions j / (m - 1) must all be found and probes
half way between them none; an evenly spaced planner with m - 1 or m + 1 configurations misses
interior fractions (j / (m - 1) and i / (m - 2) differ by at least 1 / ((m - 1)(m - 2)), far
more than the window) or finds half-way ones. Where ceil(d / resolution) + 1 <= 2, the probe
at t = 1/2 tells the minimum: found with minimum 3, not with minimum 2. The expected verdicts
are this package's local planner's (``BuildingBlocks3D.local_planner``, the spec's rule) in the
same environments.
"""

from __future__ import annotations

import numpy as np

from threeD.building_blocks import BuildingBlocks3D
from threeD.edge_checks import local_planner_counts
from threeD.environment import Environment

PROBE_RADIUS = 0.01  # metres, the probe obstacle sphere
DEPTH = 1e-6  # metres the tool tip's sphere reaches into the probe at its fraction of the motion
MINIMUMS = (2, 3)


def rule_counts(conf1, conf2, resolution: float) -> dict[int, int]:
    """{minimum: configurations the spec's rule checks on conf1 -> conf2 at ``resolution``}."""
    a, b = np.asarray(conf1, dtype=float)[None], np.asarray(conf2, dtype=float)[None]
    return {m: int(local_planner_counts(a, b, resolution, m)[0]) for m in MINIMUMS}


def probe_fractions(counts: dict[int, int]) -> list[float]:
    """Fractions of the motion to probe for the rule's counts (each minimum's): the first,
    middle and last interior configuration, and half way before the first, at the middle and
    after the last; sorted, without repeats."""
    out = set()
    for m in counts.values():
        gaps = m - 1
        for j in {1, gaps // 2, gaps - 1}:
            if 1 <= j <= gaps - 1:
                out.add(j / gaps)
        for j in {0, (gaps - 1) // 2, gaps - 1}:
            out.add((j + 0.5) / gaps)
    return sorted(out)


def probe_centre(bb: BuildingBlocks3D, conf1, conf2, t: float) -> np.ndarray:
    """(3,) centre [m] of a probe that the tool tip's sphere grazes at fraction t of the motion.

    The centre lies at distance (tip radius + PROBE_RADIUS - DEPTH) from the tip's centre, in
    the direction of the tool's axis made perpendicular to the tip's velocity, so that the tip
    passes it sideways and beyond the rest of the arm.
    """
    conf1, conf2 = np.asarray(conf1, dtype=float), np.asarray(conf2, dtype=float)
    h = 1e-6
    q = conf1 + np.array([t - h, t, t + h])[:, None] * (conf2 - conf1)
    tip = bb.transform.sphere_centres(q)[:, -1]  # (3, 3): the tool's last sphere
    velocity = (tip[2] - tip[0]) / (2 * h)
    axis = bb.transform.link_transforms(q[1])[-1][:3, 2]  # wrist 3's z axis: the tool
    unit_v = velocity / np.linalg.norm(velocity)
    side = axis - np.dot(axis, unit_v) * unit_v
    if np.linalg.norm(side) < 0.3:  # the tool points along its motion: go sideways and up
        side = np.cross(unit_v, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    reach = bb.transform.sphere_radii[-1] + PROBE_RADIUS - DEPTH
    return tip[1] + reach * side


def probes(conf1, conf2, resolutions) -> dict:
    """The probes of every resolution and this package's verdicts on them.

    Returns
    -------
    dict
        ``resolutions`` (P,) the resolution of each probe [rad], ``fractions`` (P,), ``centres``
        (P, 3) [m], ``expected`` {minimum: (P,) bool, the spec's rule's verdict}, ``counts``
        {resolution: {minimum: configurations}}.
    """
    empty = BuildingBlocks3D.for_env(0)
    rows, counts = [], {}
    for resolution in resolutions:
        counts[resolution] = rule_counts(conf1, conf2, resolution)
        for t in probe_fractions(counts[resolution]):
            rows.append((resolution, t, probe_centre(empty, conf1, conf2, t)))
    expected = {m: [] for m in MINIMUMS}
    for resolution, _, centre in rows:
        env = Environment.from_spheres(centre[None], PROBE_RADIUS)
        for m in MINIMUMS:
            bb = BuildingBlocks3D(
                empty.transform, empty.ur_params, env, resolution=resolution, min_configs=m
            )
            expected[m].append(bb.local_planner(conf1, conf2))
    return {
        "resolutions": np.array([r for r, _, _ in rows]),
        "fractions": np.array([t for _, t, _ in rows]),
        "centres": np.array([c for _, _, c in rows]),
        "expected": {m: np.array(v) for m, v in expected.items()},
        "counts": counts,
    }


def judge_probes(found: dict, got) -> tuple[bool, str]:
    """Verdicts ``got`` (P,) of the submission on the probes ``found`` (``probes``): passed
    when they are the rule's with one minimum at every resolution."""
    got = np.asarray(got, dtype=bool)
    resolutions = found["resolutions"]
    agree = {m: got == found["expected"][m] for m in MINIMUMS}
    best = max(MINIMUMS, key=lambda m: (agree[m].sum(), m))
    shown = sorted(found["counts"])
    if agree[best].all():
        counts = ", ".join(str(found["counts"][r][best]) for r in shown)
        return True, (
            f"configurations as the rule with minimum {best} at {len(shown)} resolutions "
            f"({counts}; {len(got)} probes)"
        )
    first = float(resolutions[np.flatnonzero(~agree[best])[0]])
    wrong = int((~agree[best]).sum())
    missed = int(np.sum(~agree[best] & ~found["expected"][best]))
    return False, (
        f"at resolution {first:g} rad not the rule's {found['counts'][first][best]} "
        f"configurations (minimum {best}): {wrong} of {len(got)} probes differ, {missed} of "
        "them checked configurations of the rule that it missed"
    )
