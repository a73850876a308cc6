"""The words of the writeup follow the results: the variants of its sentences that a normal run
does not reach, compiled and read back from the PDF.

Each test writes the study's JSON of made-up runs (through the study's own to_json, so the
analysis is the study's), builds the PDF and checks the sentences its conditionals chose.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import run
from report.extract import generate
from tests.report.conftest import inflation_json, prm_study_json, standin_runs

HAVE_TOOLS = shutil.which("latexmk") is not None and shutil.which("pdftotext") is not None
# CI installs both (.ci/run), so there these tests must run.
NEEDS_PDF = pytest.mark.skipif(
    not HAVE_TOOLS and not os.environ.get("CI"), reason="latexmk or pdftotext is not installed"
)
REPORT = Path(__file__).resolve().parents[2] / "report"


@pytest.fixture
def out(small_run, tmp_path) -> Path:
    copy = tmp_path / "out"
    shutil.copytree(small_run, copy)
    return copy


def write(out: Path, name: str, data: dict) -> None:
    (out / name).write_text(json.dumps(data))


def pdf_text(out: Path) -> str:
    """The text of the PDF built from ``out``, on one line (line and page breaks as spaces)."""
    assert run.main(["report", "--out", str(out)]) == 0
    text = subprocess.run(
        ["pdftotext", str(out / "report.pdf"), "-"], capture_output=True, text=True, check=True
    ).stdout
    return " ".join(text.split())


def base(n: int, k: int, seed: int) -> float:
    """The stand-in's cost: falling with n and k, one more per seed."""
    return 20 - n / 100 - k / 100 + seed


@NEEDS_PDF
def test_one_later_failure_a_joining_seed_and_no_false_negatives(out):
    # Seed 1 of k = 5 finds no path at n = 100 and 300 (after one at 200): one later failure,
    # lost. The seeds are 3 apart, so the mean of k = 5 rises 18.95 -> 19.45 when seed 1 joins at
    # n = 200, and again at n = 400, while seed 0 alone falls.
    runs = standin_runs(
        missing=(("5", 1, 100), ("5", 1, 300)), cost=lambda n, k, s: base(n, k, 0) + 3 * s
    )
    write(out, "prm_study.json", prm_study_json(runs))
    write(out, "inflation_study.json", inflation_json(false_negatives=[0] * 9))
    v = generate(out).text
    assert (v["prm.fail.later.count"], v["prm.fail.later.lost"]) == ("1", "1")
    text = pdf_text(out)
    assert "The other 1 is k = 5, seed 1, at n = 300 after the same seed and rule had" in text
    assert ", each after" not in text
    assert "The mean cost rose in 2 of the 36 steps of n over all rules." in text
    assert "In 2 of them a seed without a path is the cause" in text
    assert "(over 1 seed) to 19.45 at n = 200 (over 2)" in text
    assert "over the 1 seed with a path at both it falls from 18.95 to 17.95" in text
    assert "the 1 seed that joins at n = 200 cost 20.95 on average there" in text
    assert "and here the seeds that failed were the costly ones." in text
    assert "own costs" not in text
    # No seed's cost rose: no largest rise, no "rarer and smaller".
    assert "in which both runs found a path (0%)." in text
    assert "it rose in 0 of 33 steps; for the rules with more" in text
    assert "in 0 of 36 steps." in text and "rarer and smaller" not in text
    # (pdftotext puts a space after the emphasised head.)
    assert "No false negatives were found" in text and "False negatives were rare" not in text
    assert "0 in environment 0 and 0 in environment 1, summed over the factors" in text
    assert "not one of the 100,000 samples put one there" in text


