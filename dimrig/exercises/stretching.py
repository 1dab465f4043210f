"""Chapter 3: the stretching correction of Algorithm 1, its printed misprint, and the pairs
it pulls.

The checker runs the answer on several cases (`_cases`) and gives partial credit through
`combine`: at most half of `STRETCHING_POINTS`, by the share of cases right.
"""

import numpy as np

from .. import geodesic_distances, stretching_correction
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

# both exercises rebuild Algorithm 1 (or the pairs it pulls): its library versions are out
CORRECTION_FORBIDS = (
    "dimrig.stretching:stretching_correction",
    "dimrig.stretching:StretchLimits.correction",
    "dimrig.reference:stretching_correction",
)

STRETCHING_POINTS = 3.0  # Algorithm 1: every pair, a threshold, a split correction


def _cases():
    """(description, points, D, lam) for each case the answer is tried on."""
    rest = np.c_[np.linspace(0, 0.3, 4), np.zeros(4), np.zeros(4)]
    line = rest.copy()
    line[3, 0] += 0.05  # the last link stretched by 5 cm
    line[0, 0] += 0.03  # the first link squeezed by 3 cm: slack, nothing to correct
    rng = np.random.default_rng(3)
    cloud_rest = rng.uniform(-0.3, 0.3, size=(7, 3))
    cloud = cloud_rest + rng.normal(scale=0.03, size=(7, 3))
    squeezed = cloud_rest.mean(axis=0) + 0.9 * (cloud_rest - cloud_rest.mean(axis=0))
    return [
        ("a straight rope, one link stretched", line, geodesic_distances(rest), 0.01),
        ("a random 3D cloud", cloud, geodesic_distances(cloud_rest), 0.02),
        ("nothing stretched", squeezed, geodesic_distances(cloud_rest), 0.02),
    ]


def _variant(points, D, lam, fires=None, along_x=False, unit=False, share=0.5, pairs=None):
    """Algorithm 1 written with one of the usual mistakes, to recognise it in an answer."""
    offsets = points[None, :, :] - points[:, None, :]  # [i, j] = p_j - p_i
    lengths = np.abs(offsets[:, :, 0]) if along_x else np.linalg.norm(offsets, axis=2)
    delta = lengths - D
    fired = np.where((delta > lam) if fires is None else fires(delta, lam), delta, 0.0)
    np.fill_diagonal(fired, 0.0)
    if pairs is not None:
        fired = fired * pairs(len(points))
    if unit:
        with np.errstate(invalid="ignore", divide="ignore"):
            offsets = np.nan_to_num(offsets / np.linalg.norm(offsets, axis=2)[:, :, None])
    return share * np.einsum("ij,ijk->ik", fired, offsets)


def _as_printed(points, D, lam):
    """Algorithm 1 with its misprinted condition, Delta - lambda < 0."""
    return _variant(points, D, lam, fires=lambda delta, lam: delta - lam < 0)


def _neighbours(count):
    return np.eye(count, k=1) + np.eye(count, k=-1)


