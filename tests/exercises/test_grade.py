"""run.py grade: submissions built from this package's own files under the course's layout, each
with one planted defect, are caught by the right check; the clean copy passes every check."""

import dataclasses
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString

import run
from exercises import grade
from exercises.grade_planar import touching_arms
from exercises.grade_sandbox import REQUIRED, Sandbox, Task
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment

REPO = Path(run.__file__).resolve().parent
# Short timeouts for the plants that hang: the same checks, less waiting.
FAST = dataclasses.replace(grade.QUICK, timeout=3.0)


def make_submission(folder: Path) -> Path:
    """This package's twoD/, threeD/ and RRTTree.py laid out as the course's skeleton."""
    folder.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.npy")
    for name in ("twoD", "threeD"):
        shutil.copytree(REPO / name, folder / name, ignore=ignore)
    shutil.copy(REPO / "RRTTree.py", folder)
    return folder


def plant(folder: Path, name: str, old: str, new: str) -> None:
    """Replace the one occurrence of ``old`` in the submission's file ``name``."""
    path = folder / name
    text = path.read_text()
    assert text.count(old) == 1, f"cannot plant the defect: {old!r} is not once in {name}"
    path.write_text(text.replace(old, new))


def append(folder: Path, name: str, anchor: str, code: str) -> None:
    """Add ``code`` (an override of a method of the class ``anchor`` names) to file ``name``."""
    path = folder / name
    text = path.read_text()
    assert anchor in text, f"cannot plant the defect: {anchor!r} is not in {name}"
    path.write_text(text + "\n\n" + code)


def grade_rows(folder: Path, tmp_path: Path, only, sizes=grade.QUICK) -> dict:
    """{check name: Row} of the submission in ``folder``, only the checks named."""
    work = tmp_path / "work"
    work.mkdir()
    result = grade.grade(folder, work, only=only, sizes=sizes)
    return {row.check: row for row in result.rows}


def figure_count(figure: str, what: str) -> int:
    """The number after ``what`` in a figure ('false negatives 16 of ...' -> 16)."""
    return int(figure.split(what, 1)[1].split()[0].replace(",", ""))


# --- the clean copy, through the command line ---------------------------------------------------


def test_clean_copy_passes_every_check(tmp_path, capsys, monkeypatch):
    sub = make_submission(tmp_path / "sub")
    before = {p: p.read_bytes() for p in sub.rglob("*") if p.is_file()}
    monkeypatch.chdir(tmp_path)  # relative paths, as typed
    out = tmp_path / "out"
    status = run.main(["grade", "sub", "--quick", "--out", "out"])
    stdout, stderr = capsys.readouterr()
    assert status == 0, stderr
    data = json.loads((out / "grade.json").read_text())
    names = [c["check"] for c in data["checks"]]
    assert len(names) == 16 and len(set(names)) == 16
    failed = [
        (c["check"], c["figure"] or c["error"]) for c in data["checks"] if c["verdict"] != "pass"
    ]
    assert failed == []
    assert data["counts"] == {"pass": 16, "fail": 0, "error": 0}
    # The table on stdout (after the progress lines) and the page: one line per check.
    table = [line for line in stdout.splitlines() if not line.startswith(("grade:", "wrote"))]
    assert table[0].split() == [
        "section",
        "check",
        "verdict",
        "figure",
        "/",
        "first",
        "error",
        "line",
    ]
    for name in names:
        assert sum(name in line and " pass " in line for line in table) == 1, name
    page = (out / "grade.md").read_text()
    assert page.count("| **pass** |") == 16
    # The original is never written, the temporary copy is gone.
    after = {p: p.read_bytes() for p in sub.rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in out.iterdir()) == ["grade.json", "grade.md"]


# --- one planted defect each, found by the right check ------------------------------------------

FK_BACKWARDS = """
def _fk_summed_backwards(self, given_config):
    q = np.asarray(given_config, dtype=float)
    theta = np.cumsum(q[::-1])[::-1]  # link i at q_i + ... + q_4: the wrong order
    steps = self.links[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    return np.cumsum(steps, axis=0)


BuildingBlocks2D.compute_forward_kinematics = _fk_summed_backwards
"""

