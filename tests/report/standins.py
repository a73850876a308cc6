"""Minimal result files and figures in the shape the studies write them, for building the report.

Values are computed here from the spec's formulas where one exists (eta, sphere covers) and are
otherwise plausible stand-ins; the tests check that the report quotes exactly these values.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import imageio.v3 as iio
import numpy as np


def png(path: Path, shade: int = 128) -> None:
    """A small grey PNG at ``path``."""
    iio.imwrite(path, np.full((24, 32, 3), shade, dtype=np.uint8))


def ball_volume(out: Path) -> dict:
    d = list(range(2, 11))
    eps = [0.2, 0.1, 0.01]
    data = {
        "d": d,
        "eps": eps,
        "eta": {str(e): [1 - (1 - e) ** k for k in d] for e in eps},
        "monte_carlo": {},
    }
    (out / "ball_volume.json").write_text(json.dumps(data))
    png(out / "ball_volume.png")
    return data


def sphere_cover(out: Path) -> dict:
    data = {}
    for k in (1, 2, 5, 10):
        half = 5.0 / k
        data[str(k)] = {
            "centres": [[half * (2 * i + 1), 0.0, 0.0] for i in range(k)],
            "radius": math.sqrt(1 + half**2),
            "excess_volume_ratio": 0.1 * k,
        }
    (out / "sphere_cover.json").write_text(json.dumps(data))
    png(out / "sphere_cover.png")
    return data


def inflation_study(out: Path) -> dict:
    factor = [round(1 + 0.1 * i, 1) for i in range(9)]
    data = {
        env: {
            "factor": factor,
            "time_s": [0.1 + 0.01 * i for i in range(9)],
            "in_collision": [40_000 + 1000 * i for i in range(9)],
            "false_negatives": [0] + [i for i in range(1, 9)],
            "false_positives": [0] + [1000 * i for i in range(1, 9)],
        }
        for env in ("0", "1")
    }
    (out / "inflation_study.json").write_text(json.dumps(data))
    png(out / "inflation_study.png")
    return data


def write_all(out: Path) -> dict:
    """Write every stand-in into ``out``; return their data by file name."""
    out.mkdir(parents=True, exist_ok=True)
    return {
        "ball_volume.json": ball_volume(out),
        "sphere_cover.json": sphere_cover(out),
        "inflation_study.json": inflation_study(out),
    }
