"""Checkers tried on several cases: a right answer gets every point, a bank of wrong ones
(including some that were right on the old single case) gets fewer, with a named message."""

import numpy as np
import pytest
from test_exercises import S

from dimrig import exercises

# -- a gripper's approach to an obstacle ----------------------------------------------------


def approach_with(velocity, clamp=True):
    """The gaps, with the step's velocity `velocity(gap, speed, beta)` and the clamp or not."""

    def answer(d0, speed, alpha, beta, steps):
        gaps = [d0]
        for _ in range(steps):
            v = velocity(gaps[-1], speed, beta)
            gaps.append(gaps[-1] + (np.clip(v, -alpha, alpha) if clamp else v))
        return np.array(gaps)

    return answer


APPROACH_WRONG = [
    (approach_with(lambda d, s, b: -s * (1 - 2 * np.exp(-b * d)), clamp=False), "clamp every"),
    (approach_with(lambda d, s, b: -s * (1 - np.exp(-b * d)) + np.exp(-b * d)), "not 1 m"),
    (approach_with(lambda d, s, b: -s + np.exp(-b * d) * s), "not the whole task"),
    (approach_with(lambda d, s, b: -s * (1 - 2 * np.exp(b * d))), "falls with the distance"),
    (approach_with(lambda d, s, b: -s * (1 - np.exp(-b * d)) - np.exp(-b * d) * s), "not the gaps"),
]


# -- a gripper's patch and Eq. 6's turn column ----------------------------------------------


def turn_with(lever="grasp", weigh=True, nearest="along", sign=1.0):
    """The turn column, with one knob per mistake."""

    def answer(points, D, grasped, v, k):
        grasped = np.asarray(grasped)
        if nearest == "along":
            c = grasped[np.argmin(D[:, grasped], axis=1)]
        else:
            c = grasped[
                np.argmin(np.linalg.norm(points[:, None] - points[grasped][None], axis=2), 1)
            ]
        w = np.exp(-k * D[np.arange(len(points)), c]) if weigh else np.ones(len(points))
        r = points[c] - v if lever == "grasp" else points - v
        return sign * w[:, None] * np.cross([0.0, 0.0, 1.0], r)

    return answer


TURN_WRONG = [
    (turn_with(lever="point"), "not p_i - v"),
    (turn_with(weigh=False), "rigidity w"),
    (turn_with(nearest="air"), "not through the air"),
    (turn_with(sign=-1.0), "not r x e_z"),
    (lambda points, D, grasped, v, k: np.zeros((len(points), 3)), "not w(i)"),
]


# -- reflection --------------------------------------------------------------------------------


def reflection(points, plane_point, normal):
    return points - 2 * ((points - plane_point) @ normal)[:, None] * normal


REFLECTION_WRONG = [
    (lambda p, c, n: p - ((p - c) @ n)[:, None] * n, "projection"),
    (lambda p, c, n: p + 2 * ((p - c) @ n)[:, None] * n, "p - 2 d n, not p + 2 d n"),
    (lambda p, c, n: p - 2 * (p @ n)[:, None] * n, "through the origin"),
    (lambda p, c, n: p, "did not move"),
    (lambda p, c, n: reflection(p, c, n).T, "transposed"),
    (lambda p, c, n: p * [-1.0, 1.0, 1.0], "x = 0"),
    (lambda p, c, n: 2 * c - p, "through the point"),
    (lambda p, c, n: reflection(p, c, n) + 0.01, "from its mirror image"),
    (  # the old case's plane, always: right on the old case only
        lambda p, c, n: reflection(p, np.array([0.1, -0.2, 0.8]), np.array([0.6, 0.0, 0.8])),
        "mirror image",
    ),
]


# -- strain ------------------------------------------------------------------------------------


def pairs(points, D):
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    i, j = np.triu_indices(len(points), k=1)
    return E[i, j], D[i, j]


def strain_neighbours_only(points, D):
    n = np.arange(len(points) - 1)
    E = np.linalg.norm(points[1:] - points[:-1], axis=1)
    return np.max((E - D[n, n + 1]) / D[n, n + 1])


