"""Gripper poses and twists: MoveToConfiguration (Algorithm 3, line 19).

A pose is a 4x4 transform, world from gripper. A twist is (vx, vy, vz, wx, wy, wz): the
translation in the world frame and the rotation vector in the gripper's own frame, the
frame whose axes are the columns of R that Eq. 6 uses. A simulator's orientation is a unit
quaternion, (x, y, z, w) for pybullet and (w, x, y, z) for MuJoCo: every world converts with
`quaternion_from_rotation` and `rotation_from_quaternion`.
"""

import math

import numpy as np

from . import _checks


def skew(w):
    """The matrix [w]x with [w]x @ r == np.cross(w, r), for one 3-vector w."""
    x, y, z = w
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotation_from_vector(w):
    """expm([w]x) by Rodrigues' formula: the rotation by |w| radians about w."""
    w = np.asarray(w, dtype=float)
    angle = np.linalg.norm(w)
    K = skew(w)
    if angle < 1e-8:
        # Second-order Taylor expansion: exact to rounding at this size, and no 0/0.
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + np.sin(angle) / angle * K + (1.0 - np.cos(angle)) / angle**2 * K @ K


def apply_twist(gripper_pose, twist):
    """MoveToConfiguration (Algorithm 3, line 19): the pose after one step of `twist`.

    t <- t + v and R <- R expm([w]x). The paper prints MoveToConfiguration(q_t - qdot);
    with J = dP/dq and qdot = J+ Pdot the step that moves the points along Pdot is
    q_t + qdot, which is what this applies (book/notes.md, 'Misprints').

    >>> pose = apply_twist(np.eye(4), [0.1, 0, 0, 0, 0, np.pi / 2])
    >>> np.round(pose[:3, 3], 6).tolist(), np.round(pose[:3, 0], 6).tolist()
    ([0.1, 0.0, 0.0], [0.0, 1.0, 0.0])
    """
    T = _checks.pose(gripper_pose, "gripper_pose")
    twist = _checks.finite_array(twist, "twist", (6,))
    moved = T.copy()
    moved[:3, 3] += twist[:3]
    moved[:3, :3] = T[:3, :3] @ rotation_from_vector(twist[3:])
    return moved


def pose_from(rotation_vector=(0.0, 0.0, 0.0), translation=(0.0, 0.0, 0.0)):
    """A 4x4 pose from a rotation vector (world frame) and a translation."""
    T = np.eye(4)
    T[:3, :3] = rotation_from_vector(_checks.finite_array(rotation_vector, "rotation_vector", (3,)))
    T[:3, 3] = _checks.finite_array(translation, "translation", (3,))
    return T


def quaternion_from_rotation(R, scalar_first=False):
    """The unit quaternion of the rotation matrix R, (x, y, z, w), or (w, x, y, z) with
    `scalar_first`, by Shepperd's method: the largest of |w|, |x|, |y|, |z| is found from the
    trace and the diagonal and computed first, so that the other three are never divided by a
    small number. In plain floats: the worlds convert every gripper at every sub-step, where
    numpy's or scipy's per-call cost would outweigh the arithmetic (benchmarks/README.md).

    >>> np.round(quaternion_from_rotation(np.diag([1.0, -1.0, -1.0])), 6).tolist()  # x, half turn
    [1.0, 0.0, 0.0, 0.0]
    """
    R = np.asarray(R, dtype=float).tolist()
    diagonal = [R[0][0], R[1][1], R[2][2]]
    trace = sum(diagonal)
    i = max(range(3), key=diagonal.__getitem__)
    if trace >= diagonal[i]:
        w = 0.5 * math.sqrt(1.0 + trace)
        q = [
            (R[2][1] - R[1][2]) / (4 * w),
            (R[0][2] - R[2][0]) / (4 * w),
            (R[1][0] - R[0][1]) / (4 * w),
            w,
        ]
    else:
        j, k = (i + 1) % 3, (i + 2) % 3
        largest = 0.5 * math.sqrt(1.0 + diagonal[i] - diagonal[j] - diagonal[k])
        q = [0.0, 0.0, 0.0, (R[k][j] - R[j][k]) / (4 * largest)]
        q[i], q[j], q[k] = (
            largest,
            (R[j][i] + R[i][j]) / (4 * largest),
            (R[k][i] + R[i][k]) / (4 * largest),
        )
    norm = math.sqrt(sum(c * c for c in q))
    q = [c / norm for c in q]
    return q[3:] + q[:3] if scalar_first else q


def rotation_from_quaternion(q, scalar_first=False):
    """The rotation matrix of the quaternion q, (x, y, z, w), or (w, x, y, z) with
    `scalar_first`; q need not be of unit length (it is scaled by 2 / |q|^2, as Bullet does).
    A (..., 4) stack gives a (..., 3, 3) stack.

    >>> quarter_turn_about_z = [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)]
    >>> (rotation_from_quaternion(quarter_turn_about_z) @ [1.0, 0.0, 0.0]).round(6) + 0.0  # x to y
    array([0., 1., 0.])
    """
    q = np.asarray(q, dtype=float)
    if scalar_first:
        w, x, y, z = np.moveaxis(q, -1, 0)
    else:
        x, y, z, w = np.moveaxis(q, -1, 0)
    s = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    rows = [
        [1.0 - (yy + zz), xy - wz, xz + wy],
        [xy + wz, 1.0 - (xx + zz), yz - wx],
        [xz - wy, yz + wx, 1.0 - (xx + yy)],
    ]
    return np.moveaxis(np.array(rows), (0, 1), (-2, -1))
