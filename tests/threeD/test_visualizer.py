"""The 3-D pictures: a path's GIF has one frame per step of at most ``step`` radians; the
snapshots mark the colliding spheres and the least gap and share a scale when shown together."""

import imageio.v3 as iio
import numpy as np
import pytest
from scipy.spatial.distance import cdist

from exercises import collision_demo
from tests.printed import record_figures
from threeD.building_blocks import BuildingBlocks3D
from threeD.contacts import sphere_contacts
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS
from threeD.scene import HIT_COLOUR, HIT_LABEL, arm_scene, projection_plane
from threeD.visualizer import save_path_gif


def test_path_gif(tmp_path):
    params = UR5e_PARAMS()
    path = np.array([np.zeros(6), [0.2, -0.2, 0, 0, 0, 0]])
    gif = save_path_gif(tmp_path / "p.gif", Transform(params), Environment(1), path, step=0.1)
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 4  # start and 3 steps of at most 0.1 rad over 0.283 rad
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.gif"]  # no temporary left


# --- snapshots: colliding spheres, the least gap, one scale for the pictures shown together ---


@pytest.mark.parametrize("env", [0, 1])
def test_colliding_spheres_are_those_of_the_checkers_verdict(env):
    bb = BuildingBlocks3D.for_env(env)
    t, pairs = bb.transform, bb.possible_link_collisions
    rng = np.random.default_rng(7)
    q = rng.uniform(-np.pi, np.pi, size=(300, 6))
    verdicts = bb.is_in_collision(q)
    assert 0 < verdicts.sum() < len(q)  # both kinds among the samples
    for conf, colliding in zip(q, verdicts, strict=True):
        found = sphere_contacts(t, bb.checker, pairs, conf)
        report = bb.collision_report(conf)
        assert found["arm"].any() == colliding
        hit_links = {link for link, sl in t.link_slices.items() if found["arm"][sl].any()}
        named = {link for pair in report["self"] for link in pair} | set(report["floor"])
        named |= {h["link"] for h in report["obstacles"]}
        assert hit_links == named
        assert set(np.flatnonzero(found["obstacles"])) == {
            h["obstacle"] for h in report["obstacles"]
        }
        if env == 0:
            assert found["gap_m"] is None
        else:  # the least gap, by another computation: negative exactly where spheres meet
            gaps = cdist(t.sphere_centres(conf), bb.checker.obstacles)
            gaps -= t.sphere_radii[:, None] + bb.checker.obstacle_radius
            assert found["gap_m"] == pytest.approx(gaps.min(), abs=1e-12)
            assert (found["gap_m"] < 0) == bool(report["obstacles"])


def test_snapshot_scene_marks_the_colliding_spheres_and_the_gap():
    wall = collision_demo.check(collision_demo.CASES[5][1], 1, 1.0)
    scene = collision_demo.scene(wall)
    found = collision_demo.contacts(wall)
    colours = [c for group in scene.colours[1:] for c in group]  # the arm's, after the obstacles
    assert [c == HIT_COLOUR for c in colours] == found["arm"].tolist()
    obstacle_red = [c[:3] == (1.0, 0.0, 0.0) for c in scene.colours[0]]
    assert obstacle_red == found["obstacles"].tolist() and any(obstacle_red)
    assert scene.legend[HIT_LABEL] == HIT_COLOUR and scene.gaps == []  # no gap where they meet
    free = collision_demo.check(collision_demo.CASES[4][1], 1, 1.0)
    scene = collision_demo.scene(free)
    assert HIT_LABEL not in scene.legend
    ((a, b, label),) = scene.gaps
    gap = collision_demo.contacts(free)["gap_m"]
    assert np.linalg.norm(b - a) == pytest.approx(gap)
    assert label == f"least gap {gap:.3f} m (shoulder)"
    assert projection_plane(scene) == "along y"  # along the wall at x = -0.17
    assert projection_plane(arm_scene(free.bb.transform, free.bb.env, np.zeros(6))) == "along y"
    empty = collision_demo.check(np.zeros(6), 0, 1.0)
    assert projection_plane(collision_demo.scene(empty)) == "top"


def test_snapshots_shown_together_share_one_scale(tmp_path, monkeypatch):
    saved = record_figures(monkeypatch)
    cases = collision_demo.CASES[:2]  # the configuration of 5.2.2c at inflation 1 and 3
    assert [c[0] for c in cases] == ["inflation_1", "inflation_3"]
    verdicts = [collision_demo.check(conf, env, f, name) for name, conf, env, f in cases]
    collision_demo.draw(collision_demo.CollisionDemo(verdicts), tmp_path)
    limits = []
    for printed in saved:
        perspective, flat = printed.figure.axes
        limits.append(
            (perspective.get_xlim3d(), perspective.get_ylim3d(), perspective.get_zlim3d(),
             flat.get_xlim(), flat.get_ylim())
        )  # fmt: skip
    assert len(limits) == 2 and limits[0] == limits[1]
    # The box holds the larger spheres of factor 3.
    big = collision_demo.scene(verdicts[1])
    centres, radii = np.concatenate(big.centres), np.concatenate(big.radii)
    (x0, x1), (y0, y1), (z0, z1) = limits[1][:3]
    assert np.all(centres[:, 0] - radii >= x0) and np.all(centres[:, 0] + radii <= x1)
    assert np.all(centres[:, 1] - radii >= y0) and np.all(centres[:, 1] + radii <= y1)
    assert np.all(centres[:, 2] + radii <= z1)
    # The view from above keeps the minus signs of its tick labels.
    assert "\u22120.3" in saved[0].strings()
