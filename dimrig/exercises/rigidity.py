"""Chapters 1 and 2: geodesic distances (Section IV.A), the rigidity of Eqs. 3-4, the rotation
block of Eq. 6 and the velocity of a point held rigidly (Eq. 5).

Each checker runs the answer on several cases (`_rigidity_cases`, `_rotation_cases`) and
gives partial credit through `combine`: at most half the points, by the share of cases right.
"""

from types import SimpleNamespace

import numpy as np

from .. import geodesic_distances, rigidity
from ..kinematics import pose_from
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

RIGIDITY_POINTS = 1.0  # Eqs. 3-4: a min over the grasped points and an exponential
ROTATION_BLOCK_POINTS = 1.0  # Eq. 6: three cross products


def _rigidity_cases():
    """The cases an answer to Eqs. 3-4 is tried on: description, rest points, D, grasped, k."""
    rope = np.c_[np.linspace(0, 1, 11), np.zeros(11), np.zeros(11)]
    rng = np.random.default_rng(2013)
    cloud = rng.uniform(-0.5, 0.5, size=(15, 3))
    chain = np.c_[np.arange(14), np.arange(1, 15)]  # a tangled rope: D runs along it
    picked = rng.permutation(15)
    sizes = [1, 2, 3]
    starts = np.cumsum([0, *sizes])
    cloud_grasped = [np.sort(picked[a : a + n]) for a, n in zip(starts, sizes, strict=False)]
    cases = [
        ("the straight rope, two grippers", rope, None, [np.array([0, 1]), np.array([10])], 3.0),
        (
            "a random 3D cloud, three grippers",
            cloud,
            chain,
            cloud_grasped,
            float(rng.uniform(1.0, 6.0)),
        ),
        ("k = 0", cloud, chain, cloud_grasped, 0.0),
        ("a gripper holding every point", rope, None, [np.arange(11), np.array([4])], 2.0),
    ]
    return [
        SimpleNamespace(
            description=description,
            points=points,
            D=geodesic_distances(points, edges),
            grasped=grasped,
            k=k,
        )
        for description, points, edges, grasped, k in cases
    ]