BY_CROSSES = """
def _validate_by_crosses(self, robot_positions):
    from shapely.geometry import LineString

    pos = np.asarray(robot_positions, dtype=float)
    if len(pos) == 4:
        pos = np.vstack([[0.0, 0.0], pos])
    links = [LineString([pos[i], pos[i + 1]]) for i in range(4)]
    return not any(links[a].crosses(links[b]) for a, b in ((0, 2), (0, 3), (1, 3)))


BuildingBlocks2D.validate_robot = _validate_by_crosses
"""


def test_fk_summing_angles_in_the_wrong_order_fails_both_fk_checks(tmp_path):
    sub = make_submission(tmp_path / "sub")
    append(sub, "twoD/building_blocks.py", "class BuildingBlocks2D", FK_BACKWARDS)
    rows = grade_rows(sub, tmp_path, ["4.2 compute_forward_kinematics", "4.2 compute_distance"])
    assert rows["compute_forward_kinematics (known)"].verdict == "fail"
    assert "wrong on 4 of 5" in rows["compute_forward_kinematics (known)"].figure  # q = 0 agrees
    assert rows["compute_forward_kinematics (random)"].verdict == "fail"
    assert rows["compute_distance"].verdict == "pass"


def test_crosses_instead_of_an_exact_intersection_misses_the_touching_links(tmp_path):
    sub = make_submission(tmp_path / "sub")
    append(sub, "twoD/building_blocks.py", "class BuildingBlocks2D", BY_CROSSES)
    rows = grade_rows(sub, tmp_path, ["4.2 validate_robot", "4.2 config_validity_checker"])
    row = rows["validate_robot"]
    assert row.verdict == "fail"
    # Every exact contact is missed; proper crossings among the random arms are found.
    assert figure_count(row.figure, "false negatives") == len(touching_arms())
    assert figure_count(row.figure, "false positives") == 0
    assert rows["config_validity_checker"].verdict == "pass"  # it does not use validate_robot


def test_the_floor_ignored_gives_false_negatives_in_every_environment(tmp_path):
    sub = make_submission(tmp_path / "sub")
    # The checker's verdicts (collide); its clearances (certified edges) keep the floor.
    low = "ends.\n        low = np.minimum(start[fl, 2], end[fl, 2])\n"
    old = low + "        hit = np.any(low < model.floor, axis=0)"
    plant(sub, "threeD/collision.py", old, low + "        hit = np.zeros(low.shape[1], dtype=bool)")
    rows = grade_rows(sub, tmp_path, ["5.2.2-3", "5.2.3"])
    collision = [r for name, r in rows.items() if name.startswith("is_in_collision")]
    assert len(collision) == 5
    for row in collision:
        assert row.verdict == "fail", row
        assert figure_count(row.figure, "false negatives") > 0
        assert figure_count(row.figure, "false positives") == 0
    assert rows["self-collision pairs"].verdict == "pass"  # its inputs are above the floor


def test_degrees_for_radians_in_the_collision_check_fails_it(tmp_path):
    sub = make_submission(tmp_path / "sub")
    code = (
        "_in_collision = BuildingBlocks3D.is_in_collision\n\n\n"
        "def _in_degrees(self, conf):\n"
        "    return _in_collision(self, np.deg2rad(conf))  # conf is in radians already\n\n\n"
        "BuildingBlocks3D.is_in_collision = _in_degrees\n"
    )
    append(sub, "threeD/building_blocks.py", "class BuildingBlocks3D", code)
    rows = grade_rows(sub, tmp_path, ["5.2.2-3 is_in_collision (env 1,", "5.2.1"])
    # Radians read as degrees are angles near 0, where the arm collides: every free
    # configuration is called colliding.
    for name in ("is_in_collision (env 1, inflation 1)", "is_in_collision (env 1, inflation 1.5)"):
        row = rows[name]
        assert row.verdict == "fail"
        free = int(row.figure.split(" free")[0].rsplit(" of ", 1)[1].replace(",", ""))
        assert free > 0 and figure_count(row.figure, "false positives") == free
    assert rows["sample"].verdict == "pass"


