"""Chapters 7 to 9: the table's targets (Section V.B), the reflection across the plane of
symmetry (Section V.C) and the strain (Section V.D)."""

import numpy as np

from .. import geodesic_distances, strain
from ..scenes import table_targets
from ..tasks import reflect
from .feedback import Feedback, call, diagnose, grade, same_points


def check_table_targets(function):
    """Chapter 7: `function(half, top, step)` -> the targets of Section V.B.

    The square table top, x and y from -half to +half (both edges included) every `step`
    metres, at the height of the top, as `dimrig.scenes.table_targets` makes them.
    """
    exercise = "table targets (Section V.B)"
    half, top, step = 0.2, 0.3, 0.05
    expected = table_targets(half, top, step)
    done, result = same_points(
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
    done, result = grade(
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
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    messages = []
    if not np.allclose(_twice(function, result, plane_point, normal), points, atol=1e-9):
        messages.append("reflecting twice should give the points back, and does not")
    worst = int(np.argmax(np.linalg.norm(result - expected, axis=1)))
    messages.append(
        f"point {worst} lands {np.linalg.norm(result[worst] - expected[worst]):.3g} m from its "
        "mirror image"
    )
    return Feedback(exercise, False, messages)


def _twice(function, reflected, plane_point, normal):
    """The reader's reflection applied to its own result (NaN if that fails)."""
    again, failure = call("", function, (reflected, plane_point, normal), like=reflected)
    return np.full_like(reflected, np.nan) if failure is not None else again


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
        message = (
            f"{value:.4g} is not the largest (E_ij - D_ij) / D_ij over the pairs i < j: "
            "compute it for every pair and take the largest"
        )
    return Feedback(exercise, False, [message])