def strain_along_x(points, D):
    i, j = np.triu_indices(len(points), k=1)
    return np.max((np.abs(points[i, 0] - points[j, 0]) - D[i, j]) / D[i, j])


def strain_from_zero(points, D):
    largest = 0.0
    for e, d in zip(*pairs(points, D), strict=True):
        largest = max(largest, (e - d) / d)
    return largest


def strain_with_the_diagonal(points, D):
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    return np.max((E - D) / D)  # 0 / 0 on the diagonal: NaN


def strain_every_pair(points, D):
    E = np.linalg.norm(points[:, None] - points[None], axis=2)
    with np.errstate(invalid="ignore"):
        return (E - D) / D


STRAIN_WRONG = [
    (lambda p, D: np.max(np.subtract(*pairs(p, D))), "in metres"),
    (strain_with_the_diagonal, "i == j"),
    (lambda p, D: np.max((lambda e, d: (d - e) / d)(*pairs(p, D))), "compression"),
    (strain_every_pair, "one number"),
    (strain_neighbours_only, "neighbouring"),  # right on the old case
    (strain_along_x, "along x only"),  # right on the old case
    (strain_from_zero, "do not start"),
    (lambda p, D: np.max(np.abs((lambda e, d: (e - d) / d)(*pairs(p, D)))), "absolute"),
    (lambda p, D: 0.3, "0.3 is not the largest"),
]


# -- UCB1-Normal -------------------------------------------------------------------------------


def ucb1(s, q, p, n, log=lambda n: np.log(n - 1), factor=16.0, ddof=1):
    mean = s / p
    return mean + np.sqrt(factor * (q - p * mean**2) / (p - ddof) * log(n) / p)


UCB1_WRONG = [
    (lambda s, q, p, n: s / p, "mean alone"),
    (lambda s, q, p, n: s / p + np.sqrt(2 * np.log(n) / p), "UCB1's bonus"),
    (lambda s, q, p, n: ucb1(s, q, p, n, log=np.log), "ln(n - 1)"),
    (lambda s, q, p, n: ucb1(s, q, p, n, factor=1.0), "factor 16"),
    (lambda s, q, p, n: ucb1(s, q, p, n, ddof=0), "n_j - 1"),
    (lambda s, q, p, n: np.zeros(2), "expected (3,)"),
    (lambda s, q, p, n: ucb1(s, q, p, n) + 0.01, "off by 0.01"),
]


# -- finite difference and chained Jacobian ----------------------------------------------------

COLUMN_WRONG = [
    (lambda a, b, h: (a - b).ravel(), "divide by h"),
    (lambda a, b, h: ((a - b) / h).T.ravel(), "point by point"),
    (lambda a, b, h: ((b - a) / h).ravel(), "sign is flipped"),
    (lambda a, b, h: ((a - b) / (2 * h)).ravel(), "central difference"),
    (lambda a, b, h: (a - b) / h, "has shape"),
    (lambda a, b, h: ((a - b) / 0.004).ravel(), "divided by the nudge"),  # the old h
]

CHAIN_WRONG = [
    (lambda Jo, Ja: Jo[:, :3] @ Ja[:3], "rotation columns"),
    (lambda Jo, Ja: Ja.T @ Jo.T, "transposed"),
    (lambda Jo, Ja: Jo @ Ja * 2, "not the product"),
    (lambda Jo, Ja: Jo[:, 3:] @ Ja[3:], "translation columns"),
    (lambda Jo, Ja: Jo[:, :3] @ Ja[3:] + Jo[:, 3:] @ Ja[:3], "swapped"),
    (lambda Jo, Ja: (Jo @ Ja)[:, :3], "has shape"),
]

