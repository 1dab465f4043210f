"""The contracts between the parts, written once: what a world, a task, a Jacobian model and
a user must have, and what `dimrig.run` needs of a controller.

Each is a `typing.Protocol`. A class meets one by having its members; the library's own
classes also name it as a base, which gives them the few members a contract fills in for
them (a world's `with` block, a task's coverage). `isinstance(thing, World)` checks that the
members are there (not what they do: `tests/test_interfaces.py` runs every implementation
through its contract). To add a world, a task or a model, fill one in: `worlds.RigidWorld`
is the smallest world, `tasks.Matching` the smallest task, `models.DiminishingRigidity` the
paper's model.

Numpy only, like the paper's core: a world's contract names no simulator.
"""

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from . import _checks

JOINTS = ("joints",)  # the dofs of a world moved by joint steps (an arm), not by twists
ALL_DOFS = (0, 1, 2, 3, 4, 5)  # the dofs of a world whose grippers move freely, every twist
# An intact object's points spread over at most sqrt(3) times its natural size (the diagonal
# of its rest shape's bounding box): past 3 times, the simulator has blown it apart.
BLOWN_UP = 3.0


class SimulationError(RuntimeError):
    """A world's simulation blew up: a point became NaN, or the object spread far past its
    natural size. A world raises it rather than hand the controller what no object does."""


@runtime_checkable
class World(Protocol):
    """The simulator as a black box: the robot and the object, as a controller may know them.

    rest_points  (P, 3) the object's natural, undeformed shape
    edges        (E, 2) the natural shape's connectivity, or None (distances are then
                 Euclidean, the paper's footnote 1)
    grasped      one index array per gripper, the points it holds (the sets C_g)
    dofs         the twist components (of vx, vy, vz, wx, wy, wz: 0-5) the grippers can
                 move, such as (0, 1, 5) in the plane; `JOINTS` for a world moved by joint
                 steps
    dt, steps_per_command, settle_steps
                 its timing: a command is carried out in `steps_per_command` steps of `dt`
                 simulated seconds, then the object settles for `settle_steps` more (at
                 most, in a world that stops once the object is still); a world without
                 simulated time has dt 0
    layout       where the object lies before the world is built (`worlds.layout`: a rope's
                 RopeLayout, its capsules and their segment; a cloth's ClothLayout), or None
                 for an object of another kind (the planar rope's nodes, a rigid body)

    `sense_points()` gives the (P, 3) true positions (the loop adds the sensor's noise);
    `gripper_poses()` the (G, 4, 4) world-from-gripper transforms; `closest(g)` the pair
    (point of gripper g, point of its nearest obstacle), or None with no obstacle.
    `move_grippers(qdot)` applies (G, 6) twists (the translation in the world frame, the
    rotation in the gripper's own) and lets the object settle, quasi-static; a twist in a
    component outside `dofs` is refused (`checked_command`). `grasp(g, indices)` puts
    gripper g (a new one when g == G) on those points, `release(g)` opens it
    (`checked_grasp`, `checked_gripper`). A world that blows up raises SimulationError.
    `close()` lets go of the simulator; afterwards every method raises RuntimeError. In a
    `with` block, the block's end closes it.
    """

    rest_points: np.ndarray
    edges: object
    grasped: list
    dofs: tuple
    dt: float
    steps_per_command: int
    settle_steps: int
    layout: object

    def sense_points(self): ...

    def gripper_poses(self): ...

    def closest(self, g): ...

    def move_grippers(self, qdot): ...

    def grasp(self, g, indices): ...

    def release(self, g): ...

    def close(self): ...

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def checked_gripper(g, n_grippers, new=False):
    """`g` as a gripper index of a world with `n_grippers`: below it, or equal to it where
    `new` (a grasp by a gripper not yet there adds one). Raises ValueError naming g."""
    bound = n_grippers + 1 if new else n_grippers
    if isinstance(g, bool) or not isinstance(g, (int, np.integer)) or not 0 <= g < bound:
        closing = "]" if new else ")"
        raise ValueError(f"g must be a gripper index in [0, {n_grippers}{closing}, got {g!r}")
    return int(g)


def checked_grasp(indices, n_points):
    """The point indices of a grasp, as an index array: at least one, each an integer in
    [0, n_points). Raises ValueError naming `indices`."""
    return _checks.grasp_sets([indices], n_points, "indices")[0]


def checked_command(qdot, n_grippers, dofs):
    """(G, 6) twists for a world whose grippers move in the components `dofs` alone: finite,
    of that shape, and zero elsewhere. Raises ValueError naming qdot."""
    qdot = _checks.finite_array(qdot, "qdot", (n_grippers, 6))
    others = np.setdiff1d(np.arange(6), dofs)
    if np.any(qdot[:, others] != 0):
        raise ValueError(
            f"qdot: this world's grippers move in components {tuple(dofs)} only, the others "
            "must be zero (build the Controller with dofs=world.dofs)"
        )
    return qdot


