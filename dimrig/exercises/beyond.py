"""Chapters 10 to 12, beyond the paper: UCB1-Normal's index and choice, a finite-difference
column of the Jacobian (forward and central), the Jacobian chained through an arm and the
damped least-squares step."""

import numpy as np

from ..tuning import ucb1_normal_index
from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

# each exercise's weight, by how much it asks
UCB1_POINTS = 2
COLUMN_POINTS = 1
CHAIN_POINTS = 1


def _arms():
    """UCB1-Normal's cases: (sums, squares, plays, n, what the case is), from rewards drawn
    at random, so that every arm's sample variance is that of real rewards."""
    cases = [
        (
            np.array([2.0, 1.0, -0.5]),
            np.array([2.5, 0.9, 0.4]),
            np.array([4, 2, 3]),
            9,
            "three arms, 9 rounds",
        )
    ]
    rng = np.random.default_rng(10)
    for arms, most, what in (
        (4, 4, "a few plays each"),
        (5, 400, "hundreds of plays"),
        (3, 2, "two plays each"),
    ):
        plays = rng.integers(2, most + 1, size=arms) if most > 2 else np.full(arms, 2)
        rewards = [rng.normal(rng.uniform(-1, 1), rng.uniform(0.2, 1.5), size=k) for k in plays]
        sums = np.array([r.sum() for r in rewards])
        squares = np.array([(r**2).sum() for r in rewards])
        n = int(plays.sum())
        cases.append((sums, squares, plays, n, f"{arms} arms, {what}, n = {n}"))
    return cases


@checked(
    "10.1",
    "ucb1_index",
    UCB1_POINTS,
    forbids=("dimrig.tuning:ucb1_normal_index",),
)
def check_ucb1_normal_index(function):
    """Chapter 10: `function(sums, squares, plays, n)` -> UCB1-Normal's index of each arm
    (`dimrig.tuning.ucb1_normal_index`), on several bandits, with few and many rounds."""
    exercise = "the UCB1-Normal index (chapter 10)"
    verdicts = [
        (case, _one_index(exercise, function, sums, squares, plays, n))
        for sums, squares, plays, n, case in _arms()
    ]
    return combine(
        exercise, verdicts, "the mean plus a bonus that shrinks as an arm is played", UCB1_POINTS
    )


