"""Every family of macros the writeup quotes, read back and checked against the result files.

An independent small reader: each macro's text is parsed back into a number (or a flag) and
compared with the value it must show, read straight from the JSON here, to the precision
printed. A macro that prints the wrong key (false positives under false negatives, eta where
1 - eta belongs, the cost of another rule, ...) fails one of these.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from exercises import timing
from report.extract import generate


@pytest.fixture(scope="module")
def macros(small_run):
    return generate(small_run).text


@pytest.fixture(scope="module")
def results(small_run):
    return {p.name: json.loads(p.read_text()) for p in small_run.glob("*.json")}


def parse(text: str) -> tuple[float, float]:
    """A macro's number and half its last printed digit (the rounding it allows)."""
    plain = (
        text.replace(r"\ensuremath{-}", "-")
        .replace("{,}", "")
        .replace(r"\%", "")
        .replace(r"\,", " ")
        .split()[0]
    )
    match = re.fullmatch(r"-?\d+(\.(\d+))?", plain)
    assert match, f"not a number: {text!r}"
    decimals = len(match.group(2) or "")
    return float(plain), 0.5 * 10.0**-decimals + 1e-12


def assert_shows(macros, key: str, value: float, scale: float = 1.0) -> None:
    """Macro ``key`` shows ``value`` (times ``scale``, e.g. 100 for a percentage)."""
    assert key in macros, key
    shown, half = parse(macros[key])
    assert abs(shown - value * scale) <= half, (key, macros[key], value)


def test_ball_volume_eta_and_its_complement(macros, results):
    data = results["ball_volume.json"]
    for eps, values in data["eta"].items():
        for d, eta in zip(data["d"], values, strict=True):
            assert_shows(macros, f"ball.eta.{eps}.d{d}", eta, 100)
            assert_shows(macros, f"ball.keep.{eps}.d{d}", 1 - eta, 100)
    # Known answer: the shell of width 0.1 holds 1 - 0.9^2 = 19% of the disk.
    assert_shows(macros, "ball.eta.0.1.d2", 0.19, 100)


def test_inflation_counts_per_factor_and_environment(macros, results):
    for env, study in results["inflation_study.json"].items():
        for i, f in enumerate(study["factor"]):
            p = f"inflation.env{env}.f{f:.1f}"
            assert_shows(macros, f"{p}.fn", study["false_negatives"][i])
            assert_shows(macros, f"{p}.fp", study["false_positives"][i])
            assert_shows(macros, f"{p}.hits", study["in_collision"][i])
            shown, half = parse(macros[f"{p}.time"])
            unit = 1e-3 if "ms" in macros[f"{p}.time"] else 1.0
            assert abs(shown * unit - study["time_s"][i]) <= half * unit


def test_prm_study_per_rule_and_n(macros, results):
    data = results["prm_study.json"]
    labels = data["k_rule_labels"]
    for rule in {r["k_rule"] for r in data["runs"]}:
        for n in data["ns"]:
            group = [r for r in data["runs"] if r["k_rule"] == rule and r["n"] == n]
            found = [r["cost"] for r in group if r["success"]]
            p = f"prm.{labels[rule]['key']}.n{n}"
            assert macros[f"{p}.succ"] == f"{len(found)}/{len(group)}"
            assert_shows(macros, f"{p}.k", group[0]["k"])
            if found:
                assert_shows(macros, f"{p}.cost", np.mean(found))
                assert_shows(macros, f"{p}.min", min(found))
                assert_shows(macros, f"{p}.max", max(found))


def test_prm_study_times_are_the_median_and_range_over_the_seeds(tmp_path):
    # Three seeds whose runs take 1, 2 and 4 times as long: the median, least and largest
    # differ, so a time taken from the wrong statistic shows.
    from tests.report.conftest import prm_study_json, standin_runs

    runs = standin_runs(seeds=(0, 1, 2))
    for run in runs:
        run["runtime_s"] *= 2.0 ** run["seed"]
        times = [x * 2.0 ** run["seed"] for x in run["runtime"]["times_s"]]
        run["runtime"] = timing.summary(times)
    data = prm_study_json(runs)
    (tmp_path / "prm_study.json").write_text(json.dumps(data))
    macros = generate(tmp_path, ["prm_study.json"]).text
    labels = data["k_rule_labels"]
    for rule in {r["k_rule"] for r in runs}:
        for n in data["ns"]:
            times = [r["runtime_s"] for r in runs if r["k_rule"] == rule and r["n"] == n]
            p = f"prm.{labels[rule]['key']}.n{n}"
            for name, value in (("time", np.median(times)), ("tmin", min(times))):
                shown = macros[f"{p}.{name}"]
                scale = 1e3 if shown.endswith("ms") else 1e6 if "mu" in shown else 1.0
                assert_shows(macros, f"{p}.{name}", value, scale)
            assert np.median(times) == 2 * min(times)  # the two statistics apart


def test_local_planner_rows(macros, results):
    for row in results["local_planner.json"]["rows"]:
        p = f"lp.m{row['min_configs']}.r{row['resolution']:g}"
        assert_shows(macros, f"{p}.count", row["configs_checked"])
        assert macros[f"{p}.valid"] == (r"\texttt{True}" if row["valid"] else r"\texttt{False}")


def test_sphere_covers(macros, results):
    for k, cover in results["sphere_cover.json"].items():
        assert_shows(macros, f"cover.{k}.radius", cover["radius"])
        # The text and table print the exact excess volume, the Monte-Carlo estimate beside it.
        assert_shows(macros, f"cover.{k}.excess", cover["excess_volume_ratio_exact"])
        assert_shows(macros, f"cover.{k}.excess.mc", cover["excess_volume_ratio"])
    # Known answer: one sphere around a cylinder of radius r and length 10 r has radius
    # sqrt(r^2 + (5 r)^2) = sqrt(26) r.
    assert_shows(macros, "cover.1.radius", math.sqrt(26))


def test_tether_planning_and_planar_path(macros, results):
    for name, tag in (("example", "ex"), ("many", "many")):
        run = results["tether.json"][name]
        assert_shows(macros, f"tether.{tag}.answer", run["answer_length"])
        assert_shows(macros, f"tether.{tag}.ghnodes", run["gh_nodes"])
        assert_shows(macros, f"tether.{tag}.classes", run["classes_at_target"])
    assert_shows(macros, "path.cost", results["prm.json"]["cost"])
    assert_shows(macros, "path.nodes", results["prm.json"]["nodes"])
    # Known answer of the stand-in: its shortcut takes the cost from 7.25 to 6.5, 10% less.
    assert_shows(macros, "path.sc.after", 6.5)
    assert_shows(macros, "path.sc.gain", 0.10, 100)
    for file, p in (("ur5e_prm.json", "urprm"), ("ur5e_rrt.json", "urrrt")):
        assert_shows(macros, f"{p}.cost", results[file]["cost"])
        assert_shows(macros, f"{p}.nodes", results[file]["nodes"])


def test_collision_demo_verdicts(macros, results):
    for snap in results["collision_demo.json"]["snapshots"]:
        key = f"demo.{snap['name'].replace('_', '-')}.colliding"
        assert macros[key] == ("1" if snap["in_collision"] else "0"), key
