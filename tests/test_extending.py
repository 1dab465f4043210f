"""The README's worked example of extending dimrig: a new task, written once against
`dimrig.interfaces.Task`, run unchanged on the planar rope (pymunk) and the paper's rope
(pybullet) with the presets of `dimrig.params`. Nothing else in the library changes."""

import numpy as np
import pytest
from helpers import world_class

import dimrig
from dimrig.interfaces import Task
from dimrig.params import PLANAR_WINDING, ROPE_WINDING
from dimrig.worlds import PlanarRope


class FollowCurve(Task):
    """Match a rope to a curve: point i of the rope goes to the i-th of as many points spaced
    evenly along `curve(s)`, s from 0 to 1 (a function to (x, y, z)). rho is the sum of the
    distances; `coverage` is left to the contract's default (NaN: no such notion here)."""

    def __init__(self, curve, n_points):
        self.goal = np.array([curve(s) for s in np.linspace(0.0, 1.0, n_points)], dtype=float)

    def targets(self, points):
        return self.goal

    def desired(self, points, targets):
        return targets - points

    def error(self, points, targets):
        return float(np.linalg.norm(targets - points, axis=1).sum())


def _arc(start, length, offset, depth):
    """A shallow arc beside the rope as it lies: `offset` metres toward +y, bowed `depth`
    further at its middle (a rope held at one end can be dragged there, not bent in place)."""
    start = np.asarray(start, dtype=float)
    return lambda s: start + [length * s, offset + depth * np.sin(np.pi * s), 0.0]


WORLDS = {
    "planar rope": (lambda: PlanarRope(n=20, length=0.5), PLANAR_WINDING, 40),
    "bullet rope": (
        lambda: world_class("BulletRope")(n=20, length=0.5, start=(0.0, 0.0)),
        ROPE_WINDING,
        40,
    ),
}


@pytest.mark.parametrize("make, params, iterations", WORLDS.values(), ids=WORLDS.keys())
def test_a_new_task_runs_on_both_ropes_unchanged(make, params, iterations):
    with make() as world:
        rest = world.sense_points()
        length = np.linalg.norm(rest[-1] - rest[0])
        task = FollowCurve(_arc(rest[0], length, 0.08, 0.02), len(rest))
        assert isinstance(task, Task) and np.isnan(task.coverage(rest, task.targets(rest)))
        controller = dimrig.Controller.for_world(world, params)
        history = dimrig.run(world, task, controller, iterations)
    # the gripper drags the rope toward the arc: rho falls, and the half of the rope nearest
    # the gripper moves toward +y (measured: 57 mm on Bullet's rope, 63 mm on the planar one;
    # Bullet's far half, its joints free to turn, is first drawn along the rope)
    assert history.errors[-1] < 0.9 * history.errors[0]
    near = slice(0, len(rest) // 2)
    assert history.points[-1, near, 1].mean() > rest[near, 1].mean() + 0.03