BROYDEN_WRONG = [
    (lambda J, dq, dP, a: J - a * np.outer(dP - J @ dq, dq) / (dq @ dq), "sign is flipped"),
    (lambda J, dq, dP, a: J + a * np.outer(dP - J @ dq, dq), "divide by dq^T dq"),
    (lambda J, dq, dP, a: J + a * np.outer(dP - J @ dq, dq) / np.linalg.norm(dq), "not the length"),
    (lambda J, dq, dP, a: J + np.outer(dP - J @ dq, dq) / (dq @ dq), "learning rate is missing"),
    (lambda J, dq, dP, a: J + a * np.outer(dP, dq) / (dq @ dq), "not dP alone"),
    (lambda J, dq, dP, a: a * np.outer(dP - J @ dq, dq) / (dq @ dq), "correction alone"),
    (
        lambda J, dq, dP, a: J + a * np.outer(dP - J @ dq, dq) / (dq @ dq) + 1e-3,
        "should have moved",
    ),
    (lambda J, dq, dP, a: (J + a * np.outer(dP - J @ dq, dq) / (dq @ dq)).T, "has shape"),
]


VELOCITY_WRONG = [
    (lambda T, p, t: t[:3] + np.cross(p - T[:3, 3], T[:3, :3] @ t[3:]), "sign flipped"),
    (lambda T, p, t: t[:3] + np.cross(t[3:], p - T[:3, 3]), "own axes"),
    (lambda T, p, t: t[:3] + np.cross(T[:3, :3] @ t[3:], p), "lever arm runs"),
    (lambda T, p, t: t[3:] + np.cross(T[:3, :3] @ t[:3], p - T[:3, 3]), "halves are swapped"),
    (lambda T, p, t: np.array(t[:3]), "turns too"),
    (lambda T, p, t: t[:3] + np.cross(T[:3, :3].T @ t[3:], p - T[:3, 3]), "not v + (R w)"),
    (lambda T, p, t: np.cross(T[:3, :3] @ t[3:], p - T[:3, 3]), "not v + (R w)"),
]


def clamp_per_gripper(qdot, alpha):
    rows = np.atleast_2d(qdot)
    lengths = np.linalg.norm(rows, axis=1, keepdims=True)
    return (rows * np.minimum(1.0, alpha / lengths)).reshape(np.shape(qdot))


CLAMP_WRONG = [
    (lambda q, a: np.clip(q, -a, a), "on its own"),
    (lambda q, a: q * a / np.linalg.norm(q), "under the cap is left"),
    (clamp_per_gripper, "each gripper's twist"),
    (lambda q, a: q / np.linalg.norm(q), "not to length 1"),
    (lambda q, a: a * q, "divide by |qdot|"),
    (lambda q, a: q * min(1.0, a / np.abs(q).sum()), "scaled down to length alpha"),
]

CENTRAL_WRONG = [
    (lambda plus, minus, h: ((plus - minus) / h).ravel(), "the two nudges are 2h apart"),
    (lambda plus, minus, h: ((minus - plus) / (2 * h)).ravel(), "sign is flipped"),
    (lambda plus, minus, h: ((plus - minus) / (2 * h)).T.ravel(), "point by point"),
    (lambda plus, minus, h: ((plus - minus) / 2).ravel(), "span between"),
    (lambda plus, minus, h: (plus - minus) / (2 * h), "has shape"),
    (lambda plus, minus, h: (plus / h).ravel(), "not the difference"),
]


def straight_line(rest, edges):
    return np.linalg.norm(rest[:, None] - rest[None], axis=2)


def _hops(count, edges):
    unit = np.full((count, count), np.inf)
    np.fill_diagonal(unit, 0.0)
    for i, j in edges:
        unit[i, j] = unit[j, i] = 1.0
    for k in range(count):
        unit = np.minimum(unit, unit[:, [k]] + unit[[k], :])
    return unit


def direct_edges_only(rest, edges):
    D = np.full((len(rest), len(rest)), np.inf)
    np.fill_diagonal(D, 0.0)
    for i, j in edges:
        D[i, j] = D[j, i] = np.linalg.norm(rest[i] - rest[j])
    return D


def one_way(rest, edges):
    return np.triu(S.geodesic_distances(rest, edges))


