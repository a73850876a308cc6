"""The spec's local planner (5.2.4) on conf1 -> conf2 in environment 1, over resolutions.

For each minimum count (2: only the end points when the resolution is coarse; 3: the midpoint
too, the default of ``BuildingBlocks3D``) and each resolution, the building blocks of that
setting check m = max(min_configs, ceil(||conf2 - conf1|| / resolution) + 1) evenly spaced
configurations of the straight joint-space motion, both ends included (Euclidean norm,
radians). The row says how many, whether the local planner accepts the motion, and which of the
configurations collide: a coarse resolution steps over the wall that the motion crosses.

Why the minimum 3 never accepts this motion. The m configurations sit at the fractions
i / (m - 1), i = 0..m-1, of the motion, so the midpoint (fraction 1/2) is one of them only when m
is odd; with m even (m = 4, or the 14 of resolution 0.1) none is. What every m >= 3 does ensure
is a spacing of at most half the motion, 1 / (m - 1) <= 1/2: a colliding stretch of the motion
(an interval of fractions whose configurations all collide) longer than 1 / (m - 1) contains a
checked configuration, so a stretch longer than half the motion is always found. ``stretch``
measures the colliding stretches of conf1 -> conf2 (a dense scan, ends refined by bisection);
the JSON gives them with the midpoint and spacing of every row.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import cli
from exercises.bounds import Bound
from outputs import write_json
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import CONF1_DEG, CONF2_DEG

RESOLUTIONS = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.3, 2.0)  # radians
MIN_CONFIGS = (2, 3)
ENV = 1
RULE = (
    "m = max(min_configs, ceil(||conf2 - conf1|| / resolution) + 1) evenly spaced "
    "configurations, both ends included (Euclidean joint-space norm, radians)"
)
GIF_STEP = 0.15  # radians between the frames of the GIF
SCAN = 2001  # configurations of the dense scan of the motion for its colliding stretches


@dataclass
class Row:
    """One setting of the local planner and what it finds on conf1 -> conf2."""

    min_configs: int
    resolution: float
    configs_checked: int
    valid: bool
    colliding_indices: list[int]

    @property
    def midpoint_checked(self) -> bool:
        """True when one of the checked configurations is the motion's midpoint (m odd)."""
        return self.configs_checked % 2 == 1

    @property
    def spacing(self) -> float:
        """The gap between consecutive checked configurations, as a fraction of the motion."""
        return 1.0 / (self.configs_checked - 1)


@dataclass
class LocalPlannerStudy:
    """The rows, minimum count major, and the motion they check (degrees, as the spec gives it)."""

    conf1_deg: tuple
    conf2_deg: tuple
    env: int
    joint_distance_rad: float
    rows: list[Row]
    stretches: list[tuple[float, float]] = ()

    @property
    def conf1(self) -> np.ndarray:
        """conf1 (6,), radians."""
        return np.deg2rad(self.conf1_deg)

    @property
    def conf2(self) -> np.ndarray:
        """conf2 (6,), radians."""
        return np.deg2rad(self.conf2_deg)


def check_row(conf1, conf2, env: int, min_configs: int, resolution: float) -> Row:
    """The local planner of ``BuildingBlocks3D`` built with ``min_configs`` and ``resolution``
    [rad] on conf1 -> conf2 (each (6,), radians) in ``env``."""
    bb = BuildingBlocks3D.for_env(env, resolution=resolution, min_configs=min_configs)
    configs = bb.local_planner_configs(conf1, conf2)
    return Row(
        min_configs=min_configs,
        resolution=resolution,
        configs_checked=len(configs),
        valid=bb.local_planner(conf1, conf2),
        colliding_indices=np.flatnonzero(bb.is_in_collision(configs)).tolist(),
    )


def stretch(conf1, conf2, env: int, scan: int = SCAN, tol: float = 1e-9) -> list[tuple]:
    """The colliding stretches of the straight motion conf1 -> conf2 (each (6,), radians).

    The motion is scanned at ``scan`` evenly spaced fractions t of its length; each run of
    colliding scan points is a stretch whose two ends are refined by bisection to ``tol``
    between the last free and the first colliding point. A stretch shorter than the scan's
    step could be missed; the scan's step is 1 / (scan - 1).

    Returns
    -------
    list of (t_start, t_end)
        Fractions of the motion, increasing; the configurations strictly inside collide.
    """
    bb = BuildingBlocks3D.for_env(env)
    conf1, conf2 = np.asarray(conf1, dtype=float), np.asarray(conf2, dtype=float)

    def hits(t) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.asarray(bb.is_in_collision(conf1 + t[:, None] * (conf2 - conf1)), dtype=bool)

    def border(free: float, hit: float) -> float:
        while abs(hit - free) > tol:
            mid = 0.5 * (free + hit)
            free, hit = (free, mid) if hits(mid)[0] else (mid, hit)
        return 0.5 * (free + hit)

    t = np.linspace(0.0, 1.0, scan)
    inside = hits(t)
    edges = np.flatnonzero(np.diff(inside.astype(int)))
    out, start = [], 0.0 if inside[0] else None
    for i in edges:
        if inside[i + 1]:
            start = border(t[i], t[i + 1])
        else:
            out.append((start, border(t[i + 1], t[i])))
            start = None
    if start is not None:
        out.append((start, 1.0))
    return out


