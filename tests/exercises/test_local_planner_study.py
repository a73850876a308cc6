"""The local-planner study: each row is the spec's rule on fresh building blocks of its setting."""

import json
import math

import imageio.v3 as iio
import numpy as np
import pytest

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
    keys = ["conf1_deg", "conf2_deg", "env", "joint_distance_rad", "rule", "rows", "colliding"]
    assert list(data) == keys
    assert data["conf1_deg"] == [80, -72, 101, -120, -90, -10] and data == lps.to_json(study)
    assert data["rows"][0] == {
        "min_configs": 2,
        "resolution": 1.3,
        "configs_checked": 2,
        "valid": True,
        "colliding_indices": [],
        "midpoint_checked": False,
        "spacing_fraction": 1.0,
    }
    written = lps.save(study, tmp_path / "b", gif=True)
    assert [p.name for p in written] == ["local_planner.gif", "local_planner.json"]
    frames = iio.imread(written[0], index=None)
    assert len(frames) == math.ceil(study.joint_distance_rad / lps.GIF_STEP) + 1


def test_midpoint_is_checked_only_for_odd_counts():
    # m configurations at the fractions i / (m - 1): the midpoint 1/2 is one of them iff m is odd
    # (the writeup: with m = 4 or 14 no checked configuration is the midpoint).
    conf1, conf2 = np.zeros(6), np.ones(6)
    bb = BuildingBlocks3D.for_env(0, resolution=1.0, min_configs=3)
    for m in (3, 4, 5, 14, 26):
        configs = bb.local_planner_configs(conf1, conf2 * (m - 1) / np.sqrt(6))
        fractions = configs[:, 0] / configs[-1, 0]
        has_midpoint = bool(np.any(np.isclose(fractions, 0.5)))
        row = lps.Row(3, 1.0, len(configs), False, [])
        assert len(configs) == m and row.midpoint_checked is has_midpoint is (m % 2 == 1)
        assert row.spacing == pytest.approx(np.diff(fractions).max())


def test_the_colliding_stretch_is_longer_than_half_so_minimum_3_never_accepts():
    study = lps.compute(resolutions=(0.1, 2.0), min_configs=(3,))
    ((a, b),) = study.stretches  # one colliding interval of the motion
    conf1, conf2 = study.conf1, study.conf2
    hit = BuildingBlocks3D.for_env(1).is_in_collision
    # Its ends are borders: free just outside, colliding just inside (bisection to 1e-9).
    for t, colliding in ((a - 1e-6, False), (a + 1e-6, True), (b - 1e-6, True), (b + 1e-6, False)):
        assert hit(conf1 + t * (conf2 - conf1)) is colliding
    c = lps.to_json(study)["colliding"]
    assert c["longer_than_half"] and b - a > 0.5
    assert c["longest_rad"] == pytest.approx((b - a) * study.joint_distance_rad)
    # Spacing at most half the motion: every m >= 3 puts a configuration in the stretch.
    for m in range(3, 40):
        t = np.linspace(0, 1, m)
        assert np.any((t > a) & (t < b))
    assert not any(r.valid for r in study.rows)
    assert c["even_counts_min3"] == [14]  # resolution 0.1: 14 configurations, no midpoint
