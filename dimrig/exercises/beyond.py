"""Chapters 11 and 12, beyond the paper: a finite-difference column of the Jacobian (forward
and central), the Jacobian chained through an arm and the damped least-squares step. (Chapter
10's bandits are in `bandits`.)"""

import numpy as np

from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

# each exercise's weight, by how much it asks
COLUMN_POINTS = 1
CHAIN_POINTS = 1


def _states():
    """The finite difference's cases: (after_nudge, after_still, h, what the case is)."""
    rng = np.random.default_rng(11)
    still = rng.normal(size=(4, 3))
    cases = [(still + rng.normal(scale=0.002, size=(4, 3)), still, 0.004, "4 points, h = 4 mm")]
    rng = np.random.default_rng(111)
    for count in (3, 7, 10):
        h = float(rng.uniform(1e-4, 1e-2))
        still = rng.normal(size=(count, 3))
        nudged = still + rng.normal(scale=h, size=(count, 3))
        cases.append((nudged, still, h, f"{count} points, h = {h:.2g}"))
    return cases


@checked("11.1", "finite_difference_column", COLUMN_POINTS)
def check_finite_difference_column(function):
    """Chapter 11: `function(after_nudge, after_still, h)` -> column j of the (3P, 6G)
    finite-difference Jacobian: the points after a command of h along degree of freedom j,
    less the points after a command of nothing, over h, laid out point by point; on several
    states and nudges."""
    exercise = "a finite-difference column (chapter 11)"
    verdicts = [
        (case, _one_column(exercise, function, nudged, still, h))
        for nudged, still, h, case in _states()
    ]
    return combine(
        exercise, verdicts, "(p(h e_j) - p(0)) / h, rows 3i..3i+2 for point i", COLUMN_POINTS
    )


def _one_column(exercise, function, nudged, still, h):
    expected = ((nudged - still) / h).ravel()
    done, result = grade(exercise, function, (nudged, still, h), expected, "right", "3P rows")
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
        (
            ((nudged - still) / (2 * h)).ravel(),
            "divide by h, the one nudge there was: 2h is for a central difference, which "
            "nudges both ways",
        ),
        ((nudged - still).ravel() * h, "divide by h, do not multiply"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        ["that is not the points' change between the two states divided by the nudge h"],
    )


def _jacobians():
    """The chained Jacobian's cases: (J_object, J_arm, what the case is)."""
    rng = np.random.default_rng(12)
    cases = [(rng.normal(size=(12, 6)), rng.normal(size=(6, 7)), "4 points, 7 joints")]
    rng = np.random.default_rng(121)
    for points, joints in ((2, 3), (6, 5), (3, 6)):
        J_object = rng.normal(size=(3 * points, 6))
        J_arm = rng.normal(size=(6, joints))
        cases.append((J_object, J_arm, f"{points} points, {joints} joints"))
    return cases


@checked("12.1", "chained_jacobian", CHAIN_POINTS)
def check_chained_jacobian(function):
    """Chapter 12: `function(J_object, J_arm)` -> the (3P, n) map from joint velocities to the
    points' motion: the object's (3P, 6) Jacobian times the arm's (6, n); on several objects
    and arms."""
    exercise = "the chained Jacobian (chapter 12)"
    verdicts = [
        (case, _one_chain(exercise, function, J_object, J_arm))
        for J_object, J_arm, case in _jacobians()
    ]
    return combine(
        exercise,
        verdicts,
        "points per joint = points per twist x twist per joint",
        CHAIN_POINTS,
    )


