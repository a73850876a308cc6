"""The writeup's figures as printed: each drawn at its print width, every text at least 8 pt
there, inside the image and clear of every other text; and what each figure must show."""

import numpy as np
import pytest

import print_size
from exercises import (
    arm_check,
    ball_volume,
    collision_demo,
    inflation_study,
    sphere_cover,
    tether_study,
)
from tests.printed import overlapping, record_figures
from threeD import visualizer as ur5e_visualizer
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import query
from twoD import prm_figures, tether_visualizer
from twoD import visualizer as planar_visualizer
from twoD.building_blocks import BuildingBlocks2D
from twoD.environment import HERE, MapEnvironment
from twoD.k_rules import K_RULES


def _inflation_study() -> inflation_study.InflationStudy:
    """A study of made-up counts and times (the figure only draws them)."""
    factor = np.array(inflation_study.FACTORS)
    envs = []
    for env in (0, 1):
        time = 0.2 + 0.01 * env - 0.01 * (factor - 1)
        hits, fn, fp = np.arange(9) * 100 + 50, np.zeros(9, int), np.arange(9) * 90
        repeats = [[t - 0.01, t, t + 0.005] for t in time]
        envs.append(inflation_study.EnvStudy(env, factor, time, hits, fn, fp, repeats))
    return inflation_study.InflationStudy(envs, 1000, 1.0)


def _draw_ball_volume(out):
    ball_volume.draw(ball_volume.compute(n_samples=2000), out)


def _draw_sphere_cover(out):
    sphere_cover.draw(sphere_cover.compute(n_points=500, n_volume=2000), out)


def _draw_tether(out):
    solved = tether_study.solve(HERE / "map_tether.json")
    tether_visualizer.draw_tether_query(solved.planner, solved.result, out / "t.png")


def _draw_arm(out):
    arm_check.draw(arm_check.compute([0.78, 0, 0, 0]), out)


def _draw_path(out):
    env = MapEnvironment()
    path = [[0.78, -0.78, 0, 0], [0.3, 0.2, 0.5, 0.4], [0.8, 0.8, 0.3, 0.5]]
    planar_visualizer.plot_path(env, BuildingBlocks2D(env), path, out / "p.png")


def _draw_snapshots(out):
    verdicts = [
        collision_demo.check(conf, env, f, name) for name, conf, env, f in collision_demo.CASES
    ]
    collision_demo.draw(collision_demo.CollisionDemo(verdicts), out)


def _draw_key_frames(out):
    bb = BuildingBlocks3D.for_env(1)
    ur5e_visualizer.save_key_frames(
        out / "k.png", bb.transform, bb.env, np.array(query(1)), "ur5e-prm, env 1: cost 1.000"
    )


def _draw_prm(out):
    runs = [
        {"n": n, "k_rule": rule, "seed": seed, "success": True, "cost": 10 - n / 100 + seed,
         "runtime_s": 0.01 * n / 100 * (1 + seed / 10), "runtime": {"steady": seed != 1}}
        for n in (100, 200, 300) for rule in K_RULES for seed in (0, 1)
    ]  # fmt: skip
    prm_figures.draw(runs, out / "p1.png", out / "p2.png")


def _draw_inflation(out):
    inflation_study.draw(_inflation_study(), out)


# (what, the drawing, the fraction of the text width it is drawn for)
FIGURES = [
    ("ball volume", _draw_ball_volume, ball_volume.PRINT_WIDTH),
    ("sphere covers", _draw_sphere_cover, sphere_cover.PRINT_WIDTH),
    ("tether query", _draw_tether, tether_visualizer.PRINT_WIDTH),
    ("arm check", _draw_arm, planar_visualizer.ARMS_WIDTH),
    ("planar path", _draw_path, planar_visualizer.ARMS_WIDTH),
    ("UR5e snapshots", _draw_snapshots, ur5e_visualizer.SNAPSHOT_WIDTH),
    ("UR5e key frames", _draw_key_frames, ur5e_visualizer.KEY_FRAMES_WIDTH),
    ("inflation study", _draw_inflation, inflation_study.PRINT_WIDTH),
    ("P1 and P2", _draw_prm, prm_figures.PRINT_WIDTH),
]