GEODESIC_WRONG = [
    (straight_line, "straight-line distances"),
    (lambda rest, edges: _hops(len(rest), edges), "counted the edges"),
    (direct_edges_only, "are inf"),
    (one_way, "symmetric"),
    (lambda rest, edges: S.geodesic_distances(rest, edges) + 1e-3, "diagonal"),
    (lambda rest, edges: 2 * S.geodesic_distances(rest, edges), "is off by"),
]


def pairs_where(fires, neighbours=False):
    def answer(points, D, lam):
        found = []
        for i in range(len(points)):
            for j in range(i + 1, len(points)):
                if neighbours and j != i + 1:
                    continue
                if fires(np.linalg.norm(points[j] - points[i]) - D[i, j], lam):
                    found.append((i, j))
        return np.array(found, dtype=int).reshape(-1, 2)

    return answer


PAIRS_WRONG = [
    (lambda p, D, lam: S.stretched_pairs(p, D, lam)[:, ::-1], "smaller index first"),
    (pairs_where(lambda excess, lam: excess - lam < 0), "as printed"),
    (pairs_where(lambda excess, lam: abs(excess) > lam), "squeezed pairs"),
    (pairs_where(lambda excess, lam: excess > lam, neighbours=True), "neighbouring points"),
    (
        lambda p, D, lam: np.r_[
            S.stretched_pairs(p, D, lam), S.stretched_pairs(p, D, lam)[:, ::-1]
        ],
        "each pair once",
    ),
    (pairs_where(lambda excess, lam: excess > 0), "less than lambda are allowed"),
    (lambda p, D, lam: S.stretched_pairs(p, D, lam)[:1], "pairs listed"),
]

DAMPED_WRONG = [
    (lambda J, dx, d: np.linalg.pinv(J) @ dx, "damping is missing"),
    (lambda J, dx, d: J.T @ np.linalg.solve(J @ J.T + d * np.eye(len(J)), dx), "square the"),
    (lambda J, dx, d: J.T @ dx, "J^T alone"),
    (lambda J, dx, d: J.T @ np.linalg.solve(J @ J.T + d**2 * np.eye(len(J)), dx) * 2, "not J^T"),
    (lambda J, dx, d: np.linalg.solve(J @ J.T + d**2 * np.eye(len(J)), dx), "has shape"),
]


def nearest_distances(points, targets, axis):
    return np.linalg.norm(targets[:, None] - points[None], axis=2).min(axis=axis)


RHO_WRONG = [
    (lambda p, t: nearest_distances(p, t, 0).sum(), "summed, over the points"),
    (lambda p, t: nearest_distances(p, t, 1).mean(), "not a mean"),
    (lambda p, t: (nearest_distances(p, t, 1) ** 2).sum(), "not their squares"),
    (lambda p, t: np.linalg.norm(t[:, None] - p[None], axis=2).sum(), "only the nearest"),
    (lambda p, t: nearest_distances(p, t, 1).max(), "rho is off by"),
]


def weighted(qdot, radian_length, factor):
    out = np.array(qdot, dtype=float)
    out[:, 3:] *= factor(radian_length)
    return out


def clamp_by(qdot, alpha, measured, scaled):
    length = np.linalg.norm(measured)
    return scaled * alpha / length if length > alpha else scaled


WEIGHTED_WRONG = [
    (lambda q, a, r: clamp_by(q, a, q, q), "plain norm"),
    (lambda q, a, r: clamp_by(q, a, weighted(q, r, lambda r: 1 / r), q), "do not divide"),
    (
        lambda q, a, r: clamp_by(q, a, weighted(q, r, lambda r: r), weighted(q, r, lambda r: r)),
        "the weights are for the norm alone",
    ),
    (lambda q, a, r: np.clip(q, -a, a), "weighted length"),
    (lambda q, a, r: clamp_by(q, a, weighted(q, r, lambda r: r), q) * 2, "weighted length"),
]


def choice(rule):
    def answer(sums, squares, plays):
        n = plays.sum() + 1
        return rule(sums, squares, plays, n)

    return answer


