"""End-effector pose of the UR5e and its analytic inverse kinematics (all up to eight solutions).

The modified-DH chain of ``threeD.kinematics`` ends in the same wrist_3 frame as the classic
(standard-DH) UR table d = (d1, 0, 0, d4, d5, d6), a = (0, a2, a3, 0, 0, 0),
alpha = (pi/2, 0, 0, pi/2, -pi/2, 0), its numbers read from ``UR5e_PARAMS.ur_dh``. The solution
below is written in that table, after K. P. Hawkins, "Analytic Inverse Kinematics for the
Universal Robots UR-5/UR-10 Arms" (2013).
The end effector is the wrist_3 frame moved ``tool_length`` along its z axis; poses are 4x4
homogeneous transforms in the base_link frame, metres and radians.
"""

from __future__ import annotations

import math

import numpy as np

from threeD.kinematics import Transform, UR5e_PARAMS, as_conf_batch

# The standard-DH table of the same chain: the modified rows (alpha_{i-1}, a_{i-1}, d_i) regroup
# into standard rows (d_i, a_i, alpha_i) by shifting a and alpha up one joint, because the first
# modified row has alpha_0 = a_0 = 0 and the last standard row has a_6 = alpha_6 = 0. The theta
# offsets are zero, so the joint angles of both tables agree.
_ARM = Transform(UR5e_PARAMS())
_DH = _ARM.ur_params.ur_dh
_STD_D = _DH[:, 2]
_STD_A = np.append(_DH[1:, 1], 0.0)
_STD_ALPHA = np.append(_DH[1:, 0], 0.0)
A2, A3 = float(_STD_A[1]), float(_STD_A[2])
D4, D6 = float(_STD_D[3]), float(_STD_D[5])


def _tool_offset(tool_length: float) -> np.ndarray:
    if isinstance(tool_length, bool) or not isinstance(tool_length, (int, float, np.floating)):
        raise ValueError(
            f"tool_length must be a non-negative number of metres, got {tool_length!r}"
        )
    if not (math.isfinite(tool_length) and tool_length >= 0):
        raise ValueError(f"tool_length must be a non-negative number of metres, got {tool_length}")
    offset = np.eye(4)
    offset[2, 3] = tool_length
    return offset


def forward_kinematics(q, tool_length: float = 0.135) -> np.ndarray:
    """Pose of the end effector in the base_link frame.

    Parameters
    ----------
    q : array_like, shape (6,) or (N, 6)
        Joint angles, radians.
    tool_length : float
        Distance of the end effector from the wrist_3 origin along its z axis, metres.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        Homogeneous transform from the end-effector frame to the base_link frame.
    """
    conf, single = as_conf_batch(q, name="q")
    wrist_3 = _ARM.link_transforms(conf)[:, 5]
    pose = wrist_3 @ _tool_offset(tool_length)
    return pose[0] if single else pose


def _std_dh(i: int, theta: float) -> np.ndarray:
    """Standard-DH transform Rz(theta) Tz(d_i) Tx(a_i) Rx(alpha_i) of joint i (0-based)."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(_STD_ALPHA[i]), math.sin(_STD_ALPHA[i])
    return np.array(
        [
            [ct, -st * ca, st * sa, _STD_A[i] * ct],
            [st, ct * ca, -ct * sa, _STD_A[i] * st],
            [0.0, sa, ca, _STD_D[i]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def _wrap(angle):
    """Angles wrapped to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def _check_pose(pose) -> np.ndarray:
    try:
        pose = np.asarray(pose, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("pose must be a 4x4 homogeneous transform of numbers") from None
    if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
        raise ValueError(f"pose must be a finite 4x4 homogeneous transform, got shape {pose.shape}")
    rot = pose[:3, :3]
    if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0:
        raise ValueError("pose rotation must be orthonormal with determinant +1")
    return pose


def inverse_kinematics(pose, tool_length: float = 0.135, tol: float = 1e-7) -> np.ndarray:
    """Every joint configuration that puts the end effector at ``pose``.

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
    pose = _check_pose(pose)
    flange = pose @ np.linalg.inv(_tool_offset(tool_length))
    solutions = []
    # Wrist-2 origin: back from the flange along its z axis by d6. Shoulder angle from it.
    p05 = flange @ np.array([0.0, 0.0, -D6, 1.0])
    r05 = math.hypot(p05[0], p05[1])
    if r05 < abs(D4):
        return np.zeros((0, 6))
    phi, psi = math.atan2(p05[1], p05[0]), math.acos(min(1.0, D4 / r05))
    p06 = flange[:3, 3]
    inv_flange = np.linalg.inv(flange)
    x, y = inv_flange[:3, 0], inv_flange[:3, 1]
    for q1 in (phi + psi + math.pi / 2, phi - psi + math.pi / 2):
        s1, c1 = math.sin(q1), math.cos(q1)
        cos5 = (p06[0] * s1 - p06[1] * c1 - D4) / D6
        if abs(cos5) > 1.0 + 1e-9:
            continue
        acos5 = math.acos(max(-1.0, min(1.0, cos5)))
        for q5 in (acos5, -acos5):
            s5 = math.sin(q5)
            if abs(s5) < 1e-10:
                q6 = 0.0
            else:
                q6 = math.atan2((-x[1] * s1 + y[1] * c1) / s5, (x[0] * s1 - y[0] * c1) / s5)
            t14 = (
                np.linalg.inv(_std_dh(0, q1))
                @ flange
                @ np.linalg.inv(_std_dh(5, q6))
                @ np.linalg.inv(_std_dh(4, q5))
            )
            # Frame 4's origin in frame 1 is planar: p = a2 e(q2) + a3 e(q2 + q3), e(t) the
            # unit vector at angle t in frame 1's x-y plane (two-link planar arm).
            px, py = t14[0, 3], t14[1, 3]
            r14 = math.hypot(px, py)
            cos3 = (r14 * r14 - A2 * A2 - A3 * A3) / (2 * A2 * A3)
            if abs(cos3) > 1.0 + 1e-9:
                continue
            acos3 = math.acos(max(-1.0, min(1.0, cos3)))
            for q3 in (acos3, -acos3):
                q2 = math.atan2(py, px) - math.atan2(A3 * math.sin(q3), A2 + A3 * math.cos(q3))
                t34 = np.linalg.inv(_std_dh(1, q2) @ _std_dh(2, q3)) @ t14
                q4 = math.atan2(t34[1, 0], t34[0, 0])
                solutions.append([q1, q2, q3, q4, q5, q6])
    if not solutions:
        return np.zeros((0, 6))
    sols = _wrap(np.array(solutions))
    error = np.abs(forward_kinematics(sols, tool_length) - pose).max(axis=(1, 2))
    sols = sols[error <= tol]
    # Coincident candidates (q5 = 0 or q3 = 0 give a solution twice) are kept once.
    kept: list[np.ndarray] = []
    for sol in sols:
        if all(np.abs(_wrap(sol - other)).max() > 1e-6 for other in kept):
            kept.append(sol)
    return np.array(kept).reshape(-1, 6)
