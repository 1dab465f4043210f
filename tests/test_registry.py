"""The checked exercises' registry: each declared once, with its points, what it forbids and
its solution; a function is forbidden only to the answers of the exercise that asks for it."""

import inspect
import json
import re
from pathlib import Path

import numpy as np
import pytest

import dimrig
from dimrig import exercises
from dimrig.course.submission import REGISTRY
from dimrig.exercises import feedback, registry, solutions

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "book").glob("[0-9][0-9]-*.ipynb"))


def checked_in_prose(chapter):
    """The ids ("01.5") of the exercises that a chapter's markdown marks "(checked)"."""
    cells = json.loads(chapter.read_text())["cells"]
    text = "".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return [f"{chapter.name[:2]}.{n}" for n in re.findall(r"\*\*(\d+) \(checked\)", text)]


def test_the_registry_holds_the_exercises_the_chapters_mark_checked_and_the_readme_counts():
    assert [int(c.name[:2]) for c in CHAPTERS] == sorted(REGISTRY)
    for chapter in CHAPTERS:
        ids = [row[0] for row in REGISTRY[int(chapter.name[:2])]]
        assert checked_in_prose(chapter) == ids, chapter.name
    readme = (ROOT / "README.md").read_text()
    stated = re.search(r"the\s+(\d+)\s+chapters\s+have\s+(\d+)\s+checked\s+exercises", readme)
    assert stated, "the README's teachers' paragraph no longer counts the exercises"
    assert (int(stated[1]), int(stated[2])) == (len(CHAPTERS), len(registry.EXERCISES))
    table = re.findall(r"^\| (\d+) \|", readme.split("## Chapters", 1)[1], re.M)
    assert [int(n) for n in table] == sorted(REGISTRY)  # the README lists every chapter


def test_every_exercise_is_declared_once_with_a_solution_worth_its_points():
    for exercise in registry.EXERCISES.values():
        assert getattr(exercises, exercise.checker.__name__) is exercise.checker
        copy = {"np": np}  # the solution's own code, as the teacher's edition holds it
        exec(inspect.getsource(exercise.solution), copy)
        verdict = exercise.checker(copy[exercise.solution.__name__])
        assert verdict.passed and verdict.points == exercise.points, exercise.id
        assert (exercise.id, exercise.function, exercise.checker.__name__, exercise.points) in (
            REGISTRY[exercise.chapter]
        )
        for name in exercise.forbids:  # each names a library function that exists
            assert callable(feedback.forbidden([name])[0]), name
    with pytest.raises(ValueError, match="declared twice"):
        registry.checked("05.5", "clamp_by_hand", 1.0)
    with pytest.raises(ValueError, match="module:name"):
        registry.checked("99.1", "nothing", 1.0, forbids=("clamp_step",))


def test_what_one_exercise_forbids_another_may_call():
    def clamp_with_a_reflection(qdot, alpha):
        dimrig.tasks.reflect(np.zeros((1, 3)), [0, 0, 0], [1, 0, 0])  # 08.1's, not 05.5's
        length = np.linalg.norm(qdot)
        return qdot * alpha / length if length > alpha else qdot

    def wraps_the_library(qdot, alpha):
        return dimrig.clamp_step(qdot, alpha)

    def wraps_the_teacher(qdot, alpha):
        return solutions.clamp_step(qdot, alpha)

    assert exercises.check_clamp_step(clamp_with_a_reflection).passed
    for cheat in (wraps_the_library, wraps_the_teacher):
        verdict = exercises.check_clamp_step(cheat)
        assert not verdict.passed and "write your own" in str(verdict)
    reflection = exercises.check_reflection(
        lambda points, plane_point, normal: dimrig.tasks.reflect(points, plane_point, normal)
    )
    assert not reflection.passed and "write your own" in str(reflection)
    # outside a check, nothing is out of order: each guarded call puts back what it blocked
    outcome = feedback.run_guarded(
        wraps_the_library, ([3.0, 4.0], 1.0), ["dimrig.solve:clamp_step"]
    )
    assert outcome == ("forbidden",)
    np.testing.assert_allclose(dimrig.clamp_step([3.0, 4.0], 1.0), [0.6, 0.8])
    assert solutions.clamp_step(np.array([3.0, 4.0]), 1.0) is not None
