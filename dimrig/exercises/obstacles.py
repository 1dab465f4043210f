"""Chapters 4 and 5: the null-space projector of Eq. 11 and the desired displacement of
Section V.A."""

import numpy as np

from .. import point_jacobian
from ..kinematics import pose_from
from ..tasks import Coverage
from .feedback import Feedback, call, grade


def check_null_space_projector(function):
    """Chapter 4: `function(J_p)` -> I - J_p+ J_p, the null-space projector of Eq. 11."""
    exercise = "null-space projector (Eq. 11)"
    J_p = point_jacobian(pose_from([0.3, -0.2, 0.5], [0.1, 0.2, 0.0]), [0.15, 0.1, 0.05])
    expected = np.eye(6) - np.linalg.pinv(J_p) @ J_p
    result, failure = call(exercise, function, (J_p,))
    if failure is not None:
        return failure
    if result.shape != (6, 6):
        return Feedback(
            exercise, False, [f"the projector acts on twists: 6 x 6, got {result.shape}"]
        )
    if np.allclose(result, expected, atol=1e-8):
        return Feedback(
            exercise,
            True,
            ["J_p N = 0 and N N = N: what N lets through leaves the closest point still"],
        )
    if np.allclose(result, np.eye(6) - expected, atol=1e-8):
        return Feedback(
            exercise,
            False,
            [
                "that is J+ J, the projector onto the motions that "
                "do move the point; the null space is I - J+ J"
            ],
        )
    messages = []
    if not np.allclose(J_p @ result, 0, atol=1e-8):
        messages.append("J_p @ N is not zero: a twist through N still moves the closest point")
    if not np.allclose(result @ result, result, atol=1e-8):
        messages.append("N @ N differs from N: a projector applied twice changes nothing more")
    return Feedback(exercise, False, messages or ["close, but not I - J+ J"])


def check_coverage_desired(function):
    """Chapter 5: `function(points, targets, covered)` -> (P, 3), Section V.A's displacement."""
    exercise = "desired displacement (Section V.A)"
    points = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    targets = np.array([[0.0, 0.5, 0], [1.0, 0.004, 0], [2.5, 0.0, 0], [2.0, -0.3, 0]])
    covered = 0.01
    task = Coverage(targets, covered)
    expected = task.desired(points, targets)
    done, result = grade(
        exercise,
        function,
        (points, targets, covered),
        expected,
        "each point is pulled by the sum of its uncovered targets",
        "one row per rope point",
    )
    if done is not None:
        return done
    messages = []
    if np.allclose(result, -expected, atol=1e-9):
        messages.append("the vectors point from the targets to the rope: use target - point")
    if abs(result[1, 1] - 0.004) < 1e-9:
        messages.append("a covered target (within `covered` of its nearest point) must not pull")
    if np.allclose(result[2], [0.5, 0, 0]) or np.allclose(result[2], [0, -0.3, 0]):
        messages.append(
            "point 2 is nearest to two targets: its displacement is the sum of both vectors"
        )
    if not messages:
        worst = int(np.argmax(np.linalg.norm(result - expected, axis=1)))
        messages.append(
            f"point {worst}'s displacement is off by "
            f"{np.linalg.norm(result[worst] - expected[worst]):.3g} m: it is the sum of the "
            "vectors to the uncovered targets it is nearest to"
        )
    return Feedback(exercise, False, messages)