def most_played_starved(sums, squares, plays, n):
    starved = np.flatnonzero(plays < max(2, np.ceil(8 * np.log(n))))
    if len(starved):
        return int(starved[np.argmax(plays[starved])])
    return int(np.argmax(S.ucb1_normal_index(sums, squares, plays, n)))


CHOICE_WRONG = [
    (choice(lambda s, q, p, n: int(np.argmax(S.ucb1_normal_index(s, q, p, n)))), "played first"),
    (choice(lambda s, q, p, n: int(np.argmax(s / p))), "cases right"),
    (
        choice(lambda s, q, p, n: int(np.argmin(S.ucb1_normal_index(s, q, p, n)))),
        "not the smallest",
    ),
    (choice(most_played_starved), "the least played"),
    (choice(lambda s, q, p, n: int(np.argmax(p))), "cases right"),
    (choice(lambda s, q, p, n: int(np.argmin(p))), "cases right"),  # the least played, always
    (
        choice(
            lambda s, q, p, n: (
                int(np.flatnonzero(p < np.ceil(8 * np.log(n)))[0])
                if np.any(p < np.ceil(8 * np.log(n)))
                else 0
            )
        ),
        "cases right",
    ),
]


def window_fit(chosen=lambda moves, window: moves[-window:], prior=True, wait=True):
    """The windowed least-squares Jacobian, with one knob per mistake."""

    def answer(J0, moves, window):
        if wait and len(moves) < window:
            return J0
        picked = chosen(moves, window)
        dQ = np.stack([dq for dq, _ in picked], axis=1)
        dP = np.stack([dp for _, dp in picked], axis=1)
        fit = (dP - J0 @ dQ) @ np.linalg.pinv(dQ)
        return J0 + fit if prior else dP @ np.linalg.pinv(dQ)

    return answer


WINDOW_WRONG = [
    (window_fit(prior=False), "keep J0"),
    (window_fit(chosen=lambda moves, window: moves), "not every move"),
    (window_fit(chosen=lambda moves, window: moves[:window]), "not the first"),
    (window_fit(wait=False), "J is J0"),
    (lambda J0, moves, window: 2 * J0, "that is not"),
]


def escape_from(pick, unit=True, sign=1):
    def answer(pairs):
        gaps = pairs[:, 0] - pairs[:, 1]
        gap = sign * gaps[pick(np.linalg.norm(gaps, axis=1))]
        return gap / np.linalg.norm(gap) if unit else gap

    return answer


ESCAPE_WRONG = [
    (escape_from(np.argmin, sign=-1), "into the obstacle"),
    (escape_from(np.argmin, unit=False), "normalise"),
    (escape_from(np.argmax), "not the farthest"),
    (escape_from(lambda lengths: 0), "not the first listed"),
    (lambda pairs: pairs[0, 0] / np.linalg.norm(pairs[0, 0]), "that is not"),
]


def mirrored(v_rule, w_rule):
    def answer(twist, n):
        v, w = twist[:3], twist[3:]
        return np.r_[v_rule(v, n), w_rule(w, n)]

    return answer


def reflect_vector(x, n):
    return x - 2 * (x @ n) * n


MIRROR_TWIST_WRONG = [
    (mirrored(reflect_vector, reflect_vector), "sense reverses"),
    (mirrored(reflect_vector, lambda w, n: w), "the turn changes too"),
    (lambda twist, n: -twist, "not a half turn"),
    (mirrored(lambda v, n: -reflect_vector(v, n), reflect_vector), "as a point does"),
    (mirrored(lambda v, n: v, lambda w, n: -w), "that is not"),
]


def cosines_of(inverse=np.linalg.pinv, parts=3, normalise=True, second=lambda d, c: c):
    """Each gripper's cosine between its two parts of Eq. 10, with one knob per mistake."""

    def answer(J, desired, correction):
        task = (inverse(J) @ desired).reshape(-1, 6)[:, :parts]
        fix = (inverse(J) @ second(desired, correction)).reshape(-1, 6)[:, :parts]
        dot = np.sum(task * fix, axis=1)
        if not normalise:
            return dot
        return dot / (np.linalg.norm(task, axis=1) * np.linalg.norm(fix, axis=1))

    return answer


