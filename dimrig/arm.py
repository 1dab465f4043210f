"""Algorithm 3 with the gripper on a robot arm (Section III leaves it out; chapter 12).

The object's Jacobian J~ maps the gripper's twist to the points' motion; the arm's Jacobian
J_a maps joint velocities to that twist. Their product maps joint velocities to the points'
motion, so Eq. 10 becomes thetadot = (J~ J_a)+ (Pdot + Pdot_s), and Algorithm 2's point
Jacobian is chained the same way. The robot knows its own kinematics (it is not the object's
model): the arm's Jacobian, joint angles and limits come from functions the robot provides.
"""

import numpy as np

from . import _checks
from .avoidance import blend_avoidance
from .interfaces import JOINTS, Controlling
from .jacobian import point_jacobian_unchecked
from .solve import apply_pseudo_inverse


class ArmController(Controlling):
    """Joint steps for an arm holding the object with one gripper.

    `controller` is a `Controller` for the object (its D, grasp and parameters: for an arm
    world, `Controller.for_world(world, params)`); `arm_jacobian()` -> (6, n) the gripper's
    twist per joint velocity, `joints()` -> (n,) the joint angles, `limits` (n, 2) their
    bounds, which an arm world provides (`worlds.bullet.arm.ArmRope`: `experiments.arm_winding`
    passes its `arm_jacobian`, `joints`, `limits` and `max_joint_step`). Each step solves the
    chained Eq. 10 over the joints that can still move: a joint at a limit that the solution
    would push further is held still and the rest solved again. Then Eqs. 11-13 in joint
    space, with the controller's `push` (the length of Algorithm 2's repulsion), and the
    clamp: the gripper moves at most alpha, a joint at most `max_joint_step`.
    """

    dofs = np.array(JOINTS)  # what it commands, joint steps: run() checks the world takes them

    def __init__(self, controller, arm_jacobian, joints, limits, max_joint_step=0.05):
        if controller.n_grippers != 1:
            raise ValueError(f"an arm has one gripper; the controller has {controller.n_grippers}")
        _refuse_learning(controller.model, "controller: its model")
        self.controller = controller
        self.arm_jacobian = arm_jacobian
        self.joints = joints
        self.limits = _checks.finite_array(limits, "limits")
        if self.limits.ndim != 2 or self.limits.shape[1] != 2:
            raise ValueError(f"limits must be (n, 2) bounds, got shape {self.limits.shape}")
        self.max_joint_step = _checks.positive(max_joint_step, "max_joint_step")

    # what run() reads of a controller
    n_grippers = 1

    @property
    def grasped(self):
        return self.controller.grasped

    @property
    def stretch_limits(self):
        return self.controller.stretch_limits

    @property
    def model(self):
        """The object's Jacobian model; one that learns is refused (`run` tells a model the
        command it sent, and an arm's are joint steps, not the twists a model learns from)."""
        return self.controller.model

    @model.setter
    def model(self, model):
        _refuse_learning(model, "model")
        self.controller.model = model

    @property
    def k(self):
        return self.controller.k

    @k.setter
    def k(self, k):
        self.controller.k = k

    def step(self, points, gripper_poses, desired, closest=None):
        """(1, n) joint steps: the chained Eq. 10, joint limits, Eqs. 11-13, the clamp."""
        object_controller = self.controller
        points, gripper_poses = object_controller.check_state(points, gripper_poses)
        desired = _checks.finite_array(desired, "desired", points.shape)
        moving = object_controller.moving
        J_arm_full = np.asarray(self.arm_jacobian(), dtype=float)
        J_arm = J_arm_full[moving]
        J = object_controller.jacobian_unchecked(points, gripper_poses)[:, moving] @ J_arm
        params = object_controller.params
        correction = object_controller.stretch_limits.correction(points) if params.correction else 0
        target = (desired + correction).ravel()
        angles = np.asarray(self.joints(), dtype=float)
        thetadot = self._within_limits(J, target, angles)

        pair = None if closest is None else closest[0]
        if pair is not None:
            p_gripper, p_obstacle = np.asarray(pair[0], float), np.asarray(pair[1], float)
            # the point's real velocity: the arm turns the gripper even when the task does not
            J_p = point_jacobian_unchecked(gripper_poses[0], p_gripper) @ J_arm_full
            thetadot = blend_avoidance(
                thetadot,
                J_p,
                p_gripper - p_obstacle,
                params.beta,
                params.push,
            )
            thetadot[self._pushing(thetadot, angles)] = 0.0

        gripper_step = np.linalg.norm(J_arm @ thetadot)
        if gripper_step > params.alpha:
            thetadot *= params.alpha / gripper_step
        largest = np.abs(thetadot).max()
        if largest > self.max_joint_step:
            thetadot *= self.max_joint_step / largest
        # rounding may leave a step a hair over the bound: it is a bound
        return np.clip(thetadot, -self.max_joint_step, self.max_joint_step)[None]

    def _within_limits(self, J, target, angles):
        """Solve J thetadot = target with the joints held still that are within one joint
        step of a limit and would move toward it; the rest can then never cross one, since
        no joint steps more than `max_joint_step`."""
        free = np.ones(len(angles), dtype=bool)
        thetadot = np.zeros(len(angles))
        for _ in range(len(angles)):
            thetadot[:] = 0.0
            thetadot[free] = apply_pseudo_inverse(J[:, free], target)
            pushing = free & self._pushing(thetadot, angles)
            if not pushing.any():
                break
            free &= ~pushing
            if not free.any():
                thetadot[:] = 0.0  # every joint is against a limit the task pushes it into
                break
        return thetadot

    def _pushing(self, thetadot, angles):
        """The joints within one joint step of a limit that `thetadot` moves toward it."""
        near_low = angles - self.limits[:, 0] < self.max_joint_step
        near_high = self.limits[:, 1] - angles < self.max_joint_step
        return (near_low & (thetadot < 0)) | (near_high & (thetadot > 0))


def _refuse_learning(model, name):
    if model.learns:
        raise ValueError(
            f"{name} learns from twists, and an arm's commands are joint steps; give the arm "
            "a model that learns nothing (the paper's, or another rate of it)"
        )
