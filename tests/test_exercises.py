"""A correct answer passes; the usual wrong ones are caught with a message that helps."""

import subprocess
import sys
import types

import numpy as np
import pytest

from dimrig import exercises
from dimrig.exercises import solutions


def flipped(function):
    return lambda *args: -np.asarray(function(*args))


def transposed(function):
    return lambda *args: np.asarray(function(*args)).T


def as_printed_in_the_paper(points, D, lam):
    """Algorithm 1 with its misprinted condition, Delta - lambda < 0."""
    correction = np.zeros_like(points)
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            delta = np.linalg.norm(points[j] - points[i]) - D[i, j]
            if delta - lam < 0:
                v = delta * (points[j] - points[i])
                correction[i] += v / 2
                correction[j] -= v / 2
    return correction


def farthest_grasped(D, grasped, k):
    return np.stack([np.exp(-k * D[:, g].max(axis=1)) for g in grasped], axis=1)


def growing(D, grasped, k):
    return np.stack([np.exp(k * D[:, g].min(axis=1)) for g in grasped], axis=1)


def crossing_rows(R, r):
    return np.column_stack([np.cross(R[n], r) for n in range(3)])


def unclamped_approach(d0, speed, alpha, beta, steps):
    """Eq. 13 right, the clamp forgotten."""
    gaps = [d0]
    for _ in range(steps):
        gamma = np.exp(-beta * gaps[-1])
        gaps.append(gaps[-1] - speed * (1 - 2 * gamma))
    return np.array(gaps)


def broken(*args):
    raise KeyError("oops")


def projected_onto_the_plane(points, plane_point, normal):
    return points - ((points - plane_point) @ normal)[:, None] * normal


def away_from_the_plane(points, plane_point, normal):
    return points + 2 * ((points - plane_point) @ normal)[:, None] * normal


def through_the_origin(points, plane_point, normal):
    return points - 2 * (points @ normal)[:, None] * normal


def pairwise(points, D):
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    return E, D


def absolute_stretch(points, D):
    E, D = pairwise(points, D)
    return np.max(E - D)


def with_the_diagonal(points, D):
    E, D = pairwise(points, D)
    return np.max((E - D) / D)  # 0 / 0 on the diagonal: NaN


def compression(points, D):
    E, D = pairwise(points, D)
    i, j = np.triu_indices(len(points), k=1)
    return np.max((D[i, j] - E[i, j]) / D[i, j])


def every_pair(points, D):
    E, D = pairwise(points, D)
    with np.errstate(invalid="ignore"):
        return (E - D) / D


def own(function):
    """A function as a student would have typed it: the teacher's code in a new function object,
    which the checkers do not take for the teacher's own (they block that one)."""
    return types.FunctionType(
        function.__code__, function.__globals__, function.__name__, function.__defaults__
    )


S = types.SimpleNamespace(
    **{
        name: own(value)
        for name, value in vars(solutions).items()
        if isinstance(value, types.FunctionType) and value.__module__ == solutions.__name__
    }
)


