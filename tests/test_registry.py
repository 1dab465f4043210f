"""The checked exercises' registry: each declared once, with its points, what it forbids and
its solution; a function is forbidden only to the answers of the exercise that asks for it."""

import inspect

import numpy as np
import pytest

import dimrig
from dimrig import exercises
from dimrig.course.submission import REGISTRY
from dimrig.exercises import feedback, registry, solutions


def test_every_exercise_is_declared_once_with_a_solution_worth_its_points():
    assert len(registry.EXERCISES) == 27 and len(REGISTRY) == 14  # 14 chapters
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
