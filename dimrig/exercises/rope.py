"""Chapter 6: a gripper's approach to an obstacle (Eq. 13 and the clamp, the rule alpha beta < 1)
and the coverage task's rho."""

import numpy as np

from ..scenes import cylinder_targets
from .feedback import Feedback, combine, diagnose, grade
from .registry import checked

APPROACH_POINTS = 2  # Eq. 13 and the clamp, step after step


# (d0, speed, alpha, beta, steps, what the case is): alpha * beta below 1, between 1 and 2,
# and a task slower than the clamp
APPROACH_CASES = [
    (0.03, 0.01, 0.003, 200.0, 30, "alpha beta = 0.6, the chapter's"),
    (0.03, 0.01, 0.008, 200.0, 30, "alpha beta = 1.6"),
    (0.02, 0.002, 0.003, 400.0, 40, "a task slower than the clamp"),
]


def library_approach(d0, speed, alpha, beta, steps):
    """The gaps of a gripper driven straight at an obstacle, by the library's Eq. 13 (the push
    as fast as the task) and Algorithm 3's clamp: what `approach` should return."""
    from ..avoidance import avoid_obstacle
    from ..solve import clamp_step

    gaps = [d0]
    for _ in range(steps):
        gap = gaps[-1]
        toward = np.array([-speed, 0.0, 0.0, 0.0, 0.0, 0.0])  # the obstacle's point at x = 0
        pose = np.eye(4)
        pose[0, 3] = gap
        command = avoid_obstacle(toward, pose, [gap, 0, 0], [0, 0, 0], beta, dofs=(0, 1, 2))
        gaps.append(gap + clamp_step(command, alpha)[0])
    return np.array(gaps)


@checked(
    "06.1",
    "approach",
    APPROACH_POINTS,
    forbids=("dimrig.avoidance:avoid_obstacle", "dimrig.solve:clamp_step"),
)
def check_approach(function):
    """Chapter 6: `function(d0, speed, alpha, beta, steps)` -> the (steps + 1,) gaps of a
    gripper that the task drives straight at an obstacle at `speed`, from the gap d0: each
    step Eq. 13 (gamma = exp(-beta d), a push away as fast as the task) and then the clamp to
    alpha. Where alpha beta < 1 the gaps settle at ln 2 / beta; above 1 they overshoot."""
    exercise = "a gripper's approach to an obstacle (chapter 6)"
    verdicts = [
        (case, _one_approach(exercise, function, case_args)) for *case_args, case in APPROACH_CASES
    ]
    return combine(
        exercise,
        verdicts,
        "the gaps of Eq. 13 and the clamp, step after step",
        max_points=APPROACH_POINTS,
    )


def _one_approach(exercise, function, args):
    d0, speed, alpha, beta, steps = args
    expected = library_approach(*args)
    done, result = grade(exercise, function, tuple(args), expected, "right", "one gap per step")
    if done is not None:
        return done

    def walk(velocity, clamp=True):
        gaps = [d0]
        for _ in range(steps):
            v = velocity(gaps[-1])
            gaps.append(gaps[-1] + (np.clip(v, -alpha, alpha) if clamp else v))
        return np.array(gaps)

    def gamma(d):
        return np.exp(-beta * d)

    diagnoses = [
        (
            walk(lambda d: -speed * (1 - 2 * gamma(d)), clamp=False),
            "clamp every step to alpha (Algorithm 3): a step is never longer than alpha",
        ),
        (
            walk(lambda d: -speed * (1 - gamma(d)) + gamma(d) * 1.0),
            "the push is as fast as the task (the library's default), not 1 m a step",
        ),
        (
            walk(lambda d: -speed + gamma(d) * speed),
            "Eq. 13 blends: (1 - gamma) of the task's command plus gamma of the push, "
            "not the whole task plus the push",
        ),
        (
            walk(lambda d: -speed * (1 - 2 * np.exp(beta * d))),
            "gamma = exp(-beta d) falls with the distance: 1 in contact, 0 far away",
        ),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(exercise, False, ["those are not the gaps of Eq. 13 and the clamp"])


RHO_POINTS = 1  # the coverage task's error: a nearest-point query and a sum


def _rho_cases():
    """(description, points, targets): rope points and targets of several shapes."""
    rng = np.random.default_rng(6)
    rope = np.c_[np.linspace(0, 0.4, 8), 0.02 * np.sin(np.linspace(0, 3, 8)), np.zeros(8)]
    ring = cylinder_targets((0.1, 0.2), 0.15, 0.05)
    return [
        ("a rope beside a cylinder's lowest targets", rope, ring[ring[:, 2] < 0.02]),
        ("more points than targets", rng.normal(size=(20, 3)), rng.normal(size=(5, 3))),
        ("more targets than points", rng.normal(size=(4, 3)), rng.normal(size=(30, 3))),
    ]


def _rho_case(exercise, function, points, targets):
    nearest = np.linalg.norm(targets[:, None] - points[None], axis=2)  # (T, P)
    expected = np.array(nearest.min(axis=1).sum())
    done, result = grade(exercise, function, (points, targets), expected, "right")
    if done is not None:
        return done
    diagnoses = [
        (
            np.array(nearest.min(axis=0).sum()),
            "you summed, over the points, the distance to the nearest target; rho sums over "
            "the targets the distance to the nearest point (every target wants covering)",
        ),
        (np.array(nearest.min(axis=1).mean()), "rho is a sum over the targets, not a mean"),
        (np.array((nearest.min(axis=1) ** 2).sum()), "sum the distances, not their squares"),
        (np.array(nearest.sum()), "take only the nearest point to each target"),
    ]
    if (named := diagnose(exercise, result, diagnoses)) is not None:
        return named
    return Feedback(
        exercise, False, [f"rho is off by {abs(float(result) - float(expected)):.3g} m"]
    )


@checked(
    "06.5",
    "winding_rho",
    RHO_POINTS,
    forbids=("dimrig.tasks:Coverage.error",),
)
def check_winding_rho(function):
    """Chapter 6: `function(points, targets)` -> rho of the coverage task (Section V.A): the
    sum over the targets of the distance to the nearest point of the object."""
    exercise = "the coverage task's rho (Section V.A)"
    verdicts = [
        (case, _rho_case(exercise, function, points, targets))
        for case, points, targets in _rho_cases()
    ]
    return combine(
        exercise, verdicts, "for every target, its nearest point's distance, summed", RHO_POINTS
    )
