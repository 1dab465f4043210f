"""The paper's rope in MuJoCo: a chain of capsules joined by ball joints (the second engine's
rope; `BulletRope` is the first's)."""

import numpy as np

from ... import _checks
from ..layout import rope_layout
from .base import MujocoWorld

# Bullet damps its rope's capsules by 0.5: v <- v (1 - 0.5)^dt, a decay at the rate ln 2 a second
BULLET_ROPE_DAMPING = float(np.log(2.0))


class MujocoRope(MujocoWorld):
    """The paper's rope as MuJoCo builds a chain: `n` capsules of radius `radius`, `length` metres
    long end to end, each joined to the next by a ball joint at their common end, lying on
    the floor along +x from `start` (x, y), moved by a seeded Gaussian `jitter` (metres) if
    asked. `grasp` holds the capsule indices held, one gripper each, by weld equalities;
    `cylinder` is an optional (x, y, radius, height) obstacle. Every velocity decays at the
    rate `damping` (per second): ln 2, as Bullet's linear and angular damping of 0.5 halve
    its rope's capsules' velocities every second. The arguments that `BulletRope` shares
    mean what they mean there; its joints are springy constraints, these are exact. The ball
    joints are damped by `joint_damping` (N m s): less lets the rope's far end whip as the
    held end rises, until the winding blows up; the price is that a drag reaches further
    along this rope than along Bullet's (book/notes.md, 'MuJoCo', has the damping tried and
    what `experiments.engines.rope_probe` measures of it).
    MuJoCo's implicitfast integrator at 1/240 s, 4 steps moving the grippers and 6 settling,
    as in Bullet.

    >>> with MujocoRope(n=10, length=0.25) as rope:
    ...     rope.sense_points().shape, rope.gripper_poses().shape
    ((10, 3), (1, 4, 4))
    """

    hold_kind = "weld"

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
        damping=BULLET_ROPE_DAMPING,
        joint_damping=1e-3,
        dt=1.0 / 240.0,
        steps_per_command=4,
        settle_steps=6,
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
        joint_damping = _checks.nonnegative(joint_damping, "joint_damping")
        super().__init__(
            dt=dt,
            steps_per_command=steps_per_command,
            settle_steps=settle_steps,
            damping=damping,
            **options,
        )
        self.seed = seed
        self.rest_points, self.edges = layout.rest_points, layout.edges
        if layout.cylinder is not None:
            self.add_cylinder(*layout.cylinder)
        half = self.segment / 2 - self.radius  # the capsule's axis, each side of its centre
        capsule = (
            f'<geom type="capsule" fromto="{-half} 0 0 {half} 0 0" size="{self.radius}" '
            f'mass="{mass}" friction="{friction} 0.005 0.0001" rgba="0.8 0.6 0.2 1"/>'
        )
        first = self.rest_points[0]
        chain = f'<body name="link0" pos="{first[0]} {first[1]} {first[2]}"><freejoint/>{capsule}'
        for i in range(1, self.n):
            chain += (
                f'<body name="link{i}" pos="{self.segment} 0 0"><joint type="ball" '
                f'pos="{-self.segment / 2} 0 0" damping="{joint_damping}"/>{capsule}'
            )
        chain += "</body>" * self.n
        self._build(chain, "link0", len(layout.grasp), integrator="implicitfast")
        self._links = np.array([self.body_id(f"link{i}") for i in range(self.n)])
        for g, i in enumerate(layout.grasp):
            self.grasp(g, [i])

    def _sense(self):
        return np.array(self.data.xpos[self._links])

    def _hold_body(self, index):
        return int(self._links[index])
