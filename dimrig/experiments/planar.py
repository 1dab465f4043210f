"""The rope-winding experiment of Section V.A, in the plane (chapter 5)."""

import numpy as np

from .. import geodesic_distances, run, worlds
from ..params import PLANAR_WINDING, as_params
from ..scenes import DISC, winding_targets
from ..tasks import Coverage
from ..worlds import open_world
from .control import experiment_controller


def planar_winding(
    *,
    params=PLANAR_WINDING,
    noise=0.0,
    iterations=300,
    seed=0,
    disc=DISC,
    n=40,
    length=1.0,
    covered=0.015,
    model=None,
    world_options=None,
    progress=None,
):
    """Wind a planar rope around a disc with one gripper at its end: Section V.A in 2D.

    `params` are the controller's parameters (`params.ControllerParams`, or a dict of the
    fields that vary the preset): by default `params.PLANAR_WINDING`, the paper's in metres,
    translation only, as the paper found rotation unhelpful for the rope. `model` names its
    Jacobian model (`experiments.control`; None, the paper's at rate k). The world is a
    `worlds.PlanarRope` of `n` nodes and `length` metres, `world_options` its other keywords
    (a dict: friction, bending_stiffness, ...). Returns the run's History.
    """
    params = as_params(params, PLANAR_WINDING)
    scene = dict(n=n, length=length, obstacles=[disc], seed=seed)
    world = worlds.open_world(worlds.PlanarRope, world_options, **scene)
    task = Coverage(winding_targets(disc), covered=covered)
    robot = experiment_controller(world, params, model, seed=seed)
    return run(world, task, robot, iterations, noise=noise, seed=seed, progress=progress)


def rigidity_profile(twist, steps=8, world_options=None):
    """Drag a PlanarRope's held node by `steps` repeats of `twist` and measure, per node, the
    fraction of the gripper's motion it followed (Fig. 1, left; chapter 1).

    Returns (distance, fraction, frames, poses): the geodesic distance of each node from the
    held node, |dp_i| / |dp_gripper|, and the (steps + 1, P, 3) points and (steps + 1, G, 4, 4)
    gripper poses along the way. `world_options` are the PlanarRope's keywords (a dict).
    """
    world = open_world(worlds.PlanarRope, world_options)
    D = geodesic_distances(world.rest_points, world.edges)
    frames, poses = [world.sense_points()], [world.gripper_poses()]
    for _ in range(steps):
        world.move_grippers(np.atleast_2d(twist))
        frames.append(world.sense_points())
        poses.append(world.gripper_poses())
    moved = np.linalg.norm(frames[-1] - frames[0], axis=1)
    held = world.grasped[0][0]
    return D[held], moved / moved[held], np.array(frames), np.array(poses)
