"""Chapter 1: geodesic distances (Section IV.A) and the rigidity of Eqs. 3-4. (Chapter 2's
rotation block and held point are in `jacobian_blocks`.)

Each checker runs the answer on several cases (`_rigidity_cases`, `_geodesic_cases`) and
gives partial credit through `combine`: at most half the points, by the share of cases right.
"""

from types import SimpleNamespace

import numpy as np

from .. import geodesic_distances, rigidity
from .feedback import Feedback, call, combine, diagnose, grade
from .registry import checked

RIGIDITY_POINTS = 1.0  # Eqs. 3-4: a min over the grasped points and an exponential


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
