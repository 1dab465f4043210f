"""The checkers of chapters 1-5 test the idea, not one input: the right answer gets every
point, and a bank of wrong ones (the usual mistakes, named, and some plausible others) fails,
with partial credit for those right on some cases only."""

import numpy as np
import pytest
from test_exercises import S, flipped, transposed

from dimrig import exercises
from dimrig.exercises import jacobian_blocks, obstacles, rigidity, stretching
from dimrig.kinematics import skew

# ---- rigidity, Eqs. 3-4 ----


def per_gripper(distance):
    def answer(D, grasped, k):
        return np.stack([np.exp(-k * distance(D, g)) for g in grasped], axis=1)

    return answer


RIGIDITY_CASES = rigidity._rigidity_cases()  # built here: it calls geodesic_distances


def euclidean_rigidity(D, grasped, k):
    """Straight-line distances between the points (which it finds from the notebook)."""
    points = next(c.points for c in RIGIDITY_CASES if np.array_equal(c.D, D))
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    return np.stack([np.exp(-k * E[:, g].min(axis=1)) for g in grasped], axis=1)


def first_grasped(D, grasped, k):
    w = np.zeros((len(D), len(grasped)))
    for g, indices in enumerate(grasped):
        for i in range(len(D)):
            w[i, g] = np.exp(-k * D[i, indices[0]])
    return w


RIGIDITY_BANK = [
    (per_gripper(lambda D, g: D[:, g].max(axis=1)), "closest one"),
    (first_grasped, "first point each gripper holds"),
    (lambda D, g, k: np.stack([np.exp(k * D[:, i].min(axis=1)) for i in g], axis=1), "exceed 1"),
    (transposed(S.rigidity), "transposed"),
    (euclidean_rigidity, "straight-line distances"),
    (per_gripper(lambda D, g: D[:, g].sum(axis=1)), "w = 1"),  # a sum, not a min
    (lambda D, g, k: S.rigidity(D, g, 1.0), None),  # k ignored
    (lambda D, g, k: np.stack([1 - k * D[:, i].min(axis=1) for i in g], axis=1), None),
]

# ---- rotation block, Eq. 6 ----

ROTATION_BANK = [
    (flipped(S.rotation_block), "sign is flipped"),
    (transposed(S.rotation_block), "transposed"),
    (lambda R, r: np.column_stack([np.cross(R[n], r) for n in range(3)]), "rows of R"),
    (lambda R, r: np.column_stack([np.cross(r, R[:, n]) for n in range(3)]), "sign is flipped"),
    (lambda R, r: np.cross(R, r), "rows of R"),  # rows crossed, and laid out as rows
    (lambda R, r: skew(r) @ R.T, None),
    (lambda R, r: np.zeros((3, 3)), None),
    (lambda R, r: R, None),
]

# ---- stretching correction, Algorithm 1 ----


def stretching_like(fires=lambda excess, lam: excess > lam, length=None, unit=False, share=0.5):
    def answer(points, D, lam):
        correction = np.zeros_like(points)
        for i in range(len(points)):
            for j in range(i + 1, len(points)):
                offset = points[j] - points[i]
                E = np.linalg.norm(offset) if length is None else length(offset)
                excess = E - D[i, j]
                if fires(excess, lam):
                    v = excess * (offset / np.linalg.norm(offset) if unit else offset)
                    correction[i] += share * v
                    correction[j] -= share * v
        return correction

    return answer


def neighbours_only(points, D, lam):
    correction = np.zeros_like(points)
    for i in range(len(points) - 1):
        excess = np.linalg.norm(points[i + 1] - points[i]) - D[i, i + 1]
        if excess > lam:
            v = excess * (points[i + 1] - points[i])
            correction[i] += v / 2
            correction[i + 1] -= v / 2
    return correction


def one_sided(points, D, lam):
    """Only point i is pulled; point j keeps still."""
    correction = np.zeros_like(points)
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            excess = np.linalg.norm(points[j] - points[i]) - D[i, j]
            if excess > lam:
                correction[i] += excess * (points[j] - points[i]) / 2
    return correction


