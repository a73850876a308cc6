"""A small run for the writeup: tiny real runs where they are quick, stand-ins where they are not.

Real (small) runs: ball-volume, sphere-cover, local-planner, collision-demo, ur5e-rrt, arm and
the tether maps. Stand-ins, in the shape the studies write them, for the long studies (prm-study,
inflation-study), the planar PRM example and the UR5e PRM, and for the figures of those; their
values are chosen here, so the tests know what the text must quote.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import run

K_RULES = {"5": 5, "10": 10, "logn": None, "10logn": None, "n/10": None, "kprm": None}
NS = list(range(100, 701, 100))


def png(path: Path, shade: int = 128) -> None:
    """A small grey PNG standing in for a figure."""
    iio.imwrite(path, np.full((24, 32, 3), shade, dtype=np.uint8))


def k_of(rule: str, n: int) -> int:
    return {
        "5": 5,
        "10": 10,
        "logn": math.ceil(math.log(n)),
        "10logn": math.ceil(10 * math.log(n)),
        "n/10": math.ceil(n / 10),
        "kprm": math.ceil(math.e * 1.25 * math.log(n)),
    }[rule]


def prm_study_standin() -> dict:
    """Two seeds; seed 1 finds no path at n = 100 for k = 5; cost 20 - n / 100 - k / 100 + seed."""
    runs = []
    for seed in (0, 1):
        for rule in K_RULES:
            for n in NS:
                k = k_of(rule, n)
                success = not (seed == 1 and rule == "5" and n == 100)
                runs.append(
                    {
                        "n": n,
                        "k_rule": rule,
                        "k": k,
                        "seed": seed,
                        "cost": 20 - n / 100 - k / 100 + seed if success else None,
                        "runtime_s": n * k * 1e-5,
                        "success": success,
                        "edges": n * k // 2,
                    }
                )
    return {"ns": NS, "seeds": [0, 1], "runs": runs}


def inflation_standin() -> dict:
    factors = [round(1 + 0.1 * i, 1) for i in range(9)]
    links = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link"]
    return {
        env: {
            "factor": factors,
            "time_s": [0.5 - 0.01 * i for i in range(9)],
            "in_collision": [60_000 + 5000 * i for i in range(9)],
            "false_negatives": [0, 0, 1, 0, 2, 0, 0, 0, 0],
            "false_positives": [5000 * i for i in range(9)],
            "n_samples": 100_000,
            "spheres_per_link": {
                f"{f:.1f}": {ln: 10 - i for ln in links} for i, f in enumerate(factors)
            },
            "total_time_s": 4.0,
        }
        for env in ("0", "1")
    }


def prm_standin() -> dict:
    return {
        "n": 700,
        "k_rule": "10logn",
        "k": 66,
        "seed": 0,
        "success": True,
        "cost": 7.25,
        "nodes": 702,
        "edges": 12345,
        "runtime_s": 0.8,
        "path": [[0.78, -0.78, 0.0, 0.0], [0.8, 0.8, 0.3, 0.5]],
    }


def ur5e_prm_standin() -> dict:
    conf1 = np.deg2rad([80, -72, 101, -120, -90, -10])
    conf2 = np.deg2rad([20, -90, 90, -90, -90, -10])
    return {
        "env": 1,
        "start": conf1.tolist(),
        "goal": conf2.tolist(),
        "n": 300,
        "k_rule": "kprm",
        "k": 19,
        "seed": 0,
        "resolution": 0.1,
        "success": True,
        "path": [conf1.tolist(), ((conf1 + conf2) / 2 + 0.5).tolist(), conf2.tolist()],
        "cost": 1.5,
        "runtime_s": 2.0,
        "nodes": 302,
        "edges": 3000,
    }


def write_small_run(out: Path) -> None:
    """Fill ``out`` with every result file and figure the writeup needs."""
    out.mkdir(parents=True, exist_ok=True)
    steps = [
        ["ball-volume", "--samples", "2000"],
        ["sphere-cover", "--samples", "2000"],
        ["local-planner"],
        ["collision-demo"],
        ["ur5e-rrt", "--no-gif"],
        ["arm", "0.78", "-0.78", "0", "0"],
    ]
    for step in steps:
        assert run.main([*step, "--out", str(out)]) == 0, step

    from twoD import tether

    summaries = {}
    for name, file in (("example", "map_tether.json"), ("many", "map_tether_many.json")):
        tmap = tether.load_tether_map(Path(run.ROOT) / "twoD" / file)
        summaries[name] = tether.solve_map(tmap)[2]
    (out / "tether.json").write_text(json.dumps(summaries))

    (out / "prm_study.json").write_text(json.dumps(prm_study_standin()))
    (out / "inflation_study.json").write_text(json.dumps(inflation_standin()))
    (out / "prm.json").write_text(json.dumps(prm_standin()))
    (out / "ur5e_prm.json").write_text(json.dumps(ur5e_prm_standin()))
    figures = ["prm_p1.png", "prm_p2.png", "prm_path.png", "inflation_study.png", "tether.png"]
    for name in [*figures, "ur5e_prm.png", "ur5e_rrt.png"]:
        png(out / name)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory) -> Path:
    """An output folder holding a complete small run (do not modify; copy it first)."""
    out = tmp_path_factory.mktemp("small_run")
    write_small_run(out)
    return out
