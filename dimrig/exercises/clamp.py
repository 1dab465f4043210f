"""Checkers for the step clamp of Algorithm 3 (lines 16-18): as printed, over the whole command
(chapter 5), and in the paper's units, a radian counted as a length (chapter 7). The right
answer is the library's own clamp (`solve.clamp_step`); the diagnoses name the usual ways to
miss it."""

import numpy as np

from ..solve import clamp_step_unchecked
from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

CLAMP_FORBIDS = ("dimrig.solve:clamp_step", "dimrig.solve:clamp_step_unchecked")  # both exercises'

CLAMP_POINTS = 1.0  # Algorithm 3, lines 16-18: one norm over the whole command, one scaling


def _clamp_cases():
    """(description, qdot, alpha): commands over and under the cap, flat and (G, 6)."""
    rng = np.random.default_rng(16)
    over = rng.normal(size=12)
    one_gripper = np.array([0.05, 0.001, 0.0, 0.002, 0.0, 0.01])
    two_grippers = rng.normal(scale=0.01, size=(2, 6))
    return [
        (
            "two grippers' command, three times the cap",
            3 * 0.01 * over / np.linalg.norm(over),
            0.01,
        ),
        ("one gripper, one component far over the cap", one_gripper, 0.01),
        ("a (2, 6) array of twists over the cap", two_grippers, 0.005),
        ("a command under the cap", 0.5 * 0.01 * over / np.linalg.norm(over), 0.01),
    ]


def _clamp_case(exercise, function, qdot, alpha):
    expected = clamp_step_unchecked(qdot, alpha)
    length = np.linalg.norm(qdot)
    done, result = grade(exercise, function, (qdot, alpha), expected, "right", "")
    if done is not None:
        return done
    rows = np.atleast_2d(qdot)
    per_row = np.linalg.norm(rows, axis=1, keepdims=True)
    diagnoses = [
        (
            np.clip(qdot, -alpha, alpha),
            "you capped each component on its own; Algorithm 3 scales the whole command by one "
            "norm, so that its direction is kept",
        ),
        (
            qdot * alpha / length,
            "a command under the cap is left as it is: scale only when |qdot| > alpha",
        ),
        (
            (rows * np.minimum(1.0, alpha / per_row)).reshape(qdot.shape),
            "you capped each gripper's twist on its own; the norm is over the whole command, "
            "all grippers together",
        ),
        (qdot / length, "scale to length alpha, not to length 1: alpha qdot / |qdot|"),
        (alpha * qdot, "divide by |qdot|: alpha qdot / |qdot| has length alpha"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, ["that is not qdot scaled down to length alpha when it is longer"]
    )


@checked(
    "05.5",
    "clamp_by_hand",
    CLAMP_POINTS,
    forbids=CLAMP_FORBIDS,
)
def check_clamp_step(function):
    """Chapter 5: `function(qdot, alpha)` -> the command capped as Algorithm 3 does (lines
    16-18): if |qdot| > alpha then alpha qdot / |qdot|, else qdot, over the whole command."""
    exercise = "the step clamp (Algorithm 3, lines 16-18)"
    verdicts = [
        (description, _clamp_case(exercise, function, qdot, alpha))
        for description, qdot, alpha in _clamp_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "one norm over the whole command, scaled down to alpha only when longer",
        CLAMP_POINTS,
        unscored=["a command under the cap"],  # returning qdot untouched is right there
    )


WEIGHTED_CLAMP_POINTS = 1  # the clamp with a radian counted as a length


def _weighted_clamp_cases():
    """(description, qdot as (G, 6), alpha, radian_length)."""
    rng = np.random.default_rng(7)
    turning = np.array([[0.001, 0.0, 0.0, 0.0, 0.0, 0.4], [0.0, 0.001, 0.0, 0.02, 0.0, 0.0]])
    return [
        ("two grippers, mostly turning, the paper's 5 cm a radian", turning, 0.002, 0.05),
        (
            "random twists over the cap, 5 cm a radian",
            rng.normal(scale=0.01, size=(2, 6)),
            0.004,
            0.05,
        ),
        ("one gripper, a radian counted as 1 m", rng.normal(scale=0.01, size=(1, 6)), 0.003, 1.0),
        ("a command under the cap", 1e-4 * rng.normal(size=(2, 6)), 0.01, 0.05),
    ]


def _weighted_clamp_case(exercise, function, qdot, alpha, radian_length):
    weights = np.r_[np.ones(3), radian_length * np.ones(3)]
    expected = clamp_step_unchecked(qdot, alpha, weights)
    length = np.linalg.norm(qdot * weights)
    done, result = grade(exercise, function, (qdot, alpha, radian_length), expected, "right")
    if done is not None:
        return done
    plain = np.linalg.norm(qdot)
    inverse = np.linalg.norm(qdot * np.r_[np.ones(3), np.ones(3) / radian_length])
    diagnoses = [
        (
            qdot * alpha / plain if plain > alpha else qdot,
            "you took the plain norm; weigh the rotations by radian_length first (a radian "
            "counts as radian_length metres)",
        ),
        (
            qdot * alpha / inverse if inverse > alpha else qdot,
            "multiply the rotations by radian_length, do not divide",
        ),
        (
            (qdot * weights) * alpha / length if length > alpha else qdot * weights,
            "the weights are for the norm alone: scale the command as it is, not the weighted one",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["that is not qdot scaled to a weighted length of alpha"])


@checked(
    "07.6",
    "weighted_clamp",
    WEIGHTED_CLAMP_POINTS,
    forbids=CLAMP_FORBIDS,
)
def check_weighted_clamp(function):
    """Chapter 7: `function(qdot, alpha, radian_length)` -> the (G, 6) command capped as the
    library's clamp does: the norm over translations and radian_length times rotations,
    the whole command scaled when that norm exceeds alpha."""
    exercise = "the step clamp in the paper's units"
    verdicts = [
        (case, _weighted_clamp_case(exercise, function, qdot, alpha, length))
        for case, qdot, alpha, length in _weighted_clamp_cases()
    ]
    return combine(
        exercise,
        verdicts,
        "one weighted norm, a radian worth radian_length metres; the command scaled as it is",
        WEIGHTED_CLAMP_POINTS,
        unscored=["a command under the cap"],  # returning qdot untouched is right there
    )
