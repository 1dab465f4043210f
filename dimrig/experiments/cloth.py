"""Cloth: spreading it across a table (Section V.B, Figs. 5 and 7), folding it with a user
(Section V.C, Fig. 6) and compensating for excessive stretching (Section V.D, Fig. 8)."""

import numpy as np

from .. import _checks, run
from ..loop import Converged
from ..params import CLOTH_SPREADING, COLLABORATIVE, as_params
from ..scenes import TABLE, TABLE_TOP, table_targets
from ..tasks import Coverage, Symmetry
from ..users import ScriptedUser
from ..worlds import book_engine, engine_world, open_world
from .control import experiment_controller

CLOTH_SIZE = 0.5  # the paper's 10 x 10 Bullet units
COVERED = 0.03  # a table target is covered within 3 cm of the 15 x 15 cloth (book/notes.md)
# A cloth of 45 x 45 nodes 1.1 cm apart, covering a target within 1 cm (the paper's size,
# `book/notes.md`), as `cloth_spreading(**PAPER_SCALE)`. pybullet's cloth that fine needs stiffer
# springs and a shorter time step than the 15 x 15 one to reach the table whole: the settings
# tried, their cost and their tears are in benchmarks/README.md (benchmarks/cloth_settings.py).
PAPER_SCALE = dict(
    n=45,
    covered=0.01,
    world_options=dict(stiffness=120.0, dt=1.0 / 1440.0, steps_per_command=8, settle_steps=4),
)
# The hanging cloth of Sections V.C and V.D on each engine (`collaborative_cloth` says why
# pybullet's is stiffer and lighter than the spreading one; MuJoCo's edges keep their lengths)
HANGING = {"bullet": dict(stiffness=100.0, mass=0.1), "mujoco": dict(mass=0.1)}
SETTLE_SECONDS = 50 * 10 / 240  # simulated time to let the laid cloth drape: 15 x 15's 50 commands


def corner_patch(n, corner, pinch=2):
    """The `pinch` x `pinch` nodes of an n x n cloth at one of its corner nodes: what a gripper
    pinching that corner holds. `pinch=1` is the corner node alone.

    >>> corner_patch(4, 15).tolist()            # the far right corner of a 4 x 4 grid
    [10, 11, 14, 15]
    """
    n = _checks.count(n, "n", minimum=2)
    pinch = _checks.count(pinch, "pinch")
    if pinch > n:
        raise ValueError(f"pinch must be at most n = {n}, got {pinch}")
    if corner not in _corners(n):
        raise ValueError(f"corner must be a corner node of the {n} x {n} grid, got {corner!r}")
    column, row = corner % n, corner // n
    columns = range(column, column + pinch) if column == 0 else range(column - pinch + 1, n)
    rows = range(row, row + pinch) if row == 0 else range(row - pinch + 1, n)
    return np.array(sorted(j * n + i for j in rows for i in columns))


def cloth_spreading(
    *,
    params=CLOTH_SPREADING,
    noise=0.0,
    iterations=400,
    seed=0,
    n=15,
    covered=COVERED,
    pinch=2,
    jitter=0.0,
    converge=False,
    model=None,
    world_options=None,
    engine=None,
    progress=None,
):
    """Spread a 0.5 m square cloth of n x n nodes across a 0.4 m square table with two grippers.

    The cloth starts flat, 3 cm above the table top and mostly off its near side (y < -0.2),
    and drapes over the edge when it settles; the grippers pinch the two corners of its far
    edge, which is over the table, and the targets are the table top (`table_targets`), each
    covered when a node is within `covered` metres.

    `params` are the controller's parameters (`params.ControllerParams`, or a dict of the
    fields that vary the preset): by default `params.CLOTH_SPREADING`, which says why its
    beta and its rotation differ from the paper's printed values. Each gripper holds the
    `pinch` x `pinch` nodes at its corner (`corner_patch`) and sits at their centre, so that
    Eq. 6's lever arms are not zero and turning a gripper moves the cloth; with `pinch=1` the
    rotation columns of J are zero and rotation does nothing. `jitter` (metres) moves where
    the cloth is laid, drawn from `seed`. `model` names the Jacobian model
    (`experiments.control`). `engine` is the simulator ("bullet": `worlds.BulletCloth`,
    "mujoco": `worlds.MujocoCloth`, None: the book's), `world_options` its other keywords (a
    dict: mass, stiffness, dt, ...; `PAPER_SCALE` holds the paper's 45 x 45 cloth). With
    `converge=True` the run goes on until the coverage stops improving (`loop.Converged`),
    `iterations` then being a cap. Returns the History, whose `coverage` is the fraction of the
    table's targets covered.
    """
    params = as_params(params, CLOTH_SPREADING)
    task = Coverage(table_targets(), covered=covered)
    grasp = [corner_patch(n, corner, pinch) for corner in (n * (n - 1), n * n - 1)]  # far edge
    scene = dict(
        n=n,
        size=CLOTH_SIZE,
        grasp=grasp,
        table=TABLE,
        corner=(-CLOTH_SIZE / 2, -0.6),
        height=TABLE_TOP + 0.03,
        seed=seed,
        jitter=jitter,
    )
    with open_world(engine_world("cloth", engine), world_options, **scene) as world:
        settle(world, settle_commands(world))
        controller = experiment_controller(world, params, model, seed=seed)
        stop = Converged() if converge else None
        return run(
            world,
            task,
            controller,
            iterations,
            noise=noise,
            seed=seed,
            progress=progress,
            stop=stop,
        )


