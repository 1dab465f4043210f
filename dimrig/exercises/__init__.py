"""Checkers for the chapters' exercises: run the reader's function, say what is wrong.

Each `check_*` calls the reader's function on inputs chosen so that the usual mistakes show
(a transposed block, a flipped sign, the printed misprint of Algorithm 1), compares with
the library's answer, and returns a Feedback that reads as advice, not as a traceback.
The teacher's answers are in `dimrig.exercises.solutions`.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from .. import geodesic_distances, point_jacobian, rigidity, strain, stretching_correction
from ..experiments.cloth import table_targets
from ..experiments.rope import cylinder_targets
from ..kinematics import pose_from
from ..tasks import Coverage, reflect
from ..tuning import ucb1_normal_index


@dataclass
class Feedback:
    """The verdict on one exercise: `passed`, and what the checker saw."""

    exercise: str
    passed: bool
    messages: list = field(default_factory=list)

    def __str__(self):
        head = f"{self.exercise}: {'correct' if self.passed else 'not yet'}"
        return "\n".join([head] + [f"  - {message}" for message in self.messages])

    __repr__ = __str__

    def __bool__(self):
        return self.passed


def _call(exercise, function, args, like=None, hint=""):
    """The reader's result as a float array, or the Feedback that explains why there is none.

    With `like` (the expected answer), a result of another shape is refused too, and one of
    the transposed shape is called so, with `hint` on the expected layout.
    """
    try:
        result = function(*args)
    except Exception as error:  # the reader's code: any failure is feedback, not a crash
        return None, Feedback(
            exercise, False, [f"your function raised {type(error).__name__}: {error}"]
        )
    try:
        result = np.asarray(result, dtype=float)
    except (TypeError, ValueError):
        return None, Feedback(
            exercise,
            False,
            [f"your function returned {type(result).__name__}, not an array of numbers"],
        )
    if like is not None and result.shape != like.shape:
        message = f"the result has shape {result.shape}, expected {like.shape}"
        if result.shape == like.shape[::-1]:
            message += f": it looks transposed ({hint})"
        return None, Feedback(exercise, False, [message])
    return result, None


def _grade(exercise, function, args, expected, praise, hint=""):
    """(Feedback, None) when the answer is settled: right, or not an array shaped like
    `expected`; else (None, result), for the checker to say what is wrong."""
    result, failure = _call(exercise, function, args, expected, hint)
    if failure is not None:
        return failure, None
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, [praise]), None
    return None, result


def _diagnose(exercise, result, diagnoses):
    """The Feedback for the first (wrong answer, message) pair that `result` matches."""
    for wrong, message in diagnoses:
        if np.shape(wrong) == result.shape and np.allclose(result, wrong, atol=1e-9):
            return Feedback(exercise, False, [message])
    return None


def check_rigidity(function):
    """Chapter 1/2: `function(D, grasped, k)` -> (P, G) rigidities, Eqs. 3-4."""
    exercise = "rigidity (Eqs. 3-4)"
    rest = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    D = geodesic_distances(rest)
    grasped, k = [np.array([0, 1]), np.array([10])], 3.0
    expected = rigidity(D, grasped, k)
    done, result = _grade(
        exercise,
        function,
        (D, grasped, k),
        expected,
        "w = exp(-k d) to the nearest grasped point, for every point and gripper",
        "one row per point, one column per gripper",
    )
    if done is not None:
        return done
    messages = []
    if np.any(result > 1 + 1e-9):
        messages.append("some w exceed 1: the exponent must be -k d (rigidity falls with distance)")
    farthest = np.exp(-k * np.stack([D[:, g].max(axis=1) for g in grasped], axis=1))
    if np.allclose(result, farthest, atol=1e-9):
        messages.append("you used the farthest grasped point; Eq. 3 takes the closest one (argmin)")
    if not np.allclose(result[[0, 1], 0], 1.0):
        messages.append("grasped points must have w = 1 (they move rigidly with the gripper)")
    if not messages:
        worst = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
        point, gripper = worst
        nearest = D[point, grasped[gripper]].min()
        messages.append(
            f"w[{point}, {gripper}] is {result[worst]:.4g}, expected {expected[worst]:.4g}: "
            f"point {point} is {nearest:.2f} m from the nearest point gripper {gripper} holds"
        )
    return Feedback(exercise, False, messages)


def check_rotation_block(function):
    """Chapter 2: `function(R, r)` -> the 3 x 3 block of Eq. 6, columns R[:, n] x r."""
    exercise = "rotation block (Eq. 6)"
    rng = np.random.default_rng(7)
    R = pose_from(rng.normal(size=3))[:3, :3]
    r = rng.normal(size=3)
    expected = np.column_stack([np.cross(R[:, n], r) for n in range(3)])
    result, failure = _call(exercise, function, (R, r))
    if failure is not None:
        return failure
    if result.shape != (3, 3):
        return Feedback(exercise, False, [f"the block must be 3 x 3, got shape {result.shape}"])
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, ["column n is R[:, n] x r, as Eq. 6 writes"])
    diagnoses = [
        (-expected, "the sign is flipped: Eq. 6 has R[:, n] x r, not r x R[:, n]"),
        (expected.T, "the block is transposed: each cross product is a column, not a row"),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]),
            "you crossed the rows of R; Eq. 6 uses its columns R[:, n], the gripper's axes",
        ),
    ]
    if (named := _diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [
            "not R[:, n] x r in column n; check it on R = I, "
            "r = (1, 0, 0): the columns are 0, (0, 0, -1), (0, 1, 0)"
        ],
    )


def check_stretching_correction(function):
    """Chapter 3: `function(points, D, lam)` -> (P, 3), Algorithm 1 with its condition fixed."""
    exercise = "stretching correction (Algorithm 1)"
    rest = np.c_[np.linspace(0, 0.3, 4), np.zeros(4), np.zeros(4)]
    D = geodesic_distances(rest)
    points = rest.copy()
    points[3, 0] += 0.05  # the last link stretched by 5 cm
    points[0, 0] += 0.03  # the first link squeezed by 3 cm: slack, nothing to correct
    lam = 0.01
    expected = stretching_correction(points, D, lam)
    done, result = _grade(
        exercise,
        function,
        (points, D, lam),
        expected,
        "only pairs stretched past lambda are pulled, each half of v toward the other",
        "one row per point",
    )
    if done is not None:
        return done
    messages = []
    if np.allclose(result, _as_printed(points, D, lam), atol=1e-9):
        messages.append(
            "this is Algorithm 1 as printed: 'Delta - lambda < 0' fires on the pairs that "
            "are not stretched (and pushes squeezed ones apart); it is a misprint, fire on "
            "Delta - lambda > 0"
        )
    if np.allclose(result, -expected, atol=1e-9):
        messages.append(
            "the correction pushes the stretched pair apart: point i moves by "
            "+v/2 toward p_j, with v = Delta (p_j - p_i)"
        )
    if np.allclose(result, 2 * expected, atol=1e-9):
        messages.append("each point should get half of v, not all of it")
    if not messages:
        messages.append(
            f"point 3 moves by {np.round(result[3], 4).tolist()}, expected "
            f"{np.round(expected[3], 4).tolist()}"
        )
    return Feedback(exercise, False, messages)


def _as_printed(points, D, lam):
    """Algorithm 1 with its misprinted condition, to recognise it in an answer."""
    offsets = points[None, :, :] - points[:, None, :]  # [i, j] = p_j - p_i
    delta = np.linalg.norm(offsets, axis=2) - D
    fired = np.where(delta - lam < 0, delta, 0.0)
    np.fill_diagonal(fired, 0.0)
    return 0.5 * np.einsum("ij,ijk->ik", fired, offsets)


def check_null_space_projector(function):
    """Chapter 4: `function(J_p)` -> I - J_p+ J_p, the null-space projector of Eq. 11."""
    exercise = "null-space projector (Eq. 11)"
    J_p = point_jacobian(pose_from([0.3, -0.2, 0.5], [0.1, 0.2, 0.0]), [0.15, 0.1, 0.05])
    expected = np.eye(6) - np.linalg.pinv(J_p) @ J_p
    result, failure = _call(exercise, function, (J_p,))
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
    done, result = _grade(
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
    return Feedback(exercise, False, messages or [f"expected {expected.tolist()}"])


def _same_points(exercise, function, args, expected, praise):
    """(Feedback, None) when the answer is settled, right or of the wrong shape; else
    (None, result) for the checker to diagnose. The points may come in any order."""
    result, failure = _call(exercise, function, args)
    if failure is not None:
        return failure, None
    if result.ndim != 2 or result.shape[1] != 3:
        return Feedback(
            exercise, False, [f"return one row (x, y, z) per target, got shape {result.shape}"]
        ), None
    # the same set of points, in any order: every row has its twin in the expected set
    if result.shape == expected.shape and np.allclose(
        cKDTree(expected).query(result)[0], 0.0, atol=1e-9
    ):
        return Feedback(exercise, True, [praise]), None
    return None, result


def check_cylinder_targets(function):
    """Chapter 6: `function(center, radius, height)` -> the targets of Section V.A.

    The side of the cylinder (no caps) every 0.3 rad around and at 30 heights, at the radius
    plus half the rope's radius (1 cm), as `dimrig.experiments.cylinder_targets` makes them.
    """
    exercise = "cylinder targets (Section V.A)"
    center, radius, height = (0.1, 0.2), 0.15, 0.3
    expected = cylinder_targets(center, radius, height)
    done, result = _same_points(
        exercise,
        function,
        (center, radius, height),
        expected,
        f"{len(expected)} targets on the side, just outside the surface",
    )
    if done is not None:
        return done
    messages = []
    if len(result) != len(expected):
        messages.append(
            f"{len(result)} targets, expected {len(expected)}: 21 angles "
            f"(0 to 2 pi in steps of 0.3 rad) times 30 heights"
        )
    rim = np.hypot(result[:, 0] - center[0], result[:, 1] - center[1])
    if np.allclose(rim, radius, atol=1e-6):
        messages.append(
            "the targets lie on the surface itself: put them half a rope radius "
            "(5 mm) outside, where the rope's centre line can be"
        )
    if np.any(result[:, 2] <= 0) or np.any(result[:, 2] >= height):
        messages.append(
            "some targets are at z = 0 or z = height: the caps and their rims are "
            "not part of the task; use heights (j + 0.5) * height / 30"
        )
    if not messages:
        messages.append("the targets are not where expected; compare with a plot of yours")
    return Feedback(exercise, False, messages)


def check_table_targets(function):
    """Chapter 7: `function(half, top, step)` -> the targets of Section V.B.

    The square table top, x and y from -half to +half (both edges included) every `step`
    metres, at the height of the top, as `dimrig.experiments.table_targets` makes them.
    """
    exercise = "table targets (Section V.B)"
    half, top, step = 0.2, 0.3, 0.05
    expected = table_targets(half, top, step)
    done, result = _same_points(
        exercise,
        function,
        (half, top, step),
        expected,
        f"{len(expected)} targets, edge to edge, on the table top",
    )
    if done is not None:
        return done
    messages = []
    side = round(2 * half / step) + 1
    if len(result) != len(expected):
        messages.append(
            f"{len(result)} targets, expected {len(expected)}: {side} x {side}, from -half "
            f"to +half every step, both edges included"
        )
    if len(result) and np.all(result[:, :2].max(axis=0) < half - step / 2):
        messages.append(
            "the far edges x = +half and y = +half are missing: np.arange(a, b, step) stops "
            "before b; go to half + step / 2, or use np.linspace(-half, half, n)"
        )
    if len(result) and not np.allclose(result[:, 2], top, atol=1e-9):
        messages.append(
            "the targets must lie on the table top, at z = top: the cloth covers the top, "
            "not the floor"
        )
    if not messages:
        messages.append("the targets are not where expected; compare with a plot of yours")
    return Feedback(exercise, False, messages)


def check_reflection(function):
    """Chapter 8: `function(points, plane_point, normal)` -> the points mirrored across the
    plane through `plane_point` with unit `normal` (the GetTargets of Section V.C)."""
    exercise = "reflection across the plane of symmetry (Section V.C)"
    plane_point = np.array([0.1, -0.2, 0.8])
    normal = np.array([0.6, 0.0, 0.8])  # a unit normal, tilted so no axis is special
    rng = np.random.default_rng(3)
    points = plane_point + rng.normal(scale=0.3, size=(6, 3))
    points[0] = plane_point + 0.25 * normal  # one point straight in front of the plane
    side = (points - plane_point) @ normal
    expected = reflect(points, plane_point, normal)
    done, result = _grade(
        exercise,
        function,
        (points, plane_point, normal),
        expected,
        "each point moves twice its signed distance to the plane, against the normal",
        "one row per point",
    )
    if done is not None:
        return done
    projection = points - side[:, None] * normal
    diagnoses = [
        (
            projection,
            "your points land on the plane: that is the projection, one signed distance; "
            "the mirror image goes twice as far, p - 2 d n",
        ),
        (
            points + 2 * side[:, None] * normal,
            "the points move away from the plane instead of through it: with "
            "d = (p - plane_point) . n, the image is p - 2 d n, not p + 2 d n",
        ),
        (
            points - 2 * (points @ normal)[:, None] * normal,
            "that mirrors across a plane through the origin: the signed distance is "
            "(p - plane_point) . n",
        ),
        (points, "the points did not move"),
    ]
    if (named := _diagnose(exercise, result, diagnoses)) is not None:
        return named
    messages = []
    if not np.allclose(_twice(function, result, plane_point, normal), points, atol=1e-9):
        messages.append("reflecting twice should give the points back, and does not")
    messages.append(
        f"point 0, 0.25 m in front of the plane, went to {np.round(result[0], 3).tolist()}; "
        f"its mirror image is {np.round(expected[0], 3).tolist()}"
    )
    return Feedback(exercise, False, messages)


def _twice(function, reflected, plane_point, normal):
    """The reader's reflection applied to its own result (NaN if that fails)."""
    try:
        return np.asarray(function(reflected, plane_point, normal), dtype=float)
    except Exception:  # the reader's code: its first call worked, the second is a bonus
        return np.full_like(reflected, np.nan)


