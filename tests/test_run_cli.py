"""The command line: the `arm` subcommand, and bad input as one stderr line with exit status 2."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

import run

ROOT = Path(run.__file__).resolve().parent
RING = [[130, 80], [80, 80], [80, 220], [220, 220], [220, 80], [170, 80], [170, 100]]


def run_main(argv, capsys):
    """run.main(argv) -> (status, stdout, stderr); parser errors exit via SystemExit."""
    try:
        status = run.main(argv)
    except SystemExit as exc:
        status = exc.code
    out, err = capsys.readouterr()
    return status, out, err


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
    proc = subprocess.run(
        [sys.executable, str(ROOT / "run.py"), "arm", "0", "0", "0", "0", "--map", bad],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "invalid JSON at line 1, column 2" in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_out_that_is_a_file_is_one_line_and_exit_2(tmp_path, capsys):
    blocker = write(tmp_path, "out.txt", "not a folder")
    assert run.main(["ball-volume", "--samples", "10", "--out", blocker]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file, not a folder" in err
    assert Path(blocker).read_text() == "not a folder"


def test_help_lists_arm():
    proc = subprocess.run(
        [sys.executable, str(ROOT / "run.py"), "--help"], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0 and "arm" in proc.stdout
