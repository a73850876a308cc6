"""The course's names for the UR5e parameters, transforms, environments and building blocks.

Known answers come from ur5e.md and skeleton_api.md, worked out here independently of the package
(the course's sphere and wall formulas are re-written below); "course" objects are plain classes
carrying the course's fields, not ours.
"""

import warnings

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
    CourseParams,
    CourseTransform,
    course_local_spheres,
)
from threeD.building_blocks import BuildingBlocks3D
from threeD.environment import Environment
from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch

# --- UR5e_PARAMS -------------------------------------------------------------------------------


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
