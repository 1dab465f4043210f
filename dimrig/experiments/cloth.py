"""Cloth: spreading it across a table (Section V.B, Figs. 5 and 7), folding it with a user
(Section V.C, Fig. 6) and compensating for excessive stretching (Section V.D, Fig. 8)."""

import numpy as np

from .. import _checks, run
from ..loop import Converged
from ..params import CLOTH_SPREADING, COLLABORATIVE
from ..scenes import TABLE, TABLE_HALF, TABLE_TOP, table_targets
from ..tasks import Coverage, Symmetry
from ..users import ScriptedUser
from ..worlds import book_engine, engine_world
from .control import experiment_controller

CLOTH_SIZE = 0.5  # the paper's 10 x 10 Bullet units
COVERED = 0.03  # a table target is covered within 3 cm of the 15 x 15 cloth (book/notes.md)
# The paper's cloth, 45 x 45 nodes 1.1 cm apart, covering a target within 1 cm. With the 15 x 15
# cloth's springs (40) and time step (1/240 s) it blows up in pybullet as it reaches the table
# (measured 2026-12-14: strain 1300 ten commands in). Springs of 120 let it settle with no pair
# past lambda. At 1/720 s a step (what --paper-scale ran until 2026-12-17) the cloth snags on
# the table's corners and comes apart for a few iterations at a time; at 1/1440 s it stays whole,
# and 8 + 4 sub-steps make a command cheaper than 12 + 18 at 1/720 s (the settings tried, their
# cost and their tears: benchmarks/README.md, benchmarks/cloth_settings.py).
PAPER_SCALE = dict(
    n=45,
    covered=0.01,
    cloth=dict(stiffness=120.0, dt=1.0 / 1440.0, steps_per_command=8, settle_steps=4),
)  # the experiment's size and coverage radius, and (`cloth`) the world's options apart
# The hanging cloth of Sections V.C and V.D on each engine (`collaborative_cloth` says why
# pybullet's is stiffer and lighter than the spreading one; MuJoCo's edges keep their lengths)
HANGING = {"bullet": dict(stiffness=100.0, mass=0.1), "mujoco": dict(mass=0.1)}
SETTLE_SECONDS = 50 * 10 / 240  # simulated time to let the laid cloth drape: 15 x 15's 50 commands
GRIPPER_RADIUS = 0.005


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
    noise=0.0,
    iterations=400,
    seed=0,
    n=15,
    covered=COVERED,
    pinch=2,
    jitter=0.0,
    converge=False,
    model=None,
    cloth=None,
    engine=None,
    progress=None,
    **controller,
):
    """Spread a 0.5 m square cloth across a 0.4 m square table with two grippers.

    The cloth starts flat, 3 cm above the table top and mostly off its near side (y < -0.2),
    and drapes over the edge when it settles; the grippers pinch the two corners of its far
    edge, which is over the table, and the targets are the table top (`table_targets`).

    The controller's parameters are `params.CLOTH_SPREADING`, varied by `controller` (k=7.0,
    rotation=False, ...). Rotation is on, with the rotation columns of J scaled by 50
    (Section V.B). Each gripper
    holds the `pinch` x `pinch` nodes at its corner (`corner_patch`) and sits at their
    centre, so Eq. 6's lever arms c(i, g) - v^g are the patch's half-spacing, not zero, and
    turning a gripper moves the cloth: the rotation columns of J are non-zero and the
    commands turn the grippers. With `pinch=1` a gripper sits on its one node, the lever arm
    is zero, and so are the rotation columns: rotation then does nothing (but amplify
    sensor noise, scaled by 50). `rotation=False` leaves rotation out.

    The paper's beta, 100 /unit -> 2000 /m, stops a gripper 0.35 mm from the table, and with
    steps of 2 mm (alpha * beta = 4) the grippers oscillate: with `beta=2000.0` we measured
    their heights turning back 345 times in 400 iterations (71 at 400 /m) and a gripper
    coming within 0.05 mm of the table top (1.7 mm at 400 /m). 400 /m with alpha = 2 mm keeps
    alpha * beta < 1 (chapter 6). A target is covered when
    a node is within 3 cm: our 15 x 15 nodes are 3.6 cm apart (the paper's 45 x 45, 1.1 cm,
    with 1 cm). 400 iterations by default. `jitter` (metres) moves
    where the cloth is laid, drawn from `seed`. `model` names the Jacobian model
    (`experiments.control`: None, the paper's at rate k; "fit", "ucb1", "kalman"; a learning
    model's spec, or a list of them for a bandit over models). `cloth`, a dict, goes to
    `BulletCloth` (its mass, stiffness, and the world's dt, steps_per_command, settle_steps):
    `PAPER_SCALE` holds the paper's 45 x 45 cloth, `cloth_spreading(**PAPER_SCALE)`.
    `engine` is the simulator: "bullet" (`worlds.BulletCloth`) or "mujoco"
    (`worlds.MujocoCloth`, whose options `cloth` then gives), None the book's
    (`worlds.book_engine`); the controller, the task and
    the loop are the same.
    The step clamp counts a radian of gripper rotation as `radian_length` metres, by default
    the paper's Bullet unit (`scenes.BULLET_UNIT`, 0.05 m: its clamp took one norm over Bullet
    units and radians); 1.0 takes the norm over metres and radians, as printed. With
    `converge=True` the run goes on until the coverage stops improving (`loop.Converged`:
    less than 1 point gained over the last 100 iterations), `iterations` then being a cap.
    Returns the History, whose `coverage` is the fraction of the table's targets covered.
    """
    params = CLOTH_SPREADING.varied(**controller)
    task = Coverage(table_targets(), covered=covered)
    grasp = [corner_patch(n, corner, pinch) for corner in (n * (n - 1), n * n - 1)]  # far edge
    corner = (-CLOTH_SIZE / 2, -0.6)
    with engine_world("cloth", engine)(
        n=n,
        size=CLOTH_SIZE,
        grasp=grasp,
        table=TABLE,
        corner=corner,
        height=TABLE_TOP + 0.03,
        seed=seed,
        jitter=jitter,
        **(cloth or {}),
    ) as world:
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


