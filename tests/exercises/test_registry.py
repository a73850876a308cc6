"""The registry of subcommands, and the one place of each default: what is derived from them
agrees with them."""

import importlib
import inspect
from pathlib import Path

import pytest

import run
from exercises import bounds, registry
from report import schema
from report.extract import EXTRACTORS
from twoD import planning

ROOT = Path(run.__file__).resolve().parent


def test_every_subcommand_is_its_modules_and_the_parser_has_them_all():
    parser = run.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert list(sub.choices) == [c.name for c in registry.COMMANDS] + ["all"]
    for command in registry.COMMANDS:
        module = importlib.import_module(command.module)
        assert callable(module.arguments) and callable(module.main), command.name
        assert sub.choices[command.name].get_default("func") is module.main
        # A module declares bounds only for its own subcommands.
        for table in ("BOUNDS", "WHILE_RUNNING", "DISTINCT"):
            for name in getattr(module, table, {}):
                assert registry.BY_NAME[name].module == command.module, (table, name)


def test_all_runs_the_registrys_steps_in_order_the_report_last():
    steps = [c.rerun for c in registry.ALL_STEPS]
    assert steps[-1] == "report" and steps[0] == "ball-volume"
    assert "prm --shortcut" in steps and "prm-study" in steps
    assert steps.index("prm --shortcut") < steps.index("prm-study")  # the spec's order
    for command in registry.ALL_STEPS:  # every step parses as run.py all parses it
        run.build_parser(command.name).parse_args(command.rerun.split())


def test_the_writeups_readers_are_the_registrys_and_every_file_read_has_a_schema():
    assert list(EXTRACTORS) == [c.result for c in registry.WRITEUP]
    for command in registry.WRITEUP:
        source, reader = EXTRACTORS[command.result]
        assert (source.command, source.prefix) == (command.rerun, command.prefix)
        assert reader.__module__ == command.extractor.split(":")[0]
        assert command.result in schema.SCHEMAS
        assert command.step is not None, "the writeup reads a file run.py all writes"


def test_bounds_are_declared_by_the_modules_and_described_in_the_help():
    assert bounds.has_bounds("prm") and bounds.has_bounds("tether")
    assert not bounds.has_bounds("report") and not bounds.has_bounds("collision-demo")
    assert "milestones n <= 20,000" in bounds.describe("prm")
    assert "G_h nodes <= 100,000" in bounds.describe("tether")
    p = run.build_parser("prm")
    sub = next(a for a in p._actions if a.dest == "command").choices["prm"]
    assert sub.epilog == bounds.describe("prm")


def test_the_readme_lists_every_subcommand():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for command in [*registry.COMMANDS, registry.Command("all", "run", "")]:
        assert f"| `{command.name}" in readme, command.name


def defaults(function) -> dict:
    return {
        name: p.default
        for name, p in inspect.signature(function).parameters.items()
        if p.default is not inspect.Parameter.empty
    }


def test_each_default_is_defined_once_and_the_course_signatures_agree():
    from exercises import planar_prm, prm_study, ur5e_planning
    from threeD.building_blocks import BuildingBlocks3D
    from twoD.prm import PRMController
    from twoD.rrt import RRTPlanner

    rrt = planning.RRTSettings()
    # The planners' own signatures repeat their settings' defaults.
    assert {k: defaults(RRTPlanner)[k] for k in ("max_step", "p_bias", "max_iterations")} == {
        "max_step": rrt.max_step, "p_bias": rrt.p_bias, "max_iterations": rrt.max_iterations
    }  # fmt: skip
    # The course's UR5e blocks fix p_bias = 0.05 in their signature: the same goal bias.
    assert defaults(BuildingBlocks3D)["p_bias"] == rrt.p_bias
    # The course's create_graph() defaults are the P1/P2 study's n = 100, 200, ..., 700.
    graph = defaults(PRMController.create_graph)
    ns = [graph["base_number"] + i * graph["how_many_to_add"] for i in range(graph["num_searches"])]
    assert tuple(ns) == prm_study.NS
    # The studies and the command line take theirs from the settings.
    assert defaults(planar_prm.compute)["settings"] is planning.PLANAR_PRM
    assert defaults(ur5e_planning.compute_prm)["settings"] is planning.UR5E_PRM
    assert defaults(ur5e_planning.compute_rrt)["settings"] is planning.UR5E_RRT
    args = run.build_parser("prm").parse_args(["prm"])
    assert (args.n, args.k, args.seed) == (
        planning.PLANAR_PRM.n, planning.PLANAR_PRM.k, planning.PLANAR_PRM.seed
    )  # fmt: skip
    args = run.build_parser("ur5e-rrt").parse_args(["ur5e-rrt"])
    assert (args.p_bias, args.max_step, args.max_iterations) == (
        planning.UR5E_RRT.p_bias, planning.UR5E_RRT.max_step, planning.UR5E_RRT.max_iterations
    )  # fmt: skip
    args = run.build_parser("ur5e-prm").parse_args(["ur5e-prm"])
    assert (args.n, args.k) == (planning.UR5E_PRM.n, planning.UR5E_PRM.k)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: planning.PRMSettings(n=0), "n must be a positive integer"),
        (lambda: planning.PRMSettings(k=5), "k must be a k rule or a number as text"),
        (lambda: planning.PRMSettings(seed=-1), "seed"),
        (lambda: planning.RRTSettings(p_bias=1.5), "p_bias"),
        (lambda: planning.RRTSettings(max_step=0), "max_step"),
        (lambda: planning.RRTSettings(max_iterations=2.5), "max_iterations"),
    ],
)
def test_settings_are_checked_on_construction(make, message):
    with pytest.raises(ValueError, match=message):
        make()
