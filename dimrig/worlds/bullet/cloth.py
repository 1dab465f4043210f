"""A square cloth in pybullet's deformable world: a mass-spring soft body (Sections V.B-V.D;
chapters 7-11)."""

import os
import tempfile

import numpy as np
import pybullet as p

from ... import _checks
from ...scenes import flat_grid, grid_triangles
from ..layout import cloth_layout
from .base import BulletWorld


def _grid_obj(path, n, size):
    """`scenes.flat_grid`'s n x n nodes, `size` metres square at z = 0, and their
    `scenes.grid_triangles`, as a triangle mesh file."""
    with open(path, "w") as file:
        for x, y, _ in flat_grid(n, size):
            file.write(f"v {x:.9f} {y:.9f} 0\n")
        for triangle in grid_triangles(n) + 1:  # OBJ counts vertices from 1
            file.write("f {} {} {}\n".format(*triangle))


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
        margin=0.005,
        bending=True,
        sdf_voxel=None,
        **options,
    ):
        self.layout = layout = cloth_layout(n, size, grasp, table, seed, height, corner, jitter)
        self.n, self.size, corner, height = layout.n, layout.size, layout.corner, layout.height
        mass = _checks.positive(mass, "mass")
        stiffness = _checks.positive(stiffness, "stiffness")
        damping = _checks.nonnegative(damping, "damping")
        friction = _checks.nonnegative(friction, "friction")
        margin = _checks.positive(margin, "margin")
        bending = _checks.flag(bending, "bending")
        if sdf_voxel is not None:
            sdf_voxel = _checks.positive(sdf_voxel, "sdf_voxel")
        super().__init__(deformable=True, **options)
        self.seed = seed
        if sdf_voxel is not None:
            # the cell of the signed-distance fields by which Bullet finds the cloth's contacts
            self._call(p.setPhysicsEngineParameter, sparseSdfVoxelSize=sdf_voxel)

        self.rest_points = layout.rest_points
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
                useBendingSprings=int(bending),
                useMassSpring=1,
                springElasticStiffness=stiffness,
                springDampingStiffness=damping,
                springDampingAllDirections=1,
                useSelfCollision=0,
                frictionCoeff=friction,
                useFaceContact=1,
                collisionMargin=margin,
            )
        if layout.table is not None:
            x, y, half_width, half_depth, top = layout.table
            self.add_box([x, y, top / 2], [half_width, half_depth, top / 2])
        for indices in layout.grasp:
            self.grasp(len(self._grippers), indices)

    def sense_points(self):
        """(n * n, 3) node positions of the simulated mesh."""
        _, vertices = self._call(p.getMeshData, self.body, -1, flags=p.MESH_DATA_SIMULATION_MESH)
        return np.array(vertices)

    def _attach(self, gripper, indices):
        """Anchor each node to the gripper where it is."""
        return [self._call(p.createSoftBodyAnchor, self.body, int(i), gripper, -1) for i in indices]
