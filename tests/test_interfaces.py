"""The contracts of dimrig.interfaces, one test each over every implementation the library
has: worlds, tasks, Jacobian models, users and controllers."""

import numpy as np
import pytest
from helpers import chain, world_class

import dimrig
from dimrig import interfaces, models, tuning
from dimrig.arm import ArmController
from dimrig.experiments import collaborative_cloth, folding_plan
from dimrig.interfaces import JOINTS, Controlling, JacobianModel, Task, User, World
from dimrig.params import ROPE_WINDING, ControllerParams
from dimrig.scenes import CYLINDER
from dimrig.tasks import Coverage, Matching, Symmetry
from dimrig.users import ScriptedUser, WidgetUser
from dimrig.worlds import PlanarRope, RigidWorld, installed

# each engine an optional extra: its worlds skipped where it is not installed
WORLDS = {
    "planar rope": lambda: PlanarRope(n=10, length=0.5, obstacles=[(0.2, 0.2, 0.05)]),
    "bullet rope": lambda: world_class("BulletRope")(n=10, length=0.25, cylinder=CYLINDER),
    "bullet cloth": lambda: world_class("BulletCloth")(n=5, size=0.2),
    "mujoco rope": lambda: world_class("MujocoRope")(n=10, length=0.25, cylinder=CYLINDER),
    "mujoco cloth": lambda: world_class("MujocoCloth")(
        n=5, size=0.2, table=(0.1, 0.1, 0.2, 0.2, 0.1)
    ),
    "arm rope": lambda: world_class("ArmRope")(n=10, length=0.25, start=(0.3, 0.0)),
    "rigid": lambda: RigidWorld(chain(4, 0.3), np.eye(4), obstacles=[((0.0, 0.5, 0.0), 0.1)]),
}


def _command(world, scale=0.0):
    """A command the world takes: a twist in each of its dofs, or a step of each joint."""
    if tuple(world.dofs) == JOINTS:
        return np.full((1, len(world.joints())), scale * 0.01)
    qdot = np.zeros((len(world.grasped), 6))
    qdot[:, list(world.dofs)] = scale * 0.002
    return qdot


@pytest.mark.parametrize("make", WORLDS.values(), ids=WORLDS.keys())
def test_every_world_keeps_the_world_contract(make):
    with make() as world:
        assert isinstance(world, World)
        P, G = len(world.rest_points), len(world.grasped)
        assert world.rest_points.shape == (P, 3) and np.all(np.isfinite(world.rest_points))
        if world.edges is not None:
            edges = np.asarray(world.edges)
            assert edges.shape[1] == 2 and edges.min() >= 0 and edges.max() < P
        assert tuple(world.dofs) == JOINTS or set(world.dofs) <= set(range(6))
        assert all(np.issubdtype(np.asarray(held).dtype, np.integer) for held in world.grasped)
        assert world.dt >= 0 and isinstance(world.dt, float)
        assert isinstance(world.steps_per_command, int) and world.steps_per_command >= 1
        assert isinstance(world.settle_steps, int) and world.settle_steps >= 0
        if world.layout is not None:
            np.testing.assert_array_equal(world.layout.rest_points, world.rest_points)
        assert world.sense_points().shape == (P, 3)
        poses = world.gripper_poses()
        assert poses.shape == (G, 4, 4)
        np.testing.assert_allclose(
            poses[:, :3, :3] @ poses[:, :3, :3].transpose(0, 2, 1),
            np.tile(np.eye(3), (G, 1, 1)),
            atol=1e-6,
        )
        for g in range(G):
            pair = world.closest(g)
            assert pair is None or (np.shape(pair[0]) == (3,) and np.shape(pair[1]) == (3,))

        before = world.gripper_poses()
        world.move_grippers(_command(world, scale=1.0))
        assert not np.allclose(world.gripper_poses(), before)  # the command moved a gripper
        assert np.all(np.isfinite(world.sense_points()))
        if tuple(world.dofs) != JOINTS and len(world.dofs) < 6:
            outside = np.zeros((G, 6))
            outside[:, sorted(set(range(6)) - set(world.dofs))[0]] = 0.001
            with pytest.raises(ValueError, match="qdot"):
                world.move_grippers(outside)

        with pytest.raises(ValueError, match="indices"):
            world.grasp(0, [P])
        with pytest.raises(ValueError, match="g must be a gripper index"):
            world.release(G)
        held = np.array(world.grasped[0])
        world.release(0)
        assert len(world.grasped[0]) == 0
        world.grasp(0, held)
        np.testing.assert_array_equal(world.grasped[0], held)
    with pytest.raises(RuntimeError, match="closed"):
        world.sense_points()