def _case(exercise, function, points, D, lam):
    expected = stretching_correction(points, D, lam)
    done, result = grade(
        exercise, function, (points, D, lam), expected, "right", "one row per point"
    )
    if done is not None:
        return done
    diagnoses = [
        (
            _as_printed(points, D, lam),
            "this is Algorithm 1 as printed: 'Delta - lambda < 0' fires on the pairs that "
            "are not stretched (and pushes squeezed ones apart); it is a misprint",
        ),
        (
            _variant(points, D, lam, fires=lambda delta, lam: delta > 0),
            "pairs stretched by less than lambda were corrected too: lambda is the slack "
            "allowed before a pair is pulled",
        ),
        (
            -expected,
            "the correction pushes the stretched pair apart: each point should move toward "
            "the other",
        ),
        (2 * expected, "each point should get half of v, not all of it"),
        (
            _variant(points, D, lam, along_x=True),
            "you measured the pairs along x only; E_ij is the Euclidean distance "
            "between p_i and p_j, in 3D",
        ),
        (
            _variant(points, D, lam, unit=True),
            "you normalised the direction p_j - p_i; Algorithm 1 does not, so the pull grows "
            "with the pair's length too",
        ),
        (
            _variant(points, D, lam, pairs=_neighbours),
            "only neighbouring points (j = i + 1) were compared; Algorithm 1 checks every "
            "pair i < j",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    if not np.allclose(result.sum(axis=0), 0.0, atol=1e-9):
        return Feedback(
            exercise,
            False,
            [
                "the corrections do not add up to zero: what point i gets from a pair, "
                "point j must get with the opposite sign"
            ],
        )
    worst = int(np.argmax(np.linalg.norm(result - expected, axis=1)))
    error = np.linalg.norm(result[worst] - expected[worst])
    return Feedback(exercise, False, [f"point {worst}'s correction is off by {error:.3g} m"])


@checked(
    "03.1",
    "stretching_correction",
    STRETCHING_POINTS,
    forbids=CORRECTION_FORBIDS,
)
def check_stretching_correction(function):
    """Chapter 3: `function(points, D, lam)` -> (P, 3), Algorithm 1 with its condition fixed."""
    exercise = "stretching correction (Algorithm 1)"
    verdicts = [
        (description, _case(exercise, function, points, D, lam))
        for description, points, D, lam in _cases()
    ]
    return combine(
        exercise,
        verdicts,
        "only pairs stretched past lambda are pulled, each half of v toward the other",
        STRETCHING_POINTS,
        unscored=["nothing stretched"],  # no correction: doing nothing is right there
    )


PAIRS_POINTS = 1.0  # Algorithm 1's condition: which pairs it pulls


def _stretched(points, D, lam, fires=lambda excess, lam: excess > lam, pairs=None):
    """The (K, 2) pairs i < j that `fires`, in order."""
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    i, j = np.triu_indices(len(points), k=1)
    keep = fires((E - D)[i, j], lam)
    if pairs is not None:
        keep &= pairs[i, j] > 0
    return np.c_[i[keep], j[keep]]


def _rows(array):
    """The rows of a (K, 2) array as a sorted list of pairs, whatever their order."""
    return sorted(map(tuple, np.asarray(array, dtype=float).reshape(-1, 2).tolist()))


def _pair_case(exercise, function, points, D, lam):
    expected = _stretched(points, D, lam)
    result, failure = call(exercise, function, (points, D, lam))
    if failure is not None:
        return failure
    if result.size and (result.ndim != 2 or result.shape[1] != 2):
        return Feedback(exercise, False, [f"return one row (i, j) per pair, got {result.shape}"])
    if _rows(result) == _rows(expected):
        return Feedback(exercise, True, ["right"])
    both_ways = np.r_[expected, expected[:, ::-1]]
    diagnoses = [
        (
            _stretched(points, D, lam, lambda excess, lam: excess - lam < 0),
            "this is Algorithm 1 "
            "as printed, 'Delta - lambda < 0': it fires on the pairs that are not stretched",
        ),
        (
            _stretched(points, D, lam, lambda excess, lam: np.abs(excess) > lam),
            "squeezed pairs are slack, not stretched: compare E - D with lambda, not |E - D|",
        ),
        (
            _stretched(points, D, lam, pairs=_neighbours(len(points))),
            "only neighbouring points "
            "(j = i + 1) were compared; Algorithm 1 checks every pair i < j",
        ),
        (both_ways, "each pair once, with i < j: you listed (j, i) too"),
        (expected[:, ::-1], "list each pair as (i, j) with i < j, the smaller index first"),
        (
            _stretched(points, D, lam, lambda excess, lam: excess > 0),
            "pairs stretched by less than lambda are allowed: only E - D > lambda counts",
        ),
    ]
    for wrong, message in diagnoses:
        if _rows(result) == _rows(wrong):
            return Feedback(exercise, False, [message])
    return Feedback(
        exercise,
        False,
        [f"{len(_rows(result))} pairs listed, {len(expected)} are stretched past lambda"],
    )


@checked(
    "03.5",
    "stretched_pairs",
    PAIRS_POINTS,
    forbids=CORRECTION_FORBIDS,
)
def check_stretched_pairs(function):
    """Chapter 3: `function(points, D, lam)` -> (K, 2), the pairs (i, j), i < j, that
    Algorithm 1 pulls: those whose distance exceeds D_ij by more than lambda, in any order."""
    exercise = "the pairs Algorithm 1 pulls"
    verdicts = [
        (description, _pair_case(exercise, function, points, D, lam))
        for description, points, D, lam in _cases()  # the correction's cases
    ]
    return combine(
        exercise,
        verdicts,
        "every pair i < j with E_ij - D_ij > lambda, each once",
        PAIRS_POINTS,
        unscored=["nothing stretched"],  # no pair: an empty answer is right there
    )
