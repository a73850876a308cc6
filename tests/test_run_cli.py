"""The command line, run.py: every subcommand end to end in a temporary folder, and bad input as
one stderr line with exit status 2.

Two ways of running it, shared by every test: ``cli`` / ``run_main`` call ``run.main(argv)`` in
this process, ``run_process`` runs ``python run.py`` in a real one.
"""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

import run
from exercises import ur5e_planning
from tests.threeD.ur5e_paths import (
    CONF1,
    CONF2,
    assert_valid_path,
    blocks,
    first_colliding_segment,
)
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import QUERIES_DEG, Environment
from threeD.kinematics import Transform, UR5e_PARAMS

ROOT = Path(run.__file__).resolve().parent
RING = [[130, 80], [80, 80], [80, 220], [220, 220], [220, 80], [170, 80], [170, 100]]


def cli(argv) -> int:
    """run.main(argv) in this process; a parser error's SystemExit gives its status."""
    try:
        return run.main(argv)
    except SystemExit as exc:
        return exc.code


def run_main(argv, capsys):
    """cli(argv) -> (status, stdout, stderr)."""
    status = cli(argv)
    out, err = capsys.readouterr()
    return status, out, err


def run_process(argv, cwd=None) -> subprocess.CompletedProcess:
    """``python run.py *argv`` in a real process, text output captured."""
    return subprocess.run(
        [sys.executable, str(ROOT / "run.py"), *argv],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=60,
    )


def read_json(path):
    return json.loads(path.read_text(encoding="utf-8"))


# --- arm, bad arguments and maps, --out --------------------------------------------------------


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_arm_valid_start(tmp_path, capsys):
    status, out, err = run_main(["arm", "0.78", "-0.78", "0", "0", "--out", str(tmp_path)], capsys)
    assert status == 0 and err == ""
    assert ": valid" in out
    assert f"wrote {tmp_path / 'arm.png'}" in out and f"wrote {tmp_path / 'arm.json'}" in out
    assert (tmp_path / "arm.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((tmp_path / "arm.json").read_text())
    assert data["valid"] is True and data["reasons"] == []
    assert data["q_rad"] == [0.78, -0.78, 0.0, 0.0]
    assert len(data["joints"]) == 4 and data["joints"][1][1] == pytest.approx(data["joints"][3][1])


@pytest.mark.parametrize(
    "q, reasons",
    [
        (["0.78", "0", "0", "0"], "invalid: obstacle"),
        (["-0.5", "0", "0", "0"], "invalid: out of bounds"),
        (["0.5", "0.5", "3.141592653589793", "0"], "self-collision"),
        (["0.5", "0", "0", "4"], "joint limits"),
    ],
)
def test_arm_says_why_invalid(tmp_path, capsys, q, reasons):
    status, out, err = run_main(["arm", *q, "--out", str(tmp_path)], capsys)
    assert status == 0 and err == ""
    assert reasons in out
    assert json.loads((tmp_path / "arm.json").read_text())["valid"] is False


def test_arm_on_the_inspection_map(tmp_path, capsys):
    ip = str(ROOT / "twoD" / "map_ip.json")
    status, out, _ = run_main(
        ["arm", "0.3", "0", "0", "0", "--map", ip, "--out", str(tmp_path)], capsys
    )
    assert status == 0 and "valid" in out


BAD_ARGS = [
    (["arm", "1", "2", "3"], "the following arguments are required: Q4"),
    (["arm", "1", "2", "3", "x"], "argument Q4: invalid float value: 'x'"),
    (["arm", "1", "2", "3", "nan"], "joint angles must be finite numbers"),
    (["arm", "1", "2", "3", "inf"], "joint angles must be finite numbers"),
    (["arm", "1", "2", "3", "4", "--bogus"], "unrecognized arguments: --bogus"),
    (["no-such-subcommand"], "invalid choice: 'no-such-subcommand'"),
]


@pytest.mark.parametrize("argv, message", BAD_ARGS)
def test_bad_arguments(tmp_path, capsys, argv, message):
    status, out, err = run_main(
        [*argv, "--out", str(tmp_path)] if argv[0] == "arm" else argv, capsys
    )
    assert status == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "arm.png").exists()


