"""Winding a rope around a cylinder: Section V.A and Figs. 2-4, in pybullet."""

import numpy as np

from .. import run
from ..params import ROPE_WINDING
from ..scenes import (
    ARM_BASE,
    CYLINDER,
    CYLINDER_CENTER,
    CYLINDER_HEIGHT,
    CYLINDER_RADIUS,
    ROPE_START,
    cylinder_targets,
)
from ..tasks import Coverage
from ..worlds import engine_world
from .control import experiment_controller


def rope_winding(
    *,
    noise=0.0,
    iterations=800,
    seed=0,
    cylinder_radius=CYLINDER_RADIUS,
    cylinder_center=CYLINDER_CENTER,
    covered=0.01,
    jitter=0.0,
    model=None,
    engine=None,
    progress=None,
    **controller,
):
    """Wind the paper's rope (1.25 m, 50 capsules) around a cylinder beside its middle.

    The rope lies along x, centred on x = 0, held at its end x = -0.625 m; the cylinder
    stands at `cylinder_center`, beside the middle of the rope, so that the points the
    targets pull on first are far from the gripper, as Section V.A describes.

    The controller's parameters are `params.ROPE_WINDING` (the paper's in metres: k 10 /m,
    translation only, steps of at most 3 mm), varied by `controller` (k=4.0, lam=..., any of
    `params.ControllerParams`). 800 iterations by default. `jitter` (metres) moves where the rope
    is laid, drawn from `seed`, as the noise is. `model` names the Jacobian model
    (`experiments.control`: None, the paper's at rate k; "fit", "ucb1", "kalman" to tune k as
    the run goes; a learning model's spec, or a list of them for a bandit over models).
    `engine` is the simulator: "bullet" (`worlds.BulletRope`, the paper's) or "mujoco"
    (`worlds.MujocoRope`), None the book's (`worlds.book_engine`); the controller, the task
    and the loop are the same. Returns the run's History.
    """
    params = ROPE_WINDING.varied(**controller)
    cylinder = (*cylinder_center, cylinder_radius, CYLINDER_HEIGHT)
    task = Coverage(cylinder_targets(cylinder_center, cylinder_radius), covered=covered)
    rope = engine_world("rope", engine)
    with rope(cylinder=cylinder, seed=seed, start=ROPE_START, jitter=jitter) as world:
        controller = experiment_controller(world, params, model, seed=seed)
        return run(world, task, controller, iterations, noise=noise, seed=seed, progress=progress)


def cylinder_clearance(
    history,
    center=CYLINDER_CENTER,
    radius=CYLINDER_RADIUS,
    height=CYLINDER_HEIGHT,
    gripper_radius=0.005,
):
    """(T,) the distance from the gripper's sphere to the cylinder at each iteration, from
    the geometry (History.clearance is to the nearest obstacle, which is often the table)."""
    centres = history.gripper_poses[:, 0, :3, 3]
    sideways = np.hypot(centres[:, 0] - center[0], centres[:, 1] - center[1]) - radius
    above = centres[:, 2] - height
    outside = np.hypot(np.maximum(sideways, 0.0), np.maximum(above, 0.0))
    inside = np.minimum(np.maximum(sideways, above), 0.0)  # negative when inside
    return outside + inside - gripper_radius


def arm_winding(
    *, iterations=800, seed=0, base=None, world=None, model=None, progress=None, **controller
):
    """`rope_winding` with the rope held by a KUKA iiwa standing at `base` (chapter 12;
    `scenes.ARM_BASE` by default): the same task and parameters (`params.ROPE_WINDING`, varied
    by `controller`), commands in joint space (`dimrig.arm.ArmController`), its `model` one
    that learns nothing (`experiments.control`; None, the paper's). `world` may be an open
    ArmRope to use instead (and leave open), to inspect afterwards; its arm stands where the
    world was built, so give `base` to the ArmRope, not here."""
    params = ROPE_WINDING.varied(**controller)
    if world is not None and base is not None:
        raise ValueError("base must be None when world is given: build the ArmRope at the base")
    cylinder = CYLINDER
    task = Coverage(cylinder_targets(), covered=0.01)
    own = world is None
    if own:
        world = engine_world("arm", "bullet")(
            cylinder=cylinder, seed=seed, start=ROPE_START, base=ARM_BASE if base is None else base
        )
    try:
        arm = experiment_controller(world, params, model, seed=seed, arm=True)
        return run(world, task, arm, iterations, seed=seed, progress=progress)
    finally:
        if own:
            world.close()
