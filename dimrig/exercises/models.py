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


WINDOW_POINTS = 2


def _window_cases():
    """(description, J0, moves [(dq, dP)], window): the moves are J's own plus noise."""
    rng = np.random.default_rng(1305)
    cases = []
    for what, points, grippers, count, window in (
        ("a window of 8 moves among 12, one gripper", 2, 1, 12, 8),
        ("a window of 3 moves, fewer than the 6 twist directions", 2, 1, 7, 3),
        ("two grippers, a window of 5", 3, 2, 9, 5),
        ("fewer moves than the window", 2, 1, 4, 6),
    ):
        J0 = rng.normal(size=(3 * points, 6 * grippers))
        J = J0 + rng.normal(scale=0.5, size=J0.shape)  # what the object really does
        moves = []
        for _ in range(count):
            dq = rng.normal(0, 0.01, 6 * grippers)
            moves.append((dq, J @ dq + rng.normal(0, 1e-4, 3 * points)))
        cases.append((what, J0, moves, window))
    return cases


def _library_fit(J0, moves, window):
    """What `models.LeastSquaresJacobian` learns from `moves`, told them one by one."""
    from ..models import LeastSquaresJacobian

    points, grippers = J0.shape[0] // 3, J0.shape[1] // 6
    model = LeastSquaresJacobian(J0, window=window)
    here, poses = np.zeros((points, 3)), np.tile(np.eye(4), (grippers, 1, 1))
    for dq, dP in moves:
        model.observe(here, poses, dq.reshape(grippers, 6), here + dP.reshape(points, 3))
    return model.jacobian(here, poses)


@checked("13.5", "windowed_least_squares", WINDOW_POINTS)
def check_windowed_least_squares(function):
    """Chapter 13: `function(J0, moves, window)` -> the least-squares Jacobian of the last
    `window` moves (each (dq, dP)), J0 + (dP - J0 dQ) dQ^+, or J0 until `window` moves have
    been seen: what `models.LeastSquaresJacobian` learns."""
    exercise = "the least-squares Jacobian of the last moves (chapter 13)"
    verdicts = [
        (case, _one_window(exercise, function, J0, moves, window))
        for case, J0, moves, window in _window_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "J0 corrected by the last moves, and kept where they say nothing",
        WINDOW_POINTS,
        unscored=["fewer moves than the window"],  # J0 itself: what doing nothing returns
    )


def _one_window(exercise, function, J0, moves, window):
    expected = _library_fit(J0, moves, window)
    done, result = grade(
        exercise, function, (J0, moves, window), expected, "right", "(3P, 6G), as J0"
    )
    if done is not None:
        return done

    def fit(chosen, prior=True):
        dQ = np.stack([dq for dq, _ in chosen], axis=1)
        dP = np.stack([dp for _, dp in chosen], axis=1)
        return (J0 + (dP - J0 @ dQ) @ np.linalg.pinv(dQ)) if prior else dP @ np.linalg.pinv(dQ)

    diagnoses = [
        (
            fit(moves[-window:], prior=False),
            "dP dQ^+ alone sets J to zero in every direction the moves do not span: keep J0 "
            "there, J0 + (dP - J0 dQ) dQ^+",
        ),
        (fit(moves), "fit the last `window` moves only, not every move so far"),
        (fit(moves[:window]), "the last `window` moves, not the first"),
    ]
    if len(moves) < window:
        diagnoses = [(fit(moves), "until `window` moves have been seen, J is J0")]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not J0 + (dP - J0 dQ) dQ^+ over the last moves"])
