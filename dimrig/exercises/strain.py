"""Chapter 9: the strain of Section V.D, its largest over the pairs and every pair's, as
Algorithm 1 measures it: (E_ij - D_ij) / D_ij."""

import numpy as np

from .. import geodesic_distances, strain
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

STRAIN_POINTS = 3
STRAIN_FORBIDS = ("dimrig.stretching:strain", "dimrig.stretching:StretchLimits.strain")


def _clouds():
    """The strain's cases: (points, D, what the case is)."""
    rest = np.c_[[0.0, 0.1, 0.2, 0.3], np.zeros(4), np.zeros(4)]
    # the first link stretched by 20 %, the second squeezed to half its length
    points = np.c_[[0.0, 0.12, 0.17, 0.27], np.zeros(4), np.zeros(4)]
    cases = [(points, geodesic_distances(rest), "a rope along x, one link stretched")]
    rng = np.random.default_rng(9)
    for count, (i, j), what in ((7, (0, 4), "a 3D cloud"), (9, (2, 7), "another 3D cloud")):
        rest = rng.uniform(-0.1, 0.1, size=(count, 3))
        middle = rest.mean(axis=0)
        points = middle + 0.97 * (rest - middle) + rng.normal(scale=1e-3, size=(count, 3))
        # pull i and j apart across x: the most stretched pair is neither neighbours nor along x
        apart = np.cross(rest[j] - rest[i], [1.0, 0.0, 0.0])
        apart *= 0.4 * np.linalg.norm(rest[j] - rest[i]) / np.linalg.norm(apart)
        points[i] -= apart
        points[j] += apart
        cases.append((points, geodesic_distances(rest), f"{what} stretched between two points"))
    rest = rng.uniform(-0.1, 0.1, size=(6, 3))
    slack = rest.mean(axis=0) + 0.9 * (rest - rest.mean(axis=0))
    slack += rng.normal(scale=1e-3, size=slack.shape)
    cases.append((slack, geodesic_distances(rest), "a slack cloud, every pair shorter"))
    return cases


@checked(
    "09.1",
    "strain_by_hand",
    STRAIN_POINTS,
    forbids=STRAIN_FORBIDS,
)
def check_strain(function):
    """Chapter 9: `function(points, D)` -> the largest (E_ij - D_ij) / D_ij over pairs i < j,
    the strain of Section V.D (`dimrig.strain`), on a rope, 3D clouds and a slack cloud."""
    exercise = "strain (Section V.D)"
    verdicts = [(case, _one_strain(exercise, function, points, D)) for points, D, case in _clouds()]
    return combine(exercise, verdicts, "the largest relative stretch over all pairs", STRAIN_POINTS)


def _one_strain(exercise, function, points, D):
    expected = strain(points, D)
    with np.errstate(divide="ignore", invalid="ignore"):
        result, failure = call(exercise, function, (points, D), finite=False)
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
        return Feedback(exercise, True, ["right"])
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    along_x = np.abs(points[:, None, 0] - points[None, :, 0])
    i, j = np.triu_indices(len(points), k=1)
    n = np.arange(len(points) - 1)
    relative = (E[i, j] - D[i, j]) / D[i, j]
    candidates = [
        (
            np.max(E[i, j] - D[i, j]),
            "that is the largest stretch in metres, E - D; strain is relative: divide each "
            "pair's stretch by its rest distance D_ij",
        ),
        (
            np.max((D[i, j] - E[i, j]) / D[i, j]),
            f"{value:.3g} is how much a pair is squeezed: (D - E) / D, or its absolute value, "
            "measures compression; the strain is (E - D) / D, positive when stretched",
        ),
        (
            np.max(np.abs(relative)),
            "the absolute value counts squeezed pairs as stretched: keep the sign, the strain "
            "is negative for a pair shorter than at rest",
        ),
        (
            np.max((E[n, n + 1] - D[n, n + 1]) / D[n, n + 1]),
            "that is the largest over neighbouring points (i, i + 1) only: the strain takes "
            "every pair i < j, and here the most stretched pair is not neighbours",
        ),
        (
            np.max((along_x[i, j] - D[i, j]) / D[i, j]),
            "that measures the distances along x only: E_ij is the full 3D distance "
            "between p_i and p_j",
        ),
        (
            max(0.0, expected),
            "every pair is shorter than at rest here, so the strain is negative: do not start "
            "the search for the largest from 0 (start from -inf, or from the first pair)",
        ),
    ]
    if not np.isfinite(value):
        message = (
            f"the result is {value}: pairs with i == j have E = D = 0, and 0 / 0 is NaN; "
            "take the pairs i < j only (np.triu_indices(P, k=1))"
        )
    else:
        message = next(
            (text for wrong, text in candidates if np.isclose(value, wrong, atol=1e-9)),
            f"{value:.4g} is not the largest (E_ij - D_ij) / D_ij over the pairs i < j: "
            "compute it for every pair and take the largest",
        )
    return Feedback(exercise, False, [message])


STRAIN_MATRIX_POINTS = 1  # the strain of every pair, before the largest is taken


def _strain_matrix_case(exercise, function, points, D):
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        expected = np.where(D > 0, (E - D) / D, 0.0)
    done, result = grade(exercise, function, (points, D), expected, "right", "(P, P)")
    if done is not None:
        return done
    with np.errstate(divide="ignore", invalid="ignore"):
        diagnoses = [
            (E - D, "divide by D: strain is relative to the natural length"),
            (np.abs(expected), "keep the sign: a squeezed pair has a negative strain"),
            (np.where(D > 0, (E - D) / E, 0.0), "divide by D, the length at rest, not by E"),
            (np.triu(expected), "the matrix is symmetric: fill both (i, j) and (j, i)"),
        ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not (E_ij - D_ij) / D_ij, with 0 on the diagonal"])


@checked(
    "09.5",
    "strain_matrix",
    STRAIN_MATRIX_POINTS,
    forbids=STRAIN_FORBIDS,
)
def check_strain_matrix(function):
    """Chapter 9: `function(points, D)` -> (P, P), the strain (E_ij - D_ij) / D_ij of every
    pair, 0 on the diagonal; on the strain exercise's cases."""
    exercise = "the strain of every pair (Section V.D)"
    verdicts = [
        (case, _strain_matrix_case(exercise, function, points, D)) for points, D, case in _clouds()
    ]
    return combine(
        exercise, verdicts, "(E_ij - D_ij) / D_ij, signed, 0 where i = j", STRAIN_MATRIX_POINTS
    )
