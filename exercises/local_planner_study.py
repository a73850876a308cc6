"""The spec's local planner (5.2.4) on conf1 -> conf2 in environment 1, over resolutions.

For each minimum count (2: only the end points when the resolution is coarse; 3: the midpoint
too, the default of ``BuildingBlocks3D``) and each resolution, the building blocks of that
setting check m = max(min_configs, ceil(||conf2 - conf1|| / resolution) + 1) evenly spaced
configurations of the straight joint-space motion, both ends included (Euclidean norm,
radians). The row says how many, whether the local planner accepts the motion, and which of the
configurations collide: a coarse resolution steps over the wall that the motion crosses.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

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


@dataclass
class Row:
    """One setting of the local planner and what it finds on conf1 -> conf2."""

    min_configs: int
    resolution: float
    configs_checked: int
    valid: bool
    colliding_indices: list[int]


@dataclass
class LocalPlannerStudy:
    """The rows, minimum count major, and the motion they check (degrees, as the spec gives it)."""

    conf1_deg: tuple
    conf2_deg: tuple
    env: int
    joint_distance_rad: float
    rows: list[Row]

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
    return LocalPlannerStudy(tuple(CONF1_DEG), tuple(CONF2_DEG), env, distance, rows)


def to_json(study: LocalPlannerStudy) -> dict:
    """Content of ``local_planner.json``: the motion, the rule, the rows."""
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
            }
            for row in study.rows
        ],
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