@NEEDS_PDF
def test_several_later_failures_some_never_found_and_own_rises(out):
    # k = 5 seed 0 loses its path at n = 200 and 300; k = 10 seed 2 has none up to n = 200.
    # Every cost rises by 3 - 1 at n = 500: six rises of the mean, all the seeds' own.
    missing = (("5", 0, 200), ("5", 0, 300), ("10", 2, 100), ("10", 2, 200))
    runs = standin_runs(
        seeds=(0, 1, 2),
        missing=missing,
        cost=lambda n, k, s: base(n, k, s) + (3 if n == 500 else 0),
    )
    write(out, "prm_study.json", prm_study_json(runs))
    text = pdf_text(out)
    assert (
        "The other 3 are k = 5, seed 0, at n = 200, 300; k = 10, seed 2, at n = 200, 2 of them "
        "after the same seed and rule had found a path" in text
    )
    assert "The mean cost rose in 6 of the 36 steps of n over all rules." in text
    assert "All 6 are rises of the seeds’ own costs, which 3 seeds do not average out." in text
    assert "a seed without a path is the cause" not in text
    assert "it rose in 9 of 49 steps, by up to 2.00 rad" in text
    # The stand-in's false negatives, 1 + 2 in each environment.
    assert "False negatives were rare" in text and "No false negatives were found" not in text
    assert "3 in environment 0 and 3 in environment 1, summed over the factors" in text
    assert "6 did, over all factors and environments" in text


@NEEDS_PDF
def test_a_failure_never_found_and_one_own_rise(out):
    # k = 5 seed 1 has no path up to n = 200: a later failure that was never a path. Seed 0 of
    # k = 10 costs 5 more at n = 500: the one rise of a mean, and of a seed.
    runs = standin_runs(
        missing=(("5", 1, 100), ("5", 1, 200)),
        cost=lambda n, k, s: base(n, k, s) + (5 if (n, k, s) == (500, 10, 0) else 0),
    )
    write(out, "prm_study.json", prm_study_json(runs))
    text = pdf_text(out)
    assert (
        "The other 1 is k = 5, seed 1, at n = 200: seeds that had found no path with fewer "
        "milestones either." in text
    )
    assert "It is a rise of the seeds’ own costs, which 2 seeds do not average out." in text
    assert "by at most 4.00 rad (k = 10, seed 0, n = 400 → 500)." in text
    assert "it rose in 1 of 34 steps, by up to 4.00 rad; for the rules with more" in text
    assert "in 0 of 36 steps. With more neighbours the rises are rarer and smaller." in text


@NEEDS_PDF
def test_the_inflation_time_trend_follows_its_fit(out):
    # The stand-in's times fall by 10 ms per 0.1 of factor in both environments: a line with
    # R^2 = 1, stated as the fit (not step by step, where two repeats cannot tell 1 ms apart).
    # Environment 1's times below go up and down around 300 ms: no trend.
    text = pdf_text(out)
    assert "falls by 10.0 ms per 0.1 of factor with R2 = 1.00: a trend that explains most" in text
    noisy = [0.30, 0.31, 0.29, 0.32, 0.30, 0.31, 0.29, 0.30, 0.31]
    flat = [0.5 - 0.01 * i for i in range(9)]
    write(out, "inflation_study.json", inflation_json(times={0: flat, 1: noisy}))
    v = generate(out).text
    assert v["inflation.env1.time.fits"] == "0"
    text = pdf_text(out)
    assert "it explains little of the medians’ variation, so the study shows no clear trend" in text
    assert "a trend that explains most" not in text


def test_no_later_failure_in_the_small_run(small_run):
    # The small run's one failure is at n = 100: the sentence on later failures is the short one.
    v = generate(small_run).text
    assert (v["prm.fail.later.count"], v["prm.fail.later.places"]) == ("0", "")


def test_the_report_imports_no_robot_module():
    for path in REPORT.glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        names += [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module]
        robots = [m for m in names if m.split(".")[0] in ("twoD", "threeD", "exercises")]
        # The list of subcommands is plain data (checked below), the one module it may read.
        robots = [m for m in robots if m != "exercises.registry" and m != "exercises"]
        assert robots == [], f"{path.name} imports {robots}"
    # What the report imports of exercises: the registry alone, which imports nothing else.
    registry = (REPORT.parent / "exercises" / "registry.py").read_text(encoding="utf-8")
    tree = ast.parse(registry)
    imports = [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]
    assert [getattr(n, "module", None) for n in imports] == ["__future__", "dataclasses"]
