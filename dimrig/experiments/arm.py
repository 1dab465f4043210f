"""The rope of Section V.A held by a robot arm (chapter 12), on pybullet."""

from .. import run
from ..arm import ArmController
from ..params import ROPE_WINDING, as_params
from ..scenes import ARM_BASE, CYLINDER, ROPE_START, cylinder_targets
from ..tasks import Coverage
from ..worlds import engine_world
from .control import experiment_controller


def arm_winding(
    *, params=ROPE_WINDING, iterations=800, seed=0, base=None, world=None, model=None, progress=None
):
    """`rope_winding` with the rope held by a KUKA iiwa standing at `base` (chapter 12;
    `scenes.ARM_BASE` by default): the same task and parameters (`params`, by default
    `params.ROPE_WINDING`, as in `rope_winding`), commands in joint space
    (`dimrig.arm.ArmController`, given the world's arm kinematics), its `model` one that
    learns nothing (`experiments.control`; None, the paper's). `world` may be an open ArmRope
    to use instead (and leave open), to inspect afterwards; its arm stands where the world
    was built, so give `base` to the ArmRope, not here."""
    params = as_params(params, ROPE_WINDING)
    if world is not None and base is not None:
        raise ValueError("base must be None when world is given: build the ArmRope at the base")
    task = Coverage(cylinder_targets(), covered=0.01)
    own = world is None
    if own:
        world = engine_world("arm", "bullet")(
            cylinder=CYLINDER, seed=seed, start=ROPE_START, base=ARM_BASE if base is None else base
        )
    try:
        controller = experiment_controller(world, params, model, seed=seed)
        arm = ArmController(
            controller, world.arm_jacobian, world.joints, world.limits, world.max_joint_step
        )
        return run(world, task, arm, iterations, seed=seed, progress=progress)
    finally:
        if own:
            world.close()
