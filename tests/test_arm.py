"""Grippers on an arm: the chained Jacobian, joint limits, the arm world and the winding."""

import pytest

pytest.importorskip("pybullet", reason="pybullet is not installed (the extra `bullet`)")

import numpy as np
import pytest

import dimrig
from dimrig.arm import ArmController
from dimrig.experiments import arm_winding
from dimrig.params import ControllerParams
from dimrig.scenes import ARM_BASE, CYLINDER, ROPE_START
from dimrig.worlds.bullet.arm import ArmRope
from tests.helpers import chain


def _controller(rotation=True):
    D = dimrig.geodesic_distances(chain(6, 0.5))
    params = ControllerParams(k=5.0, lam=0.01, beta=50.0, alpha=0.01, rotation=rotation)
    return dimrig.Controller(D, [[0]], params)


def test_with_an_identity_arm_the_joint_steps_are_the_gripper_twist():
    rng = np.random.default_rng(0)
    controller = _controller()
    arm = ArmController(controller, lambda: np.eye(6), lambda: np.zeros(6), [[-9, 9]] * 6, 1.0)
    points = chain(6, 0.5) + rng.normal(0, 0.01, (6, 3))
    pose = np.eye(4)[None]
    desired = rng.normal(0, 0.05, (6, 3))
    closest = [(np.zeros(3), np.array([0.0, 0.0, -0.004]))]
    np.testing.assert_allclose(
        arm.step(points, pose, desired, closest), controller.step(points, pose, desired, closest)
    )


def test_a_joint_at_its_limit_is_held_and_another_takes_over():
    controller = _controller(rotation=False)
    J_arm = np.zeros((6, 4))
    J_arm[:3, :3] = np.eye(3)
    J_arm[0, 3] = 1.0  # joints 0 and 3 both move the gripper along x
    limits = np.array([[-1.0, 1.0]] * 4)
    angles = np.array([1.0, 0.0, 0.0, 0.0])  # joint 0 at its upper limit
    arm = ArmController(controller, lambda: J_arm, lambda: angles, limits, 0.05)
    desired = np.tile([0.05, 0.0, 0.0], (6, 1))  # everything asked to go +x
    thetadot = arm.step(chain(6, 0.5), np.eye(4)[None], desired)[0]
    assert thetadot[0] == 0.0 and thetadot[3] > 0
    assert np.linalg.norm(J_arm[:3] @ thetadot) == pytest.approx(0.01)  # clamped to alpha
    angles[3] = 1.0  # now both joints that move x are at their limits: neither moves
    thetadot = arm.step(chain(6, 0.5), np.eye(4)[None], desired)[0]
    assert thetadot[0] == 0.0 and thetadot[3] == 0.0


def test_the_arm_jacobian_is_the_derivative_of_the_gripper_pose():
    with ArmRope(n=10, length=0.25, start=(0.3, 0.0), base=(0.0, -0.3)) as world:
        q0 = world.joints()
        J = world.arm_jacobian()
        numeric = []
        for j in range(7):
            step = np.zeros(7)
            step[j] = 1e-3
            world.set_joints(q0 + step)
            ahead = world.gripper_poses()[0]
            world.set_joints(q0 - step)
            behind = world.gripper_poses()[0]
            world.set_joints(q0)
            turn = behind[:3, :3].T @ ahead[:3, :3]  # small: its skew part is the rotation
            omega = (
                np.array(
                    [turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]]
                )
                / 2
            )
            numeric.append(np.r_[(ahead[:3, 3] - behind[:3, 3]) / 2e-3, omega / 2e-3])
        np.testing.assert_allclose(J, np.array(numeric).T, atol=2e-3)


def test_the_arm_starts_on_the_rope_and_refuses_bad_commands():
    with ArmRope(n=10, length=0.25, start=(0.3, 0.0), base=(0.0, -0.3)) as world:
        np.testing.assert_allclose(
            world.gripper_poses()[0][:3, 3], world.sense_points()[0], atol=2e-3
        )
        with pytest.raises(ValueError, match="max_joint_step"):
            world.move_grippers(np.full((1, 7), 0.2))
        with pytest.raises(ValueError, match="qdot"):
            world.move_grippers(np.zeros((1, 6)))
        with pytest.raises(ValueError, match="one gripper"):
            world.grasp(1, [3])


def test_winding_with_the_arm_lowers_rho_within_the_joint_limits():
    with ArmRope(cylinder=CYLINDER, start=ROPE_START, base=ARM_BASE) as world:
        history = arm_winding(iterations=60, world=world)
        # the commands themselves stay within the limits (the world would clip them)
        reached = np.array(world.joint_log[:-1]) + history.commands[:, 0]
        assert np.all(reached >= world.limits[:, 0]) and np.all(reached <= world.limits[:, 1])
    assert history.errors[-1] < 0.95 * history.errors[0]
    assert history.commands.shape == (60, 1, 7)  # joint steps
