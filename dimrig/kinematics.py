"""Gripper poses and twists: MoveToConfiguration (Algorithm 3, line 19).

A pose is a 4x4 transform, world from gripper. A twist is (vx, vy, vz, wx, wy, wz): the
translation in the world frame and the rotation vector in the gripper's own frame, the
frame whose axes are the columns of R that Eq. 6 uses.
"""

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
