"""The course's faces of the UR5e building blocks, viewer, inverse kinematics and study template.

Each course call is checked against our own call it wraps, or against a hand-made answer; the
"course" parameters and Transform are plain classes with the course's fields, not ours.
"""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from tests.threeD.course_fakes import CONF1, CONF2, SELF_COLLIDING, CourseParams, CourseTransform
from threeD import inverse_kinematics as ik
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.exercise_5_graph import main as exercise_main
from threeD.kinematics import Transform, UR5e_PARAMS
from threeD.visualizer import Visualize_UR, save_snapshot

PI = math.pi
REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # np.matrix


def wrapped(q):
    return (np.asarray(q, dtype=float) + PI) % (2 * PI) - PI


# --- BuildingBlocks3D --------------------------------------------------------------------------


@pytest.mark.parametrize("env_idx", [1, 3])
def test_course_objects_give_our_verdicts(env_idx):
    fake = CourseParams()
    theirs = BuildingBlocks3D(CourseTransform(fake), fake, Environment(env_idx))
    ours = BuildingBlocks3D.for_env(env_idx)
    q = np.random.default_rng(env_idx).uniform(-PI, PI, size=(1000, 6))
    want = ours.is_in_collision(q)
    assert 0.05 < want.mean() < 0.95
    assert [theirs.is_in_collision(conf) for conf in q] == want.tolist()
    assert np.array_equal(theirs.config_validity_checker(q), ours.config_validity_checker(q))
    # The radii are read from the course object's fields: fatter spheres, other verdicts.
    fat = CourseParams(inflation_factor=1.5)
    fatter = BuildingBlocks3D(CourseTransform(fat), fat, Environment(env_idx))
    assert fatter.is_in_collision(q).sum() > want.sum()


def test_transform_and_params_must_agree():
    thin, fat = CourseParams(1.0), CourseParams(1.5)
    with pytest.raises(ValueError, match=r"ur_params and transform .* sphere_radius"):
        BuildingBlocks3D(CourseTransform(thin), fat, Environment(0))


def test_course_attributes_of_the_building_blocks():
    bb = BuildingBlocks3D.for_env(1)
    assert (bb.resolution, bb.p_bias) == (0.1, 0.05)
    assert bb.cost_weights == [0.4, 0.3, 0.2, 0.1, 0.07, 0.05]
    np.testing.assert_array_equal(bb.metric_weights, bb.cost_weights)
    assert bb.single_mechanical_limit == PI
    narrow = CourseParams(limit=2.0)
    small = BuildingBlocks3D(CourseTransform(narrow), narrow, Environment(0), seed=0)
    assert small.single_mechanical_limit == 2.0
    draws = np.array([small.sample_random_config(0.0, CONF2) for _ in range(300)])
    assert draws.min() >= -2.0 and draws.max() <= 2.0 and draws.max() > 1.9
    conf1, conf2 = CONF1, CONF1 + [0.3, 0, 0, 0, 0, 0]
    assert bb.edge_cost(conf1, conf2) == bb.compute_distance(conf1, conf2)
    assert bb.edge_cost(conf1, conf2) == pytest.approx(0.3 * math.sqrt(0.4))
    assert bb.edge_validity_checker(prev_conf=CONF1, current_conf=CONF2) is False


def test_the_checked_link_pairs_are_the_list():
    bb = BuildingBlocks3D.for_env(0)
    pairs = bb.possible_link_collisions
    assert isinstance(pairs, list) and len(pairs) == 9 and all(len(p) == 2 for p in pairs)
    assert bb.is_in_collision(SELF_COLLIDING) is True
    assert ["shoulder_link", "forearm_link"] in bb.collision_report(SELF_COLLIDING)["self"]
    bb.possible_link_collisions = []
    assert bb.is_in_collision(SELF_COLLIDING) is False
    assert bb.collision_report(SELF_COLLIDING)["self"] == []
    bb.possible_link_collisions.append(["shoulder_link", "forearm_link"])  # changed in place
    assert bb.is_in_collision(SELF_COLLIDING) is True
    bb.possible_link_collisions = [["shoulder_link", "elbow"]]
    with pytest.raises(ValueError, match="link pairs"):
        bb.is_in_collision(SELF_COLLIDING)


def test_sample_random_config_and_sample():
    bb = BuildingBlocks3D.for_env(1, seed=4)
    goal = bb.sample_random_config(goal_prob=1.0, goal_conf=CONF2)
    assert np.array_equal(goal, CONF2) and goal is not CONF2
    never = np.array([bb.sample_random_config(0.0, CONF2) for _ in range(500)])
    assert not np.any(np.all(never == CONF2, axis=1))
    assert never.min() >= -PI and never.max() <= PI and never.min() < -3.0 and never.max() > 3.0
    for bad in (-0.1, 1.5, float("nan"), True):
        with pytest.raises(ValueError, match="goal_prob"):
            bb.sample_random_config(bad, CONF2)
    # sample() is sample_random_config(p_bias, ...): the same stream.
    a, b = BuildingBlocks3D.for_env(1, seed=9, p_bias=0.3), BuildingBlocks3D.for_env(1, seed=9)
    np.testing.assert_array_equal(
        [a.sample(CONF2) for _ in range(200)],
        [b.sample_random_config(0.3, CONF2) for _ in range(200)],
    )