def table_clearance(history, half=TABLE_HALF, top=TABLE_TOP, gripper_radius=GRIPPER_RADIUS):
    """(T, G) the distance from each gripper's sphere to the table box, from the geometry
    (negative inside it): an independent check of Bullet's closest points."""
    centres = history.gripper_poses[:, :, :3, 3]
    low = np.array([-half, -half, 0.0])
    high = np.array([half, half, top])
    outside = np.linalg.norm(np.maximum(np.maximum(low - centres, centres - high), 0.0), axis=-1)
    inside = np.minimum(np.max(np.maximum(low - centres, centres - high), axis=-1), 0.0)
    return outside + inside - gripper_radius


def _corners(n):
    """Node indices of the cloth's corners: (near left, far left, near right, far right)."""
    return 0, n * (n - 1), n - 1, n * n - 1


def collaborative_cloth(n=14, height=0.8, *, pinch=1, model=None, engine=None, **controller):
    """The set-up of Sections V.C and V.D: (world, task, controller).

    A 0.5 m cloth of n x n nodes held flat in the air at its four corners, and left to
    settle: the user's grippers 0 and 1 on its left edge (x < 0; 0 the near corner), the
    robot's 2 and 3 on its right edge. The task is `Symmetry` about the fixed plane x = 0,
    halfway between them. The robot's controller moves grippers 2 and 3. The only obstacle is
    the floor, far below: at beta = 200 /m its gamma is e^-160. No avoidance between grippers
    (the paper's hand-off needs them to meet). Close the world when done (`with world:`).

    The controller's parameters are `params.COLLABORATIVE`, varied by `controller`
    (correction=False, rotation=True, ...), and `model` names its Jacobian model, one that
    learns nothing (a run with a user refuses one that learns; `experiments.control`).
    Translation only, a departure from Section V.C
    (which used rotation, unscaled). Each gripper starts on its corner node alone
    (`pinch=1`), where its rotation columns are zero;
    after the re-grasps of `folding_plan` it holds two or four nodes, and they are not. We
    measured the paper's way, `collaborative_folding(rotation=True)`: the same run until the
    first re-grasp, then rho at the ends of the user's next two pauses is 7.6 and 15.3 m,
    against 1.4 and 2.0 m translating. (Stretching, with no re-grasp, is the same either
    way.) Grippers that pinch 2 x 2 nodes from the start (`pinch=2`), as the spreading ones
    do, make pybullet's hanging cloth come apart when the user pulls: Section V.D's largest
    strain passes 4, with or without rotation and with or without Algorithm 1 (1.2 on one
    node without Algorithm 1). Both options stay, to measure that.

    The cloth is stiffer and lighter than the spreading one (springs 100, not 40; 0.1 kg,
    not 0.2): hung from its corners, the default cloth sags by 19 % strain, far past
    lambda, and Algorithm 1 then fights the sag all the time (we measured the robot drifting
    6 cm off its mirror image in the second fold). Lying on the table, the stiffer cloth's
    contacts go unstable in pybullet, so spreading keeps the default. `engine` is the
    simulator, None the book's (`worlds.book_engine`); MuJoCo's cloth is as light (`HANGING`).
    """
    params = COLLABORATIVE.varied(**controller)
    engine = engine or book_engine()
    world = engine_world("cloth", engine)(
        n=n,
        size=CLOTH_SIZE,
        grasp=[corner_patch(n, corner, pinch) for corner in _corners(n)],
        corner=(-CLOTH_SIZE / 2, -CLOTH_SIZE / 2),
        height=height,
        **HANGING[engine],
    )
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
    user=None,
    iterations=2000,
    seed=0,
    n=14,
    pause=40,
    speed=0.003,
    engine=None,
    progress=None,
    **cloth,
):
    """Fold a cloth twice with a user, by symmetry preservation (Section V.C).

    The set-up is `collaborative_cloth`. `user=None` is the `ScriptedUser` with
    `folding_plan`, its moves at `speed` metres an iteration and each followed by `pause`
    iterations, run through to the hand-off (`iterations` is only a bound: the user decides);
    any object with `n_grippers`, `done` and `twists(world)` can take its place. `cloth` are
    `collaborative_cloth`'s keywords (k, lam, alpha, rotation, pinch, model: translation only by
    default, and its docstring says why). Returns the History; its rows have every gripper,
    the user's first.
    """
    if user is None:
        user = ScriptedUser(folding_plan(n, pause=pause), speed=speed)
    world, task, controller = collaborative_cloth(n, engine=engine, **cloth)
    with world:
        return run(world, task, controller, iterations, seed=seed, user=user, progress=progress)


