"""End-effector pose of the UR5e and its analytic inverse kinematics (all up to eight solutions).

Both work in a standard-DH table, rows [a_i, alpha_i, d_i] (the course's layout): joint i's
transform is Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) and the end effector is the last frame.
Our table (``standard_dh_table``) is the modified-DH chain of ``threeD.kinematics`` regrouped: the
modified rows (alpha_{i-1}, a_{i-1}, d_i) become standard rows (a_i, alpha_i, d_i) by shifting a
and alpha up one joint, because the first modified row has alpha_0 = a_0 = 0 and the last standard
row has a_6 = alpha_6 = 0; the theta offsets are zero, so the joint angles of both tables agree,
and the tool length is added to d6 (the tool runs along the wrist_3 z axis). The solution follows
K. P. Hawkins, "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms" (2013).
Poses are 4x4 homogeneous transforms in the base_link frame, metres and radians.

Two faces of one core (``ik_branches``, ``_chain``): ours, ``forward_kinematics`` and
``inverse_kinematics`` (batches, wrapped and checked solutions), and the course's
``DH_matrix_UR5e``, ``mat_transtorm_DH``, ``forward_kinematic_solution`` and
``inverse_kinematic_solution`` (np.matrix in and out, eight raw branch columns).
"""

from __future__ import annotations

if not __package__:  # imported as a plain module from inside threeD/, as the course's templates do
    import _flat

    _flat.adopt(__name__)

import math
import warnings

import numpy as np

from threeD.kinematics import UR5e_PARAMS, as_conf_batch
from threeD.ur5e_params import DEFAULT_TOOL_LENGTH
from twoD import checks

_MODIFIED_DH = UR5e_PARAMS().ur_dh


def _matrix(values) -> np.matrix:
    """``values`` as the np.matrix the course's functions exchange (without numpy's notice that
    np.matrix is not recommended, which the course's callers cannot act on)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        return np.matrix(values)


# The course's table, tool included in d6. Its d4 = 0.1333 m is 0.3 mm off the 0.133 m of the
# kinematics model (UR5e_PARAMS.ur_DH, which our own table uses); kept as the course writes it.
DH_matrix_UR5e = _matrix(
    [
        [0, np.pi / 2.0, 0.1625],
        [-0.425, 0, 0],
        [-0.3922, 0, 0],
        [0, np.pi / 2.0, 0.1333],
        [0, -np.pi / 2.0, 0.0997],
        [0, 0, 0.0996 + DEFAULT_TOOL_LENGTH],
    ]
)


def _tool(tool_length) -> float:
    return checks.non_negative(tool_length, "tool_length", "a non-negative number of metres")


def standard_dh_table(tool_length: float = DEFAULT_TOOL_LENGTH) -> np.ndarray:
    """Our standard-DH table, rows [a_i [m], alpha_i [rad], d_i [m]], shape (6, 3).

    Derived from ``UR5e_PARAMS().ur_DH``, with ``tool_length`` [m] added to d6.
    """
    dh = _MODIFIED_DH
    table = np.column_stack([np.append(dh[1:, 1], 0.0), np.append(dh[1:, 0], 0.0), dh[:, 2]])
    table[5, 2] += _tool(tool_length)
    return table


def dh_matrix(tool_length: float = DEFAULT_TOOL_LENGTH) -> np.matrix:
    """``standard_dh_table`` as an np.matrix, for the course's functions."""
    return _matrix(standard_dh_table(tool_length))


def _table(dh) -> np.ndarray:
    table = np.asarray(dh, dtype=float)
    if table.shape != (6, 3) or not np.all(np.isfinite(table)):
        raise ValueError(f"DH_matrix must be 6 finite rows [a, alpha, d], got shape {np.shape(dh)}")
    return table