def settle_commands(world):
    """How many still commands give `world` `SETTLE_SECONDS` of simulated time to settle in."""
    command = world.dt * (world.steps_per_command + world.settle_steps)
    return max(1, round(SETTLE_SECONDS / command))


def settle(world, commands):
    """Let the object come to rest with the grippers still."""
    still = np.zeros((len(world.grasped), 6))
    for _ in range(commands):
        world.move_grippers(still)


def _corners(n):
    """Node indices of the cloth's corners: (near left, far left, near right, far right)."""
    return 0, n * (n - 1), n - 1, n * n - 1


def collaborative_cloth(
    n=14,
    height=0.8,
    *,
    params=COLLABORATIVE,
    pinch=1,
    model=None,
    world_options=None,
    engine=None,
):
    """The set-up of Sections V.C and V.D: (world, task, controller).

    A 0.5 m cloth of n x n nodes held flat in the air at its four corners, and left to
    settle: the user's grippers 0 and 1 on its left edge (x < 0; 0 the near corner), the
    robot's 2 and 3 on its right edge. The task is `Symmetry` about the fixed plane x = 0,
    halfway between them. The robot's controller moves grippers 2 and 3. The only obstacle is
    the floor, far below: at beta = 200 /m its gamma is e^-160. No avoidance between grippers
    (the paper's hand-off needs them to meet). Close the world when done (`with world:`).

    `params` are the controller's parameters (`params.ControllerParams`, or a dict of the
    fields that vary the preset): by default `params.COLLABORATIVE`, translation only, a
    departure from Section V.C, which used rotation (`book/notes.md` has what rotation does to
    the folds here). `model` names its Jacobian model, one that learns nothing (a run with a
    user refuses one that learns; `experiments.control`). Each gripper starts holding the
    `pinch` x `pinch` nodes at its corner (`corner_patch`). The cloth hangs from its corners,
    so it is stiffer and lighter than the spreading one (`HANGING`, per engine), or it would
    sag past lambda and Algorithm 1 would fight the sag all the time; `world_options` (a dict)
    change the world's keywords from there. `engine` is the simulator, None the book's
    (`worlds.book_engine`).
    """
    params = as_params(params, COLLABORATIVE)
    engine = engine or book_engine()
    scene = dict(
        n=n,
        size=CLOTH_SIZE,
        grasp=[corner_patch(n, corner, pinch) for corner in _corners(n)],
        corner=(-CLOTH_SIZE / 2, -CLOTH_SIZE / 2),
        height=height,
    )
    options = HANGING[engine] | (world_options or {})
    world = open_world(engine_world("cloth", engine), options, **scene)
    try:
        task = Symmetry(world.rest_points, plane_point=[0, 0, height], plane_normal=[1, 0, 0])
        settle(world, 50)
        controller = experiment_controller(world, params, model, user_grippers=2)
    except Exception:
        world.close()
        raise
    return world, task, controller


