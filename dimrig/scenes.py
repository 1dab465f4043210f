"""The paper's scenes as numbers: the cylinder, the table, the disc, and their targets.

Lengths in metres. Section V gives the tasks; the sizes come from the authors' experiment
code (book/notes.md, 'From the 2013 code'), converted from its Bullet units (1 unit = 5 cm).
This module imports numpy only, so that the exercises and the figures can draw and check
the scenes without a simulator; the worlds (`dimrig.worlds`) build them.
"""

import numpy as np

from . import _checks

BULLET_UNIT = 0.05  # metres: the paper's lengths and parameters were in Bullet units of 5 cm
GRIPPER_RADIUS = 0.005  # the grippers' spheres, in every world

# -- the rope experiment (Section V.A) --------------------------------------------------------

CYLINDER_CENTER = (0.0, 0.25)  # 5 units beside the rope, which lies along x (book/notes.md)
CYLINDER_RADIUS = 0.15  # 3 units
CYLINDER_HEIGHT = 0.3  # 6 units
CYLINDER = (*CYLINDER_CENTER, CYLINDER_RADIUS, CYLINDER_HEIGHT)  # (x, y, radius, height)
ROPE_RADIUS = 0.01  # the radius of the rope's capsules, 0.2 units (book/notes.md)
ROPE_START = (
    -0.625,
    0.0,
)  # where the 1.25 m rope's first capsule lies: centred beside the cylinder
ARM_BASE = (-0.25, -0.3)  # where chapter 12's arm stands, within reach of the rope's end
FLOOR = ((-0.9, -0.4), (0.9, 0.6))  # the floor drawn under the rope: two corners (x, y)


def cylinder_targets(
    center=CYLINDER_CENTER,
    radius=CYLINDER_RADIUS,
    height=CYLINDER_HEIGHT,
    step=0.3,
    levels=30,
    rope_radius=ROPE_RADIUS,
):
    """The cylinder's side (no caps) sampled every `step` radians around and at `levels`
    heights, at the radius plus half the rope's radius (book/notes.md, 'From the 2013 code').

    The targets of Section V.A's rope winding: 21 angles times 30 heights.

    >>> targets = cylinder_targets()
    >>> targets.shape
    (630, 3)
    >>> bool(np.allclose(np.hypot(targets[:, 0], targets[:, 1] - 0.25), 0.155))
    True
    """
    angles = np.arange(0.0, 2 * np.pi, step)
    heights = (np.arange(levels) + 0.5) * height / levels
    a, h = np.meshgrid(angles, heights)
    r = radius + rope_radius / 2
    return np.c_[center[0] + r * np.cos(a.ravel()), center[1] + r * np.sin(a.ravel()), h.ravel()]


# -- the cloth experiments (Section V.B) ------------------------------------------------------


def flat_grid(n, size, corner=(0.0, 0.0), height=0.0):
    """(n * n, 3) an n x n grid of nodes, `size` metres square, laid flat at `height` with its
    node 0 at `corner` (x, y), row by row along +x then +y (node j * n + i): the natural state
    of the cloth.

    >>> flat_grid(2, 1.0).tolist()
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]
    """
    xs = np.linspace(0.0, size, n)
    x, y = np.meshgrid(xs, xs)
    return np.c_[corner[0] + x.ravel(), corner[1] + y.ravel(), np.full(n * n, height)]


