"""A correct answer passes; the usual wrong ones are caught with a message that helps."""

import subprocess
import sys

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


def rows_mixed_up(function):
    """Right columns, wrong rows: each x, y and z sorted on its own."""
    return lambda *args: np.sort(np.asarray(function(*args)), axis=0)


def broken(*args):
    raise KeyError("oops")


def without_far_edges(half, top, step):
    """np.arange stops before its end: the targets miss x = +half and y = +half."""
    xs = np.arange(-half, half, step)
    return np.array([[x, y, top] for y in xs for x in xs])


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


CHECKS = [
    (
        exercises.check_rigidity,
        solutions.rigidity,
        [
            (transposed(solutions.rigidity), "transposed"),
            (farthest_grasped, "closest one"),
            (growing, "exceed 1"),
            (broken, "raised KeyError"),
        ],
    ),
    (
        exercises.check_rotation_block,
        solutions.rotation_block,
        [
            (flipped(solutions.rotation_block), "sign is flipped"),
            (transposed(solutions.rotation_block), "transposed"),
            (crossing_rows, "rows of R"),
            (lambda R, r: "abc", "not an array of numbers"),
        ],
    ),
    (
        exercises.check_stretching_correction,
        solutions.stretching_correction,
        [
            (as_printed_in_the_paper, "misprint"),
            (flipped(solutions.stretching_correction), "pushes the stretched pair apart"),
            (lambda *args: 2 * solutions.stretching_correction(*args), "half of v"),
            (transposed(solutions.stretching_correction), "transposed"),
        ],
    ),
    (
        exercises.check_null_space_projector,
        solutions.null_space_projector,
        [
            (lambda J: np.linalg.pinv(J) @ J, "I - J+ J"),
            (lambda J: np.eye(6), "J_p @ N is not zero"),
            (lambda J: np.eye(3), "6 x 6"),
        ],
    ),
    (
        exercises.check_coverage_desired,
        solutions.coverage_desired,
        [
            (flipped(solutions.coverage_desired), "target - point"),
            (lambda p, t, c: solutions.coverage_desired(p, t, 0.0), "covered target"),
        ],
    ),
    (
        exercises.check_cylinder_targets,
        solutions.cylinder_targets,
        [
            (lambda c, r, h: solutions.cylinder_targets(c, r - 0.005, h), "surface itself"),
            (lambda c, r, h: solutions.cylinder_targets(c, r, h)[:300], "expected 630"),
            (rows_mixed_up(solutions.cylinder_targets), "not where expected"),
        ],
    ),
    (
        exercises.check_table_targets,
        solutions.table_targets,
        [
            (without_far_edges, "far edges"),
            (lambda h, t, s: solutions.table_targets(h, 0.0, s), "z = top"),
            (lambda h, t, s: solutions.table_targets(h, t, s)[:40], "expected 81"),
            (lambda h, t, s: solutions.table_targets(h, t, s) + [0.01, 0, 0], "not where"),
        ],
    ),
    (
        exercises.check_reflection,
        solutions.reflection,
        [
            (projected_onto_the_plane, "projection"),
            (away_from_the_plane, "p - 2 d n, not p + 2 d n"),
            (through_the_origin, "through the origin"),
            (lambda p, c, n: p, "did not move"),
            (transposed(solutions.reflection), "transposed"),
            (lambda p, c, n: solutions.reflection(p, c, n) + 0.01, "its mirror image is"),
        ],
    ),
    (
        exercises.check_strain,
        solutions.strain,
        [
            (absolute_stretch, "in metres"),
            (with_the_diagonal, "i == j"),
            (compression, "compression"),
            (every_pair, "one number"),
            (lambda p, D: 0.3, "got 0.3"),
        ],
    ),
    (
        exercises.check_ucb1_normal_index,
        solutions.ucb1_normal_index,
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
        solutions.finite_difference_column,
        [
            (lambda a, b, h: (a - b).ravel(), "divide by h"),
            (lambda a, b, h: ((a - b) / h).T.ravel(), "point by point"),
            (lambda a, b, h: ((b - a) / h).ravel(), "sign"),
        ],
    ),
    (
        exercises.check_chained_jacobian,
        solutions.chained_jacobian,
        [
            (lambda Jo, Ja: Jo[:, :3] @ Ja[:3], "rotation columns"),
            (lambda Jo, Ja: Ja.T @ Jo.T, "transposed"),
            (lambda Jo, Ja: Jo @ Ja * 2, "J_object @ J_arm"),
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
