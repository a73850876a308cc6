"""The planar arm's demos: a configuration's verdict (default the map's START), a PRM's files."""

import json

import numpy as np
import pytest

from exercises import arm_check, planar_prm
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import MapEnvironment
from twoD.planning import PRMSettings
from twoD.prm import PRMController


def test_arm_check_defaults_to_the_maps_start(tmp_path):
    check = arm_check.compute()
    assert check.q == MapEnvironment().start.tolist() == [0.78, -0.78, 0.0, 0.0]
    assert check.valid and check.verdict == "valid"
    written = arm_check.save(check, tmp_path)
    assert [p.name for p in written] == ["arm.png", "arm.json"]
    data = json.loads(written[1].read_text())
    assert list(data) == ["map", "q_rad", "valid", "reasons", "joints", "file", "shown"]
    assert data == arm_check.to_json(check) and data["map"] == str(arm_check.MAP)
    # The picture shows the map's START (the checked configuration) and GOAL, both valid.
    assert data["shown"] == [
        {"name": "START (checked)", "q_rad": [0.78, -0.78, 0.0, 0.0], "valid": True, "reasons": []},
        {"name": "GOAL", "q_rad": [0.8, 0.8, 0.3, 0.5], "valid": True, "reasons": []},
    ]


def test_arm_check_reasons_and_a_map_without_start(tmp_path):
    check = arm_check.compute([0.78, 0, 0, 0])
    assert check.verdict == "invalid: obstacle" and not check.valid
    # Neither START nor GOAL: the picture shows it third, with its reasons.
    assert [row["name"] for row in check.shown] == ["START", "GOAL", "checked"]
    assert check.shown[2] == {
        "name": "checked",
        "q_rad": [0.78, 0, 0, 0],
        "valid": False,
        "reasons": ["obstacle"],
    }
    bare = tmp_path / "bare.json"
    bare.write_text('{"WIDTH": 300, "HEIGHT": 300, "OBSTACLES": []}')
    with pytest.raises(ValueError, match="the map has no START"):
        arm_check.compute(map_path=bare)
    bare_check = arm_check.compute([0.5, 0, 0, 0], bare)
    assert bare_check.valid
    assert [row["name"] for row in bare_check.shown] == ["checked"]  # no START, no GOAL


def test_planar_prm_json_and_no_pictures_without_a_path(tmp_path):
    lines = []
    plan = planar_prm.compute(settings=PRMSettings(n=1, k="1"), progress=lines.append)
    assert lines[0] == "n = 1, k = 1 (rule 1), seed 0 ..." and len(lines) == 2
    assert not plan.run.result.success
    written = planar_prm.save(plan, tmp_path)
    assert [p.name for p in written] == ["prm.json"]
    data = json.loads(written[0].read_text())
    keys = ["map", "n", "k_rule", "k", "seed", "success", "cost", "nodes", "edges", "runtime_s"]
    assert list(data) == [*keys, "runtime", "path", "k_rule_tex", "valid_share"]
    assert data["path"] is None
    # A run without a path is timed once: no result reports its time.
    assert data["runtime"]["times_s"] == [data["runtime_s"]] == [data["runtime"]["min_s"]]
    assert data["k_rule_tex"] == r"\texttt{1}"  # a plain number, not a rule of the table


def test_the_reference_is_a_denser_plan_of_the_same_query_and_seed(tmp_path):
    lines = []
    settings = PRMSettings(n=300, seed=1)
    plan = planar_prm.compute(settings=settings, progress=lines.append, reference_n=600)
    ref = plan.reference
    assert (ref["n"], ref["k"]) == (600, 64)  # k = ceil(10 ln 600)
    again = PRMController(plan.bb.env.start, plan.bb.env.goal, plan.bb, seed=1)
    assert ref["cost"] == again.plan(600, 64).cost  # the same run, by its seed
    assert ref["shortcut_cost"] <= ref["cost"] and ref["shortcut_dense_valid"]
    assert lines[-2] == "reference: n = 600, the same rule and seed ..."
    data = planar_prm.to_json(plan)
    assert data["reference"] == ref and "shortcut" not in data
    assert "reference" not in planar_prm.to_json(planar_prm.compute(settings=settings))


def test_the_valid_share_counts_what_single_checks_accept():
    bb = BuildingBlocks2D(MapEnvironment())
    share = planar_prm.valid_share(bb, samples=3000, seed=3)
    configs = np.random.default_rng(3).uniform(-np.pi, np.pi, size=(3000, 4))
    single = sum(bool(bb.config_validity_checker(q)) for q in configs)
    assert single > 0 and share["valid"] == single and share["share"] == single / 3000
    assert share["stderr"] == pytest.approx(np.sqrt(single / 3000 * (1 - single / 3000) / 3000))
    # The start configuration alone, as a box of one point: every sample valid, no error.
    pinned = BuildingBlocks2D(MapEnvironment())
    pinned.limits = np.repeat(np.array(MapEnvironment().start)[:, None], 2, axis=1)
    assert planar_prm.valid_share(pinned, samples=10) | {"seed": 0} == {
        "samples": 10, "seed": 0, "valid": 10, "share": 1.0, "stderr": 0.0
    }  # fmt: skip
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="samples must be a positive whole number"):
            planar_prm.valid_share(bb, samples=bad)
