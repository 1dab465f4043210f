"""Chapter 3: the stretching correction of Algorithm 1, and its printed misprint."""

import numpy as np

from .. import geodesic_distances, stretching_correction
from .feedback import Feedback, grade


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
    done, result = grade(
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
