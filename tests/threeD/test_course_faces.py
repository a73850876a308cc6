"""The course's names and faces of the UR5e: parameters, transforms, environments, building
blocks, viewer, inverse kinematics and the study template.

Known answers come from ur5e.md and skeleton_api.md, worked out here independently of the package
(the course's sphere and wall formulas are re-written below); each course call is also checked
against our own call it wraps. "Course" parameters and Transforms are plain classes carrying the
course's fields, not ours.
"""

import json
import math
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from tests.threeD.course_fakes import (
    CONF1,
    CONF2,
    DH,
    GEOMETRY,
    LINKS,
    MIN_RADIUS,
    PI,
    SELF_COLLIDING,
    CourseParams,
    CourseTransform,
    course_local_spheres,
)
from threeD import inverse_kinematics as ik
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.exercise_5_graph import main as exercise_main
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch
from threeD.visualizer import Visualize_UR, save_snapshot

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


def test_params_course_fields():
    p = UR5e_PARAMS(inflation_factor=1.5, tool_lenght=0.2)
    assert isinstance(p.ur_DH, list) and np.allclose(p.ur_DH, DH) and p.ur_dim == 6
    assert np.array_equal(p.ur_dh, np.array(p.ur_DH)) and p.ur_dh.shape == (6, 4)
    assert p.ur_links == LINKS
    assert len(p.ur_geometry) == 11
    for (link, end, axis), (name, want, want_axis) in zip(p.ur_geometry, GEOMETRY, strict=True):
        assert (link, axis) == (name, want_axis)
        assert isinstance(end, np.ndarray) and end.shape == (3,)
        assert np.allclose(end, want if name != "wrist_3_link" else (0, 0, 0.2))
    assert {"base_link", "base_link_inertia", *LINKS} <= set(p.ur_links_color)
    assert p.mechanical_limits is p.mechamical_limits
    assert p.mechamical_limits == {link: [-PI, PI] for link in LINKS}
    assert np.array_equal(p.joint_limits, np.tile([-PI, PI], (6, 1)))
    assert p.min_sphere_radius == MIN_RADIUS
    assert p.sphere_radius == pytest.approx({k: 1.5 * v for k, v in MIN_RADIUS.items()})
    assert p.tool_lenght == p.tool_length == 0.2 and p.inflation_factor == 1.5
    # The joint limits follow the dict, under either name.
    p.mechanical_limits["wrist_3_link"] = [-1.0, 2.0]
    assert p.joint_limits[5].tolist() == [-1.0, 2.0]


def test_tool_length_keywords():
    assert UR5e_PARAMS(1.0, 0.3).tool_length == 0.3  # the second positional is tool_lenght
    assert UR5e_PARAMS(tool_length=0.3).ur_geometry[-1][1][2] == 0.3
    assert UR5e_PARAMS().tool_lenght == 0.135
    with pytest.raises(ValueError, match="not both"):
        UR5e_PARAMS(tool_lenght=0.1, tool_length=0.2)
    assert UR5e_PARAMS(tool_lenght=0.2, tool_length=0.2).tool_length == 0.2  # the same value


def test_params_from_fields_copies_and_checks():
    fake = CourseParams(inflation_factor=1.3, limit=2.0)
    ours = UR5e_PARAMS.from_fields(fake)
    assert isinstance(ours, UR5e_PARAMS) and ours.inflation_factor == 1.3
    assert ours.sphere_radius == fake.sphere_radius and ours.joint_limits[0].tolist() == [-2, 2]
    assert ours.ur_links_color["base_link"] == "white" and ours.ur_links_color["wrist_3_link"]
    mine = UR5e_PARAMS()
    assert UR5e_PARAMS.from_fields(mine) is mine
    del fake.sphere_radius
    with pytest.raises(ValueError, match=r"lacks \['sphere_radius'\]"):
        UR5e_PARAMS.from_fields(fake)


# --- Transform ---------------------------------------------------------------------------------


def test_transform_course_attributes():
    params = UR5e_PARAMS(inflation_factor=1.2)
    t = Transform(params)
    assert t.ur is params and t.ur_params is params
    assert t.frame_list == LINKS and list(t.get_trans_matrix(np.zeros(6))) == LINKS
    assert t.sphere_radius is params.sphere_radius
    assert t.robot_geometry is params.ur_geometry
    expected = course_local_spheres(params)
    for link in LINKS:
        local = t.local_sphere_coords[link]
        assert isinstance(local, list) and all(np.shape(p) == (4,) and p[3] == 1 for p in local)
        assert np.allclose(np.array(local)[:, :3], expected[link], atol=1e-15)
    # Our per-sphere radii, in the order of the (S, 3) centres.
    assert t.sphere_radii.shape == (len(t.local_centres),)
    for link, sl in t.link_slices.items():
        assert np.all(t.sphere_radii[sl] == params.sphere_radius[link])


