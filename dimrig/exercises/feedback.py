"""The feedback harness: a verdict that reads as advice, and the helpers every checker uses
to call the reader's function, refuse a wrong shape, and name a recognised mistake.

The reader's function runs in a child process of its own (forked, where the system can fork),
under a time limit (`TIMEOUT` seconds, `set_timeout` to change it): an endless loop, a crash
of the interpreter or a huge allocation ends that process, not the notebook. While it runs, the
library functions that the exercise asks the reader to write (declared with the exercise,
`registry.checked`) and the teacher's solutions are out of order (`forbidden`): an answer
that returns or wraps one is told to write its own. An answer that overruns the limit once
is not run again on the exercise's other cases: one time limit per answer, not one per case.
"""

import abc
import contextlib
import copy
import importlib
import multiprocessing
import pickle
import weakref
from dataclasses import dataclass, field

import numpy as np

TIMEOUT = 10.0  # seconds an answer may run


def set_timeout(seconds):
    """How long, in seconds, the checkers let an answer run before they give up on it."""
    global TIMEOUT
    seconds = float(seconds)
    if not seconds > 0:
        raise ValueError(f"seconds must be > 0, got {seconds}")
    TIMEOUT = seconds


@dataclass
class Feedback:
    """The verdict on one exercise: `passed`, its points, and what the checker saw.

    `points` out of `max_points`: all of them when the answer is right, none otherwise, unless
    given (`combine` gives partial credit).

    >>> print(Feedback("an exercise", False, ["the sign is flipped"]))
    an exercise: not yet (0 of 1 exercise point)
      - the sign is flipped
    >>> bool(Feedback("an exercise", True))
    True
    """

    exercise: str
    passed: bool
    messages: list = field(default_factory=list)
    max_points: float = 1.0
    points: float = None

    def __post_init__(self):
        if self.points is None:
            self.points = self.max_points if self.passed else 0.0

    def __str__(self):
        verdict = "correct" if self.passed else "not yet"
        head = f"{self.exercise}: {verdict} ({points_text(self.points, self.max_points)})"
        return "\n".join([head] + [f"  - {message}" for message in self.messages])

    __repr__ = __str__

    def __bool__(self):
        return self.passed


def points_text(points, max_points):
    """'1 of 1 exercise point', '1.5 of 3 exercise points': said so that they cannot be read
    as the points of a cloth."""
    unit = "exercise point" if max_points == 1 else "exercise points"
    return f"{points:g} of {max_points:g} {unit}"


OUT_OF_ORDER = "dimrig.exercises: this function is out of order while an answer is checked"


def _out_of_order(*args, **kwargs):
    # Its code replaces a forbidden function's: it may use builtins and constants only.
    raise RuntimeError("dimrig.exercises: this function is out of order while an answer is checked")


_FORBIDS = ()  # "module:name" of what the exercise being checked forbids (`forbidding`)


@contextlib.contextmanager
def forbidding(names):
    """While the block runs, the answers checked may not call the functions `names`
    ("module:name", as `registry.checked` declares them) nor the teacher's answers."""
    global _FORBIDS
    saved, _FORBIDS = _FORBIDS, tuple(names)
    try:
        yield
    finally:
        _FORBIDS = saved


def _resolve(name):
    module, _, path = name.partition(":")
    value = importlib.import_module(module)
    for part in path.split("."):
        value = getattr(value, part)
    return value


def forbidden(names=None):
    """The functions an answer may not call: those of `names` ("module:name"; by default what
    the exercise being checked forbids, `forbidding`), the library's own versions of what it
    asks for, and every teacher's answer."""
    from . import solutions

    library = [_resolve(name) for name in (_FORBIDS if names is None else names)]
    answers = [
        value
        for name, value in vars(solutions).items()
        if callable(value)
        and not name.startswith("_")
        and getattr(value, "__module__", "") == solutions.__name__
    ]
    return library + answers


def _same(before, after):
    """Whether an argument is as it was: arrays element by element, containers item by item."""
    if isinstance(before, np.ndarray) or isinstance(after, np.ndarray):
        return np.shape(before) == np.shape(after) and np.array_equal(before, after, equal_nan=True)
    if isinstance(before, (list, tuple)):
        return (
            isinstance(after, (list, tuple))
            and len(before) == len(after)
            and all(_same(a, b) for a, b in zip(before, after, strict=True))
        )
    if isinstance(before, dict):
        return before.keys() == after.keys() and all(_same(before[k], after[k]) for k in before)
    try:
        return bool(before == after)
    except Exception:
        return True


