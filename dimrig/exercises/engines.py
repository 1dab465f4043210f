"""Checker for chapter 14, a second engine: where a held point must be while its gripper moves,
what a MuJoCo equality holds it to once a grasp has stored its offset in the gripper's frame
(a connect's anchor, a weld's relative position)."""

import numpy as np
from scipy.spatial.transform import Rotation

from .feedback import Feedback, call, combine, diagnose, grade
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


QUATERNION_POINTS = 2.0


def _half_turn(axis):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return 2 * np.outer(axis, axis) - np.eye(3)  # a turn of pi about `axis`


def _rotations():
    """(description, rotation matrix): the last two are half turns, where w = 0."""
    rng = np.random.default_rng(1405)
    return [
        ("a quarter turn about z", Rotation.from_euler("z", 90, degrees=True).as_matrix()),
        ("a turn every way", Rotation.random(random_state=rng).as_matrix()),
        ("a small turn about x and y", Rotation.from_rotvec([0.02, -0.01, 0.0]).as_matrix()),
        ("no turn at all", np.eye(3)),
        ("a half turn about x, where w = 0", _half_turn([1.0, 0.0, 0.0])),
        ("a half turn about the diagonal of x and y, where w = 0", _half_turn([1.0, 1.0, 0.0])),
    ]


def _same_turn(q, expected):
    """Whether q is `expected` up to its sign: q and -q are the same turn."""
    return np.allclose(q, expected, atol=1e-9) or np.allclose(q, -expected, atol=1e-9)


def _one_quaternion(exercise, function, R):
    from ..kinematics import quaternion_from_rotation

    expected = np.array(quaternion_from_rotation(R, scalar_first=True))
    result, failure = call(exercise, function, (R,), expected, "four numbers, (w, x, y, z)")
    if failure is not None:
        return failure
    if _same_turn(result, expected):
        return Feedback(exercise, True, ["right"])
    length = np.linalg.norm(result)
    diagnoses = [
        (
            np.roll(expected, -1),
            "MuJoCo writes the scalar first, (w, x, y, z); pybullet and scipy write it last",
        ),
        (
            expected * [1, -1, -1, -1],
            "that is the opposite turn's quaternion (the vector part's signs flipped): "
            "x = (R[2, 1] - R[1, 2]) / 4w, not (R[1, 2] - R[2, 1]) / 4w",
        ),
        (
            expected * length,
            f"a rotation's quaternion has length 1, yours {length:.3g}",
        ),
    ]
    for wrong, message in diagnoses:
        if _same_turn(result, wrong):
            return Feedback(exercise, False, [message])
    if np.allclose(np.abs(result), np.abs(expected), atol=1e-9):
        return Feedback(
            exercise,
            False,
            [
                "the sizes are right and some signs are not: a square root gives |x|, and "
                "the sign comes from an off-diagonal difference or sum of R"
            ],
        )
    return Feedback(exercise, False, ["that is not the quaternion of this rotation"])


@checked(
    "14.5",
    "mocap_quaternion",
    QUATERNION_POINTS,
    forbids=("dimrig.kinematics:quaternion_from_rotation",),
)
def check_mocap_quaternion(function):
    """Chapter 14: `function(R)` -> (4,), the unit quaternion (w, x, y, z) of the 3 x 3
    rotation R, as a MuJoCo mocap body takes it; q and -q are the same turn, either is right."""
    exercise = "a rotation as MuJoCo's quaternion (chapter 14)"
    verdicts = [(case, _one_quaternion(exercise, function, R)) for case, R in _rotations()]
    return combine(
        exercise,
        verdicts,
        "the quaternion of every rotation, the half turns included",
        QUATERNION_POINTS,
        # no turn: the opposite turn's quaternion and most mistakes get (1, 0, 0, 0) right
        unscored=["no turn at all"],
    )
