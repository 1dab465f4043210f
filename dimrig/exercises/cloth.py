"""Chapters 7 and 8: the table's targets (Section V.B), the reflection across the plane of
symmetry and a mirrored twist (Section V.C). (The clamp in the paper's units is in `clamp`,
chapter 9's strain in `strain`.)"""

import numpy as np

from ..scenes import table_targets
from ..tasks import reflect
from .feedback import Feedback, call, combine, diagnose, grade, same_points
from .registry import checked

# each exercise's weight, by how much it asks
TABLE_POINTS = 2
REFLECTION_POINTS = 2

# (half, top, step, what the case is): steps that divide the table and steps that do not
TABLE_CASES = [
    (0.2, 0.3, 0.05, "the chapter's table every 5 cm"),
    (0.2, 0.3, 0.03, "a step of 3 cm, which does not divide the table"),
    (0.2, 0.75, 0.07, "a higher table every 7 cm, which does not divide it"),
    (0.25, 0.5, 0.025, "a larger table every 2.5 cm"),
]


@checked(
    "07.1",
    "table_targets_by_hand",
    TABLE_POINTS,
    forbids=("dimrig.scenes:table_targets",),
)
def check_table_targets(function):
    """Chapter 7: `function(half, top, step)` -> the targets of Section V.B.

    The square table top, x and y from -half every `step` metres up to +half (included when
    the step reaches it, never beyond the table), at the height of the top, as
    `dimrig.scenes.table_targets` makes them; tried on several tables and steps.
    """
    exercise = "table targets (Section V.B)"
    verdicts = [
        (case, _one_table(exercise, function, half, top, step))
        for half, top, step, case in TABLE_CASES
    ]
    return combine(exercise, verdicts, "edge to edge on every table top, every step", TABLE_POINTS)


def _one_table(exercise, function, half, top, step):
    expected = table_targets(half, top, step)
    done, result = same_points(exercise, function, (half, top, step), expected, "right")
    if done is not None:
        return done
    messages = []
    if len(result) and not np.allclose(result[:, 2], top, atol=1e-9):
        messages.append(
            "the targets must lie on the table top, at z = top: the cloth covers the top, "
            "not the floor"
        )
    if len(result) and np.any(np.abs(result[:, :2]) > half + 1e-9):
        messages.append(
            "some targets are off the table, past -half or +half; np.arange(-half, half + step, "
            "step), for one, adds a row past the edge when the step does not divide the table: "
            "stop at the last step that stays on it"
        )
    elif len(result) and np.all(result[:, :2].max(axis=0) < expected[:, :2].max() - step / 2):
        messages.append(
            "the far edges x = +half and y = +half are missing: np.arange(a, b, step) stops "
            "before b; go a little past half (half + step / 2 is too far when the step does "
            "not divide the table: a tiny margin such as 1e-9 is enough)"
        )
    if not messages and len(result):
        xs = np.unique(np.round(result[:, 0], 9))
        if len(xs) > 1 and not np.allclose(np.diff(xs), step, atol=1e-6):
            messages.append(
                "neighbouring targets are not `step` apart: start at -half and add the step "
                "while you stay on the table; np.linspace spreads the points evenly, which "
                "changes the spacing when the step does not divide the table"
            )
    if len(result) != len(expected):
        side = int(np.sqrt(len(expected)))
        messages.append(
            f"{len(result)} targets, expected {len(expected)}: {side} x {side}, from -half "
            "every step up to +half"
        )
    if not messages:
        messages.append("the targets are not where expected; compare with a plot of yours")
    return Feedback(exercise, False, messages)


def _planes():
    """The reflection's cases: (points, plane_point, normal, what the case is)."""
    plane_point = np.array([0.1, -0.2, 0.8])
    normal = np.array([0.6, 0.0, 0.8])  # a unit normal, tilted so no axis is special
    rng = np.random.default_rng(3)
    points = plane_point + rng.normal(scale=0.3, size=(6, 3))
    points[0] = plane_point + 0.25 * normal  # one point straight in front of the plane
    cases = [(points, plane_point, normal, "a tilted plane, one point straight in front")]
    rng = np.random.default_rng(8)
    for count, what in ((5, "a random plane"), (9, "another"), (4, "a third, far off")):
        normal = rng.normal(size=3)
        while np.min(np.abs(normal)) < 0.3 * np.linalg.norm(normal):  # along no axis
            normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        plane_point = rng.uniform(-1.0, 1.0, size=3) * (3.0 if "far" in what else 1.0)
        points = plane_point + rng.normal(scale=0.5, size=(count, 3))
        cases.append((points, plane_point, normal, f"{what} (unit normal, {count} points)"))
    return cases


