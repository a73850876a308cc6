"""Result files are input: a damaged, stale or hand-edited one is refused in one line naming the
file and the key, never formatted into a wrong number, never carries TeX into the text, never
ends in a traceback. And the submission packs only a regular file that is a PDF."""

from __future__ import annotations

import copy
import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import run
from report.extract import EXTRACTORS, generate, render
from report.submission import pack

INJECTION = "\\input{/etc/passwd}"


@pytest.fixture
def out(small_run, tmp_path) -> Path:
    copy_ = tmp_path / "out"
    shutil.copytree(small_run, copy_)
    return copy_


def edit(path: Path, change) -> None:
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


def refused(out: Path, name: str, pattern: str, capsys) -> None:
    """generate refuses ``out``'s ``name`` with a message matching ``pattern``, and
    ``run.py report`` says so in one line with exit status 2, writing no numbers.tex."""
    with pytest.raises(ValueError, match=pattern):
        generate(out, [name])
    (out / "numbers.tex").unlink(missing_ok=True)
    assert run.main(["report", "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and re.search(pattern, lines[0]), lines
    assert not (out / "numbers.tex").exists()


# --- TeX from a result file -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "change", "pattern"),
    [
        ("prm.json", lambda d: d.update(k_rule_tex=INJECTION), r"prm\.json: k_rule_tex must be"),
        (
            "ur5e_prm.json",
            lambda d: d.update(k_rule_tex="$k$" + INJECTION),
            r"ur5e_prm\.json: k_rule_tex must be",
        ),
        (
            "prm_study.json",
            lambda d: d["k_rule_labels"]["5"].update(tex=INJECTION),
            r"prm_study\.json: k_rule_labels\.5\.tex must be",
        ),
        (
            "tether.json",
            lambda d: d["example"].update(map="map_" + INJECTION),
            r"tether\.json: example\.map must be a file name",
        ),
        (
            "ur5e_rrt.json",
            lambda d: d.update(edge_check=INJECTION),
            r"ur5e_rrt\.json: edge_check must be one of \['certified', 'local-planner'\]",
        ),
        (
            "inflation_study.json",
            lambda d: d["0"].update(samples_source="file /tmp/" + INJECTION),
            r"inflation_study\.json: 0\.samples_source must be",
        ),
        (
            "collision_demo.json",
            lambda d: d["snapshots"][0].update(file="x}" + INJECTION + ".png"),
            r"collision_demo\.json: snapshots\[0\]\.file must be a figure's file name",
        ),
        (
            "collision_demo.json",
            lambda d: d["snapshots"][1]["collisions"].update(floor=[INJECTION]),
            r"collision_demo\.json: snapshots\[1\]\.collisions\.floor\[0\] must be one of",
        ),
        (
            "arm.json",
            lambda d: d.update(reasons=[INJECTION]),
            r"arm\.json: reasons\[0\] must be one of",
        ),
    ],
)
def test_tex_in_a_result_file_is_refused(out, capsys, name, change, pattern):
    edit(out / name, change)
    refused(out, name, pattern, capsys)


def test_the_labels_the_studies_write_are_taken(small_run):
    from exercises.prm_analysis import rule_labels
    from report import schema
    from twoD.k_rules import K_RULE_TABLE

    text = generate(small_run).text
    assert text["path.rule"] == r"$k=\lceil 10\ln n\rceil$"
    src = EXTRACTORS["prm.json"][0]
    for label in [rule.tex for rule in K_RULE_TABLE] + [rule_labels("17")["tex"]]:
        schema.TEX_LABEL.check(label, "k_rule_tex", src)
    for bad in (INJECTION, "$k$}", "{", "$k", r"\lceilx", r"\texttt{a}\relax", "%", "a\nb"):
        with pytest.raises(ValueError, match="k_rule_tex must be a TeX label"):
            schema.TEX_LABEL.check(bad, "k_rule_tex", src)


# --- numbers no study writes ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "change", "pattern"),
    [
        # null printed "nan\%" in 11 places of the PDF.
        (
            "ball_volume.json",
            lambda d: d["eta"][next(iter(d["eta"]))].__setitem__(0, None),
            r"ball_volume\.json: eta\.0\.\d+\[0\] must be a number in \[0, 1\], got None",
        ),
        ("prm.json", lambda d: d.update(cost=-5.0), r"prm\.json: cost must be a number above 0"),
        # 0 divided the planners' costs and times.
        ("ur5e_prm.json", lambda d: d.update(cost=0), r"ur5e_prm\.json: cost must be a number"),
        ("ur5e_rrt.json", lambda d: d.update(runtime_s=0), r"ur5e_rrt\.json: runtime_s must be"),
        (
            "prm.json",
            lambda d: d["shortcut"].update(cost_after=0.0),
            r"prm\.json: shortcut\.cost_after must be a number above 0",
        ),
        (
            "prm_study.json",
            lambda d: d["summary"][3].update(runtime_median="fast"),
            r"prm_study\.json: summary\[3\]\.runtime_median must be a number above 0",
        ),
        (
            "local_planner.json",
            lambda d: d["rows"][0].update(configs_checked=2.5),
            r"local_planner\.json: rows\[0\]\.configs_checked must be a whole number",
        ),
        (
            "tether.json",
            lambda d: d["many"]["timing"]["gh"].update(repeats=True),
            r"tether\.json: many\.timing\.gh\.repeats must be a whole number",
        ),
        (
            "sphere_cover.json",
            lambda d: d["1"].update(n_points_checked=1e15),
            r"sphere_cover\.json: 1\.n_points_checked must be a whole number in \[1, 1e\+12\]",
        ),
    ],
)
def test_an_implausible_number_is_refused_naming_the_file_and_key(
    out, capsys, name, change, pattern
):
    edit(out / name, change)
    refused(out, name, pattern, capsys)


