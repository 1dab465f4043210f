"""Chapters 4 and 5: the null-space projector of Eq. 11, the way out of the nearest obstacle
(Algorithm 2), the desired displacement of Section V.A and the step clamp (Algorithm 3).

Each checker runs the answer on several cases (`_projector_cases`, `_coverage_cases`) and
gives partial credit through `combine`: at most half the points, by the share of cases right.
"""

import numpy as np
from scipy.spatial import cKDTree

from .. import point_jacobian
from ..kinematics import pose_from
from ..tasks import Coverage
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

PROJECTOR_POINTS = 1.0  # Eq. 11: one line with a pseudo-inverse
COVERAGE_POINTS = 2.0  # Section V.A: an assignment of targets to points, a threshold, a sum


def _projector_cases():
    """(description, J_p) for each case: point Jacobians of several poses and points."""
    rng = np.random.default_rng(11)
    cases = [
        (
            "the chapter's pose",
            point_jacobian(pose_from([0.3, -0.2, 0.5], [0.1, 0.2, 0.0]), [0.15, 0.1, 0.05]),
        )
    ]
    for n in range(3):
        pose = pose_from(rng.normal(size=3), rng.uniform(-0.5, 0.5, size=3))
        cases.append((f"random pose {n + 1}", point_jacobian(pose, rng.uniform(-0.5, 0.5, size=3))))
    cases.append(("the point at the gripper's origin", point_jacobian(pose_from(), np.zeros(3))))
    return cases


def _projector_case(exercise, function, J_p):
    expected = np.eye(6) - np.linalg.pinv(J_p) @ J_p
    result, failure = call(exercise, function, (J_p,))
    if failure is not None:
        return failure
    if result.shape != (6, 6):
        return Feedback(
            exercise, False, [f"the projector acts on twists: 6 x 6, got {result.shape}"]
        )
    if np.allclose(result, expected, atol=1e-8):
        return Feedback(exercise, True, ["right"])
    if np.allclose(result, np.eye(6) - expected, atol=1e-8):
        return Feedback(
            exercise,
            False,
            [
                "that is J+ J, the projector onto the motions that do move the point; "
                "the null space is what it leaves out"
            ],
        )
    messages = []
    if not np.allclose(J_p @ result, 0, atol=1e-8):
        messages.append("J_p @ N is not zero: a twist through N still moves the closest point")
    if not np.allclose(result @ result, result, atol=1e-8):
        messages.append("N @ N differs from N: a projector applied twice changes nothing more")
    if not np.allclose(result, result.T, atol=1e-8):
        messages.append("N is not symmetric: an orthogonal projector equals its transpose")
    return Feedback(exercise, False, messages or ["close, but not the projector of Eq. 11"])


@checked(
    "04.1",
    "null_space_projector",
    PROJECTOR_POINTS,
    forbids=("dimrig.reference:obstacle_avoidance",),
)
def check_null_space_projector(function):
    """Chapter 4: `function(J_p)` -> I - J_p+ J_p, the null-space projector of Eq. 11."""
    exercise = "null-space projector (Eq. 11)"
    verdicts = [
        (description, _projector_case(exercise, function, J_p))
        for description, J_p in _projector_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "J_p N = 0 and N N = N: what N lets through leaves the closest point still",
        PROJECTOR_POINTS,
    )


def _coverage_cases():
    """(description, points, targets, covered) for each case the answer is tried on."""
    rng = np.random.default_rng(5)
    cloud = rng.uniform(-0.5, 0.5, size=(5, 3))
    scattered = rng.uniform(-0.8, 0.8, size=(20, 3))
    # some targets on the points themselves (covered), among uncovered ones for the same points
    near = cloud[[0, 2, 3]] + rng.normal(scale=0.002, size=(3, 3))
    mixed = np.vstack([scattered[:12], near])
    return [
        (
            "three rope points, four targets",
            np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]),
            np.array([[0.0, 0.5, 0], [1.0, 0.004, 0], [2.5, 0.0, 0], [2.0, -0.3, 0]]),
            0.01,
        ),
        ("a random 3D cloud, several targets per point", cloud, scattered, 0.01),
        ("a random 3D cloud, some targets covered", cloud, mixed, 0.01),
        (
            "a point with a covered and an uncovered target",
            np.array([[0.0, 0, 0], [1.0, 0, 0]]),
            np.array([[1.0, 0.003, 0], [1.2, 0.4, 0.1], [-0.2, 0.1, 0.3]]),
            0.01,
        ),
    ]


def _coverage_variants(points, targets, covered):
    """The usual wrong answers, to recognise them: (name, result)."""
    distances, nearest = cKDTree(points).query(targets)
    pulls = targets - points[nearest]
    uncovered = distances > covered

    def summed(which, vectors=pulls):
        desired = np.zeros_like(points)
        np.add.at(desired, nearest[which], vectors[which])
        return desired

    everything = np.ones(len(targets), bool)
    closest_only = np.zeros_like(points)
    for i in range(len(points)):
        mine = np.flatnonzero((nearest == i) & uncovered)
        if len(mine):
            closest_only[i] = pulls[mine[np.argmin(distances[mine])]]
    spoiled = np.isin(nearest, nearest[~uncovered])  # targets of points that cover one
    counts = np.maximum(np.bincount(nearest[uncovered], minlength=len(points)), 1)
    own_nearest = targets[cKDTree(targets).query(points)[1]] - points
    return [
        ("reversed", summed(uncovered, -pulls)),
        ("covered", summed(everything)),
        ("closest only", closest_only),
        ("skips points", summed(uncovered & ~spoiled)),
        ("mean", summed(uncovered) / counts[:, None]),
        ("nearest target", own_nearest),
    ]