def test_a_local_planner_checking_one_configuration_too_few_fails_the_count(tmp_path):
    sub = make_submission(tmp_path / "sub")
    old = "np.ceil(np.round(ratio, 9)) + 1.0)"
    plant(sub, "threeD/edge_checks.py", old, "np.ceil(np.round(ratio, 9)))")
    rows = grade_rows(sub, tmp_path, ["5.2.4"])
    row = rows["local_planner configurations"]
    assert row.verdict == "fail"
    assert "at resolution 0.1 rad not the rule's 14 configurations" in row.figure


def test_run_prm_returning_a_path_through_the_obstacle_fails(tmp_path):
    sub = make_submission(tmp_path / "sub")
    code = (
        "def _straight_through(self, num_coords=100, k=5):\n"
        "    return [self.start, self.goal]\n\n\n"
        "PRMController.run_PRM = _straight_through\n"
    )
    append(sub, "twoD/prm.py", "class PRMController", code)
    row = grade_rows(sub, tmp_path, ["4.3"])["run_PRM"]
    assert row.verdict == "fail"
    assert row.figure.startswith("1 of 1 edges collide")


@pytest.mark.parametrize(
    "body, error",
    [
        ("raise NotImplementedError", "NotImplementedError (twoD/building_blocks.py:"),
        ("import os; os._exit(3)", "the process exited with status 3"),
        ("return np.ones(2**40)", "MemoryError"),
    ],
)
def test_a_raise_or_a_crash_is_that_checks_error_and_the_others_run(tmp_path, body, error):
    sub = make_submission(tmp_path / "sub")
    code = f"def _broken(self, prev_config, next_config):\n    {body}\n\n\n"
    code += "BuildingBlocks2D.compute_distance = _broken\n"
    append(sub, "twoD/building_blocks.py", "class BuildingBlocks2D", code)
    rows = grade_rows(sub, tmp_path, ["4.2"])
    assert rows["compute_distance"].verdict == "error"
    assert error in rows["compute_distance"].error
    assert len(rows) == 6
    assert all(r.verdict == "pass" for name, r in rows.items() if name != "compute_distance")


def test_an_infinite_loop_times_out_and_the_group_goes_on(tmp_path):
    sub = make_submission(tmp_path / "sub")
    code = "def _forever(self, goal_conf):\n    while True:\n        pass\n\n\n"
    code += "BuildingBlocks3D.sample = _forever\n"
    append(sub, "threeD/building_blocks.py", "class BuildingBlocks3D", code)
    rows = grade_rows(sub, tmp_path, ["5.2.1", "5.2.2-3 is_in_collision (env 0"], FAST)
    assert rows["sample"].verdict == "error"
    assert rows["sample"].error.startswith("timed out after 3 s, in threeD/building_blocks.py:")
    assert rows["is_in_collision (env 0, inflation 1)"].verdict == "pass"


def test_answers_of_the_wrong_shape_fail_with_the_shapes(tmp_path):
    sub = make_submission(tmp_path / "sub")
    code = (
        "_fk = BuildingBlocks2D.compute_forward_kinematics\n\n\n"
        "def _with_base(self, given_config):\n"
        "    return np.vstack([np.zeros(2), _fk(self, given_config)])\n\n\n"
        "BuildingBlocks2D.compute_forward_kinematics = _with_base\n"
    )
    append(sub, "twoD/building_blocks.py", "class BuildingBlocks2D", code)
    rows = grade_rows(sub, tmp_path, ["4.2 compute_forward_kinematics (known)"])
    row = rows["compute_forward_kinematics (known)"]
    assert row.verdict == "fail"
    assert row.figure == "answers of the wrong kind: answers of shape (5, 2), expected (4, 2)"


# --- the references ----------------------------------------------------------------------------