def checked_sane(points, rest_points, name):
    """`points`, a world's sensed points, if its simulation has not blown up; otherwise raise
    SimulationError naming the world `name`: a point is NaN, or the points spread over more
    than `BLOWN_UP` times the object's natural size (the diagonal of `rest_points`' bounding
    box), which no intact object can (its points stay within its geodesic diameter of each
    other). Tears short of that are recorded, not raised: see `History.torn`."""
    points = np.asarray(points, dtype=float)
    natural = float(np.linalg.norm(np.ptp(rest_points, axis=0)))
    if not np.all(np.isfinite(points)):
        raise SimulationError(
            f"{name} blew up (a point is NaN): lower dt, the step alpha or the stiffness"
        )
    spread = float(np.linalg.norm(np.ptp(points, axis=0)))
    if spread > BLOWN_UP * natural:
        raise SimulationError(
            f"{name} blew up: its points spread over {spread:.3g} m, more than {BLOWN_UP} times "
            f"its natural size ({natural:.3g} m); lower dt, the step alpha or the stiffness"
        )
    return points


@dataclass(frozen=True)
class Evaluation:
    """A task's answers for one set of points: its targets (T, 3), the desired displacement
    (P, 3), rho and the coverage (`Task`)."""

    targets: np.ndarray
    desired: np.ndarray
    error: float
    coverage: float


@runtime_checkable
class Task(Protocol):
    """What the controller is asked to do (Section V): GetTargets, DesiredDisplacement, rho.

    `targets(points)` -> (T, 3) the targets for the sensed points; `desired(points,
    targets)` -> (P, 3) the displacement the task asks of each point; `error(points,
    targets)` -> rho, a float, the number the run drives down; `coverage(points, targets)`
    -> the fraction of targets covered, NaN for a task that has no such notion (the
    default). `evaluate(points)` is all four at once, as an `Evaluation`: what `dimrig.run`
    asks, once per set of points (the default asks the four in turn; a task whose answers
    share a computation, `tasks.Coverage`'s nearest points, does it once).
    """

    def targets(self, points): ...

    def desired(self, points, targets): ...

    def error(self, points, targets): ...

    def coverage(self, points, targets):
        return float("nan")

    def evaluate(self, points):
        targets = self.targets(points)
        return Evaluation(
            targets,
            self.desired(points, targets),
            self.error(points, targets),
            self.coverage(points, targets),
        )


@runtime_checkable
class JacobianModel(Protocol):
    """J~, the (3P, 6G) map from the grippers' twists to the points' motion (Section IV).

    n_points, n_grippers  its size; grasped, one index array per gripper (setting it is a
    re-grasp: a model that cannot raises ValueError and stays as it was); `k`, its rigidity
    rate of Eq. 4 per metre (NaN for a model without one); `learns`, whether `observe`
    changes it or a model it holds (a run with a user refuses a model that learns: it would
    put the user's moves down to the robot). `jacobian(points, gripper_poses)` -> (3P, 6G)
    for the sensed state; `observe(points_before, gripper_poses_before, twists,
    points_after, rho=None)` is told after every move what the (G, 6) twists did, and rho =
    (before, after), the task's error on the sensed points around the move (`dimrig.run`
    always gives it; a model that needs it, a bandit, refuses None).
    """

    n_points: int
    n_grippers: int
    grasped: list
    k: float
    learns: bool

    def jacobian(self, points, gripper_poses): ...

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None): ...


@runtime_checkable
class User(Protocol):
    """A person in the loop (Sections V.C-D), who moves the world's first `n_grippers`.

    `twists(world)` looks at the world and gives their (n_grippers, 6) twists for this
    iteration (it may also re-grasp, for both sides, as the paper's experimenter did);
    `done` is True once they are finished, which ends the run.
    """

    n_grippers: int
    done: bool

    def twists(self, world): ...


@runtime_checkable
class Controlling(Protocol):
    """What `dimrig.run` needs of a controller (`Controller`, `arm.ArmController`).

    dofs        what its commands move: twist components, or `JOINTS`; a world must take
                them
    n_grippers  the grippers it moves (the world's last ones, after a user's)
    grasped     their grasp; `run` sets it when a user re-grasps
    model       its Jacobian model, told every move; `k` that model's rate (History.k)
    stretch_limits  the natural distances and lambda, by which History.stretch is measured
    `step(points, gripper_poses, desired, closest)` -> the command for this iteration.
    """

    dofs: object
    n_grippers: int
    grasped: list
    model: JacobianModel
    k: float
    stretch_limits: object

    def step(self, points, gripper_poses, desired, closest=None): ...