def _rigidity_case(exercise, function, case):
    D, grasped, k = case.D, case.grasped, case.k
    expected = rigidity(D, grasped, k)
    done, result = grade(
        exercise,
        function,
        (D, grasped, k),
        expected,
        "right",
        "one row per point, one column per gripper",
    )
    if done is not None:
        return done

    def per_gripper(distance):
        return np.stack([np.exp(-k * distance(g)) for g in grasped], axis=1)

    euclidean = np.linalg.norm(case.points[:, None] - case.points[None], axis=2)
    diagnoses = [
        (
            per_gripper(lambda g: D[:, g].max(axis=1)),
            "you used the farthest grasped point; Eq. 3 takes the closest one (argmin)",
        ),
        (
            per_gripper(lambda g: D[:, g[0]]),
            "you used the first point each gripper holds; Eq. 3 takes the grasped point "
            "closest to point i, whichever it is",
        ),
        (
            np.stack([np.exp(k * D[:, g].min(axis=1)) for g in grasped], axis=1),
            "some w exceed 1: the exponent must be negative (rigidity falls with distance)",
        ),
        (
            per_gripper(lambda g: euclidean[:, g].min(axis=1)),
            "you measured straight-line distances between the points; Eq. 3 uses D, the "
            "geodesic distance along the object",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    if np.any(result > 1 + 1e-9):
        return Feedback(
            exercise, False, ["some w exceed 1: rigidity is at most 1, on the grasped points"]
        )
    held = [(c, g) for g, indices in enumerate(grasped) for c in indices]
    if not all(np.isclose(result[c, g], 1.0, atol=1e-9) for c, g in held):
        return Feedback(
            exercise, False, ["grasped points must have w = 1 (they move rigidly with the gripper)"]
        )
    worst = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
    point, gripper = (int(n) for n in worst)
    return Feedback(
        exercise,
        False,
        [
            f"w[{point}, {gripper}] is off by {abs(result[worst] - expected[worst]):.3g}: point "
            f"{point} is {D[point, grasped[gripper]].min():.2f} m (along D) from the nearest "
            f"point gripper {gripper} holds"
        ],
    )


@checked(
    "01.1",
    "rigidity",
    RIGIDITY_POINTS,
    forbids=(
        "dimrig.jacobian:rigidity",
        "dimrig.jacobian:rigidity_unchecked",
        "dimrig.jacobian:jacobian",
        "dimrig.jacobian:jacobian_unchecked",
    ),
)
def check_rigidity(function):
    """Chapter 1/2: `function(D, grasped, k)` -> (P, G) rigidities, Eqs. 3-4."""
    exercise = "rigidity (Eqs. 3-4)"
    cases = _rigidity_cases()
    verdicts = [(case.description, _rigidity_case(exercise, function, case)) for case in cases]
    return combine(
        exercise,
        verdicts,
        "w = exp(-k d) to the nearest grasped point, for every point and gripper",
        RIGIDITY_POINTS,
        unscored=[case.description for case in cases if case.k == 0],  # every w is 1 there
    )


def _rotation_cases():
    """The cases an answer to Eq. 6 is tried on: description, R, r."""
    rng = np.random.default_rng(7)
    rotations = [pose_from(rng.normal(size=3))[:3, :3] for _ in range(4)]
    cases = [
        (f"random rotation {n + 1} and lever arm", R, rng.normal(size=3) * rng.uniform(0.1, 2))
        for n, R in enumerate(rotations[:3])
    ]
    cases.append(("a lever arm along the z axis", rotations[3], np.array([0.0, 0.0, 0.4])))
    cases.append(("R = I, a lever arm along x", np.eye(3), np.array([0.25, 0.0, 0.0])))
    return cases


def _rotation_case(exercise, function, R, r):
    expected = np.column_stack([np.cross(R[:, n], r) for n in range(3)])
    result, failure = call(exercise, function, (R, r))
    if failure is not None:
        return failure
    if result.shape != (3, 3):
        return Feedback(exercise, False, [f"the block must be 3 x 3, got shape {result.shape}"])
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, ["right"])
    diagnoses = [
        (-expected, "the sign is flipped: mind the order of the cross product (a x b = -b x a)"),
        (expected.T, "the block is transposed: each cross product is a column, not a row"),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]),
            "you crossed the rows of R; Eq. 6 uses its columns R[:, n], the gripper's axes",
        ),
        (
            np.column_stack([np.cross(R[n], r) for n in range(3)]).T,
            "you crossed the rows of R and laid the products out as rows; Eq. 6 uses the "
            "columns R[:, n], one product per column",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    worst = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
    row, column = (int(n) for n in worst)
    return Feedback(
        exercise,
        False,
        [
            f"element [{row}, {column}] is off by {abs(result[worst] - expected[worst]):.3g}: "
            f"column {column} is the cross product of the gripper's axis {column} with r"
        ],
    )


@checked(
    "02.1",
    "rotation_block",
    ROTATION_BLOCK_POINTS,
    forbids=(
        "dimrig.jacobian:jacobian",
        "dimrig.jacobian:jacobian_unchecked",
        "dimrig.jacobian:point_jacobian",
        "dimrig.jacobian:point_jacobian_unchecked",
        "dimrig.reference:point_jacobian",
    ),
)
def check_rotation_block(function):
    """Chapter 2: `function(R, r)` -> the 3 x 3 block of Eq. 6, columns R[:, n] x r."""
    exercise = "rotation block (Eq. 6)"
    verdicts = [
        (description, _rotation_case(exercise, function, R, r))
        for description, R, r in _rotation_cases()
    ]
    return combine(
        exercise, verdicts, "column n is R[:, n] x r, as Eq. 6 writes", ROTATION_BLOCK_POINTS
    )


POINT_VELOCITY_POINTS = 1.0  # Eq. 5's rigid motion: a translation plus a turn about the gripper


def _velocity_cases():
    """The cases an answer is tried on: description, gripper pose, point, twist."""
    rng = np.random.default_rng(5)
    cases = [
        (
            f"random pose, point and twist {n + 1}",
            pose_from(rng.normal(size=3), rng.uniform(-0.5, 0.5, size=3)),
            rng.uniform(-0.5, 0.5, size=3),
            rng.normal(size=6),
        )
        for n in range(3)
    ]
    cases.append(
        (
            "a turn about z, the gripper at x = 0.2",
            pose_from([0, 0, 0.7], [0.2, 0, 0]),
            np.array([0.2, 0.3, 0.0]),
            np.array([0, 0, 0, 0, 0, 1.0]),
        )
    )
    cases.append(
        (
            "a pure translation",
            pose_from([0.4, 0.1, -0.3], [0.1, 0.1, 0.1]),
            np.array([0.3, -0.2, 0.1]),
            np.array([0.01, -0.02, 0.03, 0, 0, 0]),
        )
    )
    return cases


def _velocity_case(exercise, function, T, point, twist):
    R, t, v, w = T[:3, :3], T[:3, 3], twist[:3], twist[3:]
    expected = v + np.cross(R @ w, point - t)
    done, result = grade(exercise, function, (T, point, twist), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (
            v + np.cross(point - t, R @ w),
            "the turn's part has its sign flipped: it is (R w) x (p - t), the angular velocity "
            "crossed with the lever arm, in that order",
        ),
        (
            v + np.cross(w, point - t),
            "w is the angular velocity about the gripper's own axes: turn it into the world "
            "frame first (R w)",
        ),
        (
            v + np.cross(R @ w, point),
            "the lever arm runs from the gripper's origin t to the point: p - t, not p",
        ),
        (
            w + np.cross(R @ v, point - t),
            "the twist's halves are swapped: its first three numbers are the translation v, "
            "its last three the angular velocity w",
        ),
        (v, "the gripper turns too: add (R w) x (p - t) to v"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, ["that is not v + (R w) x (p - t), the velocity of a point held rigidly"]
    )


@checked(
    "02.5",
    "point_velocity",
    POINT_VELOCITY_POINTS,
    forbids=(
        "dimrig.jacobian:jacobian",
        "dimrig.jacobian:jacobian_unchecked",
        "dimrig.jacobian:point_jacobian",
        "dimrig.jacobian:point_jacobian_unchecked",
        "dimrig.reference:point_jacobian",
    ),
)
def check_point_velocity(function):
    """Chapter 2: `function(gripper_pose, point, twist)` -> (3,), the velocity of a point
    fixed to the gripper under the twist (v, w): v + (R w) x (p - t), Eq. 5 with w = 1."""
    exercise = "the velocity of a point held rigidly (Eq. 5)"
    verdicts = [
        (description, _velocity_case(exercise, function, T, point, twist))
        for description, T, point, twist in _velocity_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "v + (R w) x (p - t): the gripper's translation plus its turn about its own origin",
        POINT_VELOCITY_POINTS,
        unscored=["a pure translation"],  # leaving the turn out is right there
    )


GEODESIC_POINTS = 1.0  # Section IV.A: shortest paths along the object's edges


def _geodesic_cases():
    """(description, rest points, edges): ropes bent so that the geodesic is not the straight
    line, a cloth grid, and a straight rope, where the two agree."""
    bent = np.array([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.2, 0.1, 0], [0.2, 0.2, 0.05]])
    u = np.array([[0, 0.2, 0], [0, 0.1, 0], [0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.2, 0.1, 0]])
    u = np.vstack([u, [[0.2, 0.2, 0]]])
    grid = np.array([[x, y, 0.0] for y in (0, 0.1, 0.2) for x in (0, 0.1, 0.2)])
    grid_edges = [[i, i + 1] for i in range(9) if i % 3 != 2] + [[i, i + 3] for i in range(6)]
    straight = np.c_[np.linspace(0, 0.4, 5), np.zeros(5), np.zeros(5)]

    def chain(count):
        return [[i, i + 1] for i in range(count - 1)]

    return [
        ("a rope bent twice", bent, chain(5)),
        ("a rope bent into a U", u, chain(7)),
        ("a 3 x 3 cloth, edges along the rows and columns", grid, grid_edges),
        ("a straight rope", straight, chain(5)),
    ]


def _geodesic_case(exercise, function, rest, edges):
    expected = geodesic_distances(rest, np.array(edges))
    result, failure = call(exercise, function, (rest, np.array(edges)), expected, finite=False)
    if failure is not None:
        return failure
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, ["right"])
    if not np.all(np.isfinite(result)):
        return Feedback(
            exercise,
            False,
            [
                "some distances are inf: points not joined by an edge are still joined by a "
                "path of edges, each edge running both ways; D is the length of the shortest"
            ],
        )
    hops = _hop_counts(len(rest), edges)
    diagnoses = [
        (
            geodesic_distances(rest),
            "you measured straight-line distances; D is along the object, the shortest path "
            "through its edges",
        ),
        (hops, "you counted the edges on the path; weigh each by its length at rest"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    if not np.allclose(result, result.T, atol=1e-9):
        return Feedback(exercise, False, ["D must be symmetric: the path from i to j is j's to i"])
    if not np.allclose(np.diag(result), 0.0, atol=1e-9):
        return Feedback(exercise, False, ["a point is at distance 0 from itself: D's diagonal"])
    i, j = np.unravel_index(np.argmax(np.abs(result - expected)), expected.shape)
    return Feedback(
        exercise,
        False,
        [f"D[{i}, {j}] is off by {abs(result[i, j] - expected[i, j]):.3g} m"],
    )


def _hop_counts(count, edges):
    """The number of edges on the shortest path between every pair (unit lengths)."""
    hops = np.full((count, count), np.inf)
    np.fill_diagonal(hops, 0.0)
    for a, b in edges:
        hops[a, b] = hops[b, a] = 1.0
    for k in range(count):  # Floyd-Warshall
        hops = np.minimum(hops, hops[:, k : k + 1] + hops[k : k + 1, :])
    return hops


@checked(
    "01.5",
    "geodesic_by_hand",
    GEODESIC_POINTS,
    forbids=("dimrig.jacobian:geodesic_distances",),
)
def check_geodesic_distances(function):
    """Chapter 1: `function(rest_points, edges)` -> (P, P), the geodesic distances D of
    Section IV.A: the shortest path along the (E, 2) edges, each as long as it is at rest."""
    exercise = "geodesic distances (Section IV.A)"
    verdicts = [
        (description, _geodesic_case(exercise, function, rest, edges))
        for description, rest, edges in _geodesic_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "the shortest path along the edges, each weighed by its length at rest",
        GEODESIC_POINTS,
        unscored=["a straight rope"],  # straight-line distances are right there
    )
