"""The writeup: numbers from the result files, clear errors for missing inputs, the PDF, the zip."""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

import run
from report import build, submission
from report.extract import generate, write_numbers
from report.values import fixed, integer, percent, sci, seconds, sig, word

HAVE_LATEXMK = shutil.which("latexmk") is not None
# The writeup's limits: its pages, its closing section (the one place that speaks of the
# software) and the words that may appear only there.
MAX_PAGES = 15
REPRODUCTION = "Reproducing these results"
SOFTWARE_WORDS = [
    re.compile(pattern, re.IGNORECASE)
    for pattern in (
        r"\bJSON\b",
        r"run\.py",
        r"\bsubcommands?\b",
        r"\btest(s|ed|ing)?\b",
        r"test suite",
        r"command line",
        r"output folder",
        r"result files?",
        r"\bmacros?\b",
        r"this writeup is generated",
        r"typed by hand",
        r"\bGIFs?\b",
    )
]
# CI installs LaTeX (.ci/run), so there the PDF tests must run: skipping them is not allowed.
NEEDS_LATEXMK = pytest.mark.skipif(
    not HAVE_LATEXMK and not os.environ.get("CI"), reason="latexmk is not installed"
)


@pytest.fixture
def out(small_run, tmp_path) -> Path:
    """A private copy of the small run, free to modify."""
    copy = tmp_path / "out"
    shutil.copytree(small_run, copy)
    return copy


def edit_json(path: Path, change) -> None:
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


# --- formatting ----------------------------------------------------------------------------------


def test_number_formats_by_hand():
    assert fixed(-1.25, 1) == r"\ensuremath{-}1.2"  # round half to even, as Python formats
    assert fixed(3.14159, 2) == "3.14"
    assert sig(0.012345, 3) == "0.0123"
    assert sig(1234.6, 2) == "1235"  # integer digits kept, never exponent notation
    assert integer(100000) == "100{,}000"
    assert percent(0.19) == r"19.0\%"
    assert sci(2.34e16) == r"\ensuremath{2.3\times 10^{16}}"
    assert sci(1e6) == r"\ensuremath{10^{6}}"
    assert seconds(0.0123) == r"12.3\,ms"
    assert seconds(2.5) == r"2.50\,s"
    assert word([4, -1]) == r"\ensuremath{o_{4}\,o_{1}^{-1}}"
    assert word([]) == r"\ensuremath{\varepsilon}"


# --- numbers.tex ---------------------------------------------------------------------------------