def trace_only_quaternion(R):
    """w from the trace, and the rest divided by it: nothing at a half turn, where w = 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.sqrt(1 + np.trace(R)) / 2
        return np.array(
            [
                w,
                (R[2, 1] - R[1, 2]) / (4 * w),
                (R[0, 2] - R[2, 0]) / (4 * w),
                (R[1, 0] - R[0, 1]) / (4 * w),
            ]
        )


CHECKS = [
    (
        exercises.check_rigidity,
        S.rigidity,
        [
            (transposed(S.rigidity), "transposed"),
            (farthest_grasped, "closest one"),
            (growing, "exceed 1"),
            (broken, "raised KeyError"),
        ],
    ),
    (
        exercises.check_rotation_block,
        S.rotation_block,
        [
            (flipped(S.rotation_block), "sign is flipped"),
            (transposed(S.rotation_block), "transposed"),
            (crossing_rows, "rows of R"),
            (lambda R, r: "abc", "returned text"),
        ],
    ),
    (
        exercises.check_stretching_correction,
        S.stretching_correction,
        [
            (as_printed_in_the_paper, "misprint"),
            (flipped(S.stretching_correction), "pushes the stretched pair apart"),
            (lambda *args: 2 * S.stretching_correction(*args), "half of v"),
            (transposed(S.stretching_correction), "transposed"),
        ],
    ),
    (
        exercises.check_null_space_projector,
        S.null_space_projector,
        [
            (lambda J: np.linalg.pinv(J) @ J, "that is J+ J"),
            (lambda J: np.eye(6), "J_p @ N is not zero"),
            (lambda J: np.eye(3), "6 x 6"),
        ],
    ),
    (
        exercises.check_coverage_desired,
        S.coverage_desired,
        [
            (flipped(S.coverage_desired), "from the targets to the rope"),
            (lambda p, t, c: S.coverage_desired(p, t, 0.0), "covered target"),
        ],
    ),
    (
        exercises.check_approach,
        S.approach,
        [
            (unclamped_approach, "clamp every step"),
            (lambda d0, s, a, b, n: S.approach(d0, s, a, -b, n), "falls with the distance"),
            (lambda d0, s, a, b, n: np.full(n + 1, d0), "not the gaps"),
        ],
    ),
    (
        exercises.check_turn_column,
        S.turn_column,
        [
            (lambda p, D, g, v, k: S.turn_column(p, D, g, v, 0.0), "rigidity w"),
            (lambda p, D, g, v, k: -S.turn_column(p, D, g, v, k), "not r x e_z"),
            (lambda p, D, g, v, k: np.zeros((len(p), 3)), "not w(i)"),
        ],
    ),
    (
        exercises.check_reflection,
        S.reflection,
        [
            (projected_onto_the_plane, "projection"),
            (away_from_the_plane, "p - 2 d n, not p + 2 d n"),
            (through_the_origin, "through the origin"),
            (lambda p, c, n: p, "did not move"),
            (transposed(S.reflection), "transposed"),
            (lambda p, c, n: S.reflection(p, c, n) + 0.01, "from its mirror image"),
        ],
    ),
    (
        exercises.check_strain,
        S.strain,
        [
            (absolute_stretch, "in metres"),
            (with_the_diagonal, "i == j"),
            (compression, "compression"),
            (every_pair, "one number"),
            (lambda p, D: 0.3, "0.3 is not the largest"),
        ],
    ),
    (
        exercises.check_ucb1_normal_index,
        S.ucb1_normal_index,
        [
            (lambda s, q, p, n: s / p, "mean alone"),
            (lambda s, q, p, n: s / p + np.sqrt(2 * np.log(n) / p), "UCB1's bonus"),
            (
                lambda s, q, p, n: s / p + np.sqrt(16 * (q - s**2 / p) / (p - 1) * np.log(n) / p),
                "ln(n - 1)",
            ),
            (lambda s, q, p, n: np.zeros(2), "expected (3,)"),
        ],
    ),
    (
        exercises.check_finite_difference_column,
        S.finite_difference_column,
        [
            (lambda a, b, h: (a - b).ravel(), "divide by h"),
            (lambda a, b, h: ((a - b) / h).T.ravel(), "point by point"),
            (lambda a, b, h: ((b - a) / h).ravel(), "sign"),
        ],
    ),
    (
        exercises.check_chained_jacobian,
        S.chained_jacobian,
        [
            (lambda Jo, Ja: Jo[:, :3] @ Ja[:3], "rotation columns"),
            (lambda Jo, Ja: Ja.T @ Jo.T, "transposed"),
            (lambda Jo, Ja: Jo @ Ja * 2, "not the product"),
        ],
    ),
    (
        exercises.check_held_point,
        S.held_point,
        [
            (lambda T, o: T[:3, 3] + T[:3, :3].T @ o, "by R^T"),
            (lambda T, o: T[:3, 3] + o, "turn it into the world's"),
            (lambda T, o: T[:3, :3] @ o, "add the gripper's position"),
            (lambda T, o: T[:3, :3] @ o - T[:3, 3], "added, not subtracted"),
            (lambda T, o: np.zeros(3), "not the held point in the world"),
        ],
    ),
    (
        exercises.check_mocap_quaternion,
        S.mocap_quaternion,
        [
            (lambda R: np.roll(S.mocap_quaternion(R), -1), "scalar first"),
            (lambda R: S.mocap_quaternion(R) * [1, -1, -1, -1], "opposite turn"),
            (lambda R: 2 * S.mocap_quaternion(R), "length 1"),
            (lambda R: S.mocap_quaternion(R) * [1, 1, -1, 1], "some signs are not"),
            (trace_only_quaternion, "NaN or inf"),
            (lambda R: np.array([1.0, 0, 0, 0]), "not the quaternion"),
        ],
    ),
]


@pytest.mark.parametrize("check, solution, wrongs", CHECKS, ids=[c[0].__name__ for c in CHECKS])
def test_the_teachers_answer_passes_and_typical_mistakes_are_explained(check, solution, wrongs):
    verdict = check(solution)
    assert verdict.passed, str(verdict)
    assert "correct" in str(verdict)
    for wrong, hint in wrongs:
        verdict = check(wrong)
        assert not verdict.passed
        assert hint in str(verdict), f"{check.__name__} on {wrong}: {verdict}"


def test_the_exercises_import_neither_a_simulator_nor_a_viewer():
    """A reader without pybullet, pymunk, meshcat or matplotlib can still check answers."""
    heavy = ("pybullet", "pymunk", "meshcat", "matplotlib")
    code = f"import sys; import dimrig.exercises; print([m for m in {heavy} if m in sys.modules])"
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    assert result.stdout.strip() == "[]", result.stdout + result.stderr


ANY_CHECK = exercises.check_rigidity  # its answer takes (D, grasped, k)


def test_an_answer_that_returns_the_library_function_is_told_to_write_its_own():
    import dimrig

    for answer in (dimrig.rigidity, lambda D, g, k: dimrig.rigidity(D, g, k), solutions.rigidity):
        verdict = ANY_CHECK(answer)
        assert not verdict.passed and "write your own" in str(verdict), verdict
    assert dimrig.rigidity(np.zeros((1, 1)), [[0]], 1.0)[0, 0] == 1.0  # unblocked out here


def test_the_rotation_block_taken_from_the_library_is_refused():
    import dimrig
    from dimrig import reference

    def pose(R):
        T = np.eye(4)
        T[:3, :3] = R
        return T

    for answer in (
        lambda R, r: dimrig.point_jacobian(pose(R), r)[:, 3:],
        lambda R, r: reference.point_jacobian(pose(R), r)[:, 3:],
        lambda R, r: dimrig.jacobian(r[None], pose(R)[None], [[0]], np.zeros((1, 1)), 0)[:, 3:],
    ):
        verdict = exercises.check_rotation_block(answer)
        assert not verdict.passed and "write your own" in str(verdict), verdict


def test_answers_that_hang_crash_or_return_junk_get_a_sentence_not_a_traceback():
    from dimrig.exercises import feedback

    def endless(D, grasped, k):
        while True:
            pass

    def changes_its_input(D, grasped, k):
        grasped[0][0] = 5
        return S.rigidity(D, grasped, k)

    cases = [
        (endless, "took longer than 0.5 s"),
        (changes_its_input, "changed its second argument"),
        (lambda D, g, k: None, "returned None"),
        (lambda D, g, k: "w", "returned text"),
        (lambda D, g, k: np.full((11, 2), np.nan), "NaN or inf"),
        (lambda D, g, k: np.full((11, 2), np.inf), "NaN or inf"),
        (lambda D, g, k: S.rigidity(D, g, k) + 0j, "complex"),
        (lambda D, g, k: (x for x in range(3)), "generator"),
        (lambda D, g, k: 1 / 0, "ZeroDivisionError"),
    ]
    saved = feedback.TIMEOUT
    feedback.set_timeout(0.5)
    try:
        for answer, says in cases:
            verdict = ANY_CHECK(answer)
            assert not verdict.passed and verdict.points == 0, verdict
            assert says in str(verdict), f"{answer}: {verdict}"
    finally:
        feedback.set_timeout(saved)
    with pytest.raises(ValueError, match="seconds"):
        feedback.set_timeout(0)


def test_an_answer_that_overruns_is_timed_once_not_once_a_case(tmp_path):
    from dimrig.exercises import feedback

    calls = tmp_path / "calls"

    def endless(D, grasped, k):
        with open(calls, "a") as file:
            file.write("called\n")
        while True:
            pass

    saved = feedback.TIMEOUT
    feedback.set_timeout(0.5)
    try:
        verdict = exercises.check_rigidity(endless)
    finally:
        feedback.set_timeout(saved)
    assert "took longer" in str(verdict) and verdict.points == 0
    assert calls.read_text().count("called") == 1  # 4 cases, run once


def test_feedback_carries_points():
    right, wrong = ANY_CHECK(S.rigidity), ANY_CHECK(lambda D, g, k: S.rigidity(D, g, k) * 0.5)
    assert (right.points, right.max_points) == (1.0, 1.0)
    assert (wrong.points, wrong.max_points) == (0.0, 1.0)