def _one_chain(exercise, function, J_object, J_arm):
    expected = J_object @ J_arm
    done, result = grade(exercise, function, (J_object, J_arm), expected, "right", "(3P, n)")
    if done is not None:
        return done
    diagnoses = [
        (
            J_object[:, :3] @ J_arm[:3],
            "the rotation columns count too: each joint also turns the gripper, and turning "
            "the gripper moves the points (rows 3-5 of the arm's Jacobian)",
        ),
        (
            J_object[:, 3:] @ J_arm[3:],
            "the translation columns count too: each joint also moves the gripper along "
            "(rows 0-2 of the arm's Jacobian)",
        ),
        (
            J_object[:, :3] @ J_arm[3:] + J_object[:, 3:] @ J_arm[:3],
            "the two halves of the twist are swapped: both Jacobians put translation first, "
            "then rotation",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [
            "that is not the product of the two Jacobians in the order that maps joint "
            "velocities to the points' motion"
        ],
    )


CENTRAL_POINTS = 1.0  # two nudges, one difference, over the span between them


def _central_states():
    """(after_plus, after_minus, h, what the case is): the points after +h and -h."""
    rng = np.random.default_rng(13)
    cases = []
    for count in (4, 3, 9):
        h = float(rng.uniform(1e-4, 1e-2))
        still = rng.normal(size=(count, 3))
        rate = rng.normal(size=(count, 3))
        bend = rng.normal(scale=0.1, size=(count, 3))
        plus, minus = still + h * rate + h**2 * bend, still - h * rate + h**2 * bend
        cases.append((plus, minus, h, f"{count} points, h = {h:.2g}"))
    return cases


@checked("11.5", "central_difference_column", CENTRAL_POINTS)
def check_central_difference_column(function):
    """Chapter 11: `function(after_plus, after_minus, h)` -> column j of the finite-difference
    Jacobian by the central difference: (p(h e_j) - p(-h e_j)) / 2h, laid out point by point."""
    exercise = "a central-difference column (chapter 11)"
    verdicts = [
        (case, _one_central(exercise, function, plus, minus, h))
        for plus, minus, h, case in _central_states()
    ]
    return combine(
        exercise,
        verdicts,
        "(p(h e_j) - p(-h e_j)) / 2h, rows 3i..3i+2 for point i",
        CENTRAL_POINTS,
    )


def _one_central(exercise, function, plus, minus, h):
    expected = ((plus - minus) / (2 * h)).ravel()
    done, result = grade(exercise, function, (plus, minus, h), expected, "right", "3P rows")
    if done is not None:
        return done
    diagnoses = [
        (
            ((plus - minus) / h).ravel(),
            "divide by 2h: the two nudges are 2h apart",
        ),
        (((minus - plus) / (2 * h)).ravel(), "the sign is flipped: the +h points less the -h"),
        (
            ((plus - minus) / (2 * h)).T.ravel(),
            "the layout is point by point, x y z of point 0 first (rows 3i..3i+2 are point i): "
            "ravel the (P, 3) array as it is, not its transpose",
        ),
        (((plus - minus) / 2).ravel(), "divide by 2h, the span between the two nudges"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, ["that is not the difference of the two states over the 2h between them"]
    )


DAMPED_POINTS = 1.0  # the damped least-squares step: one regularised solve


def _damped_cases():
    """(J, dx, damping, what the case is): wide, tall and near-singular Jacobians."""
    rng = np.random.default_rng(120)
    wide = rng.normal(size=(6, 7))
    tall = rng.normal(size=(12, 6))
    singular = rng.normal(size=(6, 7))
    singular[5] = singular[4] + 1e-9  # two rows the same: a singular J J^T
    return [
        (wide, rng.normal(size=6), 0.1, "a 6 x 7 arm"),
        (tall, rng.normal(size=12), 0.3, "a 12 x 6 object Jacobian"),
        (singular, rng.normal(size=6), 0.05, "an arm at a singularity"),
    ]


@checked("12.5", "damped_least_squares", DAMPED_POINTS)
def check_damped_least_squares(function):
    """Chapter 12: `function(J, dx, damping)` -> the joint step J^T (J J^T + damping^2 I)^-1
    dx, the damped least-squares solution of J dq = dx (the same as (J^T J + damping^2 I)^-1
    J^T dx)."""
    exercise = "the damped least-squares step (chapter 12)"
    verdicts = [
        (case, _one_damped(exercise, function, J, dx, damping))
        for J, dx, damping, case in _damped_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "J^T (J J^T + damping^2 I)^-1 dx: small steps even where J is singular",
        DAMPED_POINTS,
    )


def _one_damped(exercise, function, J, dx, damping):
    rows = len(J)
    expected = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(rows), dx)
    done, result = grade(exercise, function, (J, dx, damping), expected, "right", "one per joint")
    if done is not None:
        return done
    diagnoses = [
        (np.linalg.pinv(J) @ dx, "the damping is missing: that is the plain pseudo-inverse"),
        (
            J.T @ np.linalg.solve(J @ J.T + damping * np.eye(rows), dx),
            "square the damping: J J^T + damping^2 I",
        ),
        (J.T @ dx, "solve (J J^T + damping^2 I) y = dx first, then J^T y: J^T alone is not it"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not J^T (J J^T + damping^2 I)^-1 dx"])