ignoring_lam = stretching_like(fires=lambda excess, lam: excess > 0)
along_x = stretching_like(length=lambda offset: abs(offset[0]))

STRETCHING_BANK = [
    (stretching_like(fires=lambda excess, lam: excess - lam < 0), "misprint"),
    (ignoring_lam, "stretched by less than lambda"),
    (along_x, "along x only"),
    (stretching_like(unit=True), "normalised the direction"),
    (stretching_like(share=1.0), "half of v"),
    (neighbours_only, "neighbouring points"),
    (flipped(S.stretching_correction), "pushes the stretched pair apart"),
    (one_sided, "add up to zero"),
    (transposed(S.stretching_correction), "transposed"),
    (stretching_like(fires=lambda excess, lam: excess > lam, share=0.25), None),
]

# ---- null-space projector, Eq. 11 ----

PROJECTOR_BANK = [
    (lambda J: np.linalg.pinv(J) @ J, "that is J+ J"),
    (lambda J: np.eye(6), "J_p @ N is not zero"),
    (lambda J: np.eye(3), "6 x 6"),
    (lambda J: np.linalg.pinv(J), "6 x 6"),
    (lambda J: np.eye(6) - J.T @ J, None),
    (lambda J: np.eye(6) - np.linalg.pinv(J) @ J + 0.01 * np.triu(np.ones((6, 6)), 1), None),
]

# ---- desired displacement, Section V.A ----


def nearest_points(points, targets):
    return np.argmin(np.linalg.norm(targets[:, None] - points[None], axis=2), axis=1)


def skips_points_with_a_covered_target(points, targets, covered):
    nearest = nearest_points(points, targets)
    distances = np.linalg.norm(targets - points[nearest], axis=1)
    spoiled = set(nearest[distances <= covered])
    desired = np.zeros_like(points)
    for t, i in enumerate(nearest):
        if i not in spoiled:
            desired[i] += targets[t] - points[i]
    return desired


def closest_target_only(points, targets, covered):
    nearest = nearest_points(points, targets)
    desired = np.zeros_like(points)
    for i in range(len(points)):
        mine = [t for t in np.flatnonzero(nearest == i)]
        mine = [t for t in mine if np.linalg.norm(targets[t] - points[i]) > covered]
        if mine:
            t = min(mine, key=lambda t: np.linalg.norm(targets[t] - points[i]))
            desired[i] = targets[t] - points[i]
    return desired


def averaged(points, targets, covered):
    desired = S.coverage_desired(points, targets, covered)
    nearest = nearest_points(points, targets)
    distances = np.linalg.norm(targets - points[nearest], axis=1)
    counts = np.bincount(nearest[distances > covered], minlength=len(points))
    return desired / np.maximum(counts, 1)[:, None]


def own_nearest_target(points, targets, covered):
    distances = np.linalg.norm(points[:, None] - targets[None], axis=2)
    return targets[np.argmin(distances, axis=1)] - points


COVERAGE_BANK = [
    (flipped(S.coverage_desired), "from the targets to the rope"),
    (lambda p, t, c: S.coverage_desired(p, t, 0.0), "covered target"),
    (closest_target_only, "only the closest target"),
    (skips_points_with_a_covered_target, "skip the covered target, not the point"),
    (averaged, "averaged"),
    (own_nearest_target, "its own nearest target"),
    (lambda p, t, c: S.coverage_desired(p, t, c)[::-1], None),
]

BANKS = [
    (exercises.check_rigidity, S.rigidity, rigidity.RIGIDITY_POINTS, RIGIDITY_BANK),
    (
        exercises.check_rotation_block,
        S.rotation_block,
        jacobian_blocks.ROTATION_BLOCK_POINTS,
        ROTATION_BANK,
    ),
    (
        exercises.check_stretching_correction,
        S.stretching_correction,
        stretching.STRETCHING_POINTS,
        STRETCHING_BANK,
    ),
    (
        exercises.check_null_space_projector,
        S.null_space_projector,
        obstacles.PROJECTOR_POINTS,
        PROJECTOR_BANK,
    ),
    (
        exercises.check_coverage_desired,
        S.coverage_desired,
        obstacles.COVERAGE_POINTS,
        COVERAGE_BANK,
    ),
]
IDS = [bank[0].__name__ for bank in BANKS]


