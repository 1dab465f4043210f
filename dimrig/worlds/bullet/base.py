"""The pybullet worlds' base (chapters 6-12): the paper's own simulator, used as a black box.

Each world owns one pybullet physics client in DIRECT mode (no window; `gui=True` opens one
for local use), so that many worlds can live and die in one process. Grippers are small
static spheres moved kinematically, one sub-step at a time, toward the commanded pose; they
hold the object through constraints (a pinch grasp), and collide with nothing: keeping them
off obstacles is the controller's job, and their distance to each obstacle comes from
Bullet's own collision detector (getClosestPoints), as in the paper.
"""

import numpy as np
import pybullet as p

from ... import _checks
from ...interfaces import (
    ALL_DOFS,
    World,
    checked_command,
    checked_grasp,
    checked_gripper,
    checked_sane,
)
from ...kinematics import apply_twist, quaternion_from_rotation, rotation_from_quaternion
from ...scenes import GRIPPER_RADIUS


def pose_matrix(position, quaternion):
    """The 4x4 pose of a pybullet position and (x, y, z, w) quaternion."""
    pose = np.eye(4)
    pose[:3, :3] = rotation_from_quaternion(quaternion)
    pose[:3, 3] = position
    return pose


class BulletWorld(World):
    """What every pybullet world shares: the client, the table, obstacles and grippers."""

    dofs = ALL_DOFS

    def __init__(
        self,
        *,
        gui=False,
        dt=1.0 / 240.0,
        steps_per_command=4,
        settle_steps=6,
        gripper_radius=GRIPPER_RADIUS,
        solver_iterations=50,
        deformable=False,
    ):
        self.dt = _checks.positive(dt, "dt")
        self.steps_per_command = _checks.count(steps_per_command, "steps_per_command")
        self.settle_steps = int(_checks.nonnegative(settle_steps, "settle_steps"))
        self.gripper_radius = _checks.positive(gripper_radius, "gripper_radius")
        solver_iterations = _checks.count(solver_iterations, "solver_iterations")
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        if deformable:
            # Soft-body springs act only in the deformable world, which must come first.
            self._call(p.resetSimulation, p.RESET_USE_DEFORMABLE_WORLD)
        self._grippers = []  # pybullet body ids
        self._holds = {}  # gripper index -> the constraints by which it holds the object
        self.grasped = []
        self.obstacles = []  # pybullet body ids: the table first
        self._call(p.setGravity, 0.0, 0.0, -9.81)
        self._call(p.setTimeStep, self.dt)
        # Enough solver iterations for the grasp pins to hold the rope without lag.
        self._call(p.setPhysicsEngineParameter, numSolverIterations=solver_iterations)
        plane = self._call(p.createCollisionShape, p.GEOM_PLANE)
        self.table = self._body(0, plane)
        self._call(p.changeDynamics, self.table, -1, lateralFriction=0.5)
        self.obstacles.append(self.table)

    def _call(self, function, *args, **kwargs):
        if self.client is None:
            raise RuntimeError("this world is closed: make a new one")
        return function(*args, **kwargs, physicsClientId=self.client)

    def _body(self, mass, shape, position=(0.0, 0.0, 0.0), orientation=(0.0, 0.0, 0.0, 1.0)):
        """A body of one collision shape, `mass` kg (0: static): a rigid body (btRigidBody),
        as the 2013 code built its rope's capsules (Berkeley's bulletsim), not pybullet's
        default btMultiBody, solved by Featherstone's algorithm: with those a rope run took
        1.7 times as long (benchmarks/README.md, 'Rigid bodies against multibodies')."""
        return self._call(
            p.createMultiBody,
            mass,
            shape,
            basePosition=list(position),
            baseOrientation=list(orientation),
            useMaximalCoordinates=True,
        )

    # -- life cycle ---------------------------------------------------------------------------

    def close(self):
        """Disconnect the physics client; the world cannot be used after this."""
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # the interpreter may be shutting down
            pass

    # -- obstacles and grippers ---------------------------------------------------------------

    def add_box(self, center, half_extents):
        """A static box, such as a table top."""
        shape = self._call(p.createCollisionShape, p.GEOM_BOX, halfExtents=list(half_extents))
        body = self._body(0, shape, center)
        self._call(p.changeDynamics, body, -1, lateralFriction=0.5)
        self.obstacles.append(body)
        return body

    def add_cylinder(self, x, y, radius, height):
        """A static upright cylinder standing on the table."""
        shape = self._call(p.createCollisionShape, p.GEOM_CYLINDER, radius=radius, height=height)
        body = self._body(0, shape, (x, y, height / 2))
        self._call(p.changeDynamics, body, -1, lateralFriction=0.3)
        self.obstacles.append(body)
        return body

    def _add_gripper(self, position):
        shape = self._call(p.createCollisionShape, p.GEOM_SPHERE, radius=self.gripper_radius)
        body = self._body(0, shape, position)
        self._call(p.setCollisionFilterGroupMask, body, -1, 0, 0)  # collides with nothing
        self._grippers.append(body)
        self.grasped.append(np.zeros(0, dtype=np.intp))
        return len(self._grippers) - 1

    def grasp(self, g, indices):
        """Gripper g (a new one when g == G) is placed at the centre of the points `indices`
        and takes hold of them where they are: a pinch grasp, made by the subclass's
        `_attach`. As in the paper, grasping is not planned: the gripper is put there."""
        indices = checked_grasp(indices, len(self.rest_points))
        g = checked_gripper(g, len(self._grippers), new=True)
        centre = self.sense_points()[indices].mean(axis=0)
        if g == len(self._grippers):
            self._add_gripper(centre)
        self.release(g)
        self._place(g, centre)
        self._holds[g] = self._attach(self._grippers[g], indices)
        self.grasped[g] = indices

    def _place(self, g, centre):
        """Put gripper g at `centre`, keeping its orientation (a free gripper can be put
        anywhere; a gripper on an arm cannot)."""
        orientation = self._call(p.getBasePositionAndOrientation, self._grippers[g])[1]
        self._call(p.resetBasePositionAndOrientation, self._grippers[g], list(centre), orientation)

    def release(self, g):
        """Gripper g lets go of what it holds."""
        g = checked_gripper(g, len(self._grippers))
        for constraint in self._holds.pop(g, []):
            self._call(p.removeConstraint, constraint)
        self.grasped[g] = np.zeros(0, dtype=np.intp)

    def gripper_poses(self):
        """(G, 4, 4) world-from-gripper transforms."""
        return np.stack(
            [
                pose_matrix(*self._call(p.getBasePositionAndOrientation, body))
                for body in self._grippers
            ]
        )

    def closest(self, g):
        """(p_gripper, p_obstacle) for gripper g's nearest obstacle, from getClosestPoints.

        A gripper that has gone into an obstacle gets a pair 1e-9 m apart along the
        direction out of it: in contact, where Algorithm 2 pushes it out at full strength."""
        g = checked_gripper(g, len(self._grippers))
        best = None
        for obstacle in self.obstacles:
            for contact in self._call(p.getClosestPoints, self._grippers[g], obstacle, 100.0):
                if best is None or contact[8] < best[8]:
                    best = contact
        if best is None:
            return None
        p_gripper, p_obstacle = np.array(best[5]), np.array(best[6])
        if best[8] < 0:
            # Inside the obstacle the two points swap sides: report contact (distance ~0)
            # along Bullet's normal, so that the avoidance pushes out, not further in.
            p_obstacle = p_gripper - 1e-9 * np.array(best[7])
        return p_gripper, p_obstacle

    def move_grippers(self, qdot):
        """Apply (G, 6) twists, moving the grippers in `steps_per_command` sub-steps, then let
        the object settle for `settle_steps` (quasi-static)."""
        qdot = checked_command(qdot, len(self._grippers), self.dofs)
        start = self.gripper_poses()
        for step in range(1, self.steps_per_command + 1):
            for body, pose, twist in zip(self._grippers, start, qdot, strict=True):
                target = apply_twist(pose, twist * step / self.steps_per_command)
                self._call(
                    p.resetBasePositionAndOrientation,
                    body,
                    list(target[:3, 3]),
                    quaternion_from_rotation(target[:3, :3]),
                )
            self._call(p.stepSimulation)
        for _ in range(self.settle_steps):
            self._call(p.stepSimulation)
        self._check_sane()

    def _check_sane(self):
        """Raise SimulationError if the simulation blew up (`interfaces.checked_sane`)."""
        checked_sane(self.sense_points(), self.rest_points, type(self).__name__)
