"""Chapter 2: the rotation block of Eq. 6 (the cross products of the gripper's axes with the
lever arm) and the velocity of a point held rigidly (Eq. 5)."""

import numpy as np

from ..kinematics import pose_from
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

ROTATION_BLOCK_POINTS = 1.0  # Eq. 6: three cross products
# what both exercises rebuild: the library's Jacobian holds Eq. 6's block and Eq. 5's motion
JACOBIAN_FORBIDS = (
    "dimrig.jacobian:jacobian",
    "dimrig.jacobian:jacobian_unchecked",
    "dimrig.jacobian:point_jacobian",
    "dimrig.jacobian:point_jacobian_unchecked",
    "dimrig.reference:point_jacobian",
)


def _rotation_cases():
    """The cases an answer to Eq. 6 is tried on: description, R, r."""
    rng = np.random.default_rng(7)
    rotations = [pose_from(rng.normal(size=3))[:3, :3] for _ in range(4)]
    cases = [
        (f"random rotation {n + 1} and lever arm", R, rng.normal(size=3) * rng.uniform(0.1, 2))
        for n, R in enumerate(rotations[:3])
    ]
    cases.append(("a lever arm along the z axis", rotations[3], np.array([0.0, 0.0, 0.4])))
    cases.append(("R = I, a lever arm along x", np.eye(3), np.array([0.25, 0.0, 0.0])))
    return cases


def _rotation_case(exercise, function, R, r):
    expected = np.column_stack([np.cross(R[:, n], r) for n in range(3)])
    result, failure = call(exercise, function, (R, r))
    if failure is not None:
        return failure
    if result.shape != (3, 3):
        return Feedback(exercise, False, [f"the block must be 3 x 3, got shape {result.shape}"])
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, ["right"])
    diagnoses = [
        (-expected, "the sign is flipped: mind the order of the cross product (a x b = -b x a)"),
        (expected.T, "the block is transposed: each cross product is a column, not a row"),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]),
            "you crossed the rows of R; Eq. 6 uses its columns R[:, n], the gripper's axes",
        ),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]).T,
            "you crossed the rows of R and laid the products out as rows; Eq. 6 uses the "
            "columns R[:, n], one product per column",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    worst = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
    row, column = (int(n) for n in worst)
    return Feedback(
        exercise,
        False,
        [
            f"element [{row}, {column}] is off by {abs(result[worst] - expected[worst]):.3g}: "
            f"column {column} is the cross product of the gripper's axis {column} with r"
        ],
    )


@checked(
    "02.1",
    "rotation_block",
    ROTATION_BLOCK_POINTS,
    forbids=JACOBIAN_FORBIDS,
)
def check_rotation_block(function):
    """Chapter 2: `function(R, r)` -> the 3 x 3 block of Eq. 6, columns R[:, n] x r."""
    exercise = "rotation block (Eq. 6)"
    verdicts = [
        (description, _rotation_case(exercise, function, R, r))
        for description, R, r in _rotation_cases()
    ]
    return combine(
        exercise, verdicts, "column n is R[:, n] x r, as Eq. 6 writes", ROTATION_BLOCK_POINTS
    )


POINT_VELOCITY_POINTS = 1.0  # Eq. 5's rigid motion: a translation plus a turn about the gripper


def _velocity_cases():
    """The cases an answer is tried on: description, gripper pose, point, twist."""
    rng = np.random.default_rng(5)
    cases = [
        (
            f"random pose, point and twist {n + 1}",
            pose_from(rng.normal(size=3), rng.uniform(-0.5, 0.5, size=3)),
            rng.uniform(-0.5, 0.5, size=3),
            rng.normal(size=6),
        )
        for n in range(3)
    ]
    cases.append(
        (
            "a turn about z, the gripper at x = 0.2",
            pose_from([0, 0, 0.7], [0.2, 0, 0]),
            np.array([0.2, 0.3, 0.0]),
            np.array([0, 0, 0, 0, 0, 1.0]),
        )
    )
    cases.append(
        (
            "a pure translation",
            pose_from([0.4, 0.1, -0.3], [0.1, 0.1, 0.1]),
            np.array([0.3, -0.2, 0.1]),
            np.array([0.01, -0.02, 0.03, 0, 0, 0]),
        )
    )
    return cases


def _velocity_case(exercise, function, T, point, twist):
    R, t, v, w = T[:3, :3], T[:3, 3], twist[:3], twist[3:]
    expected = v + np.cross(R @ w, point - t)
    done, result = grade(exercise, function, (T, point, twist), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (
            v + np.cross(point - t, R @ w),
            "the turn's part has its sign flipped: it is (R w) x (p - t), the angular velocity "
            "crossed with the lever arm, in that order",
        ),
        (
            v + np.cross(w, point - t),
            "w is the angular velocity about the gripper's own axes: turn it into the world "
            "frame first (R w)",
        ),
        (
            v + np.cross(R @ w, point),
            "the lever arm runs from the gripper's origin t to the point: p - t, not p",
        ),
        (
            w + np.cross(R @ v, point - t),
            "the twist's halves are swapped: its first three numbers are the translation v, "
            "its last three the angular velocity w",
        ),
        (v, "the gripper turns too: add (R w) x (p - t) to v"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, ["that is not v + (R w) x (p - t), the velocity of a point held rigidly"]
    )


@checked(
    "02.5",
    "point_velocity",
    POINT_VELOCITY_POINTS,
    forbids=JACOBIAN_FORBIDS,
)
def check_point_velocity(function):
    """Chapter 2: `function(gripper_pose, point, twist)` -> (3,), the velocity of a point
    fixed to the gripper under the twist (v, w): v + (R w) x (p - t), Eq. 5 with w = 1."""
    exercise = "the velocity of a point held rigidly (Eq. 5)"
    verdicts = [
        (description, _velocity_case(exercise, function, T, point, twist))
        for description, T, point, twist in _velocity_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "v + (R w) x (p - t): the gripper's translation plus its turn about its own origin",
        POINT_VELOCITY_POINTS,
        unscored=["a pure translation"],  # leaving the turn out is right there
    )
