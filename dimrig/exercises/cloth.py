"""Chapters 7 and 8: the turn column of a gripper's patch (Eq. 6), the reflection across the
plane of symmetry and a mirrored twist (Section V.C). (The clamp in the paper's units is in `clamp`,
chapter 9's strain in `strain`.)"""

import numpy as np

from ..tasks import reflect
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

# each exercise's weight, by how much it asks
TURN_POINTS = 2
REFLECTION_POINTS = 2


def _patches():
    """(points, D, grasped, gripper position, k, what the case is): cloths held by patches."""
    from ..jacobian import geodesic_distances
    from ..scenes import flat_grid, grid_edges

    cases = []
    for n, spacing, grasped, k, what in (
        (5, 0.036, [0, 1, 5, 6], 14.0, "the chapter's 2 x 2 patch at a corner"),
        (6, 0.02, [14, 15, 20, 21], 10.0, "a 2 x 2 patch in the middle of the cloth"),
        (4, 0.05, [0, 1, 2], 5.0, "three nodes of an edge"),
    ):
        rest = flat_grid(n, spacing * (n - 1))
        points = rest + np.random.default_rng(n).normal(scale=0.002, size=rest.shape)
        D = geodesic_distances(rest, grid_edges(n))
        cases.append((points, D, grasped, points[grasped].mean(axis=0), k, what))
    # a cloth folded in half across x, held by two nodes of its near edge's left half: its right
    # half lies over its left, so a node's nearest grasped node through the air is the wrong one
    n, side = 6, 0.2
    rest = flat_grid(n, side)
    folded = rest.copy()
    over = folded[:, 0] > side / 2
    folded[over, 0] = side - folded[over, 0]
    folded[over, 2] = 0.01
    grasped = [0, 2]
    D = geodesic_distances(rest, grid_edges(n))
    cases.append((folded, D, grasped, folded[grasped].mean(axis=0), 8.0, "a cloth folded in half"))
    return cases


@checked("07.1", "turn_column", TURN_POINTS, forbids=("dimrig.jacobian:jacobian",))
def check_turn_column(function):
    """Chapter 7: `function(points, D, grasped, v, k)` -> (P, 3), the column of Eq. 6 for a
    turn about z of the one gripper at v holding the nodes `grasped` (its axes the world's):
    w(i) (e_z x (c(i) - v)), c(i) the grasped node nearest point i along the cloth (Eq. 3),
    w(i) = exp(-k D[i, c(i)]) (Eq. 4)."""
    exercise = "the turn column of a gripper's patch (chapter 7)"
    verdicts = [
        (case, _one_turn(exercise, function, points, D, grasped, v, k))
        for points, D, grasped, v, k, case in _patches()
    ]
    return combine(exercise, verdicts, "every node turns as its nearest grasped node", TURN_POINTS)


def _one_turn(exercise, function, points, D, grasped, v, k):
    from ..jacobian import jacobian
    from ..kinematics import pose_from

    J = jacobian(points, [pose_from(translation=v)], [grasped], D, k)
    expected = J[:, 5].reshape(-1, 3)
    done, result = grade(
        exercise, function, (points, D, np.array(grasped), v, k), expected, "right", "(P, 3)"
    )
    if done is not None:
        return done
    nearest = np.asarray(grasped)[np.argmin(D[:, grasped], axis=1)]
    w = np.exp(-k * D[np.arange(len(points)), nearest])
    z = np.array([0.0, 0.0, 1.0])
    spatial = np.asarray(grasped)[
        np.argmin(np.linalg.norm(points[:, None] - points[grasped][None], axis=2), axis=1)
    ]
    diagnoses = [
        (
            w[:, None] * np.cross(z, points - v),
            "Eq. 6's lever arm is r = c(i) - v, the grasped node nearest the point, not p_i - v",
        ),
        (np.cross(z, points[nearest] - v), "weigh each point's column by its rigidity w (Eq. 4)"),
        (
            np.exp(-k * D[np.arange(len(points)), spatial])[:, None]
            * np.cross(z, points[spatial] - v),
            "the nearest grasped node along the cloth (D, Eq. 3), not through the air",
        ),
        (
            w[:, None] * np.cross(points[nearest] - v, z),
            "e_z x r, not r x e_z: a turn about +z moves a point at +x toward +y",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not w(i) (e_z x (c(i) - v)) for every point"])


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
