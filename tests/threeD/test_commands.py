"""The UR5e subcommands of run.py and the 3-D pictures, end to end in a temporary folder."""

import json
import math

import imageio.v3 as iio
import numpy as np
import pytest

import run
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS
from threeD.visualizer import save_path_gif

# What the spec asks each snapshot to show: colliding or not, and with what.
EXPECTED = {
    "inflation_1": (False, None),
    "inflation_3": (True, "self"),
    "self_free": (False, None),
    "self_collision": (True, "self"),
    "env1_free": (False, None),
    "env1_wall": (True, "obstacles"),
}


def test_collision_demo_snapshots_and_verdicts(tmp_path, capsys):
    assert run.main(["collision-demo", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "collision_demo.json").read_text())
    rows = {row["name"]: row for row in data["snapshots"]}
    assert set(rows) == set(EXPECTED)
    for name, (colliding, kind) in EXPECTED.items():
        row = rows[name]
        params = UR5e_PARAMS(inflation_factor=row["inflation"])
        bb = BuildingBlocks3D(Transform(params), params, Environment(row["env"]))
        assert bb.is_in_collision(row["configuration_rad"]) is colliding is row["in_collision"]
        report = bb.collision_report(row["configuration_rad"])
        kinds = {k for k, hits in report.items() if hits}
        assert kinds == ({kind} if kind else set())
        image = iio.imread(tmp_path / row["file"])
        assert image.ndim == 3 and image.shape[1] > 400
        assert row["file"].endswith(".png")
    assert rows["inflation_1"]["configuration_rad"] == [
        -0.694,
        -1.376,
        -2.212,
        -1.122,
        1.570,
        -2.26,
    ]
    assert rows["env1_wall"]["env"] == rows["env1_free"]["env"] == 1
    assert "wrote" in capsys.readouterr().out


def test_local_planner_rows(tmp_path):
    assert run.main(["local-planner", "--out", str(tmp_path), "--resolutions", "0.1", "1.3"]) == 0
    data = json.loads((tmp_path / "local_planner.json").read_text())
    rows = {(r["min_configs"], r["resolution"]): r for r in data["rows"]}
    # ||conf2 - conf1|| = 1.2273 rad: 14 configurations at 0.1; 2 (min 2) or 3 (min 3) at 1.3.
    assert data["joint_distance_rad"] == pytest.approx(math.radians(math.sqrt(4945)))
    assert (rows[2, 0.1]["configs_checked"], rows[2, 0.1]["valid"]) == (14, False)
    assert (rows[2, 1.3]["configs_checked"], rows[2, 1.3]["valid"]) == (2, True)
    assert (rows[3, 1.3]["configs_checked"], rows[3, 1.3]["valid"]) == (3, False)
    assert rows[3, 1.3]["colliding_indices"] == [1]


def test_ur5e_command_in_degrees(tmp_path, capsys):
    args = ["ur5e", "50", "-81", "95.5", "-105", "-90", "-10", "--deg", "--env", "1"]
    assert run.main([*args, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "in collision" in out and "obstacles: wrist_3_link" in out
    data = json.loads((tmp_path / "ur5e.json").read_text())
    assert np.allclose(data["configuration_rad"], np.deg2rad([50, -81, 95.5, -105, -90, -10]))
    assert data["in_collision"] is True and (tmp_path / "ur5e.png").is_file()


@pytest.mark.parametrize("args", [["--env", "7"], ["--inflation", "0"], ["--inflation", "nan"]])
def test_ur5e_bad_input_is_one_line_and_status_2(tmp_path, capsys, args):
    status = run.main(["ur5e", "0", "0", "0", "0", "0", "0", *args, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1 and "error" in err
    assert not any(tmp_path.iterdir())


def test_path_gif(tmp_path):
    params = UR5e_PARAMS()
    path = np.array([np.zeros(6), [0.2, -0.2, 0, 0, 0, 0]])
    gif = save_path_gif(tmp_path / "p.gif", Transform(params), Environment(1), path, step=0.1)
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 4  # start and 3 steps of at most 0.1 rad over 0.283 rad