def run_guarded(function, args, forbids=()):
    """`outcome_of(function, args)` with the functions of `forbids` ("module:name") and the
    teacher's answers out of order, restored after (in the notebook's own child process)."""
    saved = {blocked: blocked.__code__ for blocked in forbidden(forbids)}
    for blocked in saved:
        blocked.__code__ = _out_of_order.__code__
    try:
        return outcome_of(function, args)
    finally:
        for blocked, code in saved.items():
            blocked.__code__ = code


def block_for_good(forbids):
    """Put the functions of `forbids` and the teacher's answers out of order in this process
    for the rest of its life, keeping no way back: the grader's answers' process does this
    before a submission's code runs. (A guard against an honest slip more than against a
    determined student: code that reloads a library module gets its functions back.)"""
    for blocked in forbidden(forbids):
        blocked.__code__ = _out_of_order.__code__


def outcome_of(function, args):
    """What function(*args) did: ("returned", result, changed) with the indices of the
    arguments it changed, or ("raised", text), or ("forbidden",) if it called a function
    that is out of order."""
    before = copy.deepcopy(args)
    try:
        result = function(*args)
    except Exception as error:  # the reader's code: any failure is feedback
        if isinstance(error, RuntimeError) and error.args == (OUT_OF_ORDER,):
            return ("forbidden",)
        return ("raised", f"{type(error).__name__}: {error}")
    changed = [i for i, (a, b) in enumerate(zip(before, args, strict=True)) if not _same(a, b)]
    return ("returned", result, changed)


def _child(connection, function, args, forbids):
    outcome = run_guarded(function, args, forbids)
    try:
        connection.send(outcome)
    except Exception:  # a result that cannot travel (a generator, a lambda, ...)
        kind = type(outcome[1]).__name__ if outcome[0] == "returned" else "?"
        connection.send(("unsendable", kind))
    connection.close()


class AnswerElsewhere(abc.ABC):
    """A reader's function that lives in another process (the grader's `dimrig.course.answers`):
    `run_answer` asks it for the outcome instead of running it here."""

    @abc.abstractmethod
    def outcome(self, args, timeout, forbids):
        """What `run_answer` gives for function(*args) under `timeout` seconds, with the
        functions of `forbids` ("module:name") out of order."""


# the answers that took longer than the limit, with that limit: not run again under it
_OVERRAN = weakref.WeakKeyDictionary()


def _overran(function, timeout):
    try:
        return _OVERRAN.get(function, 0.0) >= timeout
    except TypeError:  # unhashable, or no weak reference to it
        return False


def _remember_overrun(function, timeout):
    try:
        _OVERRAN[function] = timeout
    except TypeError:  # a callable that cannot be remembered is timed again
        pass


def run_answer(function, args, timeout=None):
    """Run the reader's function(*args) in a child process under the time limit; the outcome
    as `run_guarded` gives it, or ("timeout",), or ("died", exitcode) when the process ended without
    an answer (out of memory, a crash of the interpreter). A function that timed out once
    times out again at once, unless the limit has grown since: it is not run a second time."""
    timeout = TIMEOUT if timeout is None else timeout
    if _overran(function, timeout):
        return ("timeout",)
    if isinstance(function, AnswerElsewhere):
        outcome = function.outcome(args, timeout, _FORBIDS)
        if outcome[0] == "timeout":
            _remember_overrun(function, timeout)
        return outcome
    if "fork" not in multiprocessing.get_all_start_methods():
        return run_guarded(function, args, _FORBIDS)  # no fork on this system: no time limit either
    context = multiprocessing.get_context("fork")  # the function may be a notebook's closure
    receive, send = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(send, function, args, _FORBIDS), daemon=True)
    process.start()
    send.close()
    try:
        if not receive.poll(timeout):
            _remember_overrun(function, timeout)
            return ("timeout",)
        try:
            return receive.recv()
        except (EOFError, pickle.UnpicklingError):
            process.join(1.0)
            return ("died", process.exitcode)
    finally:
        if process.is_alive():
            process.kill()
        process.join(1.0)
        receive.close()


ARGUMENT_NAMES = "first second third fourth fifth sixth".split()