def test_the_exact_contacts_touch_and_crosses_misses_them():
    """Each touching arm's links meet (shapely's exact intersects, integer coordinates) and no
    pair crosses; this package's validate_robot calls every one self-colliding."""
    bb = BuildingBlocks2D(MapEnvironment(str(REPO / "twoD" / "map_mp.json")))
    arms = touching_arms()
    assert len(arms) == 16 and np.array_equal(arms, np.round(arms))
    for arm in arms:
        links = [LineString(arm[i : i + 2]) for i in range(4)]
        lengths = [line.length for line in links]
        assert lengths == [80.0, 70.0, 40.0, 40.0]
        pairs = [(0, 2), (0, 3), (1, 3)]
        assert any(links[a].intersects(links[b]) for a, b in pairs)
        assert not any(links[a].crosses(links[b]) for a, b in pairs)
    assert not np.any(bb.validate_robot(arms))


# --- the sandbox -------------------------------------------------------------------------------


def test_the_child_imports_the_copy_and_not_this_package(tmp_path):
    sub = make_submission(tmp_path / "sub")
    work = tmp_path / "work"
    work.mkdir()
    sandbox = Sandbox(sub, work)
    names = ["twoD", "threeD", "RRTTree", "exercises", "outputs", "cli", "run", "report"]
    task = Task("probe", "sandbox", {"modules": names})
    seen = sandbox.run([task])["probe"].result
    copy = str((work / "submission").resolve())
    assert seen["cwd"] == copy and seen["sys_path"][0] == copy
    assert not any(str(REPO) == p or p.startswith(str(REPO) + os.sep) for p in seen["sys_path"])
    for name in ("twoD", "threeD", "RRTTree"):
        assert seen["origins"][name].startswith(copy + os.sep), name
    for name in ("exercises", "outputs", "cli", "run", "report"):
        assert seen["importable"][name] is False, name
    assert seen["mplbackend"] == "Agg"
    assert seen["memory_limit"] == sandbox.limits.memory_mb * 2**20


@pytest.mark.parametrize(
    "make, message", [("none", "no submission folder"), ("empty", "not laid out")]
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, make, message):
    folder = tmp_path / "sub"
    if make == "empty":
        (folder / "twoD").mkdir(parents=True)
    status = run.main(["grade", str(folder), "--out", str(tmp_path / "out")])
    out, err = capsys.readouterr()
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("run.py grade: error: ") and message in err
    if make == "empty":
        assert REQUIRED[0] in err
    assert not (tmp_path / "out").exists()


def test_a_submission_over_the_size_bound_is_refused_before_any_copy(tmp_path, capsys, monkeypatch):
    from exercises import bounds

    sub = make_submission(tmp_path / "sub")
    files = sum(1 for p in sub.rglob("*") if p.is_file())
    counted = grade.BOUNDS["grade"][0]
    small = (bounds.Bound(counted.what, 10, counted.amount),)
    monkeypatch.setitem(grade.BOUNDS, "grade", small)
    status = run.main(["grade", str(sub), "--out", str(tmp_path / "out")])
    _, err = capsys.readouterr()
    assert status == 2 and err.count("\n") == 1
    assert f"files in the submission folder (copied) = {files}, over the limit 10" in err
    assert not (tmp_path / "out").exists()


def test_an_interrupt_stops_the_child_and_leaves_no_temporary_folder(tmp_path):
    sub = make_submission(tmp_path / "sub")
    code = "def _forever(self, prev_config, next_config):\n    while True:\n        pass\n\n\n"
    code += "BuildingBlocks2D.compute_distance = _forever\n"
    append(sub, "twoD/building_blocks.py", "class BuildingBlocks2D", code)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, str(REPO / "run.py"), "grade", str(sub), "--quick", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    for line in proc.stdout:
        if "4.2 planar arm" in line:
            break
    time.sleep(1.0)  # the child is in its loop now
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.strip() == "run.py grade: interrupted; no file was left half-written"
    assert not out.exists() or list(out.iterdir()) == []
    children = []
    for entry in Path("/proc").iterdir():
        try:
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        if str(out).encode() in cmdline:
            children.append(entry.name)
    assert children == []