@checked(
    "08.1",
    "reflection",
    REFLECTION_POINTS,
    forbids=("dimrig.tasks:reflect",),
)
def check_reflection(function):
    """Chapter 8: `function(points, plane_point, normal)` -> the points mirrored across the
    plane through `plane_point` with unit `normal` (the GetTargets of Section V.C), on
    several planes through no axis and off the origin."""
    exercise = "reflection across the plane of symmetry (Section V.C)"
    verdicts = [
        (case, _one_reflection(exercise, function, points, plane_point, normal))
        for points, plane_point, normal, case in _planes()
    ]
    return combine(
        exercise,
        verdicts,
        "each point moves twice its signed distance to the plane, against the normal",
        REFLECTION_POINTS,
    )


def _one_reflection(exercise, function, points, plane_point, normal):
    side = (points - plane_point) @ normal
    expected = reflect(points, plane_point, normal)
    done, result = grade(
        exercise, function, (points, plane_point, normal), expected, "right", "one row per point"
    )
    if done is not None:
        return done
    projection = points - side[:, None] * normal
    diagnoses = [
        (
            projection,
            "your points land on the plane: that is the projection, one signed distance; "
            "the mirror image goes twice as far, through the plane",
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
        (
            points * [-1.0, 1.0, 1.0],
            "that mirrors across x = 0, the plane of the chapter's cloth: this plane goes "
            "through plane_point, square to `normal`",
        ),
        (
            2 * plane_point - points,
            "that mirrors through the point plane_point, flipping every direction: only the "
            "part of p - plane_point along the normal flips",
        ),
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


MIRROR_TWIST_POINTS = 1  # a reflection of a velocity and of a turn, which are not alike


def _mirror_twist_cases():
    """(description, twist (v, w) in the world frame, unit normal of a plane through 0)."""
    rng = np.random.default_rng(8)
    cases = [
        ("the chapter's plane x = 0, a random twist", rng.normal(size=6), np.array([1.0, 0, 0]))
    ]
    for n in range(2):
        normal = rng.normal(size=3)
        cases.append(
            (f"a tilted plane {n + 1}", rng.normal(size=6), normal / np.linalg.norm(normal))
        )
    cases.append(
        ("a turn about the normal", np.array([0, 0, 0, 0.3, 0, 0.0]), np.array([1.0, 0, 0]))
    )
    return cases


def _mirror_twist_case(exercise, function, twist, normal):
    v, w = twist[:3], twist[3:]
    mirrored_v = v - 2 * (v @ normal) * normal
    reflected_w = w - 2 * (w @ normal) * normal
    expected = np.r_[mirrored_v, -reflected_w]
    done, result = grade(exercise, function, (twist, normal), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (
            np.r_[mirrored_v, reflected_w],
            "a turn is not an arrow that mirrors like a velocity: in a mirror its sense "
            "reverses, so w becomes minus its reflection",
        ),
        (np.r_[mirrored_v, w], "the turn changes too: w becomes minus its reflection"),
        (-twist, "only the parts across the plane flip for v; the mirror is not a half turn"),
        (np.r_[-mirrored_v, reflected_w], "v mirrors as a point does: v - 2 (v . n) n"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not (v - 2(v.n)n, 2(w.n)n - w)"])


@checked(
    "08.6",
    "mirror_twist",
    MIRROR_TWIST_POINTS,
    forbids=("dimrig.tasks:reflect",),
)
def check_mirror_twist(function):
    """Chapter 8: `function(twist, normal)` -> (6,), a world-frame twist (v, w) mirrored
    across the plane through the origin with unit normal n: v - 2(v.n)n, and 2(w.n)n - w
    for the turn, an axial vector."""
    exercise = "a twist in the mirror (Section V.C)"
    verdicts = [
        (case, _mirror_twist_case(exercise, function, twist, normal))
        for case, twist, normal in _mirror_twist_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "v reflected, w reflected and reversed",
        MIRROR_TWIST_POINTS,
        unscored=["a turn about the normal"],  # leaving w as it is is right there
    )
