"""The rope-winding experiment of Section V.A, in the plane (chapter 5)."""

import numpy as np

from .. import Controller, geodesic_distances, run
from ..notebook import choose
from ..tasks import Coverage
from ..worlds import PlanarRope

DISC = (0.35, 0.2, 0.1)  # (x, y, radius): beside the rope, which lies along +x from 0


def winding_targets(disc=DISC, step=0.3, offset=0.008):
    """The disc's rim sampled every `step` radians, `offset` metres outside it (Section V.A
    samples the cylinder's side at the radius plus half the rope's radius)."""
    x, y, radius = disc
    angles = np.arange(0.0, 2 * np.pi, step)
    return np.c_[
        x + (radius + offset) * np.cos(angles),
        y + (radius + offset) * np.sin(angles),
        np.zeros(len(angles)),
    ]


def planar_winding(
    *,
    k=10.0,
    noise=0.0,
    iterations=None,
    seed=0,
    disc=DISC,
    n=40,
    length=1.0,
    lam=0.005,
    beta=200.0,
    alpha=0.01,
    covered=0.015,
    quick=False,
):
    """Wind a planar rope around a disc with one gripper at its end: Section V.A in 2D.

    The paper's parameters converted to metres (lambda 0.1 -> 0.005 m, beta 10 -> 200 /m,
    k per metre); translation only, as the paper found rotation unhelpful for the rope.
    300 iterations, or 60 when `quick` (or in test mode). Returns the run's History.
    """
    if iterations is None:
        iterations = 60 if quick else choose(300, 60)
    world = PlanarRope(n=n, length=length, obstacles=[disc], seed=seed)
    task = Coverage(winding_targets(disc), covered=covered)
    controller = Controller.for_world(world, k=k, lam=lam, beta=beta, alpha=alpha, rotation=False)
    return run(world, task, controller, iterations, noise=noise, seed=seed)


def rigidity_profile(twist, steps, **world_options):
    """Drag a PlanarRope's held node by `steps` repeats of `twist` and measure, per node, the
    fraction of the gripper's motion it followed (Fig. 1, left; chapter 1).

    Returns (distance, fraction, frames, poses): the geodesic distance of each node from the
    held node, |dp_i| / |dp_gripper|, and the (steps + 1, P, 3) points and (steps + 1, G, 4, 4)
    gripper poses along the way.
    """
    world = PlanarRope(**world_options)
    D = geodesic_distances(world.rest_points, world.edges)
    frames, poses = [world.sense_points()], [world.gripper_poses()]
    for _ in range(steps):
        world.move_grippers(np.atleast_2d(twist))
        frames.append(world.sense_points())
        poses.append(world.gripper_poses())
    moved = np.linalg.norm(frames[-1] - frames[0], axis=1)
    held = world.grasped[0][0]
    return D[held], moved / moved[held], np.array(frames), np.array(poses)
