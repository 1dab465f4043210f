"""Checker for chapter 14, a second engine: where a held point must be while its gripper moves,
what a MuJoCo equality holds it to once a grasp has stored its offset in the gripper's frame
(a connect's anchor, a weld's relative position)."""

import numpy as np
from scipy.spatial.transform import Rotation

from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

HOLD_POINTS = 1.0


def _cases():
    """(description, gripper pose, the point's offset in the gripper's frame)."""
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
        ("a gripper turned a quarter about z", quarter, np.array([0.05, 0.0, 0.02])),
        ("a gripper turned every way", turned, rng.normal(scale=0.05, size=3)),
        ("a gripper that is not turned", moved, np.array([0.02, 0.0, -0.05])),
        ("a point at the gripper's centre", turned, np.zeros(3)),
    ]


def _one_hold(exercise, function, pose, offset):
    R, t = pose[:3, :3], pose[:3, 3]
    expected = t + R @ offset
    done, result = grade(exercise, function, (pose, offset), expected, "right", "(3,)")
    if done is not None:
        return done
    diagnoses = [
        (
            t + R.T @ offset,
            "you turned the offset by R^T, which takes the world's frame to the gripper's; out "
            "of the gripper's frame into the world's is R itself",
        ),
        (t + offset, "the offset is in the gripper's frame: turn it into the world's, R offset"),
        (R @ offset, "add the gripper's position: t + R offset"),
        (R @ offset - t, "the gripper's position is added, not subtracted: t + R offset"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not the held point in the world, t + R offset"])


@checked("14.1", "held_point", HOLD_POINTS)
def check_held_point(function):
    """Chapter 14: `function(gripper_pose, offset)` -> (3,), where a point held at `offset`
    (in the gripper's frame) is in the world when the gripper is at the 4 x 4 pose
    `gripper_pose`: t + R offset."""
    exercise = "a held point in the world (chapter 14)"
    verdicts = [
        (case, _one_hold(exercise, function, pose, offset)) for case, pose, offset in _cases()
    ]
    return combine(
        exercise,
        verdicts,
        "the gripper's position, plus the offset turned into the world's frame",
        HOLD_POINTS,
        # without a turn, or at the centre, wrong turns come out right: no points for them
        unscored=["a gripper that is not turned", "a point at the gripper's centre"],
    )
