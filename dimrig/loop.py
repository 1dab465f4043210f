"""The main loop, Algorithm 3, run against a world, and the History it records."""

from dataclasses import dataclass, fields

import numpy as np

from . import _checks
from .interfaces import Task

# A pair of points twice its natural distance apart (strain 100 %) is a cloth or rope that the
# simulator has torn, not one that the controller stretched: no real object stretches so far.
TORN = 1.0


@dataclass(frozen=True)
class Converged:
    """The stop rule of a run to convergence: coverage has stopped improving when it has
    improved (risen `gain` above where it started, a fraction of the targets) and the best
    coverage of the last `window` iterations is less than `gain` above the best before them.
    Until it has risen so, the run goes on: a cloth is often dragged first, covering less,
    before it spreads. One rule for the whole book: `run(..., stop=Converged())` ends a run
    there, and `at` tells where a finished run would have stopped.

    >>> rule = Converged(window=2, gain=0.01)
    >>> rule.at([0.1, 0.5, 0.8, 0.805, 0.809, 0.9])  # 0.809 is less than 0.81
    5
    >>> rule.at([0.5, 0.3, 0.2, 0.2, 0.2, 0.4, 0.6, 0.6, 0.6])  # not before it passes 0.51
    9
    """

    window: int = 100
    gain: float = 0.01

    def __post_init__(self):
        _checks.count(self.window, "window")
        _checks.nonnegative(self.gain, "gain")

    def done(self, coverage):
        """Whether a run whose coverage so far is `coverage` (one value an iteration) stops."""
        if len(coverage) <= self.window:
            return False
        before = max(coverage[: -self.window])
        if before < coverage[0] + self.gain:  # it has not improved on its start yet
            return False
        return bool(max(coverage[-self.window :]) - before < self.gain)

    def at(self, coverage):
        """The number of iterations after which the rule stops a run with this coverage
        curve, or None if it never does."""
        coverage = _checks.finite_array(coverage, "coverage").tolist()
        for t in range(self.window + 1, len(coverage) + 1):
            if self.done(coverage[:t]):
                return t
        return None


@dataclass
class History:
    """What a run did, one row per iteration, each row the state when the iteration began.

    errors (T,) the task's rho on the true points; gripper_poses (T, G, 4, 4); points
    (T, P, 3) the true positions; clearance (T, G) each gripper's distance to its nearest
    obstacle (inf where it has none); stretch (T,) the largest (E_ij - D_ij) / D_ij;
    coverage (T,) the fraction of targets covered (NaN for a task without coverage);
    commands (T, G, 6) the twists sent; k (T,) the rigidity rate of each command.
    """

    errors: np.ndarray
    gripper_poses: np.ndarray
    points: np.ndarray
    clearance: np.ndarray
    stretch: np.ndarray
    coverage: np.ndarray
    commands: np.ndarray
    k: np.ndarray

    def __len__(self):
        return len(self.errors)

    @property
    def torn(self):
        """The iterations at which the simulated object was torn: some pair of its points more
        than twice its natural distance apart (strain above `TORN`). A figure drawn from a run
        with any says so."""
        return np.flatnonzero(self.stretch > TORN)

    @classmethod
    def concatenate(cls, histories):
        """One History of several runs, one after another."""
        histories = list(histories)
        if not histories:
            raise ValueError("histories must hold at least one History")
        return cls(
            **{f.name: np.concatenate([getattr(h, f.name) for h in histories]) for f in fields(cls)}
        )


