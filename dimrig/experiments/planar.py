"""The rope-winding experiment of Section V.A, in the plane (chapter 5)."""

import numpy as np

from .. import Controller, geodesic_distances, run
from ..scenes import DISC, winding_targets
from ..tasks import Coverage
from ..worlds import PlanarRope


def planar_winding(
    *,
    k=10.0,
    noise=0.0,
    iterations=300,
    seed=0,
    disc=DISC,
    n=40,
    length=1.0,
    lam=0.005,
    beta=200.0,
    alpha=0.01,
    covered=0.015,
    progress=None,
):
    """Wind a planar rope around a disc with one gripper at its end: Section V.A in 2D.

    The paper's parameters converted to metres (lambda 0.1 -> 0.005 m, beta 10 -> 200 /m,
    k per metre); translation only, as the paper found rotation unhelpful for the rope.
    300 iterations by default. Returns the run's History.
    """
    world = PlanarRope(n=n, length=length, obstacles=[disc], seed=seed)
    task = Coverage(winding_targets(disc), covered=covered)
    controller = Controller.for_world(world, k=k, lam=lam, beta=beta, alpha=alpha, rotation=False)
    return run(world, task, controller, iterations, noise=noise, seed=seed, progress=progress)


def rigidity_profile(twist, steps=8, **world_options):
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