OPPOSITION_WRONG = [
    (cosines_of(inverse=np.transpose), "not the transpose"),
    (cosines_of(parts=6), "translations only"),
    (cosines_of(normalise=False), "both lengths"),
    (cosines_of(second=lambda d, c: d + c), "not the task with their sum"),
    (lambda J, d, c: -cosines_of()(J, d, c), "not the cosines"),
]


BANK = [
    (exercises.check_approach, S.approach, APPROACH_WRONG),
    (exercises.check_turn_column, S.turn_column, TURN_WRONG),
    (exercises.check_reflection, S.reflection, REFLECTION_WRONG),
    (exercises.check_strain, S.strain, STRAIN_WRONG),
    (exercises.check_ucb1_normal_index, S.ucb1_normal_index, UCB1_WRONG),
    (exercises.check_finite_difference_column, S.finite_difference_column, COLUMN_WRONG),
    (exercises.check_chained_jacobian, S.chained_jacobian, CHAIN_WRONG),
    (exercises.check_broyden_update, S.broyden_update, BROYDEN_WRONG),
    (exercises.check_point_velocity, S.point_velocity, VELOCITY_WRONG),
    (exercises.check_clamp_step, S.clamp_step, CLAMP_WRONG),
    (exercises.check_central_difference_column, S.central_difference_column, CENTRAL_WRONG),
    (exercises.check_geodesic_distances, S.geodesic_distances, GEODESIC_WRONG),
    (exercises.check_stretched_pairs, S.stretched_pairs, PAIRS_WRONG),
    (exercises.check_damped_least_squares, S.damped_least_squares, DAMPED_WRONG),
    (exercises.check_winding_rho, S.winding_rho, RHO_WRONG),
    (exercises.check_weighted_clamp, S.weighted_clamp, WEIGHTED_WRONG),
    (exercises.check_ucb1_choice, S.ucb1_choice, CHOICE_WRONG),
    (exercises.check_windowed_least_squares, S.windowed_least_squares, WINDOW_WRONG),
    (exercises.check_escape_direction, S.escape_direction, ESCAPE_WRONG),
    (exercises.check_mirror_twist, S.mirror_twist, MIRROR_TWIST_WRONG),
    (exercises.check_opposition, S.opposition, OPPOSITION_WRONG),
]
IDS = [check.__name__ for check, _, _ in BANK]


@pytest.mark.parametrize("check, right, wrongs", BANK, ids=IDS)
def test_a_right_answer_gets_every_point_and_each_wrong_one_fewer(check, right, wrongs):
    verdict = check(right)
    assert verdict.passed and verdict.points == verdict.max_points, verdict
    assert 1 <= verdict.max_points <= 3
    assert len(wrongs) >= 5
    for wrong, says in wrongs:
        verdict = check(wrong)
        assert not verdict.passed and verdict.points <= verdict.max_points / 2, verdict
        assert says in str(verdict), f"{check.__name__}: expected {says!r} in\n{verdict}"
        assert "cases right" in str(verdict)


PASSED_THE_OLD_CASE = [
    (exercises.check_strain, strain_neighbours_only),
    (exercises.check_strain, strain_along_x),
    (exercises.check_reflection, REFLECTION_WRONG[-1][0]),
    (exercises.check_finite_difference_column, COLUMN_WRONG[-1][0]),
]


@pytest.mark.parametrize("check, wrong", PASSED_THE_OLD_CASE)
def test_answers_right_on_one_input_only_get_partial_credit(check, wrong):
    """Right on the first case (the old single one), wrong on another: some points, not all."""
    verdict = check(wrong)
    assert not verdict.passed and 0 < verdict.points < verdict.max_points, verdict


def test_no_feedback_prints_the_expected_arrays():
    for check, _, wrongs in BANK:
        for wrong, _ in wrongs[:3]:
            text = str(check(wrong))
            assert "[[" not in text and "array(" not in text, text