COVERAGE_MESSAGES = {
    "reversed": "the vectors point from the targets to the rope: turn them around",
    "covered": "a covered target (within `covered` of its nearest point) must not pull",
    "closest only": (
        "only the closest target of each point pulls it; a point is pulled by every "
        "uncovered target it is the nearest point to, summed"
    ),
    "skips points": (
        "a point with a covered target was left still; skip the covered target, not the "
        "point: its other targets still pull it"
    ),
    "mean": "you averaged the vectors to a point's targets; Section V.A sums them",
    "nearest target": (
        "each point went to its own nearest target; it is the other way round: each target "
        "picks its nearest point, which it pulls"
    ),
}


def _coverage_case(exercise, function, points, targets, covered):
    expected = Coverage(targets, covered).desired(points, targets)
    done, result = grade(
        exercise,
        function,
        (points, targets, covered),
        expected,
        "right",
        "one row per rope point",
    )
    if done is not None:
        return done
    diagnoses = [
        (wrong, COVERAGE_MESSAGES[name])
        for name, wrong in _coverage_variants(points, targets, covered)
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    worst = int(np.argmax(np.linalg.norm(result - expected, axis=1)))
    return Feedback(
        exercise,
        False,
        [
            f"point {worst}'s displacement is off by "
            f"{np.linalg.norm(result[worst] - expected[worst]):.3g} m: it is the sum of the "
            "vectors to the uncovered targets it is nearest to"
        ],
    )


@checked(
    "05.1",
    "coverage_desired",
    COVERAGE_POINTS,
    forbids=("dimrig.tasks:Coverage.desired",),
)
def check_coverage_desired(function):
    """Chapter 5: `function(points, targets, covered)` -> (P, 3), Section V.A's displacement."""
    exercise = "desired displacement (Section V.A)"
    verdicts = [
        (description, _coverage_case(exercise, function, points, targets, covered))
        for description, points, targets, covered in _coverage_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "each point is pulled by the sum of its uncovered targets",
        COVERAGE_POINTS,
    )


ESCAPE_POINTS = 1.0  # Algorithm 2, lines 1-7: the nearest obstacle and the way out of it


def _escape_cases():
    """(description, (O, 2, 3) closest pairs (p_gripper, p_obstacle))."""
    rng = np.random.default_rng(40)
    cases = []
    for count, what in ((1, "one obstacle"), (3, "three obstacles"), (5, "five obstacles")):
        grip = (
            rng.normal(size=(count, 3)) * 0.3
        )  # far apart: the nearest gap is not the nearest point
        away = rng.normal(size=(count, 3))
        away *= rng.uniform(0.01, 0.3, size=(count, 1)) / np.linalg.norm(
            away, axis=1, keepdims=True
        )
        cases.append((what, np.stack([grip, grip - away], axis=1)))
    first_far = cases[1][1].copy()
    order = np.argsort(-np.linalg.norm(first_far[:, 0] - first_far[:, 1], axis=1))
    cases.append(("three obstacles, the farthest listed first", first_far[order]))
    return cases


def _escape_case(exercise, function, pairs):
    gaps = pairs[:, 0] - pairs[:, 1]
    lengths = np.linalg.norm(gaps, axis=1)
    nearest = int(np.argmin(lengths))
    expected = gaps[nearest] / lengths[nearest]
    done, result = grade(exercise, function, (pairs,), expected, "right")
    if done is not None:
        return done
    farthest = int(np.argmax(lengths))
    diagnoses = [
        (-expected, "that points into the obstacle: the way out is p_gripper - p_obstacle"),
        (gaps[nearest], "normalise it: Algorithm 2's xdot is a unit vector (line 7)"),
        (gaps[farthest] / lengths[farthest], "take the nearest obstacle, not the farthest"),
        (gaps[0] / lengths[0], "take the nearest of all the obstacles, not the first listed"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not the unit vector away from the nearest obstacle"])


@checked(
    "04.5",
    "escape_direction",
    ESCAPE_POINTS,
    forbids=("dimrig.reference:obstacle_avoidance",),
)
def check_escape_direction(function):
    """Chapter 4: `function(pairs)` -> (3,), Algorithm 2's xdot: of the (O, 2, 3) closest
    pairs (p_gripper, p_obstacle), the nearest one's (p_gripper - p_obstacle), unit length."""
    exercise = "the way out of the nearest obstacle (Algorithm 2)"
    verdicts = [
        (description, _escape_case(exercise, function, pairs))
        for description, pairs in _escape_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "the nearest pair's p_gripper - p_obstacle, as a unit vector",
        ESCAPE_POINTS,
        unscored=["one obstacle"],  # the first pair is the nearest there
    )
