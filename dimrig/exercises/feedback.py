"""The feedback harness: a verdict that reads as advice, and the helpers every checker uses
to call the reader's function, refuse a wrong shape, and name a recognised mistake."""

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree


@dataclass
class Feedback:
    """The verdict on one exercise: `passed`, and what the checker saw.

    >>> print(Feedback("an exercise", False, ["the sign is flipped"]))
    an exercise: not yet
      - the sign is flipped
    >>> bool(Feedback("an exercise", True))
    True
    """

    exercise: str
    passed: bool
    messages: list = field(default_factory=list)

    def __str__(self):
        head = f"{self.exercise}: {'correct' if self.passed else 'not yet'}"
        return "\n".join([head] + [f"  - {message}" for message in self.messages])

    __repr__ = __str__

    def __bool__(self):
        return self.passed


def call(exercise, function, args, like=None, hint=""):
    """The reader's result as a float array, or the Feedback that explains why there is none.

    With `like` (the expected answer), a result of another shape is refused too, and one of
    the transposed shape is called so, with `hint` on the expected layout.

    >>> result, failure = call("demo", lambda: [[1, 2, 3]], (), np.zeros((3, 1)), "a column")
    >>> print(failure)
    demo: not yet
      - the result has shape (1, 3), expected (3, 1): it looks transposed (a column)
    """
    try:
        result = function(*args)
    except Exception as error:  # the reader's code: any failure is feedback, not a crash
        return None, Feedback(
            exercise, False, [f"your function raised {type(error).__name__}: {error}"]
        )
    try:
        result = np.asarray(result, dtype=float)
    except (TypeError, ValueError):
        return None, Feedback(
            exercise,
            False,
            [f"your function returned {type(result).__name__}, not an array of numbers"],
        )
    if like is not None and result.shape != like.shape:
        message = f"the result has shape {result.shape}, expected {like.shape}"
        if result.shape == like.shape[::-1]:
            message += f": it looks transposed ({hint})"
        return None, Feedback(exercise, False, [message])
    return result, None


def grade(exercise, function, args, expected, praise, hint=""):
    """(Feedback, None) when the answer is settled: right, or not an array shaped like
    `expected`; else (None, result), for the checker to say what is wrong."""
    result, failure = call(exercise, function, args, expected, hint)
    if failure is not None:
        return failure, None
    if np.allclose(result, expected, atol=1e-9):
        return Feedback(exercise, True, [praise]), None
    return None, result


def diagnose(exercise, result, diagnoses):
    """The Feedback for the first (wrong answer, message) pair that `result` matches, or None."""
    for wrong, message in diagnoses:
        if np.shape(wrong) == result.shape and np.allclose(result, wrong, atol=1e-9):
            return Feedback(exercise, False, [message])
    return None


def same_points(exercise, function, args, expected, praise):
    """(Feedback, None) when the answer is settled, right or of the wrong shape; else
    (None, result) for the checker to diagnose. The points may come in any order."""
    result, failure = call(exercise, function, args)
    if failure is not None:
        return failure, None
    if result.ndim != 2 or result.shape[1] != 3:
        return Feedback(
            exercise, False, [f"return one row (x, y, z) per target, got shape {result.shape}"]
        ), None
    # the same set of points, in any order: every row has its twin in the expected set
    if result.shape == expected.shape and np.allclose(
        cKDTree(expected).query(result)[0], 0.0, atol=1e-9
    ):
        return Feedback(exercise, True, [praise]), None
    return None, result