BAD_MAPS = [
    ("missing", None, "map file not found"),
    ("bad.json", '{"WIDTH": 300,\n "HEIGHT": }', "invalid JSON at line 2, column 12"),
    ("nowidth.json", '{"HEIGHT": 300, "OBSTACLES": []}', "missing key WIDTH"),
    (
        "text.json",
        '{"WIDTH": "x", "HEIGHT": 300, "OBSTACLES": []}',
        "WIDTH must be a finite number",
    ),
    (
        "bowtie.json",
        '{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": [[[10, 10], [20, 20], [20, 10], [10, 20]]]}',
        "is not a simple polygon",
    ),
    (
        "outside.json",
        '{"WIDTH": 100, "HEIGHT": 100, "OBSTACLES": [' + json.dumps(RING) + "]}",
        "outside the map",
    ),
]


@pytest.mark.parametrize("name, text, message", BAD_MAPS)
def test_bad_maps(tmp_path, capsys, name, text, message):
    path = str(tmp_path / name) if text is None else write(tmp_path, name, text)
    argv = ["arm", "0.78", "-0.78", "0", "0", "--map", path, "--out", str(tmp_path / "o")]
    status, out, err = run_main(argv, capsys)
    assert status == 2
    assert err.startswith("run.py arm: error: ") and message in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_bad_map_in_a_real_process(tmp_path):
    bad = write(tmp_path, "bad.json", "{not json")
    proc = run_process(["arm", "0", "0", "0", "0", "--map", bad], cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "invalid JSON at line 1, column 2" in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_out_that_is_a_file_is_one_line_and_exit_2(tmp_path, capsys):
    blocker = write(tmp_path, "out.txt", "not a folder")
    assert cli(["ball-volume", "--samples", "10", "--out", blocker]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file, not a folder" in err
    assert Path(blocker).read_text() == "not a folder"


def test_help_lists_arm():
    proc = run_process(["--help"])
    assert proc.returncode == 0 and "arm" in proc.stdout


# --- ball-volume, sphere-cover ----------------------------------------------------------------


def test_command_line_writes_files_and_rejects_bad_input(tmp_path, capsys):
    assert cli(["ball-volume", "--samples", "500", "--out", str(tmp_path)]) == 0
    names = {"ball_volume.png", "ball_volume_connection.png", "ball_volume.json"}
    assert {p.name for p in tmp_path.iterdir()} == names
    out = capsys.readouterr().out
    assert all(f"wrote {tmp_path / n}" in out for n in names)
    assert cli(["ball-volume", "--samples", "0", "--out", str(tmp_path)]) == 2
    assert "number of samples" in capsys.readouterr().err


def test_command_line_writes_files(tmp_path, capsys):
    assert cli(["sphere-cover", "--samples", "500", "--out", str(tmp_path)]) == 0
    assert {p.name for p in tmp_path.iterdir()} == {"sphere_cover.png", "sphere_cover.json"}
    assert f"wrote {tmp_path / 'sphere_cover.json'}" in capsys.readouterr().out
    assert cli(["sphere-cover", "--samples", "0", "--out", str(tmp_path)]) == 2


# --- tether -----------------------------------------------------------------------------------


def test_tether_subcommand_writes_figure_gif_and_numbers(tmp_path, capsys):
    assert cli(["tether", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for name in ("tether.png", "tether_many.png", "tether.gif", "tether.json"):
        assert f"wrote {tmp_path / name}" in out and (tmp_path / name).stat().st_size > 0
    data = json.loads((tmp_path / "tether.json").read_text())
    example, many = data["example"], data["many"]
    assert many["obstacles"] >= 10 and many["gh_nodes"] > example["gh_nodes"]
    growth = [row["gh_nodes"] for row in many["gh_nodes_by_L"]]
    at_L = [row["gh_nodes"] for row in many["gh_nodes_by_L"] if row["L"] == many["L"]]
    assert growth == sorted(growth) and at_L == [many["gh_nodes"]]
    assert example["reachable"] and example["retract_vertices"] > 0
    assert example["answer_length"] > math.dist(example["query"]["p_s"], example["query"]["p_t"])
    assert cli(["tether", "--L", "-1", "--out", str(tmp_path)]) == 2
    assert "L must be positive" in capsys.readouterr().err


# --- prm, prm-study ---------------------------------------------------------------------------


def test_cli_prm_writes_json_png_and_gif(tmp_path, capsys):
    assert cli(["prm", "--n", "200", "--k", "10", "--seed", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    names = ["prm.json", "prm_path.png", "prm_path.gif"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)
    for name in names:
        assert f"wrote {tmp_path / name}" in out
    data = json.loads((tmp_path / "prm.json").read_text())
    assert (data["n"], data["k"], data["seed"], data["nodes"], data["success"]) == (
        200,
        10,
        1,
        202,
        True,
    )
    assert data["path"][0] == [0.78, -0.78, 0.0, 0.0] and data["path"][-1] == [0.8, 0.8, 0.3, 0.5]
    assert (tmp_path / "prm_path.gif").read_bytes()[:6] == b"GIF89a"
    assert "shortcut" not in data  # only when asked for


@pytest.mark.parametrize(
    "argv",
    [["prm", "--n", "200", "--k", "10", "--seed", "1"], ["ur5e-rrt", "--no-gif"]],
    ids=["prm", "ur5e-rrt"],
)
def test_shortcut_option_adds_the_shortened_path_to_the_json(tmp_path, capsys, argv):
    assert cli([*argv, "--shortcut", "--out", str(tmp_path)]) == 0
    assert "shortcut: cost" in capsys.readouterr().out
    name = "prm.json" if argv[0] == "prm" else "ur5e_rrt.json"
    data = json.loads((tmp_path / name).read_text())
    sc = data["shortcut"]
    assert sc["cost_before"] == pytest.approx(data["cost"])
    assert sc["cost_after"] <= sc["cost_before"] and sc["dense_valid_after"] is True
    assert sc["path"][0] == data["path"][0] and sc["path"][-1] == data["path"][-1]


def test_cli_prm_without_a_path_says_so_and_fails(tmp_path, capsys):
    # One milestone and one neighbour each: seed 0 leaves the start and goal apart.
    assert cli(["prm", "--n", "1", "--k", "1", "--out", str(tmp_path)]) == 1
    assert "no path found" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["prm.json"]
    data = json.loads((tmp_path / "prm.json").read_text())
    assert data["success"] is False and data["cost"] is None and data["path"] is None


@pytest.mark.parametrize(
    "argv,message",
    [
        (["prm-study", "--seeds", "0"], "--seeds must be a positive integer"),
        (["prm", "--k", "sqrt"], "unknown k rule"),
        (["prm", "--n", "0"], "n must be a positive integer"),
        (["prm", "--map", "nowhere.json"], "map file not found"),
    ],
)
def test_cli_bad_input_is_one_line_and_status_2(argv, message, tmp_path, capsys):
    assert cli([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


# --- ur5e, collision-demo, local-planner ------------------------------------------------------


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
    assert cli(["collision-demo", "--out", str(tmp_path)]) == 0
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
    assert cli(["local-planner", "--out", str(tmp_path), "--resolutions", "0.1", "1.3"]) == 0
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
    assert cli([*args, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "in collision" in out and "obstacles: wrist_3_link" in out
    data = json.loads((tmp_path / "ur5e.json").read_text())
    assert np.allclose(data["configuration_rad"], np.deg2rad([50, -81, 95.5, -105, -90, -10]))
    assert data["in_collision"] is True and (tmp_path / "ur5e.png").is_file()


@pytest.mark.parametrize("args", [["--env", "7"], ["--inflation", "0"], ["--inflation", "nan"]])
def test_ur5e_bad_input_is_one_line_and_status_2(tmp_path, capsys, args):
    status = cli(["ur5e", "0", "0", "0", "0", "0", "0", *args, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1 and "error" in err
    assert not any(tmp_path.iterdir())


# --- inflation-study --------------------------------------------------------------------------


def test_command_line_rejects_bad_sample_count(tmp_path, capsys):
    assert cli(["inflation-study", "--samples", "0", "--out", str(tmp_path)]) == 2
    assert "number of samples" in capsys.readouterr().err
    assert not tmp_path.exists() or not any(tmp_path.iterdir())


def test_command_line_samples_file_is_recorded(tmp_path, capsys):
    samples = np.random.default_rng(3).uniform(-3, 3, size=(120, 6))
    np.save(tmp_path / "mine.npy", samples)
    argv = ["inflation-study", "--samples-file", str(tmp_path / "mine.npy"), "--envs", "1"]
    assert cli([*argv, "--out", str(tmp_path / "out")]) == 0
    entry = json.loads((tmp_path / "out" / "inflation_study.json").read_text())["1"]
    assert entry["samples_source"] == f"file {tmp_path / 'mine.npy'}" and entry["n_samples"] == 120
    assert f"120 samples, file {tmp_path / 'mine.npy'}" in capsys.readouterr().out
    np.save(tmp_path / "five.npy", np.zeros((10, 5)))
    bad = ["inflation-study", "--samples-file", str(tmp_path / "five.npy")]
    assert cli([*bad, "--out", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "five.npy" in err and not (tmp_path / "none").exists()


# --- ur5e-prm, ur5e-rrt -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("command", "extra"),
    [("ur5e-prm", ["--n", "150", "--k", "10"]), ("ur5e-rrt", ["--seed", "2"])],
)
def test_subcommand_plans_conf1_to_conf2_and_writes_its_json(tmp_path, capsys, command, extra):
    assert cli([command, "--no-gif", "--out", str(tmp_path), *extra]) == 0
    name = command.replace("-", "_")
    data = read_json(tmp_path / f"{name}.json")
    assert {"path", "cost", "runtime_s", "nodes", "edges"} <= set(data)
    assert data["success"] is True and data["env"] == 1
    assert data["edge_check"] == "certified"
    path = np.array(data["path"])
    assert_valid_path(path, 1, CONF1, CONF2)
    assert data["cost"] == pytest.approx(blocks(1).compute_path_cost(path))
    assert data["nodes"] >= len(path) and data["edges"] >= len(path) - 1
    assert data["runtime_s"] > 0
    assert f"wrote {tmp_path / f'{name}.json'}" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{name}.json"]


def test_rrt_subcommand_writes_key_frames_and_gif(tmp_path, monkeypatch):
    # Fewer frames than the writeup's (rendering dominates): the same code writes them.
    monkeypatch.setattr(ur5e_planning, "GIF_FRAMES", 8)
    monkeypatch.setattr(ur5e_planning, "KEY_FRAMES", 3)
    assert cli(["ur5e-rrt", "--seed", "2", "--out", str(tmp_path)]) == 0
    png = iio.imread(tmp_path / "ur5e_rrt.png")
    assert png.ndim == 3 and png.shape[0] > 200 and png.shape[1] > 200
    frames = iio.imread(tmp_path / "ur5e_rrt.gif", index=None)
    assert 2 <= len(frames) <= ur5e_planning.GIF_FRAMES + 10
    # The arm moves: the first and last frames differ.
    assert np.any(frames[0] != frames[-1])


def test_subcommand_with_own_start_and_goal_in_env_2(tmp_path):
    start, goal = QUERIES_DEG[2]
    argv = ["ur5e-rrt", "--env", "2", "--start", *map(str, goal), "--goal", *map(str, start)]
    argv += ["--edge-check", "local-planner", "--resolution", "0.05"]
    assert cli([*argv, "--no-gif", "--out", str(tmp_path)]) == 0
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["edge_check"] == "local-planner" and data["resolution"] == 0.05
    path = data["path"]
    assert_valid_path(path, 2, np.deg2rad(goal), np.deg2rad(start))


def test_a_local_planner_path_through_the_wall_is_not_passed_off_as_valid(tmp_path, capsys):
    # At a 2 rad resolution a local-planner edge checks only its end points: the RRT's path
    # crosses the wall, and the run must say so (exit 1), not report a path (exit 0).
    argv = ["ur5e-rrt", "--p-bias", "0", "--edge-check", "local-planner", "--resolution", "2"]
    assert cli([*argv, "--no-gif", "--out", str(tmp_path)]) == 1
    assert "not certified collision free" in capsys.readouterr().err
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["success"] is True and data["path_certified"] is False
    # A dense re-check finds the collision.
    assert first_colliding_segment(np.asarray(data["path"]), 1) is not None
    # With certified edges (the default) the path is certified and the run succeeds.
    assert cli(["ur5e-rrt", "--p-bias", "0", "--no-gif", "--out", str(tmp_path)]) == 0
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["path_certified"] is True and data["resolution"] is None


def test_a_folder_in_the_way_of_an_output_file_is_one_line(tmp_path, capsys):
    (tmp_path / "arm.json").mkdir()
    assert cli(["arm", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "arm.json: a folder of that name is in the way" in err


def test_subcommand_without_a_path_exits_1_and_says_so(tmp_path, capsys):
    assert cli(["ur5e-rrt", "--max-iterations", "1", "--no-gif", "--out", str(tmp_path)]) == 1
    data = read_json(tmp_path / "ur5e_rrt.json")
    assert data["success"] is False and data["path"] is None and data["cost"] is None
    assert "no path" in capsys.readouterr().err
    assert not (tmp_path / "ur5e_rrt.gif").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["ur5e-rrt", "--env", "7"], "--env"),
        (["ur5e-prm", "--n", "0"], "n must be a positive integer"),
        (["ur5e-prm", "--k", "many"], "unknown k rule"),
        (["ur5e-rrt", "--p-bias", "1.5"], "p_bias"),
        (["ur5e-rrt", "--max-step", "0"], "max_step"),
        (["ur5e-rrt", "--resolution", "-1"], "resolution"),
        (["ur5e-prm", "--env", "2", "--start", "80", "-72", "101", "-120", "-90", "-10"], "start"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, message):
    assert cli([*argv, "--no-gif", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


# --- hostile input: every class of defect, in real processes ------------------------------------
# Each case: the arguments (``{out}`` is replaced by a fresh output folder holding one sentinel
# file, ``{tmp}`` by a scratch folder) and what the one stderr line must say. Every case must exit
# 2 with exactly that one line, no traceback, and leave the output folder as it was.

LONG_NAME = "x" * 300
HOSTILE = [
    # Counts that would overflow or could not be honoured (a wrong answer before).
    (["ur5e-rrt", "--edge-check", "local-planner", "--resolution", "1e-300", "--no-gif"],
     "configurations per local-planner edge"),
    (["ur5e-prm", "--edge-check", "local-planner", "--resolution", "1e-300", "--no-gif"],
     "configurations per local-planner edge"),
    (["local-planner", "--resolutions", "1e-300"], "configurations checked over all resolutions"),
    # Work over the bounds.
    (["prm", "--n", "1000000000"], "milestones n = 1e\\+09, over the limit 20,000"),
    (["prm", "--n", "15000", "--k", "500"], "edge checks \\(n k\\) = 7,500,000"),
    (["local-planner", "--resolutions", "1e-7"], "over the limit 1,000,000"),
    (["ball-volume", "--samples", "1000000000"], "Monte-Carlo samples per d"),
    (["sphere-cover", "--samples", "1000000000"], "check points per cover"),
    (["prm-study", "--seeds", "1000"], "seeds \\(about 10 s each\\) = 1,000"),
    (["ur5e-prm", "--n", "100000", "--no-gif"], "milestones n = 100,000"),
    (["ur5e-rrt", "--max-iterations", "1000000000", "--no-gif"], "samples \\(--max-iterations\\)"),
    (["ur5e-rrt", "--max-iterations", "60000", "--no-gif"], "= 60,000, over the limit 50,000"),
    (["inflation-study", "--samples", "50000000"], "samples = 50,000,000"),
    (["ur5e", "0", "0", "0", "0", "0", "0", "--inflation", "1e-9"], "would need about"),
    # Inputs that gave tracebacks.
    (["arm", "--map", "{tmp}/deep.json"], "nested too deeply"),
    (["arm", "--map", "/dev/zero"], "is not a regular file"),
    (["arm", "--map", "{tmp}"], "is not a regular file"),
    (["arm", "--map", "{tmp}/strings.json"], "must be a list of numbers"),
    (["arm", "--map", "{tmp}/bool_start.json"], "START must be a list of numbers"),
    (["arm", "0.1", "0.2", "0.3", "1e400"], "joint angles must be finite numbers"),
    (["ur5e", "1e309", "0", "0", "0", "0", "0"], "must be finite joint angles"),
    (["ur5e", "0", "0", "0", "0", "0", "0", "--inflation", "1e308"], "inflation_factor must be"),
    (["arm", "--map", "{tmp}/twice.json"], "key 'WIDTH' appears twice"),
    (["arm", "--map", "{tmp}/huge.json"], "at most 1e\\+09 map units"),
    (["inflation-study", "--samples-file", "{tmp}"], "is not a regular file"),
    # Options that would be ignored, and unclear messages.
    (["ur5e-prm", "--resolution", "0.05", "--no-gif"], "applies only with --edge-check local"),
    (["ball-volume", "--seed", "-1"], "seed must be an integer >= 0, got -1"),
    (["sphere-cover", "--samples", "0"], "n_points must be a positive integer, got 0"),
    # Output folders that are not normal writable folders (the case's own folder stays as is).
    (["arm", "--out", ""], "--out must name a folder, got an empty path"),
    (["arm", "--out", "/dev"], "special file system"),
    (["arm", "--out", "/sys/run_py_out"], "special file system"),
    (["arm", "--out", "{tmp}/a_file/out"], "which is a file"),
    (["arm", "--out", "{tmp}/a_file"], "is a file, not a folder"),
    (["arm", "--out", "{tmp}/" + LONG_NAME], "File name too long"),
    (["arm", "--out", "{tmp}/loop_a"], "a loop of symbolic links"),
    (["arm", "--out", "{tmp}/dangling"], "is a broken symbolic link"),
    # Round three: output folders that are this package's own.
    (["arm", "--out", "{tmp}/x/.partial"], "a folder named .partial is this package's own"),
    (["arm", "--out", "{tmp}/.lock/y"], "a folder named .lock is this package's own"),
    # Requests no run could finish, even with --force: one line naming the amount.
    (["prm-study", "--seeds", "99999999999999999999", "--force"],
     "seeds .* = 1e\\+20, beyond 20,000, the most any run can do even with --force"),
    (["ball-volume", "--samples", "100000000000000000000", "--force"],
     "Monte-Carlo samples per d = 1e\\+20, beyond"),
    # Numbers too large for a float or for Python's reading of JSON.
    (["arm", "--map", "{tmp}/width400.json"], "WIDTH must be a finite number, got 99999"),
    (["arm", "--map", "{tmp}/width5000.json"],
     "WIDTH must be a finite number, got 99999.*\\.\\.\\."),
    # Unbounded work: a map of 200,000 triangles, long or repeated lists.
    (["arm", "--map", "{tmp}/triangles.json"], "has 30,000 obstacles; a map has at most 1,000"),
    (["arm", "--map", "{tmp}/triangles_7mb.json"],
     "6,400,044 bytes; a map file has at most 1,048,576"),
    (["local-planner", "--resolutions", *[f"{1 + i / 1e4:g}" for i in range(10_000)]],
     "resolutions = 10,000, over the limit 100"),
    (["local-planner", "--resolutions", "0.1", "0.2", "0.1"], "--resolutions gives 0.1 twice"),
    (["inflation-study", "--envs", *["0"] * 1000], "--envs gives 0 1,000 times"),
    (["inflation-study", "--envs", "0", "1", "1", "--samples", "10"], "--envs gives 1 twice"),
    # Samples files: a header of 2^62 rows (overflow warnings before), a value of 1e300.
    (["inflation-study", "--samples-file", "{tmp}/huge_header.npy"],
     "holds an array of shape \\(4611686018427387904, 6\\)"),
    (["inflation-study", "--samples-file", "{tmp}/big_value.npy"],
     "row 1 holds 1e\\+300, beyond \\+-1e\\+06 rad"),
    # Messages that name the bad value, in one line of sane length.
    (["arm", "--map", ""], "argument --map: must name a file, got an empty path"),
    (["tether", "--map", "{tmp}/long_word.json"],
     "QUERY.START_WORD has 100,001 letters \\(\\[1, 1, .*\\.\\.\\.\\]\\); "
     "a word has at most 1,000"),
]  # fmt: skip


@pytest.fixture(scope="module")
def hostile_files(tmp_path_factory) -> Path:
    """The scratch folder ``{tmp}`` of the HOSTILE cases, with their bad maps and links."""
    base = tmp_path_factory.mktemp("hostile")
    (base / "deep.json").write_text('{"WIDTH": ' + "[" * 100_000 + "]" * 100_000 + "}")
    good = {"WIDTH": 300, "HEIGHT": 300}
    (base / "strings.json").write_text(json.dumps({**good, "OBSTACLES": [[["130", 80]] * 3]}))
    bad_start = {**good, "OBSTACLES": [], "START": [True, 0, 0, 0]}
    (base / "bool_start.json").write_text(json.dumps(bad_start))
    (base / "a_file").write_text("not a folder")
    (base / "twice.json").write_text('{"WIDTH": 300, "WIDTH": 200, "HEIGHT": 300, "OBSTACLES": []}')
    (base / "huge.json").write_text(json.dumps({**good, "WIDTH": 10**26, "OBSTACLES": []}))
    (base / "loop_a").symlink_to(base / "loop_b")
    (base / "loop_b").symlink_to(base / "loop_a")
    (base / "dangling").symlink_to(base / "nowhere")
    # Round three.
    (base / "width400.json").write_text(
        '{"WIDTH": ' + "9" * 400 + ', "HEIGHT": 300, "OBSTACLES": []}'
    )
    (base / "width5000.json").write_text(
        '{"WIDTH": ' + "9" * 5000 + ', "HEIGHT": 300, "OBSTACLES": []}'
    )
    triangles = [[[10, 10], [20, 10], [10, 20]]] * 200_000
    (base / "triangles_7mb.json").write_text(json.dumps({**good, "OBSTACLES": triangles}))
    compact = json.dumps({**good, "OBSTACLES": triangles[:30_000]}, separators=(",", ":"))
    (base / "triangles.json").write_text(compact)  # 780 kB, under the size bound
    tether = json.loads((ROOT / "twoD" / "map_tether.json").read_text())
    tether["QUERY"]["START_WORD"] = [1] * 100_000 + [0]
    (base / "long_word.json").write_text(json.dumps(tether))
    with open(base / "huge_header.npy", "wb") as handle:
        header = {"descr": "<f8", "fortran_order": False, "shape": (2**62, 6)}
        np.lib.format.write_array_header_1_0(handle, header)
    big = np.zeros((3, 6))
    big[1, 2] = 1e300
    np.save(base / "big_value.npy", big)
    return base


@pytest.mark.parametrize("case", range(len(HOSTILE)), ids=[" ".join(c[0])[:60] for c in HOSTILE])
def test_hostile_input_is_one_line_exit_2_and_changes_nothing(
    hostile_files, case, tmp_path, monkeypatch, capsys
):
    # run.main in this process, as `python run.py` calls it (test_bad_map_in_a_real_process shows
    # that a real process prints the same one line); --out "" would write into the working
    # folder, so that is the case's own folder.
    argv, pattern = HOSTILE[case]
    out = tmp_path / "out"
    out.mkdir()
    (out / "sentinel.txt").write_text("kept")
    argv = [a.replace("{tmp}", str(hostile_files)) for a in argv]
    if "--out" not in argv:
        argv += ["--out", str(out)]
    monkeypatch.chdir(out)
    status = cli(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert status == 2, (status, err[-800:])
    assert len(lines) == 1 and "Traceback" not in err, err[-800:]
    assert lines[0].startswith("run.py ") and re.search(pattern, lines[0]), lines[0][:800]
    assert len(lines[0]) <= 600, len(lines[0])  # long values are cut
    assert sorted(p.name for p in out.iterdir()) == ["sentinel.txt"]
    assert (out / "sentinel.txt").read_text() == "kept"


def test_a_partial_folder_that_links_elsewhere_is_refused_and_nothing_there_deleted(
    tmp_path, capsys
):
    # A dead run's temporaries would be removed from .partial: through a link, another
    # folder's files would go.
    import subprocess as sp

    out, other = tmp_path / "out", tmp_path / "other"
    out.mkdir()
    other.mkdir()
    child = sp.Popen([sys.executable, "-c", "pass"])
    child.wait()
    for name in (f"{child.pid}-abc-results.json", "thesis.tex"):
        (other / name).write_text("precious")
    (out / ".partial").symlink_to(other)
    status, _, err = run_main(["arm", "--out", str(out)], capsys)
    assert status == 2 and err.count("\n") == 1
    assert ".partial is a symbolic link" in err
    assert sorted(p.name for p in other.iterdir()) == sorted(
        [f"{child.pid}-abc-results.json", "thesis.tex"]
    )
    assert sorted(p.name for p in out.iterdir()) == [".partial"]


def test_a_cable_length_of_zero_is_refused_before_any_line_claims_another(tmp_path, capsys):
    status, out, err = run_main(["tether", "--L", "0", "--out", str(tmp_path)], capsys)
    assert status == 2 and err.strip().splitlines() == [
        "run.py tether: error: L must be positive, got 0.0"
    ]
    assert "L = 100" not in out and "L = 0" in out


# --- interrupts, kills and two runs at once -------------------------------------------------------


def start_process(argv) -> subprocess.Popen:
    """``python run.py *argv`` started in a real process (text output captured)."""
    return subprocess.Popen(
        [sys.executable, str(ROOT / "run.py"), *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_for_lock(out: Path, proc: subprocess.Popen, timeout: float = 30.0) -> None:
    """Wait until ``proc`` holds ``out``'s lock (its work has begun)."""
    import time

    deadline = time.monotonic() + timeout
    while not (out / ".lock").exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the run never took the lock"
        time.sleep(0.02)


def assert_only_whole_files(out: Path) -> None:
    """Every file in ``out`` is whole (its format reads), none is temporary or a lock."""
    names = sorted(p.name for p in out.iterdir())
    assert ".partial" not in names and ".lock" not in names, names
    for path in out.iterdir():
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix in (".png", ".gif"):
            assert iio.imread(path, index=0).size > 0, path
        else:
            raise AssertionError(f"unexpected file {path.name}")


def test_an_interrupt_is_one_line_exit_130_and_leaves_no_temporary(tmp_path):
    import signal
    import time

    out = tmp_path / "out"
    proc = start_process(["prm-study", "--seeds", "10", "--out", str(out)])
    wait_for_lock(out, proc)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.strip().splitlines() == [
        "run.py prm-study: interrupted; no file was left half-written"
    ]
    if out.exists():  # made by the run; removed again if nothing was written
        assert_only_whole_files(out)


SAID = {130: "interrupted", 143: "terminated"}


@pytest.mark.parametrize(
    ("first", "second", "gap"),
    [("SIGINT", "SIGTERM", 0.0), ("SIGINT", "SIGTERM", 0.003), ("SIGTERM", "SIGINT", 0.02)],
)
def test_two_signals_in_quick_succession_give_one_line_and_a_status_that_agrees(
    tmp_path, first, second, gap
):
    # The second signal arrives while the first one's cleanup or report runs: no traceback,
    # one line, the status that line announces, and the cleanup done (no lock, no temporary).
    import signal
    import time

    out = tmp_path / "out"
    proc = start_process(["prm-study", "--seeds", "10", "--out", str(out)])
    wait_for_lock(out, proc)
    time.sleep(0.5)
    proc.send_signal(getattr(signal, first))
    time.sleep(gap)
    proc.send_signal(getattr(signal, second))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode in SAID, (proc.returncode, err[-600:])
    said = SAID[proc.returncode]
    assert err.strip().splitlines() == [f"run.py prm-study: {said}; no file was left half-written"]
    if out.exists():
        assert_only_whole_files(out)


@pytest.mark.parametrize("delay", [0.3, 0.9, 1.6])
def test_a_killed_run_leaves_only_whole_files_after_the_next_run(tmp_path, delay):
    import time

    out = tmp_path / "out"
    out.mkdir()
    # The tether study writes several PNGs and a GIF: kill it somewhere among them.
    proc = start_process(["tether", "--out", str(out)])
    wait_for_lock(out, proc)
    time.sleep(delay)
    proc.kill()
    proc.wait(timeout=30)
    for path in out.iterdir():  # what has a real name is whole already
        if not path.name.startswith("."):
            assert path.suffix in (".json", ".png", ".gif") and path.stat().st_size > 0
    again = run_process(["arm", "--out", str(out)])
    assert again.returncode == 0, again.stderr
    assert_only_whole_files(out)  # the dead run's temporaries and lock are gone


def test_a_second_run_into_a_busy_out_folder_is_refused(tmp_path):
    out = tmp_path / "out"
    busy = start_process(["prm-study", "--seeds", "10", "--out", str(out)])
    try:
        wait_for_lock(out, busy)
        second = run_process(["arm", "--out", str(out)])
        lines = second.stderr.strip().splitlines()
        assert second.returncode == 2 and len(lines) == 1
        assert f"is in use by another run (process {busy.pid})" in lines[0]
        assert not (out / "arm.json").exists()
    finally:
        busy.terminate()
        busy.communicate(timeout=60)
    assert busy.returncode == 143
    assert not (out / ".lock").exists()