def test_numbers_are_the_results(small_run):
    v = generate(small_run).text
    # Section 2 warm-up, by hand: 1 - 0.9^2 and 1 - 0.9^9.
    assert v["ball.warmup.d2.eta"] == percent(1 - 0.9**2) == r"19.0\%"
    assert v["ball.warmup.d9.eta"] == percent(1 - 0.9**9) == r"61.3\%"
    assert v["ball.warmup.d2.option"].startswith("(c)")
    assert v["ball.warmup.d9.option"].startswith("(d)")
    # Sphere covers: R_k = r sqrt(1 + (5/k)^2).
    assert v["cover.1.radius"] == "5.099"  # sqrt(26)
    assert v["cover.10.radius"] == "1.118"  # sqrt(1.25)
    assert v["cover.2.centres"] == r"\ensuremath{x \in \{2.5r, 7.5r\}}"
    # PRM stand-in: cost 20 - n/100 - k/100 + seed, k = ceil(10 ln 700) = 66, seeds 0 and 1.
    assert v["prm.tenlogn.n700.k"] == "66"
    assert v["prm.tenlogn.n700.cost"] == fixed(np.mean([20 - 7 - 0.66, 20 - 7 - 0.66 + 1]), 2)
    assert v["prm.k5.n100.succ"] == "1/2"
    assert v["prm.fail"] == "1"
    assert v["prm.fail.where"] == "$n=100$"
    # Planar forward kinematics at the spec's start (a real run): 80 (cos 0.78, sin 0.78), then
    # links 2-4 along x.
    x1, y1 = 80 * math.cos(0.78), 80 * math.sin(0.78)
    assert v["arm.ee"] == rf"\ensuremath{{({x1 + 150:.1f}, {y1:.1f})}}"
    # Local planner (a real run): the joint-space distance of the spec's conf1 -> conf2.
    conf1, conf2 = (
        np.deg2rad([80, -72, 101, -120, -90, -10]),
        np.deg2rad([20, -90, 90, -90, -90, -10]),
    )
    assert v["lp.dist"] == f"{np.linalg.norm(conf2 - conf1):.4f}"
    assert v["lp.m2.r0.1.count"] == str(math.ceil(np.linalg.norm(conf2 - conf1) / 0.1) + 1)
    # Inflation stand-in: false negatives 1 + 2 in each environment.
    assert v["inflation.env0.fn.total"] == "3"
    assert v["inflation.env1.f1.8.hits"] == integer(60_000 + 5000 * 8)
    # UR5e PRM stand-in: the straight motion's weighted length, by hand, and its detour factor.
    dq = np.deg2rad([20, -90, 90, -90, -90, -10]) - np.deg2rad([80, -72, 101, -120, -90, -10])
    straight = math.sqrt(np.dot([0.4, 0.3, 0.2, 0.1, 0.07, 0.05], dq**2))
    assert v["urprm.straight"] == f"{straight:.3f}"
    assert v["urprm.detour"] == sig(1.5 / straight, 2)
    # The example PRM run against the study's run of its point (k = ceil(10 ln n), seed 0,
    # n = 700): the stand-in study's run costs 20 - 7 - 0.66 and keeps 700 * 66 // 2 edges in
    # 700 * 66 * 1e-5 s, the example 7.25 and 12,345 in 0.8 s: another roadmap, 1.7 times apart.
    assert (v["path.study.found"], v["path.study.same"]) == ("1", "0")
    assert v["path.study.cost"] == fixed(20 - 7 - 0.66, 2)
    assert v["path.study.edges"] == integer(700 * 66 // 2)
    assert v["path.study.ratio"] == sig(0.8 / (700 * 66 * 1e-5), 2)
    # The share of valid configurations, as the stand-in states it: 4.7% of 1,000.
    assert (v["path.valid.share"], v["path.valid.samples"]) == (r"4.7\%", "1{,}000")


def test_changing_a_result_changes_the_text(out):
    edit_json(out / "prm.json", lambda d: d.update(cost=9.87))
    text = write_numbers(out).read_text()
    assert r"\defval{path.cost}{9.87}" in text
    edit_json(out / "prm.json", lambda d: d.update(cost=1.23))
    assert r"\defval{path.cost}{1.23}" in write_numbers(out).read_text()


def test_every_value_the_text_quotes_is_generated(small_run):
    values = generate(small_run)
    build.check(values, small_run)  # raises when a key or figure is missing
    assert build.used_keys(build.tex_sources()) <= values.text.keys()


# --- errors ---------------------------------------------------------------------------------------


def test_missing_file_names_the_subcommand_that_makes_it(out, capsys):
    (out / "prm_study.json").unlink()
    (out / "tether.json").unlink()
    with pytest.raises(FileNotFoundError) as err:
        generate(out)
    assert "prm_study.json (python run.py prm-study)" in str(err.value)
    assert "tether.json (python run.py tether)" in str(err.value)
    assert run.main(["report", "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "prm_study.json (python run.py prm-study)" in lines[0]


def test_missing_key_names_the_file_and_subcommand(out):
    edit_json(out / "ball_volume.json", lambda d: d.pop("warmup"))
    with pytest.raises(ValueError, match=r"ball_volume\.json: no 'warmup'.*run\.py ball-volume"):
        generate(out)


def test_malformed_value_names_the_file_and_subcommand(out, capsys):
    edit_json(out / "collision_demo.json", lambda d: d.update(snapshots=[{"name": 3}]))
    with pytest.raises(ValueError, match=r"collision_demo\.json.*run\.py collision-demo"):
        generate(out)
    assert run.main(["report", "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_missing_figure_names_the_subcommand(out):
    (out / "collision_env1_wall.png").unlink()
    with pytest.raises(FileNotFoundError, match=r"collision_env1_wall\.png \(python run\.py "
                       r"collision-demo\)"):  # fmt: skip
        build.check(generate(out), out)


def test_text_quoting_an_unknown_value_is_reported(small_run, tmp_path):
    source = tmp_path / "extra.tex"
    source.write_text("The cost is \\val{prm.nosuch}. % \\val{ignored.in.comment}\n")
    with pytest.raises(ValueError) as err:
        build.check(generate(small_run), small_run, [source])
    assert "prm.nosuch" in str(err.value)
    assert "ignored.in.comment" not in str(err.value)
    assert "prm_study.json (python run.py prm-study)" in str(err.value)


def test_without_latexmk_numbers_are_written_and_packages_named(out, monkeypatch, capsys):
    monkeypatch.setattr(build, "latexmk_available", lambda: False)
    assert run.main(["report", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "apt-get install latexmk texlive-latex-recommended" in printed
    assert (out / "numbers.tex").is_file()
    assert not (out / "report.pdf").exists()


# --- the PDF ---------------------------------------------------------------------------------


@NEEDS_LATEXMK
@pytest.mark.skipif(
    shutil.which("pdftotext") is None, reason="pdftotext (poppler-utils) reads the PDF's text"
)
def test_report_pdf_builds_says_the_numbers_of_the_run_and_works_inside_out(
    out, capsys, monkeypatch
):
    import tempfile

    def no_tmp(*args, **kwargs):
        raise AssertionError("the build must not use the system's temporary folder")

    monkeypatch.setattr(tempfile, "TemporaryDirectory", no_tmp)
    edit_json(out / "prm.json", lambda d: d.update(cost=4.321))
    assert run.main(["report", "--out", str(out)]) == 0
    pdf = out / "report.pdf"
    assert pdf.read_bytes().startswith(b"%PDF")
    assert f"wrote {pdf}" in capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir() if p.name.startswith(".")) == []  # no temporaries
    raw = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True)
    text = " ".join(raw.stdout.split())  # line breaks fall anywhere
    assert "cost 4.32" in text
    assert "61.3%" in text
    for title in ("Tethered robots", "PRM", "local planner", "Inflation factor"):
        assert title in text
    # The writeup's length and voice: at most 15 pages (pdftotext ends every page with a form
    # feed), and nothing about the software before the closing section that reproduces it.
    assert 0 < raw.stdout.count("\f") <= MAX_PAGES
    assert text.count(REPRODUCTION) == 1
    body = text[: text.index(REPRODUCTION)]
    assert len(body) > 20_000  # the whole answer comes before it
    found = {word.pattern: m.group(0) for word in SOFTWARE_WORDS if (m := word.search(body))}
    assert found == {}, f"software words before '{REPRODUCTION}': {found}"
    after = text[text.index(REPRODUCTION) :]
    for said in ("run.py all", "JSON", "GIF", "python -m pytest", "run.py grade"):
        assert said in after
    # Every float on the page of its first mention or the next.
    placed = float_pages(raw.stdout)
    assert len(placed) >= 15
    astray = {name: pages for name, pages in placed.items() if pages[0] - pages[1] not in (0, 1)}
    assert astray == {}, f"floats (caption page, first mention page) away from their text: {astray}"


def float_pages(pdf_text: str) -> dict[str, tuple[int, int | None]]:
    """Per float of the PDF's text (pages split by form feeds) the page of its caption
    ("Figure 3:") and of its first mention in the text ("figure 3", "figures 9 and 10", "table
    3"), 1-based; None when it is never mentioned."""
    captions: dict[str, int] = {}
    mentions: dict[str, int] = {}
    for page, content in enumerate(pdf_text.split("\f"), start=1):
        flat = " ".join(content.split())
        for kind, number in re.findall(r"\b(Figure|Table) (\d+):", flat):
            captions.setdefault(f"{kind.lower()} {number}", page)
        for kind, first, second in re.findall(
            r"\b(figure|table)s? (\d+)(?!\d|:)(?: and (\d+))?", flat, re.IGNORECASE
        ):
            for number in (first, second):
                if number:
                    mentions.setdefault(f"{kind.lower()} {number}", page)
    return {name: (page, mentions.get(name)) for name, page in captions.items()}


@NEEDS_LATEXMK
def test_latex_error_is_one_line_and_keeps_the_log(out, capsys, monkeypatch):
    # A result file cannot carry TeX into the text (report.schema refuses it first), so the
    # error is made in the values themselves.
    made = build.generate

    def with_an_undefined_macro(out_dir):
        values = made(out_dir)
        values.text["tether.ex.ghnodes"] = "\\nosuchmacro"
        return values

    monkeypatch.setattr(build, "generate", with_an_undefined_macro)
    assert run.main(["report", "--out", str(out)]) == 2  # a failed build is one line
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "LaTeX failed" in err[0] and "Undefined control sequence" in err[0]
    assert (out / "report.log").is_file()
    assert not (out / "report.pdf").exists()


# --- the submission --------------------------------------------------------------------------


def test_submission_zips_the_committed_files_and_the_pdf(tmp_path):
    (tmp_path / "report.pdf").write_bytes(b"%PDF-1.5 stand-in")
    assert run.main(["submission", "--out", str(tmp_path)]) == 0

    def git(*args):
        return subprocess.run(
            ["git", *args], cwd=Path(run.__file__).resolve().parent, capture_output=True, check=True
        ).stdout

    committed = set(git("ls-tree", "-r", "--name-only", "HEAD").decode().split())
    with zipfile.ZipFile(tmp_path / "submission.zip") as zf:
        names = {n for n in zf.namelist() if not n.endswith("/")}
        assert names == committed | {"report.pdf"}
        assert zf.read("report.pdf") == b"%PDF-1.5 stand-in"
        assert zf.read("run.py") == git("show", "HEAD:run.py")
    assert "run.py" in committed and "report/report.tex" in committed


def test_submission_leaves_out_and_reports_uncommitted_work(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()

    def git(*args):
        subprocess.run(["git", *args], cwd=repo, capture_output=True, check=True)

    git("init", "-q")
    (repo / "a.py").write_text("x = 1\n")
    git("add", "a.py")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "a")
    (repo / "a.py").write_text("x = 2\n")
    (repo / "new.py").write_text("y = 1\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.pdf").write_bytes(b"%PDF-1.5")
    path, count, changes = submission.pack(out, root=repo)
    with zipfile.ZipFile(path) as zf:
        assert sorted(zf.namelist()) == ["a.py", "report.pdf"]
        assert zf.read("a.py") == b"x = 1\n"
    assert count == 1 and len(changes) == 2


def test_submission_without_pdf_says_how_to_build_it(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"python run\.py report"):
        submission.pack(tmp_path)
    assert not (tmp_path / "submission.zip").exists()


def test_ci_installs_the_tex_packages_the_report_names():
    script = (Path(__file__).resolve().parents[2] / ".ci" / "run").read_text()
    assert all(package in script.split() for package in build.TEX_PACKAGES.split())


@pytest.mark.parametrize("constant", ["NaN", "Infinity", "-Infinity"])
def test_a_result_file_with_nan_is_one_line_and_exit_2(out, capsys, constant):
    path = out / "ball_volume.json"
    text = path.read_text()
    path.write_text(text.replace('"eta": {', f'"bad": {constant}, "eta": {{', 1))
    assert run.main(["report", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"holds {constant}, not a number" in err[0]
