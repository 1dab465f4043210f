"""Worlds in pybullet (chapters 6-9): the paper's own simulator, used as a black box.

Each world owns one pybullet physics client in DIRECT mode (no window; `gui=True` opens one
for local use), so that many worlds can live and die in one process. Grippers are small
static spheres moved kinematically, one sub-step at a time, toward the commanded pose; they
hold the object through constraints (a pinch grasp), and collide with nothing: keeping them
off obstacles is the controller's job, and their distance to each obstacle comes from
Bullet's own collision detector (getClosestPoints), as in the paper.
"""

import os
import tempfile

import numpy as np
import pybullet as p
from scipy.spatial.transform import Rotation

from .. import _checks
from ..kinematics import apply_twist
from .planar import SimulationError

ALL_DOFS = (0, 1, 2, 3, 4, 5)


def _quaternion(R):
    """pybullet's (x, y, z, w) quaternion of a rotation matrix."""
    return Rotation.from_matrix(R).as_quat().tolist()


def _laid(where, seed, jitter):
    """Where an object is laid: (x, y) `where` moved by a Gaussian of `jitter` metres drawn
    from `seed`, so that seeds differ where the object starts as well as in the noise."""
    jitter = _checks.nonnegative(jitter, "jitter")
    return where + np.random.default_rng(seed).normal(0.0, jitter, 2)


def _pose(position, quaternion):
    pose = np.eye(4)
    pose[:3, :3] = np.reshape(p.getMatrixFromQuaternion(quaternion), (3, 3))
    pose[:3, 3] = position
    return pose