def check_strain(function):
    """Chapter 9: `function(points, D)` -> the largest (E_ij - D_ij) / D_ij over pairs i < j,
    the strain of Section V.D (`dimrig.strain`)."""
    exercise = "strain (Section V.D)"
    rest = np.c_[[0.0, 0.1, 0.2, 0.3], np.zeros(4), np.zeros(4)]
    D = geodesic_distances(rest)
    # the first link stretched by 20 %, the second squeezed to half its length
    points = np.c_[[0.0, 0.12, 0.17, 0.27], np.zeros(4), np.zeros(4)]
    expected = strain(points, D)
    with np.errstate(divide="ignore", invalid="ignore"):
        result, failure = _call(exercise, function, (points, D))
    if failure is not None:
        return failure
    if result.size != 1:
        return Feedback(
            exercise,
            False,
            [f"return one number, the largest strain over all pairs (got shape {result.shape})"],
        )
    value = float(result.ravel()[0])
    if np.isclose(value, expected, atol=1e-9):
        return Feedback(
            exercise, True, ["the first link is 20 % longer than it may be: strain 0.2"]
        )
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    i, j = np.triu_indices(len(points), k=1)
    if not np.isfinite(value):
        message = (
            f"the result is {value}: pairs with i == j have E = D = 0, and 0 / 0 is NaN; "
            "take the pairs i < j only (np.triu_indices(P, k=1))"
        )
    elif np.isclose(value, np.max(E[i, j] - D[i, j]), atol=1e-9):
        message = (
            "that is the largest stretch in metres, E - D; strain is relative: divide each "
            "pair's stretch by its rest distance D_ij"
        )
    elif np.isclose(value, np.max((D[i, j] - E[i, j]) / D[i, j]), atol=1e-9):
        message = (
            "0.5 is how much the second link is squeezed: (D - E) / D, or its absolute "
            "value, measures compression; the strain is (E - D) / D, positive when stretched"
        )
    else:
        message = f"the largest strain here is {expected:.3g}, got {value:.4g}"
    return Feedback(exercise, False, [message])


