"""Where the rope and the cloth lie before an engine builds them: their arguments checked and
their natural shapes, the same for pybullet and MuJoCo (numpy only)."""

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..scenes import flat_grid, laid_at


@dataclass(frozen=True)
class RopeLayout:
    """A rope of `n` capsules of `radius`, `length` metres, each `segment` long, lying on the
    floor along +x: `rest_points` its capsules' centres, `edges` the chain; `grasp` the
    capsule held by each gripper; `cylinder` (x, y, radius, height) or None."""

    n: int
    length: float
    radius: float
    segment: float
    grasp: list
    cylinder: np.ndarray | None
    rest_points: np.ndarray
    edges: np.ndarray


def rope_layout(n, length, radius, grasp, cylinder, seed, start, jitter):
    """The rope's arguments checked (ValueError naming the one that is wrong) and its rest
    shape: along +x from `start` (x, y), moved by a Gaussian of `jitter` metres drawn from
    `seed`."""
    n = _checks.count(n, "n", minimum=2)
    length = _checks.positive(length, "length")
    radius = _checks.positive(radius, "radius")
    segment = length / n
    if segment <= 2 * radius:
        raise ValueError(
            f"radius must be below half a segment ({segment / 2:.4f} m) "
            f"for {n} capsules over {length} m, got {radius}"
        )
    grasp = [int(i) for i in np.atleast_1d(np.asarray(grasp))]
    if not grasp or min(grasp) < 0 or max(grasp) >= n:
        raise ValueError(f"grasp must hold capsule indices in [0, {n}), got {grasp}")
    start = _checks.finite_array(start, "start", (2,))
    if cylinder is not None:
        cylinder = _checks.finite_array(cylinder, "cylinder", (4,))
        if np.any(cylinder[2:] <= 0):
            raise ValueError("cylinder must be (x, y, radius, height) with radius, height > 0")
    start = laid_at(start, seed, jitter)
    x = start[0] + segment * (np.arange(n) + 0.5)
    rest_points = np.c_[x, np.full(n, start[1]), np.full(n, radius)]
    edges = np.c_[np.arange(n - 1), np.arange(1, n)]
    return RopeLayout(n, length, radius, segment, grasp, cylinder, rest_points, edges)


@dataclass(frozen=True)
class ClothLayout:
    """An n x n cloth `size` metres square, laid flat with node 0 at `corner` (x, y, after
    the jitter) and `height`: `rest_points` row by row along +x then +y; `grasp` the nodes
    of each gripper; `table` (x, y, half width, half depth, height) or None."""

    n: int
    size: float
    grasp: list
    table: np.ndarray | None
    corner: np.ndarray
    height: float
    rest_points: np.ndarray


def cloth_layout(n, size, grasp, table, seed, height, corner, jitter):
    """The cloth's arguments checked (ValueError naming the one that is wrong) and its rest
    shape; `grasp` None is the first row's two corners."""
    n = _checks.count(n, "n", minimum=2)
    size = _checks.positive(size, "size")
    height = _checks.nonnegative(height, "height")
    corner = _checks.finite_array(corner, "corner", (2,))
    grasp = [[0], [n - 1]] if grasp is None else grasp
    grasp = _checks.grasp_sets(grasp, n * n, "grasp")
    if table is not None:
        table = _checks.finite_array(table, "table", (5,))
        if np.any(table[2:] <= 0):
            raise ValueError("table must be (x, y, half width, half depth, height) > 0")
    corner = laid_at(corner, seed, jitter)
    return ClothLayout(n, size, grasp, table, corner, height, flat_grid(n, size, corner, height))