class BulletWorld:
    """What every pybullet world shares: the client, the table, obstacles and grippers."""

    dofs = ALL_DOFS

    def __init__(
        self,
        *,
        gui=False,
        dt=1.0 / 240.0,
        steps_per_command=4,
        settle_steps=6,
        gripper_radius=0.005,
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
        self.table = self._call(p.createMultiBody, 0, plane)
        self._call(p.changeDynamics, self.table, -1, lateralFriction=0.5)
        self.obstacles.append(self.table)

    def _call(self, function, *args, **kwargs):
        return function(*args, **kwargs, physicsClientId=self.client)

    # -- life cycle ---------------------------------------------------------------------------

    def close(self):
        """Disconnect the physics client; the world cannot be used after this."""
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # the interpreter may be shutting down
            pass

    # -- obstacles and grippers ---------------------------------------------------------------

    def add_box(self, center, half_extents):
        """A static box, such as a table top."""
        shape = self._call(p.createCollisionShape, p.GEOM_BOX, halfExtents=list(half_extents))
        body = self._call(p.createMultiBody, 0, shape, basePosition=list(center))
        self._call(p.changeDynamics, body, -1, lateralFriction=0.5)
        self.obstacles.append(body)
        return body

    def add_cylinder(self, x, y, radius, height):
        """A static upright cylinder standing on the table."""
        shape = self._call(p.createCollisionShape, p.GEOM_CYLINDER, radius=radius, height=height)
        body = self._call(p.createMultiBody, 0, shape, basePosition=[x, y, height / 2])
        self._call(p.changeDynamics, body, -1, lateralFriction=0.3)
        self.obstacles.append(body)
        return body

    def _add_gripper(self, position):
        shape = self._call(p.createCollisionShape, p.GEOM_SPHERE, radius=self.gripper_radius)
        body = self._call(p.createMultiBody, 0, shape, basePosition=list(position))
        self._call(p.setCollisionFilterGroupMask, body, -1, 0, 0)  # collides with nothing
        self._grippers.append(body)
        self.grasped.append(np.zeros(0, dtype=np.intp))
        return len(self._grippers) - 1

    def grasp(self, g, indices):
        """Gripper g (a new one when g == G) is placed at the centre of the points `indices`
        and takes hold of them where they are: a pinch grasp, made by the subclass's
        `_attach`. As in the paper, grasping is not planned: the gripper is put there."""
        indices = _checks.grasp_sets([indices], len(self.rest_points), "indices")[0]
        if not 0 <= g <= len(self._grippers):
            raise ValueError(f"g must be a gripper index in [0, {len(self._grippers)}], got {g}")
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
        if not 0 <= g < len(self._grippers):
            raise ValueError(f"g must be a gripper index in [0, {len(self._grippers)}), got {g}")
        for constraint in self._holds.pop(g, []):
            self._call(p.removeConstraint, constraint)
        self.grasped[g] = np.zeros(0, dtype=np.intp)

    def gripper_poses(self):
        """(G, 4, 4) world-from-gripper transforms."""
        return np.stack(
            [_pose(*self._call(p.getBasePositionAndOrientation, body)) for body in self._grippers]
        )

    def closest(self, g):
        """(p_gripper, p_obstacle) for gripper g's nearest obstacle, from getClosestPoints.

        A gripper that has gone into an obstacle gets a pair 1e-9 m apart along the
        direction out of it: in contact, where Algorithm 2 pushes it out at full strength."""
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
        qdot = _checks.finite_array(qdot, "qdot", (len(self._grippers), 6))
        others = np.setdiff1d(np.arange(6), self.dofs)
        if np.any(qdot[:, others] != 0):
            raise ValueError(f"qdot: this world's grippers move in components {self.dofs} only")
        start = self.gripper_poses()
        for step in range(1, self.steps_per_command + 1):
            for body, pose, twist in zip(self._grippers, start, qdot, strict=True):
                target = apply_twist(pose, twist * step / self.steps_per_command)
                self._call(
                    p.resetBasePositionAndOrientation,
                    body,
                    list(target[:3, 3]),
                    _quaternion(target[:3, :3]),
                )
            self._call(p.stepSimulation)
        for _ in range(self.settle_steps):
            self._call(p.stepSimulation)
        self._check_sane()

    def _check_sane(self):
        points = self.sense_points()
        if not np.all(np.isfinite(points)) or np.abs(points).max() > 100.0:
            raise SimulationError(
                f"{type(self).__name__} blew up (a point is NaN or over 100 m away): lower dt, "
                f"the step alpha or the stiffness"
            )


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
        self.n = _checks.count(n, "n", minimum=2)
        self.length = _checks.positive(length, "length")
        self.radius = _checks.positive(radius, "radius")
        self.segment = self.length / self.n
        if self.segment <= 2 * self.radius:
            raise ValueError(
                f"radius must be below half a segment ({self.segment / 2:.4f} m) "
                f"for {n} capsules over {length} m, got {radius}"
            )
        mass = _checks.positive(mass, "mass")
        friction = _checks.nonnegative(friction, "friction")
        damping = _checks.nonnegative(damping, "damping")
        joint_force = _checks.positive(joint_force, "joint_force")
        grasp = [int(i) for i in np.atleast_1d(np.asarray(grasp))]
        if not grasp or min(grasp) < 0 or max(grasp) >= self.n:
            raise ValueError(f"grasp must hold capsule indices in [0, {self.n}), got {grasp}")
        start = _checks.finite_array(start, "start", (2,))
        if cylinder is not None:
            cylinder = _checks.finite_array(cylinder, "cylinder", (4,))
            if np.any(cylinder[2:] <= 0):
                raise ValueError("cylinder must be (x, y, radius, height) with radius, height > 0")
        start = _laid(start, seed, jitter)
        super().__init__(**options)
        self.seed = seed

        x = start[0] + self.segment * (np.arange(self.n) + 0.5)
        self.rest_points = np.c_[x, np.full(self.n, start[1]), np.full(self.n, self.radius)]
        self.edges = np.c_[np.arange(self.n - 1), np.arange(1, self.n)]
        shape = self._call(
            p.createCollisionShape,
            p.GEOM_CAPSULE,
            radius=self.radius,
            height=self.segment - 2 * self.radius,
        )
        along_x = p.getQuaternionFromEuler([0.0, np.pi / 2, 0.0])  # capsule axis z -> x
        self.capsules = []
        for position in self.rest_points:
            body = self._call(
                p.createMultiBody, mass, shape, basePosition=list(position), baseOrientation=along_x
            )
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
        if cylinder is not None:
            self.add_cylinder(*cylinder)
        for i in grasp:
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


def _grid_obj(path, n, size):
    """An n x n grid of vertices, `size` metres square at z = 0, as a triangle mesh file.

    Each square is cut along its diagonal that points to the centre, so that the
    mesh, and the cloth's springs, are mirror-symmetric about both midlines: a symmetry task
    (Section V.C) then asks for a shape the cloth can take."""
    xs = np.linspace(0.0, size, n)
    with open(path, "w") as file:
        for j in range(n):
            for i in range(n):
                file.write(f"v {xs[i]:.9f} {xs[j]:.9f} 0\n")
        for j in range(n - 1):
            for i in range(n - 1):
                a = j * n + i + 1  # OBJ counts vertices from 1
                b, c, d = a + 1, a + n + 1, a + n  # counter-clockwise around the square
                if (2 * i + 1 < n - 1) == (2 * j + 1 < n - 1):
                    file.write(f"f {a} {b} {c}\nf {a} {c} {d}\n")
                else:
                    file.write(f"f {a} {b} {d}\nf {b} {c} {d}\n")


class BulletCloth(BulletWorld):
    """A square cloth of n x n nodes, `size` metres wide, as a mass-spring soft body.

    It is laid flat at height `height`, its corner node 0 at `corner` (x, y) moved by a
    seeded Gaussian `jitter` (metres) if asked, row by row
    along +x then +y (node j * n + i). `grasp` holds the node indices of each gripper
    (default: the two corners of the first row). `table` is an optional box
    (x, y, half width, half depth, height) standing on the floor. Soft bodies need
    pybullet's deformable world; a 0.01 kg cloth goes unstable (book/notes.md, 'pybullet').

    >>> with BulletCloth(n=5, size=0.2) as cloth:
    ...     cloth.sense_points().shape, len(cloth.grasped)
    ((25, 3), 2)
    """

    def __init__(
        self,
        n=20,
        size=0.5,
        grasp=None,
        table=None,
        seed=0,
        *,
        height=0.3,
        corner=(0.0, 0.0),
        jitter=0.0,
        mass=0.2,
        stiffness=40.0,
        damping=0.1,
        friction=0.5,
        **options,
    ):
        self.n = _checks.count(n, "n", minimum=2)
        self.size = _checks.positive(size, "size")
        height = _checks.nonnegative(height, "height")
        corner = _checks.finite_array(corner, "corner", (2,))
        mass = _checks.positive(mass, "mass")
        stiffness = _checks.positive(stiffness, "stiffness")
        damping = _checks.nonnegative(damping, "damping")
        friction = _checks.nonnegative(friction, "friction")
        grasp = [[0], [self.n - 1]] if grasp is None else grasp
        grasp = _checks.grasp_sets(grasp, self.n * self.n, "grasp")
        if table is not None:
            table = _checks.finite_array(table, "table", (5,))
            if np.any(table[2:] <= 0):
                raise ValueError("table must be (x, y, half width, half depth, height) > 0")
        corner = _laid(corner, seed, jitter)
        super().__init__(deformable=True, **options)
        self.seed = seed

        xs = np.linspace(0.0, self.size, self.n)
        x, y = np.meshgrid(xs, xs)
        self.rest_points = np.c_[
            corner[0] + x.ravel(), corner[1] + y.ravel(), np.full(self.n * self.n, height)
        ]
        # Laid flat, the square is convex: its geodesic distances are the Euclidean ones
        # (footnote 1), as in the lab's code. Paths along the grid lines would overstate the
        # diagonals by up to sqrt(2), and so the stretch allowed off the grid's axes.
        self.edges = None
        with tempfile.TemporaryDirectory() as folder:
            mesh = os.path.join(folder, "cloth.obj")
            _grid_obj(mesh, self.n, self.size)
            self.body = self._call(
                p.loadSoftBody,
                mesh,
                basePosition=[corner[0], corner[1], height],
                scale=1.0,
                mass=mass,
                useNeoHookean=0,
                useBendingSprings=1,
                useMassSpring=1,
                springElasticStiffness=stiffness,
                springDampingStiffness=damping,
                springDampingAllDirections=1,
                useSelfCollision=0,
                frictionCoeff=friction,
                useFaceContact=1,
                collisionMargin=0.005,
            )
        if table is not None:
            x, y, half_width, half_depth, top = table
            self.add_box([x, y, top / 2], [half_width, half_depth, top / 2])
        for indices in grasp:
            self.grasp(len(self._grippers), indices)

    def sense_points(self):
        """(n * n, 3) node positions of the simulated mesh."""
        _, vertices = self._call(p.getMeshData, self.body, -1, flags=p.MESH_DATA_SIMULATION_MESH)
        return np.array(vertices)

    def _attach(self, gripper, indices):
        """Anchor each node to the gripper where it is."""
        return [self._call(p.createSoftBodyAnchor, self.body, int(i), gripper, -1) for i in indices]
