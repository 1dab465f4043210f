"""The paper's rope, held by a KUKA iiwa arm instead of a free-flying gripper (chapter 12).

Section III says that putting the grippers on a robot arm is easy and leaves it out. Here the
gripper is the arm's last link: the configuration q of Algorithm 3 becomes the arm's seven
joint angles, and `move_grippers` takes joint velocities. The arm is moved kinematically,
and its links collide with nothing (keeping them off obstacles would be Algorithm 2 for
every link; the controller keeps the gripper off them, as in the paper).
"""

import numpy as np
import pybullet as p
import pybullet_data

from ... import _checks
from ...interfaces import JOINTS
from ...kinematics import quaternion_from_rotation
from .base import pose_matrix
from .rope import BulletRope

DOWN = np.diag([1.0, -1.0, -1.0])  # the gripper pointing down at the table


class ArmRope(BulletRope):
    """A BulletRope whose capsule 0 is held by the end of a KUKA iiwa (from pybullet_data)
    standing on the table at `base` (x, y). The arm starts where inverse kinematics puts
    its end on the held capsule, pointing down.

    `arm_jacobian()` is the (6, 7) map from joint velocities to the gripper's twist in this
    project's convention (translation in the world frame, rotation in the gripper's);
    `joints()` and `limits` are the joint angles and their (7, 2) bounds. `joint_log` keeps
    the joint angles after every command.

    >>> with ArmRope(n=10, length=0.25, start=(0.3, 0.0)) as world:
    ...     world.joints().shape, world.gripper_poses().shape
    ((7,), (1, 4, 4))
    """

    dofs = JOINTS  # the commands are joint velocities, not gripper twists

    def __init__(self, base=(-0.2, -0.45), max_joint_step=0.05, **options):
        self.max_joint_step = _checks.positive(max_joint_step, "max_joint_step")
        base = _checks.finite_array(base, "base", (2,))
        self._base = base
        super().__init__(**options)

    def _add_gripper(self, position):
        g = super()._add_gripper(position)
        self._call(p.setAdditionalSearchPath, pybullet_data.getDataPath())
        self.arm = self._call(
            p.loadURDF, "kuka_iiwa/model.urdf", [*self._base, 0.0], useFixedBase=True
        )
        self.n_joints = self._call(p.getNumJoints, self.arm)
        self.end = self.n_joints - 1
        info = [self._call(p.getJointInfo, self.arm, j) for j in range(self.n_joints)]
        self.limits = np.array([[i[8], i[9]] for i in info])
        for link in range(-1, self.n_joints):
            self._call(p.setCollisionFilterGroupMask, self.arm, link, 0, 0)
        start = self._call(
            p.calculateInverseKinematics,
            self.arm,
            self.end,
            list(position),
            quaternion_from_rotation(DOWN),
            maxNumIterations=200,
            residualThreshold=1e-6,
        )
        self.set_joints(np.clip(start, self.limits[:, 0], self.limits[:, 1]))
        self.joint_log = [self.joints()]
        return g

    def grasp(self, g, indices):
        """The arm's gripper (g = 0) takes hold of the capsules `indices` where the arm is."""
        if g != 0:
            raise ValueError(f"g must be 0: the arm has one gripper, got {g}")
        super().grasp(g, indices)

    def _place(self, g, centre):
        """The gripper is where the arm is: unlike a free one it is not put on the points
        (the arm starts there)."""

    def joints(self):
        return np.array(
            [s[0] for s in self._call(p.getJointStates, self.arm, range(self.n_joints))]
        )

    def set_joints(self, q):
        """Put the arm's joints at the angles `q` at once (no motion in between), and the
        gripper, and what it holds, with it."""
        for j, angle in enumerate(q):
            self._call(p.resetJointState, self.arm, j, float(angle))
        self._follow()

    def link_positions(self, angles):
        """(8, 3) the arm's base and link origins with the joints at `angles` (for drawing;
        the arm is put back where it was)."""
        now = self.joints()
        self.set_joints(angles)
        base = self._call(p.getBasePositionAndOrientation, self.arm)[0]
        links = [
            self._call(p.getLinkState, self.arm, j, computeForwardKinematics=True)[4]
            for j in range(self.n_joints)
        ]
        self.set_joints(now)
        return np.array([base, *links])

    def _end(self):
        """The last link's frame, the gripper: (position, orientation)."""
        state = self._call(p.getLinkState, self.arm, self.end, computeForwardKinematics=True)
        return state[4], state[5]

    def _follow(self):
        """Put the gripper on the arm's last link."""
        position, orientation = self._end()
        self._call(p.resetBasePositionAndOrientation, self._grippers[0], position, orientation)

    def gripper_poses(self):
        return pose_matrix(*self._end())[None]

    def arm_jacobian(self):
        """(6, 7): the gripper's twist per joint velocity, rotation in the gripper's frame."""
        q = self.joints().tolist()
        zeros = [0.0] * self.n_joints
        linear, angular = self._call(
            p.calculateJacobian, self.arm, self.end, [0.0, 0.0, 0.0], q, zeros, zeros
        )  # at the link frame's origin (checked against finite differences in the tests)
        R = self.gripper_poses()[0][:3, :3]
        return np.vstack([np.array(linear), R.T @ np.array(angular)])

    def move_grippers(self, qdot):
        """Apply (1, 7) joint velocities (one command), clipped to the joint limits, in
        `steps_per_command` sub-steps, then let the rope settle."""
        qdot = _checks.finite_array(qdot, "qdot", (1, self.n_joints))[0]
        if np.abs(qdot).max() > self.max_joint_step * (1 + 1e-9):
            raise ValueError(
                f"qdot: a joint step of {np.abs(qdot).max():.3f} rad is over "
                f"max_joint_step = {self.max_joint_step} rad"
            )
        start = self.joints()
        goal = np.clip(start + qdot, self.limits[:, 0], self.limits[:, 1])
        for step in range(1, self.steps_per_command + 1):
            self.set_joints(start + (goal - start) * step / self.steps_per_command)
            self._call(p.stepSimulation)
        for _ in range(self.settle_steps):
            self._call(p.stepSimulation)
        self.joint_log.append(self.joints())
        self._check_sane()
