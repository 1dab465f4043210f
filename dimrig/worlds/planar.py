"""PlanarRope: a rope on a table seen from above, simulated by pymunk (chapters 1-5).

The rope is a chain of n short rigid links, one per node, joined by pivot joints at the
points halfway between nodes and stiffened against bending by damped rotary springs. There
is no gravity into the table in a 2D engine, so the table's friction is modelled the way
top-down games do it: every link is tied to the static table by a pivot joint and a gear
joint whose largest force and torque are the Coulomb friction mu m g. A link moves only
when pulled harder than that, which is what makes the far end of a dragged rope lag: the
diminishing rigidity of the paper, here for a physical reason.

A gripper is a kinematic body pinned to its node by a pivot joint and a gear joint (a pinch
grasp: the node moves and turns with it). Each command moves the grippers at a constant
velocity for `move_time` seconds, then steps until the rope is still (quasi-static), for at
most `settle_time` seconds.
"""

import numpy as np
import pymunk

from .. import _checks
from ..interfaces import World, checked_command, checked_grasp, checked_gripper, checked_sane
from ..kinematics import rotation_from_vector

PLANAR_DOFS = (0, 1, 5)
GRAVITY = 9.81


class PlanarRope(World):
    """A rope of `n` nodes, `length` metres, laid straight along +x from the origin.

    `grasp` holds the node indices held, one gripper each (default: node 0). `obstacles`
    are discs (x, y, radius) that the rope collides with and the grippers must avoid.
    `seed` draws the small lateral `jitter` (metres) of the initial lay, so that a world is
    the same for the same seed and different across seeds.

    >>> world = PlanarRope(n=10, length=0.5)
    >>> world.sense_points().shape, world.dofs
    ((10, 3), (0, 1, 5))
    """

    dofs = PLANAR_DOFS
    layout = None  # its nodes lie as it lays them, not as a rope of capsules (RopeLayout)

    def __init__(
        self,
        n=40,
        length=1.0,
        grasp=(0,),
        obstacles=(),
        seed=0,
        *,
        jitter=0.0,
        friction=0.5,
        bending_stiffness=2e-3,
        mass=0.025,
        gripper_radius=0.02,
        dt=1.0 / 500.0,
        move_time=0.1,
        settle_time=0.5,
    ):
        self.n = _checks.count(n, "n", minimum=2)
        self.length = _checks.positive(length, "length")
        self.spacing = self.length / (self.n - 1)
        self.jitter = _checks.nonnegative(jitter, "jitter")
        self.friction = _checks.nonnegative(friction, "friction")
        self.bending_stiffness = _checks.nonnegative(bending_stiffness, "bending_stiffness")
        self.mass = _checks.positive(mass, "mass")
        self.gripper_radius = _checks.positive(gripper_radius, "gripper_radius")
        self.dt = _checks.positive(dt, "dt")
        self.steps_per_command = max(1, round(_checks.positive(move_time, "move_time") / self.dt))
        self.settle_steps = round(_checks.nonnegative(settle_time, "settle_time") / self.dt)
        grasp = [int(i) for i in np.atleast_1d(np.asarray(grasp))]
        if not grasp:
            raise ValueError("grasp must name at least one node to hold")
        for i in grasp:
            if not 0 <= i < self.n:
                raise ValueError(f"grasp must hold node indices in [0, {self.n}), got {i}")
        obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 3) if len(obstacles) else []
        if len(obstacles) and (not np.all(np.isfinite(obstacles)) or np.any(obstacles[:, 2] <= 0)):
            raise ValueError("obstacles must be finite (x, y, radius) triples with radius > 0")

        rng = np.random.default_rng(seed)
        x = np.arange(self.n) * self.spacing
        y = rng.normal(0.0, self.jitter, self.n) if self.jitter else np.zeros(self.n)
        self.rest_points = np.c_[x, np.zeros(self.n), np.zeros(self.n)]
        self.edges = np.c_[np.arange(self.n - 1), np.arange(1, self.n)]

        self.closed = False
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = 30
        self._build_rope(x, y)
        self.obstacles = [self._add_obstacle(*disc) for disc in obstacles]
        self._grippers = []
        self.grasped = []
        for i in grasp:
            self.grasp(len(self._grippers), [i])

    # -- building -------------------------------------------------------------------------

    def _build_rope(self, x, y):
        radius = 0.25 * self.spacing
        self._rope_filter = pymunk.ShapeFilter(group=1)  # links do not collide with each other
        table = self.space.static_body
        self.links = []
        half = 0.5 * self.spacing
        moment = pymunk.moment_for_segment(self.mass, (-half, 0), (half, 0), radius)
        for i in range(self.n):
            body = pymunk.Body(self.mass, moment)
            body.position = (float(x[i]), float(y[i]))
            shape = pymunk.Segment(
                body, (-0.45 * self.spacing, 0), (0.45 * self.spacing, 0), radius
            )
            shape.filter = self._rope_filter
            shape.friction = 0.3
            sliding = pymunk.PivotJoint(table, body, (0, 0), (0, 0))
            turning = pymunk.GearJoint(table, body, 0.0, 1.0)
            for joint in (sliding, turning):
                joint.max_bias = 0.0  # friction only resists motion, never restores a pose
            sliding.max_force = self.friction * self.mass * GRAVITY
            turning.max_force = self.friction * self.mass * GRAVITY * half
            self.space.add(body, shape, sliding, turning)
            self.links.append(body)
        for a, b in zip(self.links[:-1], self.links[1:], strict=True):
            joint = pymunk.PivotJoint(a, b, (half, 0), (-half, 0))
            joint.collide_bodies = False
            bend = pymunk.DampedRotarySpring(
                a, b, 0.0, self.bending_stiffness, 0.1 * self.bending_stiffness
            )
            self.space.add(joint, bend)

    def _add_obstacle(self, x, y, radius):
        shape = pymunk.Circle(self.space.static_body, radius, (x, y))
        shape.friction = 0.3
        self.space.add(shape)
        return shape

    # -- the world interface ----------------------------------------------------------------

    def close(self):
        """Let go of the simulation; the world cannot be used after this."""
        self.closed = True
        self.space = None

    def _open(self):
        if self.closed:
            raise RuntimeError("this world is closed: make a new one")

    def sense_points(self):
        """(n, 3) node positions, at z = 0."""
        self._open()
        xy = np.array([tuple(body.position) for body in self.links])
        return np.c_[xy, np.zeros(self.n)]

    def gripper_poses(self):
        """(G, 4, 4): each gripper's position at z = 0, turned by its angle about z."""
        self._open()
        poses = np.tile(np.eye(4), (len(self._grippers), 1, 1))
        for pose, gripper in zip(poses, self._grippers, strict=True):
            pose[:3, :3] = rotation_from_vector([0.0, 0.0, gripper["body"].angle])
            pose[:2, 3] = tuple(gripper["body"].position)
        return poses

    def closest(self, g):
        """(p_gripper, p_obstacle) for gripper g's nearest obstacle, from pymunk's queries.

        A gripper that overlaps an obstacle gets a pair 1e-9 m apart along the direction out
        of it (as in the pybullet worlds): in contact, where Algorithm 2 pushes it out at full
        strength. Its own nearest point would lie inside, and push it further in."""
        self._open()
        g = checked_gripper(g, len(self._grippers))
        if not self.obstacles:
            return None
        centre = self._grippers[g]["body"].position
        nearest = min(
            (disc.point_query(centre) for disc in self.obstacles), key=lambda info: info.distance
        )
        on_obstacle = np.array([nearest.point.x, nearest.point.y, 0.0])
        # gradient points from the obstacle toward the query point (outward)
        outward = np.array([nearest.gradient.x, nearest.gradient.y, 0.0])
        if nearest.distance < self.gripper_radius:
            return on_obstacle + 1e-9 * outward, on_obstacle
        on_gripper = np.array([centre.x, centre.y, 0.0]) - self.gripper_radius * outward
        return on_gripper, on_obstacle

    def move_grippers(self, qdot):
        """Apply (G, 6) planar twists (vx, vy, 0, 0, 0, wz), then let the rope settle."""
        self._open()
        qdot = checked_command(qdot, len(self._grippers), self.dofs)
        duration = self.steps_per_command * self.dt
        for gripper, twist in zip(self._grippers, qdot, strict=True):
            gripper["body"].velocity = (twist[0] / duration, twist[1] / duration)
            gripper["body"].angular_velocity = twist[5] / duration
        for _ in range(self.steps_per_command):
            self.space.step(self.dt)
        for gripper in self._grippers:
            gripper["body"].velocity = (0.0, 0.0)
            gripper["body"].angular_velocity = 0.0
        self.settle()

    def settle(self):
        """Step until every link is still (below 1 mm/s), for at most settle_time."""
        for _ in range(self.settle_steps):
            self.space.step(self.dt)
            if max(body.velocity.length for body in self.links) < 1e-3:
                break
        self._check_sane()

    def grasp(self, g, indices):
        """Gripper g (a new one when g == G) takes hold of the node(s) `indices`."""
        self._open()
        indices = checked_grasp(indices, self.n)
        g = checked_gripper(g, len(self._grippers), new=True)
        if g == len(self._grippers):
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            self.space.add(body)
            self._grippers.append({"body": body, "pins": []})
            self.grasped.append(np.zeros(0, dtype=np.intp))
        self.release(g)
        gripper = self._grippers[g]
        first = self.links[int(indices[0])]
        gripper["body"].position = first.position
        gripper["body"].angle = first.angle
        for i in indices:
            link = self.links[int(i)]
            offset = gripper["body"].world_to_local(link.position)
            pin = pymunk.PivotJoint(gripper["body"], link, offset, (0, 0))
            twist = pymunk.GearJoint(gripper["body"], link, link.angle - first.angle, 1.0)
            self.space.add(pin, twist)
            gripper["pins"] += [pin, twist]
        self.grasped[g] = indices.astype(np.intp)

    def release(self, g):
        """Gripper g lets go: its pins are removed and it holds nothing."""
        self._open()
        g = checked_gripper(g, len(self._grippers))
        self.space.remove(*self._grippers[g]["pins"])
        self._grippers[g]["pins"] = []
        self.grasped[g] = np.zeros(0, dtype=np.intp)

    def strain(self):
        """The largest relative stretch of a link: (|p_i+1 - p_i| - spacing) / spacing."""
        gaps = np.linalg.norm(np.diff(self.sense_points(), axis=0), axis=1)
        return float(np.max(gaps - self.spacing) / self.spacing)

    def _check_sane(self):
        """Raise SimulationError if the simulation blew up (`interfaces.checked_sane`, the
        bound every world shares)."""
        checked_sane(self.sense_points(), self.rest_points, "PlanarRope")

    def __repr__(self):
        return (
            f"PlanarRope(n={self.n}, length={self.length}, grasp="
            f"{[g.tolist() for g in self.grasped]}, obstacles={len(self.obstacles)})"
        )