def test_global_sphere_coords_equal_conf2sphere_coords():
    t = Transform(UR5e_PARAMS())
    for conf in np.random.default_rng(0).uniform(-PI, PI, size=(50, 6)):
        mats = t.get_trans_matrix(conf)
        course = t.get_global_sphere_coords(mats)
        ours = t.conf2sphere_coords(conf)
        for link in LINKS:
            assert course[link].shape == ours[link].shape == (len(t.local_sphere_coords[link]), 3)
            np.testing.assert_allclose(course[link], ours[link], atol=1e-12)
        # A hand check: a link's first centre is its pose applied to its first local point.
        first = mats["upper_arm_link"] @ t.local_sphere_coords["upper_arm_link"][0]
        np.testing.assert_allclose(course["upper_arm_link"][0], first[:3], atol=1e-15)


def test_transform_from_course_objects():
    fake = CourseParams()
    from_params = Transform(fake)
    from_transform = Transform.of(CourseTransform(fake))
    ours = Transform(UR5e_PARAMS())
    q = np.random.default_rng(1).uniform(-PI, PI, size=(20, 6))
    for t in (from_params, from_transform):
        assert isinstance(t.ur, UR5e_PARAMS)
        np.testing.assert_array_equal(t.sphere_centres(q), ours.sphere_centres(q))
    assert Transform.of(ours) is ours
    with pytest.raises(ValueError, match="transform must be a Transform"):
        Transform.of(object())


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # np.matrix, as the course uses
def test_a_column_is_one_configuration():
    bb = BuildingBlocks3D.for_env(1)
    column, matrix = CONF1.reshape(6, 1), np.matrix(CONF1).T
    assert as_conf_batch(column)[1] is True and as_conf_batch(column)[0].shape == (1, 6)
    mid = ((CONF1 + CONF2) / 2).reshape(6, 1)
    for conf in (column, matrix):
        assert bb.is_in_collision(conf) is False and bb.is_in_collision(np.matrix(mid)) is True
        assert bb.config_validity_checker(conf) is True
        assert bb.compute_distance(conf, CONF2) == bb.compute_distance(CONF1, CONF2)
        assert bb.local_planner(conf, CONF2.reshape(6, 1)) is False
        assert np.array_equal(bb.sample_random_config(1.0, conf), CONF1)
        mats = bb.transform.get_trans_matrix(conf)
        assert np.array_equal(
            mats["wrist_3_link"], bb.transform.get_trans_matrix(CONF1)["wrist_3_link"]
        )
    with pytest.raises(ValueError, match="shape"):
        bb.is_in_collision(np.zeros((6, 2)))


# --- Environment -------------------------------------------------------------------------------


def test_environment_course_counts_and_helpers():
    e3 = Environment(3)
    assert e3.obstacles.shape == (278, 3) and len(np.unique(e3.obstacles, axis=0)) == 224
    assert e3.radius == 0.025
    # The course's arithmetic, written out: per extent int(ceil(|hi - lo| / (2 r)) + 2).
    assert e3.sphere_num(-0.3 - 0.15 / 2, -0.3 + 0.15 / 2) == 6  # 0.15000000000000002 / 0.05
    assert e3.sphere_num(0, 0.15) == 5
    # Walls: the first varying coordinate outer, the second inner (r = 0.025: 3 x 4 centres).
    z = np.linspace(0, 0.1, 4)
    wall = np.array(e3.wall_x_const(1.0, 0.0, 0.05, 0.0, 0.1))
    np.testing.assert_array_equal(wall, [[1.0, y, zz] for y in (0, 0.025, 0.05) for zz in z])
    wall = np.array(e3.wall_y_const(2.0, 0.0, 0.05, 0.0, 0.1))
    np.testing.assert_array_equal(wall, [[x, 2.0, zz] for x in (0, 0.025, 0.05) for zz in z])
    top = np.array(e3.wall_z_const(0.3, 0.0, 0.05, 0.0, 0.1))
    np.testing.assert_array_equal(top, [[x, y, 0.3] for x in (0, 0.025, 0.05) for y in z])
    # box(): faces -x, +x, -y, +y, top, appended in that order; skipped faces left out.
    obstacles = [["kept"]]
    e3.box(0.0, 0.0, 0.1, 0.1, 0.05, obstacles, skip=["-x", "top"])
    xs = np.array(obstacles[1:], dtype=float)
    assert obstacles[0] == ["kept"] and len(xs) == 3 * (4 * 3)
    assert np.all(xs[:12, 0] == 0.05) and np.all(xs[12:24, 1] == -0.05)
    with pytest.raises(ValueError, match="skip"):
        e3.box(0, 0, 1, 1, 1, [], skip=["-z"])


def test_environment_other_indices():
    with pytest.warns(UserWarning, match=r"\[0, 1, 2, 3\].*only 1, 2 and 3 have obstacles"):
        env = Environment(env_idx=4)
    assert env.obstacles.shape == (0, 3) and env.radius == 0.05
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Environment(0).obstacles.shape == (0, 3)  # known: no warning
    bb = BuildingBlocks3D(Transform(UR5e_PARAMS()), UR5e_PARAMS(), env)
    assert bb.is_in_collision(CONF1) is False
