"""Checker for chapter 14, a second engine: where a held point sits in its gripper's frame, the
number a MuJoCo equality stores when a grasp is made (a connect's anchor, a weld's relative
position), so that the point keeps its place as the gripper moves and turns."""

import numpy as np
from scipy.spatial.transform import Rotation

from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

HOLD_POINTS = 1.0


def _poses():
    """(description, gripper pose, point) for the cases."""
    rng = np.random.default_rng(14)
    quarter = np.eye(4)
    quarter[:3, :3] = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    quarter[:3, 3] = [0.2, -0.1, 0.3]
    turned = np.eye(4)
    turned[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    turned[:3, 3] = rng.normal(size=3)
    moved = np.eye(4)
    moved[:3, 3] = [0.1, 0.2, 0.05]
    return [
        ("a gripper turned a quarter about z", quarter, np.array([0.25, -0.1, 0.32])),
        ("a gripper turned every way", turned, turned[:3, 3] + rng.normal(scale=0.05, size=3)),
        ("a gripper that is not turned", moved, np.array([0.12, 0.2, 0.0])),
        ("the gripper's own centre", turned, turned[:3, 3].copy()),
    ]


def _one_hold(exercise, function, pose, point):
    R, t = pose[:3, :3], pose[:3, 3]
    expected = R.T @ (point - t)
    done, result = grade(exercise, function, (pose, point), expected, "right", "(3,)")
    if done is not None:
        return done
    diagnoses = [
        (
            R @ (point - t),
            "you turned the offset by R, which takes the gripper's frame to the world's; into "
            "the gripper's frame is the other way, by R^T (R's inverse)",
        ),
        (point - t, "that is the offset in the world's frame: turn it into the gripper's, R^T"),
        (R.T @ point - t, "subtract the gripper's position first, then turn: R^T (p - t)"),
        (R.T @ (t - point), "the sign is flipped: from the gripper to the point, p - t"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not the point in the gripper's frame, R^T (p - t)"])


@checked("14.1", "hold_offset", HOLD_POINTS)
def check_hold_offset(function):
    """Chapter 14: `function(gripper_pose, point)` -> (3,), the world point `point` in the
    frame of the gripper at the 4 x 4 pose `gripper_pose`: R^T (p - t)."""
    exercise = "a held point in its gripper's frame (chapter 14)"
    verdicts = [
        (case, _one_hold(exercise, function, pose, point)) for case, pose, point in _poses()
    ]
    return combine(
        exercise,
        verdicts,
        "the world's offset, turned into the gripper's frame",
        HOLD_POINTS,
        # any turn of p - t is right there: no points for them
        unscored=["a gripper that is not turned", "the gripper's own centre"],
    )
