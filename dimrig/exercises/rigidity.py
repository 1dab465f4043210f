"""Chapters 1 and 2: the rigidity of Eqs. 3-4 and the rotation block of Eq. 6."""

import numpy as np

from .. import geodesic_distances, rigidity
from ..kinematics import pose_from
from .feedback import Feedback, call, diagnose, grade


def check_rigidity(function):
    """Chapter 1/2: `function(D, grasped, k)` -> (P, G) rigidities, Eqs. 3-4."""
    exercise = "rigidity (Eqs. 3-4)"
    rest = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    D = geodesic_distances(rest)
    grasped, k = [np.array([0, 1]), np.array([10])], 3.0
    expected = rigidity(D, grasped, k)
    done, result = grade(
        exercise,
        function,
        (D, grasped, k),
        expected,
        "w = exp(-k d) to the nearest grasped point, for every point and gripper",
        "one row per point, one column per gripper",
    )
    if done is not None:
        return done
    messages = []
    if np.any(result > 1 + 1e-9):
        messages.append("some w exceed 1: the exponent must be -k d (rigidity falls with distance)")
    farthest = np.exp(-k * np.stack([D[:, g].max(axis=1) for g in grasped], axis=1))
    if np.allclose(result, farthest, atol=1e-9):
        messages.append("you used the farthest grasped point; Eq. 3 takes the closest one (argmin)")
    if not np.allclose(result[[0, 1], 0], 1.0):
        messages.append("grasped points must have w = 1 (they move rigidly with the gripper)")
    if not messages:
        worst = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
        point, gripper = worst
        nearest = D[point, grasped[gripper]].min()
        messages.append(
            f"w[{point}, {gripper}] is {result[worst]:.4g}, expected {expected[worst]:.4g}: "
            f"point {point} is {nearest:.2f} m from the nearest point gripper {gripper} holds"
        )
    return Feedback(exercise, False, messages)


def check_rotation_block(function):
    """Chapter 2: `function(R, r)` -> the 3 x 3 block of Eq. 6, columns R[:, n] x r."""
    exercise = "rotation block (Eq. 6)"
    rng = np.random.default_rng(7)
    R = pose_from(rng.normal(size=3))[:3, :3]
    r = rng.normal(size=3)
    expected = np.column_stack([np.cross(R[:, n], r) for n in range(3)])
    result, failure = call(exercise, function, (R, r))
    if failure is not None:
        return failure
    if result.shape != (3, 3):
        return Feedback(exercise, False, [f"the block must be 3 x 3, got shape {result.shape}"])
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, ["column n is R[:, n] x r, as Eq. 6 writes"])
    diagnoses = [
        (-expected, "the sign is flipped: Eq. 6 has R[:, n] x r, not r x R[:, n]"),
        (expected.T, "the block is transposed: each cross product is a column, not a row"),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]),
            "you crossed the rows of R; Eq. 6 uses its columns R[:, n], the gripper's axes",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [
            "not R[:, n] x r in column n; check it on R = I, "
            "r = (1, 0, 0): the columns are 0, (0, 0, -1), (0, 1, 0)"
        ],
    )
