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


OPPOSITION_POINTS = 2  # Eq. 10 split in two, and the two parts compared gripper by gripper


def _commands():
    """(J, desired, correction, what the case is): full-rank J of several points."""
    rng = np.random.default_rng(910)
    cases = []
    for points, grippers, what in (
        (6, 2, "two grippers, six points"),
        (10, 3, "three grippers, ten points"),
        (4, 1, "one gripper"),
    ):
        J = rng.normal(size=(3 * points, 6 * grippers))
        desired = rng.normal(size=3 * points)
        correction = -0.5 * desired + rng.normal(scale=0.5, size=3 * points)  # mostly against
        cases.append((J, desired, correction, what))
    return cases


def _cosines(inverse, desired, correction, parts=slice(0, 3), normalised=True):
    """Each gripper's cosine between (its `parts` of) inverse @ desired and inverse @ correction
    (their dot product alone, without `normalised`)."""
    task = (inverse @ desired).reshape(-1, 6)[:, parts]
    fix = (inverse @ correction).reshape(-1, 6)[:, parts]
    dot = np.einsum("gi,gi->g", task, fix)
    return dot / (np.linalg.norm(task, axis=1) * np.linalg.norm(fix, axis=1)) if normalised else dot


@checked("09.5", "opposition", OPPOSITION_POINTS)
def check_opposition(function):
    """Chapter 9: `function(J, desired, correction)` -> (G,), for each gripper the cosine
    between the translation the task asks of it, J+ dP, and the one Algorithm 1 asks, J+ dP_s:
    Eq. 10's two parts, -1 where they cancel."""
    exercise = "Eq. 10's two parts, gripper by gripper (chapter 9)"
    verdicts = [
        (case, _one_opposition(exercise, function, J, desired, correction))
        for J, desired, correction, case in _commands()
    ]
    return combine(
        exercise,
        verdicts,
        "the cosine between each gripper's two translations",
        OPPOSITION_POINTS,
    )


def _one_opposition(exercise, function, J, desired, correction):
    from ..solve import pseudo_inverse

    inverse = pseudo_inverse(J)
    expected = _cosines(inverse, desired, correction)
    done, result = grade(
        exercise, function, (J, desired, correction), expected, "right", "one cosine a gripper"
    )
    if done is not None:
        return done
    diagnoses = [
        (
            _cosines(J.T, desired, correction),
            "J+ is the pseudo-inverse (Eq. 9), not the transpose: np.linalg.pinv(J)",
        ),
        (
            _cosines(inverse, desired, correction, slice(0, 6)),
            "compare the translations only, the first three of each gripper's six",
        ),
        (
            _cosines(inverse, desired, correction, normalised=False),
            "divide the dot product by both lengths: a cosine lies between -1 and 1",
        ),
        (
            _cosines(inverse, desired, desired + correction),
            "compare the two parts, J+ dP and J+ dP_s, each on its own, not the task with "
            "their sum",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["those are not the cosines of each gripper's two parts"])
