"""The finite-difference Jacobian, measured (Section IV.A, chapter 11).

Section IV.A says that estimating J by perturbing each gripper degree of freedom in a
simulator is unreliable, sensitive to the perturbation size and slow. Here it is measured.
Column j of J is the points' displacement after a command of h along degree of freedom j,
divided by h, each from the same state. Bullet cannot save a deformable world's state
(book/notes.md, 'pybullet'), so every column restarts the world: a fresh world, the commands
so far replayed (pybullet is deterministic), then the perturbation. That is the cost.
"""

import time

import numpy as np

from ..params import CLOTH_SPREADING, ROPE_WINDING
from ..scenes import ROPE_START
from ..worlds import engine_world
from .control import experiment_controller


def _steps_per_command(world):
    return world.steps_per_command + world.settle_steps


def replay(make_world, commands):
    """A fresh world with `commands` (each (G, 6)) applied: the state to perturb from."""
    world = make_world()
    try:
        for command in commands:
            world.move_grippers(command)
    except BaseException:
        world.close()
        raise
    return world


def _after(make_world, commands, command):
    """The points after `commands` and then `command`, in a fresh world; and its poses
    before that last command."""
    with replay(make_world, commands) as world:
        poses = world.gripper_poses()
        before = world.sense_points()
        world.move_grippers(command)
        return world.sense_points(), before, poses


def finite_difference_jacobian(make_world, commands, h, dofs=None):
    """(J, cost): the (3P, 6G) finite-difference Jacobian at the state `commands` reach, with
    perturbation h (metres or radians), and its cost: simulation steps and seconds.

    Column j is (p(h e_j) - p(0)) / h: the points after a command of h along degree of
    freedom j, less the points after a command of nothing from the same state, so that what
    the object would have done anyway (a cloth still swinging) is not put down to the
    command. Only the columns of `dofs` (default: every twist component the world allows)
    are estimated; the others are zero, as the controller's are.
    """
    start = time.perf_counter()
    with replay(make_world, commands) as world:  # the still run, p(0)
        G = len(world.grasped)
        dofs = np.asarray(world.dofs if dofs is None else dofs)
        per_command = _steps_per_command(world)
        still = np.zeros((G, 6))
        world.move_grippers(still)
        base = world.sense_points()
    J = np.zeros((3 * len(base), 6 * G))
    for g in range(G):
        for j in dofs:
            nudge = still.copy()
            nudge[g, j] = h
            J[:, 6 * g + j] = ((_after(make_world, commands, nudge)[0] - base) / h).ravel()
    steps = (1 + len(dofs) * G) * (len(commands) + 1) * per_command
    return J, {"steps": steps, "seconds": time.perf_counter() - start}


def prediction_errors(make_world, commands, command, sizes, controller):
    """How well each Jacobian predicts what `command` does from the state `commands` reach.

    The motion the command causes is p(command) - p(0), as in `finite_difference_jacobian`.
    Returns {"fd": [relative error for each h in `sizes`], "rigidity": the diminishing-
    rigidity Jacobian's (the `controller`'s) relative error, "cost": [cost of each fd J],
    "motion": the caused motion}. The relative error is |J qdot - dp| / |dp| over all points:
    1 is no better than predicting no motion at all.
    """
    moved, before, poses = _after(make_world, commands, command)
    still = _after(make_world, commands, np.zeros_like(command))[0]
    motion = moved - still
    size = np.linalg.norm(motion)

    def error(J):
        return float(np.linalg.norm(J @ np.ravel(command) - motion.ravel()) / size)

    fd, costs = [], []
    for h in sizes:
        J, cost = finite_difference_jacobian(make_world, commands, h)
        fd.append(error(J))
        costs.append(cost)
    rigidity = error(controller.jacobian(before, poses))
    return {"fd": fd, "rigidity": rigidity, "cost": costs, "motion": motion}


def rope_world(engine=None):
    """The rope of `rope_winding`, without its cylinder, on `engine` (None: the book's): a
    fresh one each call."""
    return engine_world("rope", engine)(start=ROPE_START)


def cloth_world(n=10, engine=None):
    """A cloth held at two corners in the air, as for `cloth_spreading` but smaller."""
    cloth = engine_world("cloth", engine)
    return cloth(n=n, size=0.5, grasp=[[n * (n - 1)], [n * n - 1]], height=0.6)


def finite_difference_study(
    which="rope", sizes=(1e-4, 1e-3, 3e-3, 1e-2, 3e-2), history=10, seed=0, engine=None
):
    """Section IV.A's objection on the rope or the cloth: the state after `history` random
    commands of 5 mm, and one more command to predict, on `engine` (None: the book's).
    Returns `prediction_errors`' dict with the sizes, the k used and the cost per iteration
    of the diminishing-rigidity J."""
    rng = np.random.default_rng(seed)

    def make_world():
        return rope_world(engine) if which == "rope" else cloth_world(engine=engine)

    with make_world() as world:
        G, dofs = len(world.grasped), np.asarray(world.dofs)
        # the experiments' J: the rope's translation only, the cloth's with its rotation columns
        # unscaled (what a twist does to the points, not what the controller should ask)
        params = ROPE_WINDING if which == "rope" else CLOTH_SPREADING.varied(rotation_scale=1.0)
        controller = experiment_controller(world, params.varied(alpha=0.01))
        k = params.k

    def random_command():
        command = np.zeros((G, 6))
        command[:, :3] = rng.normal(0.0, 1.0, (G, 3))
        command *= 0.005 / np.linalg.norm(command)
        if which == "rope":
            command[:, 2] = np.abs(command[:, 2])  # lift, do not press into the table
        return command

    commands = [random_command() for _ in range(history)]
    result = prediction_errors(make_world, commands, random_command(), sizes, controller)
    with replay(make_world, commands) as world:
        points, poses = world.sense_points(), world.gripper_poses()
        start = time.perf_counter()
        for _ in range(20):
            controller.jacobian(points, poses)
        result["rigidity_seconds"] = (time.perf_counter() - start) / 20
    result.update(sizes=list(sizes), k=k, dofs=dofs.tolist())
    return result
