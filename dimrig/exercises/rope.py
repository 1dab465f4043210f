"""Chapter 6: the cylinder's targets of Section V.A and the coverage task's rho."""

import numpy as np

from ..scenes import cylinder_targets
from .feedback import Feedback, combine, diagnose, grade, same_points
from .registry import checked

POINTS = 2  # the exercise's weight: angles, heights and the offset, on any cylinder

# (center, radius, height, what the case is): heights that are not a multiple of 1 cm too
CASES = [
    ((0.1, 0.2), 0.15, 0.3, "the cylinder of the chapter's exercise"),
    ((-0.3, 0.05), 0.08, 0.47, "a thin cylinder 0.47 m high, off the origin"),
    ((0.0, 0.0), 0.3, 0.2, "a wide, low cylinder at the origin"),
    ((0.45, -0.25), 0.05, 0.835, "a tall, narrow cylinder"),
]


@checked(
    "06.1",
    "cylinder_targets_by_hand",
    POINTS,
    forbids=("dimrig.scenes:cylinder_targets",),
)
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


RHO_POINTS = 1  # the coverage task's error: a nearest-point query and a sum


def _rho_cases():
    """(description, points, targets): rope points and targets of several shapes."""
    rng = np.random.default_rng(6)
    rope = np.c_[np.linspace(0, 0.4, 8), 0.02 * np.sin(np.linspace(0, 3, 8)), np.zeros(8)]
    ring = cylinder_targets((0.1, 0.2), 0.15, 0.05)
    return [
        ("a rope beside a cylinder's lowest targets", rope, ring[ring[:, 2] < 0.02]),
        ("more points than targets", rng.normal(size=(20, 3)), rng.normal(size=(5, 3))),
        ("more targets than points", rng.normal(size=(4, 3)), rng.normal(size=(30, 3))),
    ]


def _rho_case(exercise, function, points, targets):
    nearest = np.linalg.norm(targets[:, None] - points[None], axis=2)  # (T, P)
    expected = np.array(nearest.min(axis=1).sum())
    done, result = grade(exercise, function, (points, targets), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (
            np.array(nearest.min(axis=0).sum()),
            "you summed, over the points, the distance to the nearest target; rho sums over "
            "the targets the distance to the nearest point (every target wants covering)",
        ),
        (np.array(nearest.min(axis=1).mean()), "rho is a sum over the targets, not a mean"),
        (np.array((nearest.min(axis=1) ** 2).sum()), "sum the distances, not their squares"),
        (np.array(nearest.sum()), "take only the nearest point to each target"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, [f"rho is off by {abs(float(result) - float(expected)):.3g} m"]
    )


@checked(
    "06.5",
    "winding_rho",
    RHO_POINTS,
    forbids=("dimrig.tasks:Coverage.error",),
)
def check_winding_rho(function):
    """Chapter 6: `function(points, targets)` -> rho of the coverage task (Section V.A): the
    sum over the targets of the distance to the nearest point of the object."""
    exercise = "the coverage task's rho (Section V.A)"
    verdicts = [
        (case, _rho_case(exercise, function, points, targets))
        for case, points, targets in _rho_cases()
    ]
    return combine(
        exercise, verdicts, "for every target, its nearest point's distance, summed", RHO_POINTS
    )
