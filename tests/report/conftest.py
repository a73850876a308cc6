"""A small run for the writeup: tiny real runs where they are quick, stand-ins where they are not.

Real (small) runs: ball-volume, sphere-cover, local-planner, collision-demo, ur5e-rrt, arm and
the tether maps. Stand-ins for the long studies (prm-study, inflation-study), the planar PRM
example and the UR5e PRM, and for the figures of those: their runs and counts are chosen here, so
the tests know what the text must quote, and the studies' own ``to_json`` writes them (with the
analysis the writeup quotes), except the planar PRM's, written by hand. Test modules build
variants with ``standin_runs``, ``prm_study_json`` and ``inflation_json``
(``from tests.report.conftest import ...``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import run
from exercises import inflation_study as inf
from exercises import prm_study, shortcutting, tether_study, timing, ur5e_planning
from exercises.planning_run import PlanningRun
from exercises.prm_analysis import rule_labels
from twoD.planning import PlanResult, PRMSettings

K_RULES = {"5": 5, "10": 10, "logn": None, "10logn": None, "n/10": None, "kprm": None}
NS = list(range(100, 701, 100))


# The shape (height, width) of each stand-in figure: a tenth of the real figure's pixels, so
# that the stand-ins take the real figures' room on the page.
STAND_IN_SHAPES = {
    "prm_p1.png": (81, 102),
    "prm_p2.png": (81, 102),
    "prm_path.png": (71, 70),
    "inflation_study.png": (59, 158),
    "tether.png": (67, 68),
    "ur5e_prm.png": (65, 210),
    "ur5e_rrt.png": (65, 210),
}


def png(path: Path, shade: int = 128) -> None:
    """A small grey PNG standing in for a figure, of the real figure's aspect."""
    height, width = STAND_IN_SHAPES.get(path.name, (24, 32))
    iio.imwrite(path, np.full((height, width, 3), shade, dtype=np.uint8))


def k_of(rule: str, n: int) -> int:
    return {
        "5": 5,
        "10": 10,
        "logn": math.ceil(math.log(n)),
        "10logn": math.ceil(10 * math.log(n)),
        "n/10": math.ceil(n / 10),
        "kprm": math.ceil(math.e * 1.25 * math.log(n)),
    }[rule]


def standin_runs(
    seeds=(0, 1), missing=(("5", 1, 100),), cost=lambda n, k, seed: 20 - n / 100 - k / 100 + seed
) -> list[dict]:
    """Runs of every rule at n = 100, ..., 700 for ``seeds``; no path at the (rule, seed, n) of
    ``missing``; ``cost(n, k, seed)`` elsewhere, runtime n k 10^-5 s (the median of the repeats
    0.9, 1 and 1.2 times that), n k / 2 edges."""
    runs = []
    for seed in seeds:
        for rule in K_RULES:
            for n in NS:
                k = k_of(rule, n)
                success = (rule, seed, n) not in missing
                runs.append(
                    {
                        "n": n,
                        "k_rule": rule,
                        "k": k,
                        "seed": seed,
                        "cost": cost(n, k, seed) if success else None,
                        "runtime_s": n * k * 1e-5,
                        "success": success,
                        "edges": n * k // 2,
                        "checked_edges": n * k,
                        "runtime": timing.summary([x * n * k * 1e-5 for x in (0.9, 1.0, 1.2)]),
                    }
                )
    return runs


def prm_study_json(runs: list[dict]) -> dict:
    """prm_study.json of ``runs``, as the study writes it (with its analysis)."""
    start, goal = [0.78, -0.78, 0.0, 0.0], [0.8, 0.8, 0.3, 0.5]
    timed = [timing.Timed(None, tuple(r["runtime"]["times_s"]), (0, 1, 2)) for r in runs]
    design = timing.design(timed, timing.RULE, prm_study.TIMING_INCLUDES)
    study = prm_study.PRMStudy(np.array(start), np.array(goal), 4, runs, design)
    return prm_study.to_json(study)


def prm_study_standin() -> dict:
    """Two seeds; seed 1 finds no path at n = 100 for k = 5; cost 20 - n / 100 - k / 100 + seed."""
    return prm_study_json(standin_runs())


