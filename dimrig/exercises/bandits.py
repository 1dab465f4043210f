"""Chapter 10: UCB1-Normal (Auer, Cesa-Bianchi and Fischer 2002), its index and its whole
rule, the starved arms first: the bandits that choose k online."""

import numpy as np

from ..tuning import ucb1_normal_index
from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

UCB1_POINTS = 2  # the index: a mean and a confidence term from three running sums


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
