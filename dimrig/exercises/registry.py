"""The checked exercises, each declared once: by `@checked` on its checker, with its id, the
name of the function the reader writes, its points and the library functions its answer may
not call. The teacher's answer is the function in `solutions` named as the checker is, without
its "check_". The grader, the
teacher's edition and the tests read this registry; nothing repeats it.

To add a checked exercise: ask for the function in its chapter, write the checker in one of
this package's modules (the one of its part of the book: a new module must be imported by
`dimrig.exercises` to be declared at all), declared with `@checked(...)`, and the answer in
`solutions`: three files. `dimrig.exercises.check_...` then finds it.
"""

from dataclasses import dataclass
from functools import wraps

from .feedback import forbidding


@dataclass(frozen=True)
class CheckedExercise:
    """Exercise `id` ("06.1": chapter 6's first), the reader's function `function`, checked by
    `checker` for `points`; `forbids`: "module:name" of the library functions its answer may
    not call (the teacher's answers never may)."""

    id: str
    function: str
    checker: object
    points: float
    forbids: tuple

    @property
    def chapter(self):
        return int(self.id.split(".")[0])

    @property
    def solution(self):
        """The teacher's answer: `solutions.turn_column` for `check_turn_column`."""
        from . import solutions

        return getattr(solutions, self.checker.__name__.removeprefix("check_"))


EXERCISES = {}  # id -> CheckedExercise, in the order the checkers are declared


def checked(id, function, points, forbids=()):
    """Declare the decorated checker as exercise `id`'s: while it checks an answer, the
    functions of `forbids` and the teacher's answers are out of order."""
    if id in EXERCISES:
        raise ValueError(f"id: exercise {id} is declared twice")
    if not all(isinstance(name, str) and ":" in name for name in forbids):
        raise ValueError(f"forbids must be 'module:name' strings, got {forbids!r}")

    def declare(checker):
        @wraps(checker)
        def check(answer):
            with forbidding(forbids):
                return checker(answer)

        EXERCISES[id] = CheckedExercise(id, function, check, float(points), tuple(forbids))
        return check

    return declare


def by_chapter():
    """{chapter: [CheckedExercise, ...]}, each chapter's in the order of their ids."""
    chapters = {}
    for exercise in sorted(EXERCISES.values(), key=lambda e: (e.chapter, e.id)):
        chapters.setdefault(exercise.chapter, []).append(exercise)
    return chapters