def folding_plan(n=14, height=0.8, size=CLOTH_SIZE, pause=40):
    """The two folds and the hand-off of Section V.C, for the cloth of `collaborative_cloth`.

    1. The user's far gripper swings its corner over, in a half circle, onto the near corner
       (the robot mirrors it); both sides re-grasp: the near gripper takes both corners, the
       far one the middle of the folded edge.
    2. The user lays the folded edge out straight, then brings both grippers to the plane of
       symmetry, where the robot's are (the robot mirrors, so the cloth folds in half again).
    3. Hand-off: the user's grippers take the robot's points too and the robot lets go.
    Each move ends with `pause` iterations for the robot to catch up.
    """
    half = size / 2
    near_left, far_left, near_right, far_right = _corners(n)
    middle = [n * (n // 2 - 1), n * (n // 2)]  # the left edge's middle nodes
    robot_middle = [m + n - 1 for m in middle]  # and the right edge's
    near = np.array([-half, -half, height])
    swing = [
        [near, [-half, half * np.cos(a), height + half * np.sin(a)]]
        for a in np.linspace(0.0, np.pi, 13)[1:]
    ]
    swing[-1][1] = near + [0.0, 0.02, 0.02]  # just beside the near corner
    plan = [("move", np.array(waypoint)) for waypoint in swing]
    plan += [
        ("wait", pause),
        (
            "grasp",
            {
                0: [near_left, far_left],
                1: middle,
                2: [near_right, far_right],
                3: robot_middle,
            },
        ),
        ("move", np.array([near, [-half, 0.0, height]])),
        ("wait", pause),
        ("move", np.array([[-0.02, -half, height], [-0.02, 0.0, height]])),
        ("wait", pause),
        ("grasp", {0: [near_left, far_left, near_right, far_right], 1: middle + robot_middle}),
        ("release", [2, 3]),
    ]
    return plan


def collaborative_folding(
    *,
    params=COLLABORATIVE,
    user=None,
    iterations=2000,
    seed=0,
    n=14,
    pause=40,
    speed=0.003,
    pinch=1,
    model=None,
    world_options=None,
    engine=None,
    progress=None,
):
    """Fold a cloth twice with a user, by symmetry preservation (Section V.C).

    The set-up is `collaborative_cloth`, to which `params`, `pinch`, `model`, `world_options`
    and `engine` go. `user=None` is the `ScriptedUser` with `folding_plan`, its moves at
    `speed` metres an iteration and each followed by `pause` iterations, run through to the
    hand-off (`iterations` is only a bound: the user decides); any object with `n_grippers`,
    `done` and `twists(world)` can take its place. Returns the History; its rows have every
    gripper, the user's first.
    """
    if user is None:
        user = ScriptedUser(folding_plan(n, pause=pause), speed=speed)
    world, task, controller = collaborative_cloth(
        n, params=params, pinch=pinch, model=model, world_options=world_options, engine=engine
    )
    with world:
        return run(world, task, controller, iterations, seed=seed, user=user, progress=progress)


def stretching_plan(pull=0.15, height=0.8, size=CLOTH_SIZE, pause=40):
    """Section V.D: the user's far gripper pulls its corner `pull` metres away from the
    centre (-x, away from the robot), holds, and comes back; its near gripper stays."""
    half = size / 2
    near, far = [-half, -half, height], [-half, half, height]
    return [
        ("wait", pause // 2),
        ("move", np.array([near, [-half - pull, half, height]])),
        ("wait", pause),
        ("move", np.array([near, far])),
        ("wait", pause),
    ]


def stretching_compensation(
    *,
    params=COLLABORATIVE,
    iterations=2000,
    seed=0,
    n=14,
    pinch=1,
    model=None,
    world_options=None,
    engine=None,
    progress=None,
):
    """The user pulls the cloth past what it allows (Section V.D, Fig. 8).

    The set-up of `collaborative_cloth` (to which `params`, `pinch`, `model`, `world_options`
    and `engine` go), with the same symmetry task; the user follows `stretching_plan`, about
    200 iterations (`iterations` is only a bound). With the correction (Algorithm 1, the
    preset's) the robot's far gripper gives way toward the centre instead of mirroring the
    pull; `params={"correction": False}` leaves Algorithm 1 out, and the cloth overstretches.
    History.stretch is the largest strain.
    """
    user = ScriptedUser(stretching_plan(), speed=0.003)
    world, task, controller = collaborative_cloth(
        n, params=params, pinch=pinch, model=model, world_options=world_options, engine=engine
    )
    with world:
        return run(world, task, controller, iterations, seed=seed, user=user, progress=progress)