def _one_index(exercise, function, sums, squares, plays, n):
    expected = ucb1_normal_index(sums, squares, plays, n)
    done, result = grade(
        exercise, function, (sums, squares, plays, n), expected, "right", "one per arm"
    )
    if done is not None:
        return done
    mean = sums / plays
    variance = (squares - plays * mean**2) / (plays - 1)
    diagnoses = [
        (mean + np.sqrt(16 * variance * np.log(n) / plays), "ln(n - 1), not ln(n)"),
        (mean + np.sqrt(variance * np.log(n - 1) / plays), "the factor 16 is missing"),
        (
            mean + np.sqrt(16 * (squares - plays * mean**2) / plays * np.log(n - 1) / plays),
            "the sample variance divides by n_j - 1, not n_j",
        ),
        (mean, "the mean alone never explores: add the bonus"),
        (
            mean + np.sqrt(2 * np.log(n) / plays),
            "that is UCB1's bonus, for rewards in [0, 1]; UCB1-Normal scales it by the spread",
        ),
        (
            mean + 16 * variance * np.log(n - 1) / plays,
            "the bonus is a square root: it shrinks like 1 / sqrt(n_j)",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    worst = int(np.argmax(np.abs(result - expected)))
    return Feedback(
        exercise,
        False,
        [
            f"arm {worst}'s index is off by {abs(result[worst] - expected[worst]):.3g}: check "
            "its mean reward and the bonus term, with the spread of its rewards"
        ],
    )


def _states():
    """The finite difference's cases: (after_nudge, after_still, h, what the case is)."""
    rng = np.random.default_rng(11)
    still = rng.normal(size=(4, 3))
    cases = [(still + rng.normal(scale=0.002, size=(4, 3)), still, 0.004, "4 points, h = 4 mm")]
    rng = np.random.default_rng(111)
    for count in (3, 7, 10):
        h = float(rng.uniform(1e-4, 1e-2))
        still = rng.normal(size=(count, 3))
        nudged = still + rng.normal(scale=h, size=(count, 3))
        cases.append((nudged, still, h, f"{count} points, h = {h:.2g}"))
    return cases


@checked("11.1", "finite_difference_column", COLUMN_POINTS)
def check_finite_difference_column(function):
    """Chapter 11: `function(after_nudge, after_still, h)` -> column j of the (3P, 6G)
    finite-difference Jacobian: the points after a command of h along degree of freedom j,
    less the points after a command of nothing, over h, laid out point by point; on several
    states and nudges."""
    exercise = "a finite-difference column (chapter 11)"
    verdicts = [
        (case, _one_column(exercise, function, nudged, still, h))
        for nudged, still, h, case in _states()
    ]
    return combine(
        exercise, verdicts, "(p(h e_j) - p(0)) / h, rows 3i..3i+2 for point i", COLUMN_POINTS
    )


def _one_column(exercise, function, nudged, still, h):
    expected = ((nudged - still) / h).ravel()
    done, result = grade(exercise, function, (nudged, still, h), expected, "right", "3P rows")
    if done is not None:
        return done
    diagnoses = [
        ((nudged - still).ravel(), "divide by h: the column is a rate, metres per metre"),
        (
            ((nudged - still) / h).T.ravel(),
            "the layout is point by point, x y z of point 0 first (rows 3i..3i+2 are point i): "
            "ravel the (P, 3) array as it is, not its transpose",
        ),
        ((still - nudged).ravel() / h, "the sign is flipped: nudged minus still"),
        (
            ((nudged - still) / (2 * h)).ravel(),
            "divide by h, the one nudge there was: 2h is for a central difference, which "
            "nudges both ways",
        ),
        ((nudged - still).ravel() * h, "divide by h, do not multiply"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        ["that is not the points' change between the two states divided by the nudge h"],
    )


def _jacobians():
    """The chained Jacobian's cases: (J_object, J_arm, what the case is)."""
    rng = np.random.default_rng(12)
    cases = [(rng.normal(size=(12, 6)), rng.normal(size=(6, 7)), "4 points, 7 joints")]
    rng = np.random.default_rng(121)
    for points, joints in ((2, 3), (6, 5), (3, 6)):
        J_object = rng.normal(size=(3 * points, 6))
        J_arm = rng.normal(size=(6, joints))
        cases.append((J_object, J_arm, f"{points} points, {joints} joints"))
    return cases


@checked("12.1", "chained_jacobian", CHAIN_POINTS)
def check_chained_jacobian(function):
    """Chapter 12: `function(J_object, J_arm)` -> the (3P, n) map from joint velocities to the
    points' motion: the object's (3P, 6) Jacobian times the arm's (6, n); on several objects
    and arms."""
    exercise = "the chained Jacobian (chapter 12)"
    verdicts = [
        (case, _one_chain(exercise, function, J_object, J_arm))
        for J_object, J_arm, case in _jacobians()
    ]
    return combine(
        exercise,
        verdicts,
        "points per joint = points per twist x twist per joint",
        CHAIN_POINTS,
    )


def _one_chain(exercise, function, J_object, J_arm):
    expected = J_object @ J_arm
    done, result = grade(exercise, function, (J_object, J_arm), expected, "right", "(3P, n)")
    if done is not None:
        return done
    diagnoses = [
        (
            J_object[:, :3] @ J_arm[:3],
            "the rotation columns count too: each joint also turns the gripper, and turning "
            "the gripper moves the points (rows 3-5 of the arm's Jacobian)",
        ),
        (
            J_object[:, 3:] @ J_arm[3:],
            "the translation columns count too: each joint also moves the gripper along "
            "(rows 0-2 of the arm's Jacobian)",
        ),
        (
            J_object[:, :3] @ J_arm[3:] + J_object[:, 3:] @ J_arm[:3],
            "the two halves of the twist are swapped: both Jacobians put translation first, "
            "then rotation",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise,
        False,
        [
            "that is not the product of the two Jacobians in the order that maps joint "
            "velocities to the points' motion"
        ],
    )


CENTRAL_POINTS = 1.0  # two nudges, one difference, over the span between them


def _central_states():
    """(after_plus, after_minus, h, what the case is): the points after +h and -h."""
    rng = np.random.default_rng(13)
    cases = []
    for count in (4, 3, 9):
        h = float(rng.uniform(1e-4, 1e-2))
        still = rng.normal(size=(count, 3))
        rate = rng.normal(size=(count, 3))
        bend = rng.normal(scale=0.1, size=(count, 3))
        plus, minus = still + h * rate + h**2 * bend, still - h * rate + h**2 * bend
        cases.append((plus, minus, h, f"{count} points, h = {h:.2g}"))
    return cases


@checked("11.5", "central_difference_column", CENTRAL_POINTS)
def check_central_difference_column(function):
    """Chapter 11: `function(after_plus, after_minus, h)` -> column j of the finite-difference
    Jacobian by the central difference: (p(h e_j) - p(-h e_j)) / 2h, laid out point by point."""
    exercise = "a central-difference column (chapter 11)"
    verdicts = [
        (case, _one_central(exercise, function, plus, minus, h))
        for plus, minus, h, case in _central_states()
    ]
    return combine(
        exercise,
        verdicts,
        "(p(h e_j) - p(-h e_j)) / 2h, rows 3i..3i+2 for point i",
        CENTRAL_POINTS,
    )


def _one_central(exercise, function, plus, minus, h):
    expected = ((plus - minus) / (2 * h)).ravel()
    done, result = grade(exercise, function, (plus, minus, h), expected, "right", "3P rows")
    if done is not None:
        return done
    diagnoses = [
        (
            ((plus - minus) / h).ravel(),
            "divide by 2h: the two nudges are 2h apart",
        ),
        (((minus - plus) / (2 * h)).ravel(), "the sign is flipped: the +h points less the -h"),
        (
            ((plus - minus) / (2 * h)).T.ravel(),
            "the layout is point by point, x y z of point 0 first (rows 3i..3i+2 are point i): "
            "ravel the (P, 3) array as it is, not its transpose",
        ),
        (((plus - minus) / 2).ravel(), "divide by 2h, the span between the two nudges"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, ["that is not the difference of the two states over the 2h between them"]
    )


DAMPED_POINTS = 1.0  # the damped least-squares step: one regularised solve


def _damped_cases():
    """(J, dx, damping, what the case is): wide, tall and near-singular Jacobians."""
    rng = np.random.default_rng(120)
    wide = rng.normal(size=(6, 7))
    tall = rng.normal(size=(12, 6))
    singular = rng.normal(size=(6, 7))
    singular[5] = singular[4] + 1e-9  # two rows the same: a singular J J^T
    return [
        (wide, rng.normal(size=6), 0.1, "a 6 x 7 arm"),
        (tall, rng.normal(size=12), 0.3, "a 12 x 6 object Jacobian"),
        (singular, rng.normal(size=6), 0.05, "an arm at a singularity"),
    ]


@checked("12.5", "damped_least_squares", DAMPED_POINTS)
def check_damped_least_squares(function):
    """Chapter 12: `function(J, dx, damping)` -> the joint step J^T (J J^T + damping^2 I)^-1
    dx, the damped least-squares solution of J dq = dx (the same as (J^T J + damping^2 I)^-1
    J^T dx)."""
    exercise = "the damped least-squares step (chapter 12)"
    verdicts = [
        (case, _one_damped(exercise, function, J, dx, damping))
        for J, dx, damping, case in _damped_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "J^T (J J^T + damping^2 I)^-1 dx: small steps even where J is singular",
        DAMPED_POINTS,
    )


def _one_damped(exercise, function, J, dx, damping):
    rows = len(J)
    expected = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(rows), dx)
    done, result = grade(exercise, function, (J, dx, damping), expected, "right", "one per joint")
    if done is not None:
        return done
    diagnoses = [
        (np.linalg.pinv(J) @ dx, "the damping is missing: that is the plain pseudo-inverse"),
        (
            J.T @ np.linalg.solve(J @ J.T + damping * np.eye(rows), dx),
            "square the damping: J J^T + damping^2 I",
        ),
        (J.T @ dx, "solve (J J^T + damping^2 I) y = dx first, then J^T y: J^T alone is not it"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not J^T (J J^T + damping^2 I)^-1 dx"])


CHOICE_POINTS = 1  # UCB1-Normal's whole rule: the starved arms first, then the index


def _choice_cases():
    """(sums, squares, plays, what the case is): rounds early and late in a bandit's life,
    the rewards of each arm exactly its mean and spread. Where every arm is played enough,
    the arm of the largest index, of the largest mean, the least played and arm 0 are four
    different arms; where one is starved, its index is the lowest."""
    cases = []
    for plays, means, what in (
        ([40, 30, 40], [0.5, 0.0, 0.3], "one arm starved at round 111, its index the lowest"),
        ([400, 100, 60, 400], [0.6, 0.55, 0.2, 0.3], "every arm played enough, round 961"),
        ([5, 3, 3], [0.5, 0.1, 0.2], "early: two arms starved as much"),
        ([3, 9, 2, 9], [0.1, 0.5, 0.2, 0.4], "early: every arm starved, one less than the others"),
    ):
        plays, means = np.array(plays, dtype=float), np.array(means)
        spread = 0.3  # the rewards' standard deviation (n - 1 in the denominator)
        sums = means * plays
        squares = plays * means**2 + (plays - 1) * spread**2
        cases.append((sums, squares, plays, what))
    return cases


@checked(
    "10.5",
    "ucb1_choice",
    CHOICE_POINTS,
    forbids=(
        "dimrig.tuning:ucb1_normal_index",
        "dimrig.tuning:UCB1Normal._choose",
    ),
)
def check_ucb1_choice(function):
    """Chapter 10: `function(sums, squares, plays)` -> the arm UCB1-Normal plays this round
    (n = plays.sum() + 1): an arm played fewer than max(2, ceil(8 ln n)) times first (the
    least played, the first of a tie), else the largest index."""
    exercise = "UCB1-Normal's choice (chapter 10)"
    verdicts = [
        (case, _one_choice(exercise, function, sums, squares, plays))
        for sums, squares, plays, case in _choice_cases()
    ]
    return combine(exercise, verdicts, "starved arms first, then the largest index", CHOICE_POINTS)


def _one_choice(exercise, function, sums, squares, plays):
    n = plays.sum() + 1
    starved = np.flatnonzero(plays < max(2, np.ceil(8 * np.log(n))))
    with np.errstate(divide="ignore", invalid="ignore"):
        index = ucb1_normal_index(sums, squares, plays, n)
    best = int(np.argmax(index))
    expected = np.array(starved[np.argmin(plays[starved])] if len(starved) else best)
    done, result = grade(exercise, function, (sums, squares, plays), expected, "right")
    if done is not None:
        return done
    diagnoses = []
    if len(starved):
        diagnoses += [
            (
                np.array(starved[0]),
                "of the arms played too few times, play the least played (the first of a tie)",
            ),
            (
                np.array(best),
                "an arm played fewer than ceil(8 ln n) times is played first, whatever its index",
            ),
        ]
    diagnoses += [
        (np.array(int(np.argmax(sums / plays))), "the mean alone never explores: add the bonus"),
        (np.array(int(np.argmin(index))), "play the largest index, not the smallest"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, [f"arm {int(result)} is not the one UCB1-Normal plays"])