def compute(
    resolutions: Sequence[float] | None = None,
    min_configs: Sequence[int] = MIN_CONFIGS,
    env: int = ENV,
    progress: Callable[[str], None] | None = None,
) -> LocalPlannerStudy:
    """``check_row`` for every minimum count and resolution (default ``RESOLUTIONS``, radians).

    ``progress`` is called with the motion's length first, then one line per row.
    """
    resolutions = RESOLUTIONS if resolutions is None else resolutions
    conf1, conf2 = np.deg2rad(CONF1_DEG), np.deg2rad(CONF2_DEG)
    distance = float(np.linalg.norm(conf2 - conf1))
    if progress:
        progress(f"conf1 -> conf2 in env {env}, joint-space distance {distance:.4f} rad")
    rows = []
    for m in min_configs:
        for resolution in resolutions:
            row = check_row(conf1, conf2, env, m, resolution)
            rows.append(row)
            if progress:
                found = (
                    "valid (True)"
                    if row.valid
                    else f"invalid (False), colliding {row.colliding_indices}"
                )
                progress(
                    f"minimum {m}, resolution {resolution:g} rad: "
                    f"{row.configs_checked} configurations checked, {found}"
                )
    stretches = stretch(conf1, conf2, env)
    if progress:
        shown = ", ".join(f"[{a:.4f}, {b:.4f}]" for a, b in stretches) or "none"
        progress(f"colliding stretches of the motion (fractions of it): {shown}")
    return LocalPlannerStudy(tuple(CONF1_DEG), tuple(CONF2_DEG), env, distance, rows, stretches)


def to_json(study: LocalPlannerStudy) -> dict:
    """Content of ``local_planner.json``: the motion, the rule, the rows (each with whether the
    midpoint is checked and the spacing of its configurations as a fraction of the motion), and
    the colliding stretches with what they imply (``colliding``)."""
    return {
        "conf1_deg": list(study.conf1_deg),
        "conf2_deg": list(study.conf2_deg),
        "env": study.env,
        "joint_distance_rad": study.joint_distance_rad,
        "rule": RULE,
        "rows": [
            {
                "min_configs": row.min_configs,
                "resolution": row.resolution,
                "configs_checked": row.configs_checked,
                "valid": row.valid,
                "colliding_indices": row.colliding_indices,
                "midpoint_checked": row.midpoint_checked,
                "spacing_fraction": row.spacing,
            }
            for row in study.rows
        ],
        "colliding": colliding(study),
    }


def colliding(study: LocalPlannerStudy) -> dict:
    """The colliding stretches of the motion and what follows for the minimum 3: the stretches
    (fractions of the motion and radians of joint-space length), the longest, whether it is
    longer than half the motion (then every m >= 3 checks a configuration in it), and the rows
    of the minimum 3 with an even m (no midpoint checked), by resolution."""
    spans = [(float(a), float(b)) for a, b in study.stretches]
    longest = max(spans, key=lambda ab: ab[1] - ab[0], default=None)
    length = 0.0 if longest is None else longest[1] - longest[0]
    three = [r for r in study.rows if r.min_configs == 3]
    return {
        "stretches": [list(ab) for ab in spans],
        "count": len(spans),
        "longest_start": None if longest is None else longest[0],
        "longest_end": None if longest is None else longest[1],
        "longest_fraction": length,
        "longest_rad": length * study.joint_distance_rad,
        "longer_than_half": bool(length > 0.5),
        "even_rows_min3": [r.resolution for r in three if not r.midpoint_checked],
        "even_counts_min3": sorted({r.configs_checked for r in three if not r.midpoint_checked}),
        "scan_points": SCAN,
    }


def draw(
    study: LocalPlannerStudy, out_dir, progress: Callable[[str], None] | None = None
) -> list[Path]:
    """local_planner.gif in ``out_dir``: the arm along conf1 -> conf2, each frame saying whether
    its configuration collides."""
    from threeD import visualizer

    if progress:
        progress("animating conf1 -> conf2 ...")
    bb = BuildingBlocks3D.for_env(study.env)
    path = np.stack([study.conf1, study.conf2])
    gif = Path(out_dir) / "local_planner.gif"
    check = bb.is_in_collision
    return [
        visualizer.save_path_gif(gif, bb.transform, bb.env, path, GIF_STEP, is_in_collision=check)
    ]


def save(
    study: LocalPlannerStudy,
    out_dir,
    gif: bool = False,
    progress: Callable[[str], None] | None = None,
) -> list[Path]:
    """With ``gif``, the GIF of :func:`draw`; then local_planner.json (:func:`to_json`)."""
    figures = draw(study, out_dir, progress) if gif else []
    return [*figures, write_json(Path(out_dir) / "local_planner.json", to_json(study))]


# --- the command line (``exercises.registry``) ----------------------------------------


def arguments(parser, command: str) -> None:
    """The options of ``run.py local-planner``."""
    shown = " ".join(f"{r:g}" for r in RESOLUTIONS)
    text = f"resolutions to try, radians (default {shown})"
    cli.option(parser, "--resolutions", float, None, text, nargs="+")
    parser.add_argument("--gif", action="store_true", help="also animate conf1 -> conf2")


# Joint-space length of section 5.2.4's conf1 -> conf2 (radians), which the study checks at
# each resolution, for each of its two minimums.
LENGTH = float(np.linalg.norm(np.deg2rad(np.subtract(CONF2_DEG, CONF1_DEG))))


def _configurations(args) -> float:
    return 2 * sum(math.ceil(LENGTH / r) + 1 if r > 0 else 0 for r in (args.resolutions or ()))


BOUNDS = {
    "local-planner": (
        Bound("resolutions", 100, lambda a: len(a.resolutions or ())),
        Bound("configurations checked over all resolutions", 1e6, _configurations),
    )
}
DISTINCT = {"local-planner": ("resolutions", "--resolutions")}


def main(args) -> int:
    """The local planner on section 5.2.4's conf1 -> conf2 in env 1, over resolutions."""
    say = cli.progress("local-planner")
    study = compute(args.resolutions, progress=say)
    cli.done(*save(study, args.out, gif=args.gif, progress=say))
    return 0