@pytest.mark.parametrize("kind", ["rope", "cloth"])
def test_every_engines_world_of_a_kind_takes_its_layouts_arguments(kind):
    import inspect

    from dimrig.worlds import ENGINES, engine_world, layout

    laid = inspect.signature(getattr(layout, f"{kind}_layout")).parameters
    names = [name for name in laid if name != "cylinder" or kind == "rope"]
    for engine in ENGINES:
        if not installed(engine):
            continue
        taken = inspect.signature(engine_world(kind, engine)).parameters
        assert set(names) <= set(taken), (engine, sorted(set(names) - set(taken)))
        positional = [n for n, p in taken.items() if p.kind is p.POSITIONAL_OR_KEYWORD]
        assert positional == [n for n in names if n in positional], engine  # in their order


def test_the_rigid_world_moves_its_object_only_while_it_holds_it():
    world = RigidWorld(chain(3, 0.2), np.eye(4))
    turn = [[0.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2]]
    world.move_grippers(turn)
    np.testing.assert_allclose(world.sense_points()[-1], [0.0, 0.2, 0.0], atol=1e-12)
    world.release(0)
    world.move_grippers([[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]])
    np.testing.assert_allclose(world.sense_points()[-1], [0.0, 0.2, 0.0], atol=1e-12)
    world.grasp(0, [2])  # held where it lies now
    world.move_grippers([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0]])
    np.testing.assert_allclose(world.sense_points()[-1], [0.0, 0.2, 0.1], atol=1e-12)
    with pytest.raises(ValueError, match="one gripper"):
        world.grasp(1, [0])


rest = chain(6, 0.5) - [0.25, 0.0, 0.0]
TASKS = {
    "coverage": (Coverage(rest + [0.0, 0.1, 0.0], covered=0.01), True),
    "matching": (Matching(rest + [0.0, 0.1, 0.0]), False),
    "symmetry": (Symmetry(rest, plane_point=[0, 0, 0], plane_normal=[1, 0, 0]), False),
}


@pytest.mark.parametrize("task, covers", TASKS.values(), ids=TASKS.keys())
def test_every_task_keeps_the_task_contract(task, covers):
    assert isinstance(task, Task)
    points = rest.copy()
    points[0, 1] = 0.05  # the user's end lifted, for the symmetry task
    targets = task.targets(points)
    assert targets.ndim == 2 and targets.shape[1] == 3
    desired = task.desired(points, targets)
    assert desired.shape == points.shape and np.abs(desired).max() > 0
    rho = task.error(points, targets)
    assert isinstance(rho, float) and rho > 0
    # the task's own displacement, taken whole, brings rho down
    moved = points + desired
    assert task.error(moved, task.targets(moved)) < rho
    coverage = task.coverage(points, targets)
    assert (0.0 <= coverage <= 1.0) if covers else np.isnan(coverage)


def test_a_stop_rule_refuses_a_task_without_coverage():
    world = RigidWorld(rest, np.eye(4))
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=0.0, lam=0.01, beta=0.0, alpha=0.01)
    )
    with pytest.raises(ValueError, match=r"stop: .* has none"):
        dimrig.run(world, Matching(rest), controller, 5, stop=dimrig.Converged())
    assert np.allclose(world.sense_points(), rest)  # refused before the first move


D = dimrig.geodesic_distances(rest)
paper = models.DiminishingRigidity(D, [[0]], 5.0)
MODELS = {
    "rigidity": lambda: models.DiminishingRigidity(D, [[0]], 5.0, k_rotation=10.0),
    "adaptive": lambda: models.AdaptiveJacobian(paper, learning_rate=1.0),
    "least squares": lambda: models.LeastSquaresJacobian(paper, window=1),
    "recorder": lambda: models.PredictionRecorder(paper, [models.AdaptiveJacobian(paper, 1.0)]),
    "fitted k": lambda: tuning.FittedK(D, [[0]], 5.0, rate=1.0),
    "ucb1": lambda: tuning.UCB1Normal(tuning.over_k(paper, [2.0, 8.0])),
    "kalman over models": lambda: tuning.KalmanBandit([paper, models.AdaptiveJacobian(paper)]),
}


