"""The local-planner study: each row is the spec's rule on fresh building blocks of its setting."""

import json
import math

import imageio.v3 as iio
import numpy as np

from exercises import local_planner_study as lps
from threeD.building_blocks import BuildingBlocks3D
from threeD.edge_checks import local_planner_counts


def test_rows_follow_the_rule_and_the_collisions():
    study = lps.compute(resolutions=(0.1, 0.7, 1.3))
    conf1, conf2 = study.conf1, study.conf2
    assert study.joint_distance_rad == math.radians(math.sqrt(4945))
    checker = BuildingBlocks3D.for_env(1)
    for row in study.rows:
        counts = local_planner_counts(conf1[None], conf2[None], row.resolution, row.min_configs)
        assert row.configs_checked == counts[0]
        configs = conf1 + np.linspace(0, 1, row.configs_checked)[:, None] * (conf2 - conf1)
        colliding = np.flatnonzero(checker.is_in_collision(configs)).tolist()
        assert row.colliding_indices == colliding
        assert row.valid is (not colliding)
    rows = {(r.min_configs, r.resolution): r for r in study.rows}
    assert [(m, r) for m, r in rows] == [(2, 0.1), (2, 0.7), (2, 1.3), (3, 0.1), (3, 0.7), (3, 1.3)]
    assert rows[2, 1.3].valid and not rows[3, 1.3].valid  # the midpoint lies in the wall


def test_a_row_does_not_depend_on_the_rows_before_it():
    forward = lps.compute(resolutions=(0.2, 1.3), min_configs=(2, 3)).rows
    backward = lps.compute(resolutions=(1.3, 0.2), min_configs=(3, 2)).rows
    key = lambda r: (r.min_configs, r.resolution)  # noqa: E731
    assert sorted(forward, key=key) == sorted(backward, key=key)


def test_json_and_gif(tmp_path):
    lines = []
    study = lps.compute(resolutions=(1.3,), progress=lines.append)
    assert lines[0] == "conf1 -> conf2 in env 1, joint-space distance 1.2273 rad"
    assert lines[1] == "minimum 2, resolution 1.3 rad: 2 configurations checked, valid (True)"
    assert lines[2].endswith("3 configurations checked, invalid (False), colliding [1]")
    only_json = lps.save(study, tmp_path / "a")
    assert [p.name for p in only_json] == ["local_planner.json"]
    data = json.loads(only_json[0].read_text())
    assert list(data) == ["conf1_deg", "conf2_deg", "env", "joint_distance_rad", "rule", "rows"]
    assert data["conf1_deg"] == [80, -72, 101, -120, -90, -10] and data == lps.to_json(study)
    assert data["rows"][0] == {
        "min_configs": 2,
        "resolution": 1.3,
        "configs_checked": 2,
        "valid": True,
        "colliding_indices": [],
    }
    written = lps.save(study, tmp_path / "b", gif=True)
    assert [p.name for p in written] == ["local_planner.gif", "local_planner.json"]
    frames = iio.imread(written[0], index=None)
    assert len(frames) == math.ceil(study.joint_distance_rad / lps.GIF_STEP) + 1