def grid_triangles(n):
    """(2 (n - 1)^2, 3) the triangles of `flat_grid`'s n x n nodes, counter-clockwise seen from
    above, two a square, square by square in the nodes' order: the pybullet cloth's mesh (and
    so its springs), which the replays draw. Each square is cut along its diagonal that points
    to the centre, so that the mesh is mirror-symmetric about both midlines: a symmetry task
    (Section V.C) then asks for a shape the cloth can take.

    >>> grid_triangles(3).tolist()  # four squares, each cut through the centre node 4
    [[0, 1, 4], [0, 4, 3], [1, 2, 4], [2, 5, 4], [3, 4, 6], [4, 7, 6], [4, 5, 8], [4, 8, 7]]
    """
    n = _checks.count(n, "n", minimum=2)
    j, i = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (j * n + i).ravel()
    b, c, d = a + 1, a + n + 1, a + n  # counter-clockwise around the square
    toward_centre = ((2 * i + 1 < n - 1) == (2 * j + 1 < n - 1)).ravel()[:, None]
    first = np.where(toward_centre, np.c_[a, b, c], np.c_[a, b, d])
    second = np.where(toward_centre, np.c_[a, c, d], np.c_[b, c, d])
    return np.stack([first, second], axis=1).reshape(-1, 3)


def grid_edges(n):
    """(2 n (n - 1), 2) the neighbouring nodes of `flat_grid`'s n x n nodes, along its rows
    and its columns (the squares' sides, without `grid_triangles`' diagonals).

    >>> grid_edges(2).tolist()
    [[0, 1], [2, 3], [0, 2], [1, 3]]
    """
    nodes = np.arange(_checks.count(n, "n", minimum=2) ** 2).reshape(n, n)
    along = np.c_[nodes[:, :-1].ravel(), nodes[:, 1:].ravel()]
    across = np.c_[nodes[:-1, :].ravel(), nodes[1:, :].ravel()]
    return np.vstack([along, across])


TABLE_HALF = 0.2  # the table top is 0.4 m x 0.4 m (book/notes.md, 'From the 2013 code')
TABLE_TOP = 0.3  # the height of the table top
TABLE = (0.0, 0.0, TABLE_HALF, TABLE_HALF, TABLE_TOP)  # (x, y, half width, half depth, top)
TABLE_BOX = ((0.0, 0.0, TABLE_TOP / 2), (2 * TABLE_HALF, 2 * TABLE_HALF, TABLE_TOP))
"""The table as a box standing on the floor, (centre, size), as the viewers draw boxes."""


def table_targets(half=TABLE_HALF, top=TABLE_TOP, step=0.0125):
    """The table top sampled every `step` metres (1.25 cm, book/notes.md): the spreading targets.

    Section V.B's cloth spreading covers the table top: x and y from -half to +half, both
    edges included, at the height of the top.

    >>> targets = table_targets()
    >>> targets.shape
    (1089, 3)
    >>> targets.min(axis=0).round(4).tolist(), targets.max(axis=0).round(4).tolist()
    ([-0.2, -0.2, 0.3], [0.2, 0.2, 0.3])
    """
    xs = np.arange(-half, half + 1e-9, step)
    x, y = np.meshgrid(xs, xs)
    return np.c_[x.ravel(), y.ravel(), np.full(x.size, top)]


# -- the planar rope experiment (Section V.A in the plane, chapter 5) -------------------------

DISC = (0.35, 0.2, 0.1)  # (x, y, radius): beside the rope, which lies along +x from 0


def winding_targets(disc=DISC, step=0.3, offset=0.008):
    """The disc's rim sampled every `step` radians, `offset` metres outside it (Section V.A
    samples the cylinder's side at the radius plus half the rope's radius).

    >>> winding_targets().shape
    (21, 3)
    """
    x, y, radius = disc
    angles = np.arange(0.0, 2 * np.pi, step)
    return np.c_[
        x + (radius + offset) * np.cos(angles),
        y + (radius + offset) * np.sin(angles),
        np.zeros(len(angles)),
    ]


def laid_at(where, seed, jitter):
    """Where an object is laid: (x, y) `where` moved by a Gaussian of `jitter` metres drawn
    from `seed`, so that seeds differ where the object starts as well as in the noise."""
    jitter = _checks.nonnegative(jitter, "jitter")
    return where + np.random.default_rng(seed).normal(0.0, jitter, 2)
