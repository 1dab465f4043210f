"""Chapters 10 to 12, beyond the paper: the UCB1-Normal index, a finite-difference column
of the Jacobian, and the Jacobian chained through an arm."""

import numpy as np

from ..tuning import ucb1_normal_index
from .feedback import Feedback, diagnose, grade


def check_ucb1_normal_index(function):
    """Chapter 10: `function(sums, squares, plays, n)` -> UCB1-Normal's index of each arm
    (`dimrig.tuning.ucb1_normal_index`)."""
    exercise = "the UCB1-Normal index (chapter 10)"
    sums = np.array([2.0, 1.0, -0.5])
    squares = np.array([2.5, 0.9, 0.4])
    plays = np.array([4, 2, 3])
    n = 9
    expected = ucb1_normal_index(sums, squares, plays, n)
    done, result = grade(
        exercise,
        function,
        (sums, squares, plays, n),
        expected,
        "the mean plus a bonus that shrinks as an arm is played",
        "one per arm",
    )
    if done is not None:
        return done
    mean = sums / plays
    variance = (squares - plays * mean**2) / (plays - 1)
    diagnoses = [
        (mean + np.sqrt(16 * variance * np.log(n) / plays), "ln(n - 1), not ln(n)"),
        (mean + np.sqrt(variance * np.log(n - 1) / plays), "the factor 16 is missing"),
        (
            mean + np.sqrt(16 * (squares - plays * mean**2) / plays * np.log(n - 1) / plays),
            "the sample variance divides by n_j - 1, not n_j",
        ),
        (mean, "the mean alone never explores: add the bonus"),
        (
            mean + np.sqrt(2 * np.log(n) / plays),
            "that is UCB1's bonus, for rewards in [0, 1]; UCB1-Normal scales it by the spread",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    worst = int(np.argmax(np.abs(result - expected)))
    return Feedback(
        exercise,
        False,
        [
            f"arm {worst}'s index is off by {abs(result[worst] - expected[worst]):.3g}: check "
            "its mean reward and the bonus term, with the spread of its rewards"
        ],
    )


def check_finite_difference_column(function):
    """Chapter 11: `function(after_nudge, after_still, h)` -> column j of the (3P, 6G)
    finite-difference Jacobian: the points after a command of h along degree of freedom j,
    less the points after a command of nothing, over h, laid out point by point."""
    exercise = "a finite-difference column (chapter 11)"
    rng = np.random.default_rng(11)
    still = rng.normal(size=(4, 3))
    nudged = still + rng.normal(scale=0.002, size=(4, 3))
    h = 0.004
    expected = ((nudged - still) / h).ravel()
    done, result = grade(
        exercise,
        function,
        (nudged, still, h),
        expected,
        "(p(h e_j) - p(0)) / h, rows 3i..3i+2 for point i",
        "rows 3i..3i+2",
    )
    if done is not None:
        return done
    diagnoses = [
        ((nudged - still).ravel(), "divide by h: the column is a rate, metres per metre"),
        (
            ((nudged - still) / h).T.ravel(),
            "the layout is point by point, x y z of point 0 first (rows 3i..3i+2 are point i): "
            "ravel the (P, 3) array as it is, not its transpose",
        ),
        ((still - nudged).ravel() / h, "the sign is flipped: nudged minus still"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        ["that is not the points' change between the two states divided by the nudge h"],
    )


def check_chained_jacobian(function):
    """Chapter 12: `function(J_object, J_arm)` -> the (3P, n) map from joint velocities to the
    points' motion: the object's (3P, 6) Jacobian times the arm's (6, n)."""
    exercise = "the chained Jacobian (chapter 12)"
    rng = np.random.default_rng(12)
    J_object = rng.normal(size=(12, 6))
    J_arm = rng.normal(size=(6, 7))
    expected = J_object @ J_arm
    done, result = grade(
        exercise,
        function,
        (J_object, J_arm),
        expected,
        "points per joint = points per twist x twist per joint",
        "(3P, n)",
    )
    if done is not None:
        return done
    if np.allclose(result, J_object[:, :3] @ J_arm[:3], atol=1e-9):
        return Feedback(
            exercise,
            False,
            [
                "the rotation columns count too: each joint also turns the gripper, and turning "
                "the gripper moves the points (rows 3-5 of the arm's Jacobian)"
            ],
        )
    return Feedback(
        exercise,
        False,
        [
            "that is not the product of the two Jacobians in the order that maps joint "
            "velocities to the points' motion"
        ],
    )
