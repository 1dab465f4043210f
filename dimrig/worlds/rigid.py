"""RigidWorld: a world without a simulator, the template a new world copies.

The object is rigid and held by one gripper: every point moves with it, as if the paper's
Jacobian had k = 0 and the exact lever arm (`lever="point"`), so a test knows what the
object must do. Obstacles are spheres, and the gripper's own point nearest one is its
origin. Each method is one member of `dimrig.interfaces.World`; a world over a simulator
does the same things by asking the simulator (`worlds.bullet.base.BulletWorld`).
"""

import numpy as np

from .. import _checks
from ..interfaces import World, checked_command, checked_grasp, checked_gripper
from ..kinematics import apply_twist


class RigidWorld(World):
    """`local_points` (P, 3), the object in the gripper's frame, held by its gripper at
    `pose` (4, 4) by the point(s) `grasp`. `obstacles` are (centre, radius) spheres; `dofs`
    the twist components the gripper can move.

    >>> with RigidWorld([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], np.eye(4)) as world:
    ...     world.move_grippers([[0.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2]])   # a quarter turn
    ...     np.round(world.sense_points(), 6).tolist()
    [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """

    # a command moves the object at once: one step, no settling, no simulated time
    dt, steps_per_command, settle_steps = 0.0, 1, 0
    layout = None  # the object is any set of points

    def __init__(self, local_points, pose, obstacles=(), dofs=(0, 1, 2, 3, 4, 5), grasp=(0,)):
        self.closed = False
        self.pose = _checks.poses(np.asarray(pose, float)[None], 1, "pose")[0].copy()
        self.held = _checks.points(local_points, "local_points")  # in the gripper's frame
        self.points = self._posed(self.held)
        self.obstacles = [
            (_checks.finite_array(c, "obstacle centre", (3,)), _checks.positive(r, "radius"))
            for c, r in obstacles
        ]
        self.dofs = tuple(_checks.dofs(dofs).tolist())
        self.rest_points = self.points.copy()
        self.edges = None  # a convex object: distances are Euclidean (footnote 1)
        self.grasped = [checked_grasp(grasp, len(self.points))]

    def _posed(self, local):
        return local @ self.pose[:3, :3].T + self.pose[:3, 3]

    def _open(self):
        if self.closed:
            raise RuntimeError("this world is closed: make a new one")

    def sense_points(self):
        self._open()
        return self.points.copy()

    def gripper_poses(self):
        self._open()
        return self.pose[None].copy()

    def closest(self, g):
        """The gripper's origin and the nearest point of the nearest sphere, or None."""
        self._open()
        checked_gripper(g, 1)
        if not self.obstacles:
            return None
        origin = self.pose[:3, 3]
        pairs = []
        for centre, radius in self.obstacles:
            away = (origin - centre) / np.linalg.norm(origin - centre)
            pairs.append((origin.copy(), centre + radius * away))
        return min(pairs, key=lambda pair: np.linalg.norm(pair[0] - pair[1]))

    def move_grippers(self, qdot):
        """The gripper moves by its twist, and the object with it while it holds a point."""
        self._open()
        qdot = checked_command(qdot, 1, self.dofs)
        self.pose = apply_twist(self.pose, qdot[0])
        if len(self.grasped[0]):
            self.points = self._posed(self.held)

    def grasp(self, g, indices):
        """The one gripper holds the points `indices`, and with them the whole rigid object
        where it lies now."""
        self._open()
        if g == 1:
            raise ValueError("g: a RigidWorld has one gripper, 0")
        checked_gripper(g, 1)
        self.grasped[0] = checked_grasp(indices, len(self.points))
        rotation, origin = self.pose[:3, :3], self.pose[:3, 3]
        self.held = (self.points - origin) @ rotation  # the object in the gripper's frame

    def release(self, g):
        """The gripper opens: it then moves alone, and the object stays where it is."""
        self._open()
        checked_gripper(g, 1)
        self.grasped[0] = np.zeros(0, dtype=np.intp)

    def close(self):
        self.closed = True
