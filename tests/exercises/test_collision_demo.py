"""Collision verdicts and snapshots: the demo and the `ur5e` subcommand share one check."""

import json

import numpy as np
import pytest

from exercises import collision_demo as cd
from threeD.building_blocks import BuildingBlocks3D

FREE = [0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0]  # the spec's self-collision-free example


def test_check_is_the_building_blocks_verdict():
    for conf, env, inflation in [(FREE, 0, 1.0), (FREE, 1, 3.0), (cd.CASES[5][1], 1, 1.0)]:
        verdict = cd.check(conf, env, inflation)
        bb = BuildingBlocks3D.for_env(env, inflation)
        assert verdict.in_collision is bb.is_in_collision(conf)
        assert verdict.collisions == bb.collision_report(conf)
        assert verdict.within_limits is True


def test_verdict_text_title_and_file():
    outside = [4.0, -1.5708, 0.0, -1.5708, 0.0, 0.0]  # the base joint beyond pi
    verdict = cd.check(outside, 0, 1.0)
    assert verdict.within_limits is False
    assert verdict.text == "collision free, outside the joint limits [-pi, pi]"
    assert verdict.title == "env 0, inflation 1: " + verdict.text
    assert verdict.file == "ur5e.png"
    named = cd.check(FREE, 0, 3.0, name="free")
    # The title names what collides: at factor 3 the forearm's spheres reach wrist 2 and 3.
    pairs = [f"{a} - {b}" for a, b in named.collisions["self"]]
    assert pairs and all(p.endswith("_link") for p in pairs)
    assert named.title == f"env 0, inflation 3: {named.text} ({'; '.join(named.what())})"
    assert named.what()[0] == "forearm - wrist 2"
    assert named.file == "collision_free.png"


def test_contacts_one_line_per_kind():
    verdict = cd.Verdict(
        conf=np.zeros(6),
        env=1,
        inflation=1.0,
        in_collision=True,
        within_limits=True,
        collisions={
            "self": [["shoulder_link", "forearm_link"]],
            "floor": ["wrist_3_link"],
            "obstacles": [
                {"link": "forearm_link", "obstacle": 4},
                {"link": "wrist_1_link", "obstacle": 2},
                {"link": "forearm_link", "obstacle": 9},
            ],
        },
    )
    assert verdict.contacts() == [
        "self: shoulder_link - forearm_link",
        "floor: wrist_3_link",
        "obstacles: forearm_link - spheres [4, 9]",
        "obstacles: wrist_1_link - spheres [2]",
    ]
    # The snapshot's title says the same shortly, links by their printed names.
    assert verdict.what() == [
        "shoulder - forearm",
        "wrist 3 - floor",
        "obstacle - forearm, wrist 1",
    ]
    assert verdict.title == (
        "env 1, inflation 1: in collision (shoulder - forearm; wrist 3 - floor; obstacle - "
        "forearm, wrist 1)"
    )


def test_demo_json_rows_and_snapshots(tmp_path):
    lines = []
    demo = cd.compute(cd.CASES[2:4], progress=lines.append)
    assert lines[0] == "self_free: env 0, inflation 1: collision free"
    assert lines[1] == "self_collision: env 0, inflation 1: in collision"
    contacts = [line for line in lines[2:] if line.startswith("  ")]
    assert all(line.startswith("  self: ") for line in contacts) and contacts
    # Then one line per pair of links one link apart (exercises.link_pairs).
    assert len(lines) == 2 + len(contacts) + 4
    assert lines[-1].startswith("wrist_1_link - wrist_3_link (not checked): gap 0.0201 to 0.0201")
    written = cd.save(demo, tmp_path)
    names = ["collision_self_free.png", "collision_self_collision.png", "collision_demo.json"]
    assert [p.name for p in written] == names
    data = json.loads(written[-1].read_text())
    assert data == cd.to_json(demo)
    assert data["link_pairs"]["left_out"] == [["wrist_1_link", "wrist_3_link"]]
    row = data["snapshots"][1]
    keys = ["name", "configuration_rad", "env", "inflation", "in_collision", "collisions", "file"]
    assert list(row) == keys
    assert row["configuration_rad"] == cd.CASES[3][1] and row["file"] == names[1]


def test_ur5e_files_come_from_the_same_check(tmp_path):
    verdict = cd.check(FREE, 0, 1.0)
    written = cd.save_verdict(verdict, tmp_path)
    assert [p.name for p in written] == ["ur5e.png", "ur5e.json"]
    data = json.loads(written[1].read_text())
    assert list(data) == [
        "configuration_rad",
        "env",
        "inflation",
        "in_collision",
        "within_limits",
        "collisions",
        "file",
    ]
    assert data["configuration_rad"] == FREE and data["file"] == "ur5e.png"
    # The demo's row of the same configuration is this JSON but for its name and limits.
    (row,) = cd.to_json(cd.CollisionDemo([verdict]))["snapshots"]
    assert {k: v for k, v in data.items() if k not in ("within_limits", "file")} == {
        k: v for k, v in row.items() if k not in ("name", "file")
    }


def test_bad_environment_or_inflation_is_refused():
    with pytest.raises(ValueError, match="env_idx"):
        cd.check(FREE, 7, 1.0)
    with pytest.raises(ValueError):
        cd.check(FREE, 0, 0.0)