def _joint_transforms(table: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rz(theta) Tz(d) Tx(a) Rx(alpha) of every joint, shape (N, 6, 4, 4), for q (N, 6) [rad]."""
    a, alpha, d = table.T
    ct, st = np.cos(q), np.sin(q)
    ca, sa = np.cos(alpha), np.sin(alpha)
    out = np.zeros((*q.shape, 4, 4))
    out[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], axis=-1)
    out[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], axis=-1)
    out[..., 2, 1], out[..., 2, 2], out[..., 2, 3] = sa, ca, d
    out[..., 3, 3] = 1.0
    return out


def _chain(table: np.ndarray, q: np.ndarray) -> np.ndarray:
    """End-effector poses (N, 4, 4): the product of the joint transforms for q (N, 6)."""
    joints = _joint_transforms(table, q)
    pose = joints[:, 0]
    for i in range(1, 6):
        pose = pose @ joints[:, i]
    return pose


def _joint(table: np.ndarray, i: int, theta: float) -> np.ndarray:
    """The 4x4 transform of joint i (0-based) at angle theta [rad]."""
    q = np.zeros((1, 6))
    q[0, i] = theta
    return _joint_transforms(table, q)[0, i]


def _check_pose(pose) -> np.ndarray:
    """``pose`` as a (4, 4) float array when it is a homogeneous transform: finite numbers, a
    rotation (orthonormal, determinant +1), bottom row [0, 0, 0, 1]; else ValueError."""
    pose = checks.reals(pose, "pose", "a 4x4 homogeneous transform of numbers")
    if pose.shape != (4, 4):
        raise ValueError(f"pose must be a finite 4x4 homogeneous transform, got shape {pose.shape}")
    if not np.allclose(pose[3], [0.0, 0.0, 0.0, 1.0], rtol=0, atol=1e-9):
        raise ValueError(
            f"pose bottom row must be [0, 0, 0, 1] (a homogeneous transform), got "
            f"{checks.shown(pose[3].tolist())}"
        )
    rot = pose[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0:
        raise ValueError("pose rotation must be orthonormal with determinant +1")
    return pose


def _acos(value: float) -> tuple[float, bool]:
    """acos of ``value`` clamped to [-1, 1], and whether it needed (more than rounding) clamping."""
    return math.acos(max(-1.0, min(1.0, value))), abs(value) <= 1.0 + 1e-9


def ik_branches(dh, pose) -> tuple[np.ndarray, np.ndarray]:
    """The eight analytic branches of the inverse kinematics of a UR-type arm.

    Branch b = 4 s1 + 2 s5 + s3 (bits 0 or 1): the shoulder q1 = phi + psi + pi/2 (s1 = 0) or
    phi - psi + pi/2 (s1 = 1), the wrist q5 = +acos (s5 = 0) or -acos, the elbow q3 = +acos
    (s3 = 0) or -acos. Where an acos argument leaves [-1, 1] (the pose is out of that branch's
    reach) it is clamped to [-1, 1], as the course's code does, and the branch is not exact.
    When sin(q5) = 0 (wrist singularity) only q4 + q6 is determined and q6 = 0 is chosen.

    Parameters
    ----------
    dh : array_like, shape (6, 3)
        Standard-DH rows [a, alpha, d] (``standard_dh_table`` or ``DH_matrix_UR5e``).
    pose : array_like, shape (4, 4)
        End-effector pose in the base_link frame.

    Returns
    -------
    candidates : ndarray, shape (8, 6)
        Joint angles of each branch, radians, not wrapped.
    exact : ndarray of bool, shape (8,)
        True where the branch solves the pose (no acos argument was clamped).
    """
    table, pose = _table(dh), _check_pose(pose)
    a2, a3, d4, d6 = table[1, 0], table[2, 0], table[3, 2], table[5, 2]
    # Wrist-2 origin: back from the end effector along its z axis by d6. Shoulder angle from it.
    p05 = pose @ np.array([0.0, 0.0, -d6, 1.0])
    r05 = math.hypot(p05[0], p05[1])
    phi = math.atan2(p05[1], p05[0])
    psi, shoulder_ok = _acos(d4 / r05 if r05 > 0 else math.inf)
    shoulder_ok = shoulder_ok and r05 >= abs(d4)
    p06 = pose[:3, 3]
    inv_pose = np.linalg.inv(pose)
    x, y = inv_pose[:3, 0], inv_pose[:3, 1]
    candidates, exact = [], []
    for q1 in (phi + psi + math.pi / 2, phi - psi + math.pi / 2):
        s1, c1 = math.sin(q1), math.cos(q1)
        acos5, wrist_ok = _acos((p06[0] * s1 - p06[1] * c1 - d4) / d6)
        for q5 in (acos5, -acos5):
            s5 = math.sin(q5)
            if abs(s5) < 1e-10:
                q6 = 0.0
            else:
                q6 = math.atan2((-x[1] * s1 + y[1] * c1) / s5, (x[0] * s1 - y[0] * c1) / s5)
            t14 = (
                np.linalg.inv(_joint(table, 0, q1))
                @ pose
                @ np.linalg.inv(_joint(table, 5, q6))
                @ np.linalg.inv(_joint(table, 4, q5))
            )
            # Frame 4's origin in frame 1 is planar: p = a2 e(q2) + a3 e(q2 + q3), e(t) the
            # unit vector at angle t in frame 1's x-y plane (two-link planar arm).
            px, py = t14[0, 3], t14[1, 3]
            acos3, elbow_ok = _acos((px * px + py * py - a2 * a2 - a3 * a3) / (2 * a2 * a3))
            for q3 in (acos3, -acos3):
                q2 = math.atan2(py, px) - math.atan2(a3 * math.sin(q3), a2 + a3 * math.cos(q3))
                t34 = np.linalg.inv(_joint(table, 1, q2) @ _joint(table, 2, q3)) @ t14
                q4 = math.atan2(t34[1, 0], t34[0, 0])
                candidates.append([q1, q2, q3, q4, q5, q6])
                exact.append(shoulder_ok and wrist_ok and elbow_ok)
    return np.array(candidates), np.array(exact)


def _wrap(angle):
    """Angles wrapped to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


# --- ours ----------------------------------------------------------------------------------------


def forward_kinematics(q, tool_length: float = DEFAULT_TOOL_LENGTH) -> np.ndarray:
    """Pose of the end effector in the base_link frame.

    Parameters
    ----------
    q : array_like, shape (6,), (6, 1) or (N, 6)
        Joint angles, radians.
    tool_length : float
        Distance of the end effector from the wrist_3 origin along its z axis, metres.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        Homogeneous transform from the end-effector frame to the base_link frame.
    """
    conf, single = as_conf_batch(q, name="q")
    pose = _chain(standard_dh_table(tool_length), conf)
    return pose[0] if single else pose


def inverse_kinematics(pose, tool_length: float = DEFAULT_TOOL_LENGTH, tol: float = 1e-7):
    """Every joint configuration that puts the end effector at ``pose``.

    The exact branches of ``ik_branches`` in our table, wrapped, checked by
    ``forward_kinematics`` and with coincident ones kept once.

    Parameters
    ----------
    pose : array_like, shape (4, 4)
        End-effector pose in the base_link frame (rotation, translation in metres).
    tool_length : float
        As in ``forward_kinematics``, metres.
    tol : float
        Largest accepted difference between ``forward_kinematics`` of a solution and ``pose``
        (any matrix entry); candidates from rounding near a reach limit are dropped by it.

    Returns
    -------
    ndarray, shape (k, 6)
        k <= 8 solutions, joint angles wrapped to [-pi, pi); k = 0 if the pose is out of reach.
        When sin(q5) = 0 (wrist singularity) only q4 + q6 is determined and q6 = 0 is chosen.
    """
    tol = checks.positive(tol, "tol", "a positive tolerance (a pose entry's error)")
    table = standard_dh_table(tool_length)
    candidates, exact = ik_branches(table, pose)
    sols = _wrap(candidates[exact])
    if not len(sols):
        return np.zeros((0, 6))
    error = np.abs(_chain(table, sols) - np.asarray(pose, dtype=float)).max(axis=(1, 2))
    sols = sols[error <= tol]
    # Coincident candidates (q5 = 0 or q3 = 0 give a solution twice) are kept once.
    kept: list[np.ndarray] = []
    for sol in sols:
        if all(np.abs(_wrap(sol - other)).max() > 1e-6 for other in kept):
            kept.append(sol)
    return np.array(kept).reshape(-1, 6)


# --- the course's names --------------------------------------------------------------------------


def mat_transtorm_DH(DH_matrix, n: int, edges=None) -> np.matrix:
    """The standard-DH transform Rz(theta_n) Tz(d_n) Tx(a_n) Rx(alpha_n) of joint n (1-based).

    Parameters
    ----------
    DH_matrix : array_like, shape (6, 3)
        Rows [a, alpha, d].
    n : int
        Joint 1..6.
    edges : array_like, shape (6, 1) or (6,), optional
        Joint angles, radians (default all zero); theta_n = edges[n - 1].

    Returns
    -------
    np.matrix, shape (4, 4)
    """
    n = checks.integer(n, "n", 1, "a joint number 1..6")
    if n > 6:
        raise ValueError(f"n must be a joint number 1..6, got {n!r}")
    q, _ = as_conf_batch(np.zeros(6) if edges is None else edges, name="edges")
    return _matrix(_joint_transforms(_table(DH_matrix), q[:1])[0, n - 1])


def forward_kinematic_solution(DH_matrix, edges) -> np.matrix:
    """End-effector pose (4x4 np.matrix) of the joint angles ``edges`` ((6, 1) matrix, radians)."""
    q, _ = as_conf_batch(edges, name="edges")
    return _matrix(_chain(_table(DH_matrix), q[:1])[0])


def inverse_kinematic_solution(DH_matrix, transform_matrix) -> np.matrix:
    """The eight branches of ``ik_branches`` as the columns of a 6x8 np.matrix, radians.

    Column 4 s1 + 2 s5 + s3 holds branch (shoulder, wrist, elbow) as ``ik_branches`` numbers
    them. Branches without an exact solution are not dropped: they hold the angles computed with
    the acos arguments clamped to [-1, 1], as the course's code gives them, so a caller should
    check a column (``forward_kinematic_solution``) before using it.
    """
    candidates, _ = ik_branches(DH_matrix, transform_matrix)
    return _matrix(candidates.T)


def _example(env_idx: int = 4) -> None:
    """The course's example: every solution for one pose, checked, and a free one drawn.

    The pose is the end effector of section 5.2.4's conf2; each column of
    ``inverse_kinematic_solution`` is checked against the pose and for collisions in
    ``Environment(env_idx)`` (4: no obstacles), and ``Visualize_UR.show_conf`` saves the first
    free solution as a PNG in the working directory.
    """
    from threeD.building_blocks import BuildingBlocks3D
    from threeD.environment import CONF2_DEG, Environment
    from threeD.kinematics import Transform
    from threeD.visualizer import Visualize_UR

    ur_params = UR5e_PARAMS(inflation_factor=1)
    transform = Transform(ur_params)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # env 4 is none of the homework's, on purpose
        env = Environment(env_idx=env_idx)
    bb = BuildingBlocks3D(transform=transform, ur_params=ur_params, env=env)
    pose = forward_kinematic_solution(DH_matrix_UR5e, _matrix(np.deg2rad(CONF2_DEG)).T)
    solutions = inverse_kinematic_solution(DH_matrix_UR5e, pose)
    free = []
    for i in range(solutions.shape[1]):
        column = solutions[:, i]
        error = np.abs(forward_kinematic_solution(DH_matrix_UR5e, column) - pose).max()
        colliding = bb.is_in_collision(column)
        print(
            f"solution {i}: {np.round(np.asarray(column).ravel(), 3).tolist()} rad, "
            f"pose error {error:.1e} m, {'in collision' if colliding else 'collision free'}"
        )
        if error < 1e-6 and not colliding:
            free.append(column)
    print(f"{len(free)} of {solutions.shape[1]} columns reach the pose without collision")
    if free:
        Visualize_UR(ur_params, env=env, transform=transform, bb=bb).show_conf(free[0])


if __name__ == "__main__":
    _example()