def symmetry_recovery(errors):
    """Section V.D's "the symmetry preservation is re-established", measured on a run's rho:
    (end / start, the share of the rise to its peak undone by the end, a verdict). We call it
    re-established when rho ends within twice its start, mostly re-established when at least
    90 % of the rise is undone but not that, and not re-established otherwise.

    >>> symmetry_recovery([0.1, 2.0, 0.15])[2]
    're-established'
    """
    errors = _checks.finite_array(errors, "errors")
    if errors.ndim != 1 or len(errors) < 2 or errors[0] <= 0:
        raise ValueError("errors must be a run's rho, at least two values, starting above 0")
    ratio = errors[-1] / errors[0]
    rise = errors.max() - errors[0]
    undone = (errors.max() - errors[-1]) / rise if rise > 0 else 1.0
    if ratio <= 2.0:
        verdict = "re-established"
    elif undone >= 0.9:
        verdict = "mostly re-established"
    else:
        verdict = "not re-established"
    return float(ratio), float(undone), verdict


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
    *, correction=True, iterations=2000, seed=0, n=14, engine=None, progress=None, **cloth
):
    """The user pulls the cloth past what it allows (Section V.D, Fig. 8).

    The set-up of `collaborative_cloth`, with the same symmetry task; the user follows
    `stretching_plan`. With the correction (Algorithm 1) the robot's far
    gripper gives way toward the centre instead of mirroring the pull; `correction=False`
    leaves Algorithm 1 out, and the cloth overstretches. History.stretch is the largest
    strain. `cloth` are `collaborative_cloth`'s keywords (k, lam, alpha, rotation, pinch,
    model). The
    whole plan takes about 200 iterations, a few seconds (`iterations` is only a bound).
    """
    user = ScriptedUser(stretching_plan(), speed=0.003)
    world, task, controller = collaborative_cloth(n, correction=correction, engine=engine, **cloth)
    with world:
        return run(world, task, controller, iterations, seed=seed, user=user, progress=progress)