@pytest.mark.parametrize(("what", "draw", "fraction"), FIGURES, ids=[f[0] for f in FIGURES])
def test_figure_prints_readably(what, draw, fraction, tmp_path, monkeypatch):
    saved = record_figures(monkeypatch)
    draw(tmp_path)
    assert saved, f"{what}: no figure saved"
    width = print_size.width(fraction)
    for printed in saved:
        name = printed.path.name
        assert printed.width_in == pytest.approx(width, abs=0.01), name  # drawn at print size
        size, text = printed.smallest(width)
        assert size >= print_size.SMALL - 1e-9, f"{name}: {text!r} prints at {size:.1f} pt"
        assert printed.outside() == [], name
        assert overlapping(printed.texts) == [], name


def _texts(saved, name):
    (printed,) = [p for p in saved if p.path.name == name]
    return printed.strings()


def test_ball_volume_shows_each_estimates_deviation_in_standard_errors(tmp_path, monkeypatch):
    saved = record_figures(monkeypatch)
    study = ball_volume.compute(n_samples=2000, seed=1)
    ball_volume.draw(study, tmp_path)
    fig = saved[0].figure
    top, bottom = fig.axes
    z = (study.mc_eta - study.eta) / study.mc_stderr
    drawn = [line.get_ydata() for line in bottom.get_lines() if len(line.get_ydata()) == 9]
    assert len(drawn) == len(study.eps)
    for row, ys in zip(z, drawn, strict=True):
        np.testing.assert_allclose(ys, row)
    mc = [line.get_ydata() for line in top.get_lines() if line.get_marker() not in ("None", "")]
    assert any(np.allclose(ys, study.mc_eta[0]) for ys in mc)  # the estimates themselves too


def test_arm_figure_names_start_goal_and_the_checked_configuration(tmp_path, monkeypatch):
    saved = record_figures(monkeypatch)
    arm_check.draw(arm_check.compute(), tmp_path)
    texts = _texts(saved, "arm.png")
    assert "START (checked) [0.78, -0.78, 0.00, 0.00]: valid" in texts
    assert "GOAL [0.80, 0.80, 0.30, 0.50]: valid" in texts
    arm_check.draw(arm_check.compute([0.78, 0, 0, 0]), tmp_path / "other")
    texts = saved[-1].strings()
    assert "checked [0.78, 0.00, 0.00, 0.00]: invalid: obstacle" in texts
    assert "START [0.78, -0.78, 0.00, 0.00]: valid" in texts
    legend = saved[-1].figure.legends[0]
    assert len(legend.legend_handles) == 3  # three arms, each in the legend


def test_inflation_figure_gives_the_links_radii_at_each_factor(tmp_path, monkeypatch):
    assert inflation_study.radius_rows() == [
        ("shoulder", 0.06),
        ("upper arm, forearm", 0.05),
        ("wrist 1, wrist 2, wrist 3", 0.04),
    ]
    radii = inflation_study.link_radii(1.5)
    assert radii["shoulder_link"] == pytest.approx(0.09)
    assert radii["wrist_2_link"] == pytest.approx(0.06)
    saved = record_figures(monkeypatch)
    inflation_study.draw(_inflation_study(), tmp_path)
    texts = _texts(saved, "inflation_study.png")
    for f, label in ((1.0, "0.060\n0.050\n0.040"), (1.4, "0.084\n0.070\n0.056")):
        assert texts.count(label) == 3, f  # the top axis of each of the three panels
    assert "inflation factor f" in texts


def test_tether_figure_draws_the_retraction_apart_from_the_taut_path(tmp_path, monkeypatch):
    solved = tether_study.solve(HERE / "map_tether.json")
    result = solved.result
    back, onward = tether_visualizer.motion_parts(result)
    assert result.retract == 2 and len(back) == 3
    np.testing.assert_array_equal(back[-1], onward[0])
    lengths = [np.linalg.norm(np.diff(part, axis=0), axis=1).sum() for part in (back, onward)]
    assert sum(lengths) == pytest.approx(result.length)
    saved = record_figures(monkeypatch)
    tether_visualizer.draw_tether_query(solved.planner, result, tmp_path / "t.png")
    fig = saved[0].figure
    (ax,) = fig.axes
    lines = [line for line in ax.get_lines() if "motion" in line.get_label()]
    colours = {line.get_label(): line.get_color() for line in lines}
    (retraction,) = [k for k in colours if "retraction" in k]
    (taut,) = [k for k in colours if "taut" in k]
    assert colours[retraction] != colours[taut]
    assert retraction.endswith(f"{lengths[0]:.1f}") and taut.endswith(f"{lengths[1]:.1f}")
    assert ax.get_xlabel() == "x (map units)" and ax.get_ylabel() == "y (map units)"
