"""Winding a rope around a cylinder: Section V.A and Figs. 2-4."""

from .. import run
from ..params import ROPE_WINDING, as_params
from ..scenes import (
    CYLINDER_CENTER,
    CYLINDER_HEIGHT,
    CYLINDER_RADIUS,
    ROPE_START,
    cylinder_targets,
)
from ..tasks import Coverage
from ..worlds import engine_world, open_world
from .control import experiment_controller


def rope_winding(
    *,
    params=ROPE_WINDING,
    noise=0.0,
    iterations=800,
    seed=0,
    cylinder_radius=CYLINDER_RADIUS,
    cylinder_center=CYLINDER_CENTER,
    covered=0.01,
    jitter=0.0,
    model=None,
    world_options=None,
    engine=None,
    progress=None,
):
    """Wind the paper's rope (1.25 m, 50 capsules) around a cylinder beside its middle.

    The rope lies along x, centred on x = 0, held at its end x = -0.625 m; the cylinder
    stands at `cylinder_center`, beside the middle of the rope, so that the points the
    targets pull on first are far from the gripper, as Section V.A describes.

    `params` are the controller's parameters (`params.ControllerParams`, or a dict of the
    fields that vary the preset): by default `params.ROPE_WINDING`, the paper's in metres.
    `jitter` (metres) moves where the rope is laid, drawn from `seed`, as the noise is.
    `model` names the Jacobian model (`experiments.control`: None, the paper's at rate k;
    "fit", "ucb1", "kalman" to tune k as the run goes; a learning model's spec, or a list of
    them for a bandit over models). `engine` is the simulator: "bullet" (`worlds.BulletRope`,
    the paper's) or "mujoco" (`worlds.MujocoRope`), None the book's (`worlds.book_engine`);
    `world_options` are its other keywords (a dict: mass, friction, ...). The controller, the
    task and the loop are the same on either. Returns the run's History.
    """
    params = as_params(params, ROPE_WINDING)
    cylinder = (*cylinder_center, cylinder_radius, CYLINDER_HEIGHT)
    task = Coverage(cylinder_targets(cylinder_center, cylinder_radius), covered=covered)
    scene = dict(cylinder=cylinder, seed=seed, start=ROPE_START, jitter=jitter)
    with open_world(engine_world("rope", engine), world_options, **scene) as world:
        controller = experiment_controller(world, params, model, seed=seed)
        return run(world, task, controller, iterations, noise=noise, seed=seed, progress=progress)