def call(exercise, function, args, like=None, hint="", finite=True):
    """The reader's result as a float array, or the Feedback that explains why there is none.

    The function runs under `run_answer`. An answer that raises, takes longer than the time
    limit, calls a forbidden function, changes its arguments, or returns None, text, complex
    numbers, or (unless `finite=False`) NaN or inf, gets a sentence that says so. With `like`
    (the expected answer), a result of another shape is refused too, and one of the
    transposed shape is called so, with `hint` on the expected layout.

    >>> result, failure = call("demo", lambda: [[1, 2, 3]], (), np.zeros((3, 1)), "a column")
    >>> print(failure)
    demo: not yet (0 of 1 exercise point)
      - the result has shape (1, 3), expected (3, 1): it looks transposed (a column)
    """

    def no(message):
        return None, Feedback(exercise, False, [message])

    outcome = run_answer(function, args)
    if outcome[0] == "timeout":
        return no(
            f"your function took longer than {TIMEOUT:g} s (an endless loop?); it is not run "
            "on this exercise's other cases"
        )
    if outcome[0] == "died":
        return no(f"your function ended its process (exit code {outcome[1]}): out of memory?")
    if outcome[0] == "forbidden":
        return no(
            "your function calls the library's (or the teacher's) version of what this "
            "exercise asks for: write your own"
        )
    if outcome[0] == "raised":
        return no(f"your function raised {outcome[1]}")
    if outcome[0] == "unsendable":
        return no(f"your function returned a {outcome[1]}, not an array of numbers")
    _, result, changed = outcome
    if changed:
        which = ", ".join(ARGUMENT_NAMES[i] if i < len(ARGUMENT_NAMES) else str(i) for i in changed)
        return no(f"your function changed its {which} argument: work on a copy (np.copy)")
    if result is None:
        return no("your function returned None: is a `return` missing?")
    if isinstance(result, (str, bytes)):
        return no(f"your function returned text ({type(result).__name__}), not numbers")
    try:
        array = np.asarray(result)
        if np.iscomplexobj(array):
            return no("your function returned complex numbers: the answer is real")
        array = np.asarray(array, dtype=float)
    except (TypeError, ValueError):
        return no(f"your function returned {type(result).__name__}, not an array of numbers")
    if finite and not np.all(np.isfinite(array)):
        return no("your function returned NaN or inf: look for a division by zero")
    if like is not None and array.shape != like.shape:
        message = f"the result has shape {array.shape}, expected {like.shape}"
        if array.shape == like.shape[::-1]:
            message += f": it looks transposed ({hint})"
        return None, Feedback(exercise, False, [message])
    return array, None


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


def combine(exercise, verdicts, praise, max_points=1.0, unscored=()):
    """One Feedback for an exercise checked on several cases: `verdicts` is a list of
    (case description, Feedback) in the order tried. An answer right on every case earns
    `max_points`. One that fails a case earns half of them times the share of the scored
    cases it gets right: a wrong answer never earns more than half. The cases named in
    `unscored`, those that a do-nothing answer or a common mistake gets right by construction
    (k = 0, nothing stretched), are checked all the same but carry no points. The messages
    are those of the first case that failed, named, so that the reader fixes one thing at a
    time.

    >>> right, wrong = Feedback("x", True), Feedback("x", False, ["the sign is flipped"])
    >>> print(combine("x", [("a point", right), ("3D", wrong)], "well done", max_points=2))
    x: not yet (0.5 of 2 exercise points)
      - 1 of 2 cases right; 3D: the sign is flipped
    >>> print(combine("x", [("k = 0", right), ("3D", wrong)], "well done", 2, ["k = 0"]))
    x: not yet (0 of 2 exercise points)
      - 1 of 2 cases right; 3D: the sign is flipped
    """
    unknown = set(unscored) - {case for case, _ in verdicts}
    if unknown:
        raise ValueError(f"unscored names cases that were not tried: {sorted(unknown)}")
    passed = [verdict.passed for _, verdict in verdicts]
    if all(passed):
        return Feedback(exercise, True, [praise], max_points=max_points, points=max_points)
    scored = [verdict.passed for case, verdict in verdicts if case not in unscored]
    points = round(max_points / 2 * sum(scored) / len(scored), 3) if scored else 0.0
    case, failed = next((case, verdict) for case, verdict in verdicts if not verdict.passed)
    head = f"{sum(passed)} of {len(verdicts)} cases right; {case}: "
    messages = [head + failed.messages[0], *failed.messages[1:]] if failed.messages else [head]
    return Feedback(exercise, False, messages, max_points=max_points, points=points)
