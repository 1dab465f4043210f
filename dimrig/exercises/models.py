"""Chapter 13, the models its authors compared: Broyden's update of an adaptive Jacobian, and
the relative prediction error the models are compared by."""

import numpy as np

from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

BROYDEN_POINTS = 2


def _moves():
    """The update's cases: (J, dq, dP, learning_rate, what the case is). dq and dP are drawn
    at different scales, so that forgetting to divide by dq^T dq shows."""
    rng = np.random.default_rng(13)
    cases = [
        (
            rng.normal(size=(9, 6)),
            rng.normal(0, 0.01, 6),
            rng.normal(0, 0.005, 9),
            0.5,
            "3 points, 1 gripper, learning rate 0.5",
        ),
    ]
    rng = np.random.default_rng(131)
    for points, grippers, rate in ((5, 2, 0.1), (3, 1, 1.0), (8, 2, 0.3)):
        J = rng.normal(size=(3 * points, 6 * grippers))
        dq = rng.normal(0, 0.003, 6 * grippers)
        dP = J @ dq + rng.normal(0, 0.002, 3 * points)
        cases.append((J, dq, dP, rate, f"{points} points, {grippers} grippers, rate {rate:g}"))
    return cases


@checked("13.1", "broyden_update", BROYDEN_POINTS)
def check_broyden_update(function):
    """Chapter 13: `function(J, dq, dP, learning_rate)` -> the adaptive Jacobian after one
    move, J + learning_rate (dP - J dq) dq^T / (dq^T dq) (`dimrig.models.AdaptiveJacobian`),
    on several Jacobians, moves and learning rates."""
    exercise = "Broyden's update (chapter 13)"
    verdicts = [
        (case, _one_update(exercise, function, J, dq, dP, rate))
        for J, dq, dP, rate, case in _moves()
    ]
    return combine(
        exercise, verdicts, "J moves toward the motion it saw, along dq only", BROYDEN_POINTS
    )


def _one_update(exercise, function, J, dq, dP, rate):
    expected = J + rate * np.outer(dP - J @ dq, dq) / (dq @ dq)
    done, result = grade(
        exercise, function, (J.copy(), dq.copy(), dP.copy(), rate), expected, "right", "(3P, 6G)"
    )
    if done is not None:
        return done
    diagnoses = [
        (
            J - rate * np.outer(dP - J @ dq, dq) / (dq @ dq),
            "the sign is flipped: the error is what was seen less what J predicted, dP - J dq, "
            "and J moves toward it",
        ),
        (
            J + rate * np.outer(dP - J @ dq, dq),
            "divide by dq^T dq: without it the step grows with the square of the move",
        ),
        (
            J + rate * np.outer(dP - J @ dq, dq) / np.linalg.norm(dq),
            "divide by dq^T dq, the squared length, not the length |dq|",
        ),
        (
            J + np.outer(dP - J @ dq, dq) / (dq @ dq),
            "the learning rate is missing: it says how far of the way to go",
        ),
        (
            J + rate * np.outer(dP, dq) / (dq @ dq),
            "the update corrects J's error, dP - J dq, not dP alone",
        ),
        (
            rate * np.outer(dP - J @ dq, dq) / (dq @ dq),
            "return the updated J, J plus the correction, not the correction alone",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [
            "after the update, J dq should have moved learning_rate of the way from J dq to "
            "dP, and J should be unchanged on every direction at right angles to dq"
        ],
    )


ERROR_POINTS = 1  # how the models are compared: one relative norm


def _prediction_cases():
    """(J, dq, dP, what the case is)."""
    rng = np.random.default_rng(31)
    cases = []
    for points, scale, what in (
        (3, 0.01, "3 points, one gripper"),
        (10, 0.002, "10 points"),
        (5, 0.05, "5 points, a long move"),
    ):
        J = rng.normal(size=(3 * points, 6))
        dq = rng.normal(0, scale, 6)
        dP = J @ dq + rng.normal(0, scale / 3, 3 * points)
        cases.append((J, dq, dP, what))
    return cases


@checked("13.5", "prediction_error", ERROR_POINTS)
def check_prediction_error(function):
    """Chapter 13: `function(J, dq, dP)` -> the relative error of J's prediction of a move,
    |J dq - dP| / |dP|, as the chapter compares the models."""
    exercise = "a model's relative prediction error (chapter 13)"
    verdicts = [
        (case, _one_prediction(exercise, function, J, dq, dP))
        for J, dq, dP, case in _prediction_cases()
    ]
    return combine(
        exercise, verdicts, "|J dq - dP| / |dP|: the share of the move missed", ERROR_POINTS
    )


def _one_prediction(exercise, function, J, dq, dP):
    miss = np.linalg.norm(J @ dq - dP)
    expected = np.array(miss / np.linalg.norm(dP))
    done, result = grade(exercise, function, (J, dq, dP), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (np.array(miss), "divide by |dP|: the error is relative to the move"),
        (
            np.array(miss / np.linalg.norm(J @ dq)),
            "divide by the move that happened, |dP|, not the predicted one",
        ),
        (np.array(miss**2 / np.linalg.norm(dP) ** 2), "the norms, not their squares"),
        (
            np.array(np.abs(J @ dq - dP).sum() / np.abs(dP).sum()),
            "use Euclidean norms, not sums of absolute values",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not |J dq - dP| / |dP|"])
