"""Chapter 6: the cylinder's targets of Section V.A."""

import numpy as np

from ..scenes import cylinder_targets
from .feedback import Feedback, combine, same_points

POINTS = 2  # the exercise's weight: angles, heights and the offset, on any cylinder

# (center, radius, height, what the case is): heights that are not a multiple of 1 cm too
CASES = [
    ((0.1, 0.2), 0.15, 0.3, "the cylinder of the chapter's exercise"),
    ((-0.3, 0.05), 0.08, 0.47, "a thin cylinder 0.47 m high, off the origin"),
    ((0.0, 0.0), 0.3, 0.2, "a wide, low cylinder at the origin"),
    ((0.45, -0.25), 0.05, 0.835, "a tall, narrow cylinder"),
]


def check_cylinder_targets(function):
    """Chapter 6: `function(center, radius, height)` -> the targets of Section V.A.

    The side of the cylinder (no caps) every 0.3 rad around and at 30 heights, at the radius
    plus half the rope's radius (1 cm), as `dimrig.scenes.cylinder_targets` makes them; tried
    on several cylinders, with partial credit.
    """
    exercise = "cylinder targets (Section V.A)"
    verdicts = [
        (case, _one_cylinder(exercise, function, center, radius, height))
        for center, radius, height, case in CASES
    ]
    return combine(
        exercise,
        verdicts,
        "630 targets on the side of every cylinder, just outside the surface",
        max_points=POINTS,
    )


def _one_cylinder(exercise, function, center, radius, height):
    expected = cylinder_targets(center, radius, height)
    done, result = same_points(
        exercise, function, (center, radius, height), expected, "right on this cylinder"
    )
    if done is not None:
        return done
    messages = []
    if len(result) != len(expected):
        messages.append(
            f"{len(result)} targets, expected {len(expected)}: 21 angles "
            f"(0 to 2 pi in steps of 0.3 rad) times 30 heights, whatever the height"
        )
    rim = np.hypot(result[:, 0] - center[0], result[:, 1] - center[1])
    on_rim = len(result) and np.allclose(rim, radius + 0.005, atol=1e-6)
    if len(result) and np.allclose(rim, radius, atol=1e-6):
        messages.append(
            "the targets lie on the surface itself: put them half a rope radius "
            "(5 mm) outside, where the rope's centre line can be"
        )
    elif len(result) and not on_rim:
        worst = float(np.max(np.abs(rim - radius - 0.005)))
        messages.append(
            f"some targets are {worst:.3g} m off the circle they belong on, around the "
            "cylinder's centre at half a rope radius (5 mm) outside the surface"
        )
    z = result[:, 2]
    if np.any(z <= 1e-9) or np.any(z >= height - 1e-9):
        messages.append(
            "some targets are at z = 0 or z = height (or beyond): the caps and their rims "
            "are not part of the task; 30 levels, each in the middle of its slice of the height"
        )
    levels = np.unique(expected[:, 2])
    if not messages and not np.allclose(levels[np.abs(z[:, None] - levels).argmin(axis=1)], z):
        messages.append(
            "the heights are off: 30 levels that split this cylinder's height into equal "
            "slices, one in the middle of each, whatever the height is (not a fixed spacing)"
        )
    if not messages and len(result) == len(expected) and on_rim:
        angles = np.arctan2(result[:, 1] - center[1], result[:, 0] - center[0]) % (2 * np.pi)
        wanted = np.arctan2(expected[:, 1] - center[1], expected[:, 0] - center[0]) % (2 * np.pi)
        if not np.allclose(np.sort(angles), np.sort(wanted), atol=1e-6):
            messages.append(
                "the targets are on the right circle but at the wrong angles: every 0.3 rad "
                "from 0, and np.cos and np.sin take radians, not degrees"
            )
    if not messages:
        messages.append("the targets are not where expected; compare with a plot of yours")
    return Feedback(exercise, False, messages)
