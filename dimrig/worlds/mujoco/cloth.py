"""A square cloth in MuJoCo: a flex grid whose edges keep their lengths by equality constraints
(the second engine's cloth; `BulletCloth` is the first's)."""

import numpy as np

from ... import _checks
from ..layout import cloth_layout
from .base import MujocoWorld


class MujocoCloth(MujocoWorld):
    """A square cloth of n x n nodes, `size` metres wide, as a MuJoCo flex (`flexcomp` grid):
    each node a point mass, the grid's edges held near their rest lengths by soft equality
    constraints whose time constant `edge_timeconst` (seconds) sets how far they give (MuJoCo's
    solref; larger is softer). Every velocity decays at the rate `damping` (per second). The
    defaults make it behave as `BulletCloth`'s defaults do under `experiments.engines
    .cloth_probe` (how far it stretches hanging, how fast it falls, how a drag on a table
    spreads): MuJoCo's friction of 0.2 against the table and floor does what Bullet's 0.5
    does; the measured differences that remain are in chapter 14 and `figures/README.md`.

    The arguments that `BulletCloth` shares mean what they mean there: laid flat at `height`,
    node 0 at `corner` (x, y) moved by a seeded Gaussian `jitter`, nodes row by row along +x
    then +y (node j * n + i); `grasp` the nodes of each gripper (default: the first row's two
    corners), `table` an optional box (x, y, half width, half depth, height). A gripper holds
    each of its nodes by a connect equality. MuJoCo's Euler integrator at `dt` = 2 ms, 8 steps
    moving the grippers and 13 settling: a command is 1/24 s of simulated time, as in Bullet.

    >>> with MujocoCloth(n=5, size=0.2) as cloth:
    ...     cloth.sense_points().shape, len(cloth.grasped)
    ((25, 3), 2)
    """

    hold_kind = "connect"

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
        friction=0.2,
        edge_timeconst=0.014,
        damping=20.0,
        margin=0.005,
        dt=0.002,
        steps_per_command=8,
        settle_steps=13,
        **options,
    ):
        self.layout = layout = cloth_layout(n, size, grasp, table, seed, height, corner, jitter)
        self.n, self.size, corner, height = layout.n, layout.size, layout.corner, layout.height
        mass = _checks.positive(mass, "mass")
        friction = _checks.nonnegative(friction, "friction")
        edge_timeconst = _checks.positive(edge_timeconst, "edge_timeconst")
        margin = _checks.positive(margin, "margin")
        super().__init__(
            dt=dt,
            steps_per_command=steps_per_command,
            settle_steps=settle_steps,
            damping=damping,
            floor_friction=friction,
            **options,
        )
        self.seed = seed
        self.rest_points = layout.rest_points
        self.edges = None  # laid flat, a square's geodesic distances are Euclidean (footnote 1)
        if layout.table is not None:
            x, y, half_width, half_depth, top = layout.table
            self.add_box([x, y, top / 2], [half_width, half_depth, top / 2], friction)
        # MuJoCo numbers a grid's vertices along y first: node j * n + i is vertex i * n + j
        rows, columns = np.divmod(np.arange(self.n * self.n), self.n)
        self._vertex = columns * self.n + rows
        spacing = self.size / (self.n - 1)
        centre = [corner[0] + self.size / 2, corner[1] + self.size / 2, height]
        cloth = (
            f'<flexcomp name="cloth" type="grid" dim="2" count="{self.n} {self.n} 1" '
            f'spacing="{spacing} {spacing} {spacing}" pos="{centre[0]} {centre[1]} {centre[2]}" '
            f'radius="{margin}" mass="{mass}" rgba="0.3 0.5 0.9 1">'
            f'<edge equality="true" solref="{edge_timeconst} 1"/>'
            f'<contact condim="3" friction="{friction} 0.005 0.0001" selfcollide="none"/>'
            "</flexcomp>"
        )
        self._build(cloth, "cloth_0", len(layout.grasp), integrator="Euler")
        for g, indices in enumerate(layout.grasp):
            self.grasp(g, indices)

    def _sense(self):
        return np.array(self.data.flexvert_xpos[self._vertex])

    def _hold_body(self, index):
        return int(self.model.flex_vertbodyid[self._vertex[index]])