def test_a_number_beyond_float_range_is_refused(out, capsys):
    # 1e400 reads as infinity: it was an OverflowError when formatted as a count.
    path = out / "sphere_cover.json"
    path.write_text(
        re.sub(r'"n_points_checked": \d+', '"n_points_checked": 1e400', path.read_text())
    )
    refused(out, "sphere_cover.json", r"n_points_checked must be a whole number.*got inf", capsys)


def test_a_deeply_nested_result_file_is_named_as_such(out, capsys):
    (out / "arm.json").write_text("[" * 100_000 + "]" * 100_000)
    refused(out, "arm.json", r"arm\.json: not JSON \(nested too deeply\)", capsys)


# --- whatever a file holds: a one-line refusal or clean text ----------------------------------


HOSTILE_VALUES = [INJECTION, None, -1, 0, "__1e400__", True, {}, [], "x" * 5000, 1e300]


def leaves(data, path=()):
    """(path, value) of every leaf of a JSON value; a path is a tuple of keys and indices."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from leaves(value, (*path, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from leaves(value, (*path, i))
    else:
        yield path, data


def replaced(data, path, value):
    data = copy.deepcopy(data)
    node = data
    for step in path[:-1]:
        node = node[step]
    node[path[-1]] = value
    return data


def test_any_value_anywhere_is_refused_in_one_line_or_formats_cleanly(small_run, tmp_path):
    rng = np.random.default_rng(25)
    out = tmp_path / "out"
    out.mkdir()
    cases = 0
    for name in EXTRACTORS:
        data = json.loads((small_run / name).read_text())
        paths = [p for p, _ in leaves(data)]
        strings = [p for p, v in leaves(data) if isinstance(v, str)]
        chosen = {paths[i] for i in rng.choice(len(paths), min(15, len(paths)), replace=False)}
        for path in sorted(chosen | set(strings[:30]), key=str):
            for value in HOSTILE_VALUES:
                text = json.dumps(replaced(data, path, value)).replace('"__1e400__"', "1e400")
                (out / name).write_text(text)
                cases += 1
                try:
                    rendered = render(generate(out, [name]))
                except ValueError as exc:  # FileNotFoundError is one too
                    message = str(exc)
                    assert "\n" not in message and name in message, (path, value, message)
                    assert len(message) < 600, (path, value, len(message))
                    continue
                assert "\\input" not in rendered and "x" * 100 not in rendered, (name, path)
                assert not re.search(r"\b(nan|inf)\b", rendered), (name, path, value)
    assert cases > 800


# --- every value an extractor reads is in its file's schema ---------------------------------------


class Tracked(dict):
    """A JSON object that records which of its keys are read (``*``: all, by iteration)."""

    reads: list = []

    def at(self, path):
        self.path = path
        return self

    def _note(self, key):
        Tracked.reads.append((self.path, key))

    def __getitem__(self, key):
        self._note(key)
        return super().__getitem__(key)

    def get(self, key, default=None):
        self._note(key)
        return super().get(key, default)

    def __contains__(self, key):
        self._note(key)
        return super().__contains__(key)

    def __iter__(self):
        self._note("*")
        return super().__iter__()

    def items(self):
        self._note("*")
        return super().items()

    def values(self):
        self._note("*")
        return super().values()

    def keys(self):
        self._note("*")
        return super().keys()


def tracked(data, path=()):
    if isinstance(data, dict):
        return Tracked({k: tracked(v, (*path, k)) for k, v in data.items()}).at(path)
    if isinstance(data, list):
        return [tracked(v, (*path, "[]")) for v in data]
    return data


def covered(spec, path) -> bool:
    """Whether ``spec`` describes the value at ``path`` (keys, '[]' for list items, '*' for
    every key of an object keyed by a pattern)."""
    from report import schema

    for step in path:
        while isinstance(spec, schema.Maybe):
            spec = spec.spec
        if isinstance(spec, dict):
            if step not in spec:
                return False
            spec = spec[step]
        elif isinstance(spec, (schema.Keyed, schema.Each)):
            spec = spec.item
        else:
            return False
    return True


@pytest.mark.parametrize("name", list(EXTRACTORS))
def test_every_value_an_extractor_reads_is_checked_by_the_schema(small_run, name):
    from report import schema
    from report.values import Values

    src, extract = EXTRACTORS[name]
    data = tracked(json.loads((small_run / name).read_text()))
    Tracked.reads = []
    extract(data, src, Values())
    assert Tracked.reads, name
    unchecked = sorted(
        {
            ".".join(map(str, (*p, k)))
            for p, k in Tracked.reads
            if not covered(schema.SCHEMAS[name], (*p, k))
        }
    )
    assert unchecked == [], f"{name}: read without a schema: {unchecked}"


# --- the submission -------------------------------------------------------------------------------


def test_the_submission_packs_no_link_as_the_pdf(tmp_path, capsys):
    secret = tmp_path / "secret.pdf"
    secret.write_bytes(b"%PDF-1.5 a file outside --out")
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.pdf").symlink_to(secret)
    with pytest.raises(ValueError, match=r"report\.pdf is a symbolic link"):
        pack(out)
    assert run.main(["submission", "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (out / "submission.zip").exists()


@pytest.mark.parametrize(
    ("kind", "pattern"),
    [
        ("text", r"report\.pdf is not a PDF \(it starts with b'just text'\)"),
        ("empty", r"report\.pdf is not a PDF \(it starts with b''\)"),
        ("folder", r"report\.pdf is a folder, not a PDF file"),
        ("fifo", r"report\.pdf is a special file, not a PDF file"),
    ],
)
def test_the_submission_packs_only_a_pdf_file(tmp_path, capsys, kind, pattern):
    out = tmp_path / "out"
    out.mkdir()
    pdf = out / "report.pdf"
    if kind == "text":
        pdf.write_text("just text")
    elif kind == "empty":
        pdf.write_bytes(b"")
    elif kind == "folder":
        pdf.mkdir()
    else:
        os.mkfifo(pdf)
    with pytest.raises(ValueError, match=pattern):
        pack(out)
    assert run.main(["submission", "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (out / "submission.zip").exists()