def run(
    world,
    task,
    controller,
    iterations,
    noise=0.0,
    seed=0,
    user=None,
    progress=None,
    stop=None,
):
    """MainLoop, Algorithm 3: `iterations` passes of sense, plan and move.

    Each pass senses the points (line 3) and adds zero-mean Gaussian noise of standard
    deviation `noise` metres to them (the paper's sensor model, drawn from a Generator
    seeded by `seed`), senses the gripper poses (line 4), asks the task for targets and the
    desired displacement (lines 5-6, `task.evaluate`, once per set of points: the sensed
    ones, and the true ones that the History records when they differ), asks the world for
    each gripper's closest obstacle point, lets `controller.step` do lines 7-18, and sends
    the twists to the world (line 19, MoveToConfiguration(q_t + qdot)). The controller sees
    only what a real sensor would: noisy points, gripper poses, closest points. The History
    records the true state.

    A collaborative task (Section V.C) has a `user` who moves the world's first
    `user.n_grippers` grippers; the controller moves the rest. Each iteration the user's
    `twists(world)` looks at the world and gives the (U, 6) twists of the user's grippers; it
    may also re-grasp (the user places grippers where they choose, as in the paper), and the
    controller learns its own new grasp from `world.grasped`. The run ends early once
    `user.done`. History then holds every gripper's pose, clearance and command.

    The controller's Jacobian model (`controller.model`, `dimrig.models`, `dimrig.tuning`) is
    told after every move what it did, from what the controller could know: the sensed points
    before and after, and rho on them before and after (`observe(..., rho=(before, after))`).
    A model that learns (`model.learns`: a learned J, a fitted k, a bandit over k) adapts
    itself from it. History.k records the k of every command (NaN for a model without one).

    `stop`, a rule such as `Converged()`, ends the run before `iterations` (then a cap) once
    `stop.done(coverage so far)` says so: a run to convergence, for a task with coverage. It
    is the experimenter's rule, read on the true coverage that the History records; the
    controller knows nothing of it.

    `progress`, if given, is called as progress(done, iterations) after each iteration (the
    chapters' progress bars, `dimrig.infra.notebook.progress_bar`), and as progress(done, done) if
    the run ends before its bound, so that a bar ends complete.
    """
    iterations = _checks.count(iterations, "iterations")
    noise = _checks.nonnegative(noise, "noise")
    if not isinstance(task, Task):
        raise ValueError(
            "task must meet dimrig.interfaces.Task (targets, desired, error and coverage; "
            f"subclass it for coverage's default), got {type(task).__name__}"
        )
    world_dofs = set(np.asarray(world.dofs).tolist())
    if not set(controller.dofs.tolist()) <= world_dofs:
        raise ValueError(
            f"controller.dofs {controller.dofs.tolist()} must be among the world's dofs "
            f"{sorted(world_dofs)}: build the Controller with dofs=world.dofs"
        )
    if user is not None and controller.model.learns:
        raise ValueError(
            "user: a model that learns from the motion would put the user's moves down to "
            "the robot's grippers; use the paper's model (a number k) with a user"
        )
    rng = np.random.default_rng(seed)
    U = 0 if user is None else user.n_grippers
    G = U + controller.n_grippers
    if len(world.grasped) != G:
        raise ValueError(
            f"the world has {len(world.grasped)} grippers; the user's {U} and the "
            f"controller's {controller.n_grippers} make {G}"
        )
    rows = {f.name: [] for f in fields(History)}
    last = None  # (points, poses, twists, sensed rho) of the last command, for the model
    for _ in range(iterations):
        if user is not None and user.done:
            break
        if stop is not None and stop.done(rows["coverage"]):
            break
        if U and not all(map(np.array_equal, world.grasped[U:], controller.grasped)):
            controller.grasped = world.grasped[U:]  # the user re-grasped for both sides
            last = None  # a command under the old grasp teaches nothing about the new one
        # Copies: a world may hand out a buffer that it later updates in place.
        true_points = np.array(world.sense_points(), dtype=float)
        sensed = true_points + rng.normal(0.0, noise, true_points.shape) if noise else true_points
        poses = np.array(world.gripper_poses(), dtype=float)
        asked = task.evaluate(sensed)
        if last is not None:
            controller.model.observe(*last[:3], sensed, rho=(last[3], asked.error))
        closest = [world.closest(g) for g in range(G)]
        qdot = controller.step(sensed, poses[U:], asked.desired, closest[U:])
        last = (sensed, poses[U:], qdot, asked.error)
        if U:
            qdot = np.vstack([user.twists(world), qdot])

        truth = asked if sensed is true_points else task.evaluate(true_points)
        rows["errors"].append(truth.error)
        rows["gripper_poses"].append(poses)
        rows["points"].append(true_points)
        rows["clearance"].append(
            [np.inf if pair is None else np.linalg.norm(np.subtract(*pair)) for pair in closest]
        )
        rows["stretch"].append(controller.stretch_limits.strain(true_points))
        rows["coverage"].append(truth.coverage)
        if stop is not None and np.isnan(rows["coverage"][0]):
            raise ValueError("stop: a stop rule reads the task's coverage; this task has none")
        rows["commands"].append(qdot)
        rows["k"].append(controller.k)

        world.move_grippers(qdot)
        if progress is not None:
            progress(len(rows["errors"]), iterations)
    done = len(rows["errors"])
    if progress is not None and done < iterations:
        progress(done, done)  # ended before its bound (the user or the stop rule): complete
    return History(**{name: np.asarray(values, dtype=float) for name, values in rows.items()})