def inflation_json(false_negatives=(0, 0, 1, 0, 2, 0, 0, 0, 0), envs=(0, 1), times=None) -> dict:
    """inflation_study.json as the study writes it: 100,000 samples, factors 1.0, ..., 1.8,
    60,000 + 5,000 i in collision and 5,000 i false positives at the i-th factor, four links of
    10 - i spheres of radius 50 f mm; times 0.5 - 0.01 i s, or ``times[env]`` (nine seconds)."""
    factors = np.round(1 + 0.1 * np.arange(9), 1)
    links = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link"]
    i = np.arange(9)
    study = inf.InflationStudy(
        envs=[
            inf.EnvStudy(
                env_idx=env,
                factor=factors,
                time_s=np.asarray(times[env]) if times else 0.5 - 0.01 * i,
                in_collision=60_000 + 5000 * i,
                false_negatives=np.array(false_negatives),
                false_positives=5000 * i,
            )
            for env in envs
        ],
        n_samples=100_000,
        total_time_s=4.0,
        spheres={f"{f:.1f}": {ln: 10 - j for ln in links} for j, f in enumerate(factors)},
        radii={f"{f:.1f}": {ln: 0.05 * f for ln in links} for f in factors},
    )
    return inf.to_json(study)


def inflation_standin() -> dict:
    return inflation_json()


def shortcut_standin(before: float, after: float, path) -> dict:
    """A ``shortcut`` object as exercises.shortcutting writes it: five runs of 0.1 .. 0.14 s."""
    run = shortcutting.ShortcutRun(
        path=np.asarray(path, dtype=float),
        cost_before=before,
        cost_after=after,
        seconds=[0.10, 0.11, 0.12, 0.13, 0.14],
        vertices_before=len(path) + 2,
        vertices_after=len(path),
        dense_step=0.002,
        dense_valid_before=True,
        dense_valid_after=True,
    )
    return shortcutting.to_json(run)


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
        "runtime": timing.summary([0.8, 0.85, 0.8]),
        "path": [[0.78, -0.78, 0.0, 0.0], [0.8, 0.8, 0.3, 0.5]],
        "k_rule_tex": rule_labels("10logn")["tex"],
        "valid_share": {"samples": 1000, "seed": 0, "valid": 47, "share": 0.047, "stderr": 0.0067},
        "shortcut": shortcut_standin(7.25, 6.5, [[0.78, -0.78, 0.0, 0.0], [0.8, 0.8, 0.3, 0.5]]),
    }


def ur5e_prm_standin() -> dict:
    """A UR5e PRM path conf1 -> (midpoint + 0.5) -> conf2 of cost 1.5, written by the study."""
    conf1 = np.deg2rad([80, -72, 101, -120, -90, -10])
    conf2 = np.deg2rad([20, -90, 90, -90, -90, -10])
    path = np.array([conf1, (conf1 + conf2) / 2 + 0.5, conf2])
    found = PlanResult(path, 1.5, nodes=302, edges=3000, runtime_s=2.0)
    plan = ur5e_planning.UR5ePlan(
        command="ur5e-prm",
        query=ur5e_planning.Query(env=1, edge_check="local-planner", resolution=0.1),
        settings=PRMSettings(n=300, k="kprm"),
        start=conf1,
        goal=conf2,
        run=PlanningRun(found, [2.0, 2.2]),
        k=19,
    )
    data = ur5e_planning.to_json(plan)
    data["shortcut"] = shortcut_standin(1.5, 1.0, [conf1, conf2])
    return data


def write_small_run(out: Path) -> None:
    """Fill ``out`` with every result file and figure the writeup needs."""
    out.mkdir(parents=True, exist_ok=True)
    steps = [
        ["ball-volume", "--samples", "2000"],
        ["sphere-cover", "--samples", "2000"],
        ["local-planner"],
        ["collision-demo"],
        ["ur5e-rrt", "--no-gif", "--shortcut"],
        ["arm", "0.78", "-0.78", "0", "0"],
    ]
    for step in steps:
        assert run.main([*step, "--out", str(out)]) == 0, step

    # The tether study with a short sweep of G_h (two cable lengths).
    (out / "tether.json").write_text(
        json.dumps(tether_study.to_json(tether_study.compute(sweep=(0.75, 1.0))))
    )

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