@pytest.mark.parametrize("make", MODELS.values(), ids=MODELS.keys())
def test_every_model_keeps_the_model_contract(make):
    model = make()
    assert isinstance(model, JacobianModel)
    assert (model.n_points, model.n_grippers) == (len(rest), 1)
    assert isinstance(model.learns, bool) and isinstance(model.k, float)
    pose = np.eye(4)[None]
    J = model.jacobian(rest, pose)
    assert J.shape == (3 * len(rest), 6) and np.all(np.isfinite(J))
    # a move the models mispredict: the rope is stiffer (k = 2 /m) than they start (5 /m)
    twist = np.array([[0.0, 0.01, 0.0, 0.0, 0.0, 0.0]])
    after = rest + np.outer(np.exp(-2.0 * D[0]), [0.0, 0.01, 0.0])
    missed = np.linalg.norm(J @ twist.ravel() - (after - rest).ravel())
    model.observe(rest, pose, twist, after, rho=(1.0, 0.5))
    again = np.linalg.norm(model.jacobian(rest, pose) @ twist.ravel() - (after - rest).ravel())
    if isinstance(model, models.PredictionRecorder):  # drives with the paper's J, unchanged,
        assert again == pytest.approx(missed) and model.learns  # and holds a model that learns
        assert len(model.errors[0]) == 1
    elif isinstance(model, tuning.Bandit):  # rewarded the arm it played, drives with the next
        assert model.learns and model.plays.sum() == 1 and model.played[0] in (0, 1)
        arm = model.arms[model.arm]
        np.testing.assert_array_equal(model.jacobian(rest, pose), arm.jacobian(rest, pose))
        assert model.k == arm.k or (np.isnan(model.k) and np.isnan(arm.k))
        return
    elif model.learns:
        assert again < 0.5 * missed  # it corrected itself from what it saw
    else:
        assert again == pytest.approx(missed)
    learned = (models.AdaptiveJacobian, models.LeastSquaresJacobian)
    assert np.isnan(model.k) == isinstance(model, learned)


def test_every_user_and_controller_keeps_its_contract():
    user = ScriptedUser([("wait", 2)], n_grippers=1)
    assert isinstance(user, User) and user.n_grippers == 1 and not user.done
    world, task, controller = collaborative_cloth(n=6)
    with world:
        assert isinstance(controller, Controlling)
        assert isinstance(WidgetUser(world, task, controller, folding_plan(6)), User)
        assert user.twists(world).shape == (1, 6)
    if not installed("bullet"):
        return  # the arm is pybullet's alone
    with world_class("ArmRope")(n=10, length=0.25, start=(0.3, 0.0)) as arm_world:
        arm = ArmController(
            dimrig.Controller.for_world(arm_world, ROPE_WINDING),
            arm_world.arm_jacobian,
            arm_world.joints,
            arm_world.limits,
            arm_world.max_joint_step,
        )
        assert isinstance(arm, Controlling) and tuple(arm.dofs) == tuple(arm_world.dofs)
        assert arm.grasped is arm.controller.grasped
        step = arm.step(arm_world.sense_points(), arm_world.gripper_poses(), np.ones((10, 3)))
        assert step.shape == (1, len(arm_world.joints()))


def test_a_thing_missing_a_member_is_not_taken_for_one():
    class HalfAModel:
        def jacobian(self, points, gripper_poses):
            return np.zeros((3 * len(points), 6))

    assert not isinstance(HalfAModel(), JacobianModel)
    with pytest.raises(ValueError, match="k must be a number"):
        ControllerParams(k=HalfAModel(), lam=0.01, beta=1.0, alpha=0.01)
    controller = dimrig.Controller(
        D, [[0]], ControllerParams(k=1.0, lam=0.01, beta=1.0, alpha=0.01)
    )
    with pytest.raises(ValueError, match="model must be a Jacobian model"):
        controller.model = HalfAModel()
    assert not isinstance(object(), interfaces.World)