def test_sample_follows_np_random_seed_unless_seeded():
    def draws(bb):
        return np.array([bb.sample(CONF2) for _ in range(20)])

    bb = BuildingBlocks3D.for_env(1, p_bias=0.2)
    np.random.seed(5)  # noqa: NPY002  (the course's drivers seed this way)
    first = draws(bb)
    np.random.seed(5)  # noqa: NPY002
    assert np.array_equal(draws(BuildingBlocks3D.for_env(1, p_bias=0.2)), first)
    np.random.seed(6)  # noqa: NPY002
    assert not np.array_equal(draws(bb), first)
    np.random.seed(5)  # noqa: NPY002
    seeded = draws(BuildingBlocks3D.for_env(1, p_bias=0.2, seed=5))
    np.random.seed(77)  # noqa: NPY002
    assert np.array_equal(draws(BuildingBlocks3D.for_env(1, p_bias=0.2, seed=5)), seeded)


# --- Visualize_UR ------------------------------------------------------------------------------


def repo_pictures():
    return {p for d in (REPO, REPO / "threeD", REPO / "tests") for p in d.glob("*.[pg][ni][gf]")}


def test_viewer_saves_through_our_renderer(tmp_path, monkeypatch, capsys):
    before = repo_pictures()
    monkeypatch.chdir(tmp_path)
    bb = BuildingBlocks3D.for_env(1)
    view = Visualize_UR(bb.ur_params, bb.env, CourseTransform(CourseParams()), bb)
    first = view.show_conf(np.matrix(CONF1).T)
    second = view.show_conf(CONF1)
    assert first != second and first.parent == second.parent == tmp_path
    assert first.name.startswith("ur5e_conf_") and first.suffix == ".png"
    assert f"saved {first}" in capsys.readouterr().out
    ours = save_snapshot(tmp_path / "ours" / "snapshot.png", bb.transform, bb.env, CONF1)
    picture = iio.imread(first)
    assert np.array_equal(picture, iio.imread(second))
    assert np.array_equal(picture, iio.imread(ours))
    # The course's drawing calls build the same scene: obstacles, then the arm.
    view.draw_obstacles()
    view.draw_spheres(bb.transform.conf2sphere_coords(CONF1), track_end_effector=True)
    assert np.array_equal(iio.imread(view.show()), picture)
    tip = bb.transform.conf2sphere_coords(CONF1)["wrist_3_link"][-1]
    assert np.array_equal(view.end_effectors[-1], tip)
    empty = iio.imread(view.show())  # the scene was cleared by the last show
    assert not np.array_equal(empty, picture)
    view.plot_links(np.array([[0, 0, 0], [0.3, 0.3, 0.5]]))
    assert not np.array_equal(iio.imread(view.show()), empty)
    assert repo_pictures() == before
    assert len(list(tmp_path.glob("ur5e_*"))) == 5 and not list(tmp_path.glob(".*"))


def test_viewer_gif_of_a_path(tmp_path):
    bb = BuildingBlocks3D.for_env(1)
    view = Visualize_UR(bb.ur_params, bb.env, bb.transform, bb, out_dir=tmp_path / "pictures")
    gif = view.show_path([CONF2, CONF2 + [0.15, 0, 0, 0, 0, 0]])
    assert gif.parent == tmp_path / "pictures" and gif.name.startswith("ur5e_path_")
    assert len(iio.imread(gif, index=None)) == 3  # ceil(0.15 / 0.1) steps: three frames
    with pytest.raises(ValueError, match="path"):
        view.show_path([])


# --- inverse kinematics ------------------------------------------------------------------------


def test_course_tables():
    table = np.asarray(ik.DH_matrix_UR5e)
    assert isinstance(ik.DH_matrix_UR5e, np.matrix)
    np.testing.assert_array_equal(table[:, 0], [0, -0.425, -0.3922, 0, 0, 0])
    np.testing.assert_allclose(table[:, 1], [PI / 2, 0, 0, PI / 2, -PI / 2, 0])
    np.testing.assert_allclose(table[:, 2], [0.1625, 0, 0, 0.1333, 0.0997, 0.0996 + 0.135])
    ours = np.asarray(ik.dh_matrix())
    np.testing.assert_allclose(ours, np.where(table == 0.1333, 0.133, table), atol=1e-15)


def test_course_fk_is_our_fk():
    table = ik.dh_matrix()
    for q in np.random.default_rng(2).uniform(-PI, PI, size=(20, 6)):
        course = ik.forward_kinematic_solution(table, np.matrix(q).T)
        assert isinstance(course, np.matrix) and course.shape == (4, 4)
        assert np.array_equal(np.asarray(course), ik.forward_kinematics(q))
        chain = np.eye(4)
        for n in range(1, 7):
            chain = chain @ np.asarray(ik.mat_transtorm_DH(table, n, np.matrix(q).T))
        np.testing.assert_allclose(chain, ik.forward_kinematics(q), atol=1e-12)


