"""The paper's rope in pybullet: a chain of capsules (Section V.A; chapters 6 and 10-12)."""

import numpy as np
import pybullet as p

from ... import _checks
from ..layout import rope_layout
from .base import BulletWorld


class BulletRope(BulletWorld):
    """The paper's rope: `n` capsules of radius `radius` joined end to end by springy
    point-to-point constraints, `length` metres long, lying on a table along +x from
    `start` (x, y), moved by a seeded Gaussian `jitter` (metres) if asked. `grasp` holds the
    capsule indices held, one gripper each; `cylinder` is an optional (x, y, radius, height)
    obstacle. Defaults: 1.25 m, 50 capsules of 1 cm radius (book/notes.md, 'Units').

    >>> with BulletRope(n=10, length=0.25) as rope:
    ...     rope.sense_points().shape, rope.gripper_poses().shape
    ((10, 3), (1, 4, 4))
    """

    def __init__(
        self,
        n=50,
        length=1.25,
        radius=0.01,
        grasp=(0,),
        cylinder=None,
        seed=0,
        *,
        start=(0.0, 0.0),
        jitter=0.0,
        mass=0.01,
        friction=0.5,
        damping=0.5,
        joint_force=50.0,
        **options,
    ):
        self.layout = layout = rope_layout(n, length, radius, grasp, cylinder, seed, start, jitter)
        self.n, self.length, self.radius, self.segment = (
            layout.n,
            layout.length,
            layout.radius,
            layout.segment,
        )
        mass = _checks.positive(mass, "mass")
        friction = _checks.nonnegative(friction, "friction")
        damping = _checks.nonnegative(damping, "damping")
        joint_force = _checks.positive(joint_force, "joint_force")
        super().__init__(**options)
        self.seed = seed
        self.rest_points, self.edges = layout.rest_points, layout.edges
        shape = self._call(
            p.createCollisionShape,
            p.GEOM_CAPSULE,
            radius=self.radius,
            height=self.segment - 2 * self.radius,
        )
        along_x = p.getQuaternionFromEuler([0.0, np.pi / 2, 0.0])  # capsule axis z -> x
        self.capsules = []
        for position in self.rest_points:
            body = self._body(mass, shape, position, along_x)
            self._call(
                p.changeDynamics,
                body,
                -1,
                lateralFriction=friction,
                linearDamping=damping,
                angularDamping=damping,
            )
            self.capsules.append(body)
        half = self.segment / 2
        for a, b in zip(self.capsules[:-1], self.capsules[1:], strict=True):
            joint = self._call(
                p.createConstraint,
                a,
                -1,
                b,
                -1,
                p.JOINT_POINT2POINT,
                [0, 0, 0],
                [0, 0, half],
                [0, 0, -half],
            )
            self._call(p.changeConstraint, joint, maxForce=joint_force)
            self._call(p.setCollisionFilterPair, a, b, -1, -1, 0)
        if layout.cylinder is not None:
            self.add_cylinder(*layout.cylinder)
        for i in layout.grasp:
            self.grasp(len(self._grippers), [i])

    def sense_points(self):
        """(n, 3) capsule centres."""
        return np.array(
            [self._call(p.getBasePositionAndOrientation, body)[0] for body in self.capsules]
        )

    def _attach(self, gripper, indices):
        """Pin each capsule to the gripper where it is, with a fixed joint."""
        g_position, g_orientation = self._call(p.getBasePositionAndOrientation, gripper)
        inverse = p.invertTransform(g_position, g_orientation)
        pins = []
        for i in indices:
            capsule = self.capsules[int(i)]
            c_position, c_orientation = self._call(p.getBasePositionAndOrientation, capsule)
            offset, turn = p.multiplyTransforms(*inverse, c_position, c_orientation)
            pin = self._call(
                p.createConstraint,
                gripper,
                -1,
                capsule,
                -1,
                p.JOINT_FIXED,
                [0, 0, 0],
                offset,
                [0, 0, 0],
                turn,
            )
            self._call(p.changeConstraint, pin, maxForce=1000.0)
            pins.append(pin)
        return pins
