"""Chapter 6: the cylinder's targets of Section V.A."""

import numpy as np

from ..scenes import cylinder_targets
from .feedback import Feedback, same_points


def check_cylinder_targets(function):
    """Chapter 6: `function(center, radius, height)` -> the targets of Section V.A.

    The side of the cylinder (no caps) every 0.3 rad around and at 30 heights, at the radius
    plus half the rope's radius (1 cm), as `dimrig.scenes.cylinder_targets` makes them.
    """
    exercise = "cylinder targets (Section V.A)"
    center, radius, height = (0.1, 0.2), 0.15, 0.3
    expected = cylinder_targets(center, radius, height)
    done, result = same_points(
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