def test_course_ik_columns():
    table = ik.DH_matrix_UR5e
    for q in np.random.default_rng(3).uniform(-PI, PI, size=(100, 6)):
        pose = ik.forward_kinematic_solution(table, np.matrix(q).T)
        columns = ik.inverse_kinematic_solution(table, pose)
        assert isinstance(columns, np.matrix) and columns.shape == (6, 8)
        branches, exact = ik.ik_branches(table, pose)
        assert np.array_equal(np.asarray(columns), branches.T) and exact.any()
        for i in np.flatnonzero(exact):
            got = ik.forward_kinematic_solution(table, columns[:, i])
            np.testing.assert_allclose(np.asarray(got), np.asarray(pose), atol=1e-9)
        assert np.abs(wrapped(branches[exact] - q)).max(axis=1).min() < 1e-9
        # Branch order 4 s1 + 2 s5 + s3: shoulder, then wrist +-acos, then elbow +-acos.
        c = np.asarray(columns)
        assert np.all(c[0, :4] == c[0, 0]) and np.all(c[0, 4:] == c[0, 4])
        assert c[0, 0] - c[0, 4] >= 0  # phi + psi first
        np.testing.assert_array_equal(c[4, [0, 1, 4, 5]], -c[4, [2, 3, 6, 7]])
        assert np.all(c[4, [0, 4]] >= 0)
        np.testing.assert_array_equal(c[2, ::2], -c[2, 1::2])
        assert np.all(c[2, ::2] >= 0)


def test_course_and_our_ik_agree_on_the_solutions():
    table = ik.dh_matrix()
    for q in np.random.default_rng(4).uniform(-PI, PI, size=(100, 6)):
        pose = ik.forward_kinematics(q)
        ours = ik.inverse_kinematics(pose)
        columns = wrapped(np.asarray(ik.inverse_kinematic_solution(table, pose)).T)
        error = np.abs(ik.forward_kinematics(columns) - pose).max(axis=(1, 2))
        solving = columns[error < 1e-7]
        for sol in ours:
            assert np.abs(wrapped(solving - sol)).max(axis=1).min() < 1e-9
        for sol in solving:
            assert np.abs(wrapped(ours - sol)).max(axis=1).min() < 1e-9


def test_unreachable_pose_keeps_eight_clamped_columns():
    pose = np.eye(4)
    pose[:3, 3] = [1.5, 0.0, 0.3]
    columns = ik.inverse_kinematic_solution(ik.DH_matrix_UR5e, pose)
    assert columns.shape == (6, 8) and np.all(np.isfinite(columns))
    assert not ik.ik_branches(ik.DH_matrix_UR5e, pose)[1].any()
    assert ik.inverse_kinematics(pose).shape == (0, 6)


# --- exercise_5_graph.py ------------------------------------------------------------------------


def run_script(args, tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(
        [sys.executable, "exercise_5_graph.py", *args, "--out", str(tmp_path)],
        cwd=REPO / "threeD",
        env={**env, "MPLBACKEND": "Agg"},
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_exercise_5_graph_from_inside_threeD_on_the_stand_in(tmp_path):
    proc = run_script(["--samples", "2000"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "stand-in" in proc.stdout.splitlines()[0]
    data = json.loads((tmp_path / "inflation_study.json").read_text())
    assert list(data) == ["0", "1"] and data["0"]["n_samples"] == 2000
    assert data["1"]["samples_source"].startswith("stand-in")
    assert f"wrote {tmp_path / 'inflation_study.png'}" in proc.stdout


def test_exercise_5_graph_on_a_samples_file(tmp_path):
    samples = np.random.default_rng(5).uniform(-PI, PI, size=(300, 6))
    np.save(tmp_path / "mine.npy", samples)
    proc = run_script(["--samples-file", str(tmp_path / "mine.npy"), "--envs", "0"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert f"file {tmp_path / 'mine.npy'}" in proc.stdout.splitlines()[0]
    entry = json.loads((tmp_path / "inflation_study.json").read_text())["0"]
    assert entry["n_samples"] == 300 and entry["samples_source"] == f"file {tmp_path / 'mine.npy'}"
    truth = BuildingBlocks3D.for_env(0).is_in_collision(samples)
    assert entry["in_collision"][0] == truth.sum()


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (np.array([{"q": 1}], dtype=object), "Python objects"),
        (np.zeros((10, 5)), r"shape \(10, 5\)"),
    ],
)
def test_exercise_5_graph_rejects_a_bad_samples_file(tmp_path, capsys, content, message):
    bad = tmp_path / "bad.npy"
    np.save(bad, content, allow_pickle=True)
    out = tmp_path / "out"
    assert exercise_main(["--samples-file", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(bad) in err and "(N, 6)" in err
    assert re.search(message, err)
    assert not out.exists()


def test_transform_of_the_params_is_accepted_by_the_viewer(tmp_path):
    params = UR5e_PARAMS()
    view = Visualize_UR(CourseParams(), Environment(0), Transform(params), None, out_dir=tmp_path)
    assert view.show_conf(CONF2).is_file()