def check_ucb1_normal_index(function):
    """Chapter 10: `function(sums, squares, plays, n)` -> UCB1-Normal's index of each arm
    (`dimrig.tuning.ucb1_normal_index`)."""
    exercise = "the UCB1-Normal index (chapter 10)"
    sums = np.array([2.0, 1.0, -0.5])
    squares = np.array([2.5, 0.9, 0.4])
    plays = np.array([4, 2, 3])
    n = 9
    expected = ucb1_normal_index(sums, squares, plays, n)
    done, result = _grade(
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
    if (named := _diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [f"expected {np.round(expected, 4).tolist()}, got {np.round(result, 4).tolist()}"],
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
    done, result = _grade(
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
    if (named := _diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["expected ((after_nudge - after_still) / h).ravel()"])


def check_chained_jacobian(function):
    """Chapter 12: `function(J_object, J_arm)` -> the (3P, n) map from joint velocities to the
    points' motion: the object's (3P, 6) Jacobian times the arm's (6, n)."""
    exercise = "the chained Jacobian (chapter 12)"
    rng = np.random.default_rng(12)
    J_object = rng.normal(size=(12, 6))
    J_arm = rng.normal(size=(6, 7))
    expected = J_object @ J_arm
    done, result = _grade(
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
    return Feedback(exercise, False, ["expected J_object @ J_arm"])