@pytest.mark.parametrize("check, solution, points, bank", BANKS, ids=IDS)
def test_the_right_answer_gets_every_point(check, solution, points, bank):
    verdict = check(solution)
    assert verdict.passed and verdict.points == verdict.max_points == points, verdict


@pytest.mark.parametrize("check, solution, points, bank", BANKS, ids=IDS)
def test_every_wrong_answer_in_the_bank_fails_and_the_known_ones_are_named(
    check, solution, points, bank
):
    assert len(bank) >= 5
    for wrong, says in bank:
        verdict = check(wrong)
        assert not verdict.passed and verdict.max_points == points, verdict
        assert verdict.points <= verdict.max_points / 2, verdict  # never more than half
        assert "cases right" in str(verdict), verdict
        assert "[[" not in str(verdict), verdict  # no whole expected array
        if says is not None:
            assert says in str(verdict), f"{check.__name__} on {wrong}: {verdict}"


def test_partial_credit_counts_the_cases_right():
    verdict = exercises.check_stretching_correction(ignoring_lam)
    # right where no pair is stretched by less than lambda: the rope and the squeezed cloud;
    # the squeezed cloud, where nothing is to be corrected, carries no points: 1 of 2 scored
    assert verdict.points == pytest.approx(stretching.STRETCHING_POINTS / 2 / 2), verdict
    assert "2 of 3 cases right; a random 3D cloud" in str(verdict)


@pytest.mark.parametrize(
    "wrong, solution, case",
    [
        (ignoring_lam, S.stretching_correction, stretching._cases()[0][1:]),
        (along_x, S.stretching_correction, stretching._cases()[0][1:]),
        (
            skips_points_with_a_covered_target,
            S.coverage_desired,
            obstacles._coverage_cases()[0][1:],
        ),
    ],
    ids=["stretching ignoring lambda", "stretching along x", "coverage skipping a point"],
)
def test_answers_right_on_the_old_single_case_now_fail(wrong, solution, case):
    assert np.allclose(wrong(*case), solution(*case))  # the one case the checker used to try
    check = (
        exercises.check_coverage_desired
        if solution is S.coverage_desired
        else exercises.check_stretching_correction
    )
    verdict = check(wrong)
    assert not verdict.passed and 0 < verdict.points < verdict.max_points, verdict


def test_the_cases_hold_what_they_are_said_to():
    cloud = rigidity._rigidity_cases()[1]
    assert sorted(len(g) for g in cloud.grasped) == [1, 2, 3] and cloud.k > 0
    E = np.linalg.norm(cloud.points[:, None] - cloud.points[None], axis=2)
    assert not np.allclose(E, cloud.D)  # geodesic, not straight-line
    _, points, D, lam = stretching._cases()[1]
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    i, j = np.triu_indices(len(points), k=1)
    excess = (E - D)[i, j]
    assert np.any(excess > lam) and np.any((excess > 0) & (excess <= lam))
    assert np.any((excess > lam) & (j > i + 1))  # a stretched pair that are not neighbours
    _, points, D, lam = stretching._cases()[2]
    assert not np.any(S.stretching_correction(points, D, lam))
    for _, points, targets, covered in obstacles._coverage_cases():
        assert np.all(np.isfinite(S.coverage_desired(points, targets, covered)))
    _, points, targets, covered = obstacles._coverage_cases()[3]
    nearest = nearest_points(points, targets)
    distances = np.linalg.norm(targets - points[nearest], axis=1)
    shared = set(nearest[distances <= covered]) & set(nearest[distances > covered])
    assert shared  # a point with both a covered and an uncovered target
