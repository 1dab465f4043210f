"""How the two engines' ropes and cloths behave, measured through the world interface alone
(chapter 14, ext4): each probe does to a world what a controller could, moves its grippers and
senses its points, and reports numbers that say how the object responds. The same probe on
`engine="bullet"` and `engine="mujoco"` measures each physical difference between them."""

import numpy as np

from ..jacobian import geodesic_distances
from ..scenes import ROPE_START, grid_edges
from ..stretching import StretchLimits
from ..tuning import FittedK
from ..worlds import engine_world, open_world
from .cloth import settle


def _moves(world, twist, commands):
    """Send `twist` (one gripper's) `commands` times; the world's points before and after."""
    before, poses = world.sense_points(), world.gripper_poses()
    qdot = np.zeros((len(world.grasped), 6))
    qdot[0] = twist
    for _ in range(commands):
        world.move_grippers(qdot)
    return before, poses, qdot * commands, world.sense_points()


def follow_rate(world, twist, commands):
    """The k of Eq. 4 that best describes how `world`'s object follows gripper 0 moving by
    `twist` for `commands` (`tuning.FittedK.fit` on the whole move, translation only): low
    for an object that follows as one piece, high for one that stays put."""
    before, poses, moved, after = _moves(world, twist, commands)
    D = geodesic_distances(world.rest_points, world.edges)
    model = FittedK(D, world.grasped, 10.0, rotation=False)
    return model.fit(before, poses, moved, after), StretchLimits(D, 1.0).strain(after)


def rope_probe(engine, seed=0, world_options=None):
    """The paper's rope on the floor (as `rope_winding` lays it, without the cylinder), on
    `engine`: `settled_gap`, the mean gap between neighbouring capsules' centres after 50
    still commands, over the natural one, minus 1 (how much the joints give under their own
    weight); `follow_k`, the rate of `follow_rate` for its end dragged 10 cm sideways in 3 mm
    steps (how far along the rope friction lets a pull reach); `drag_strain`, the largest
    strain of that drag. `world_options` are the world's other keywords (a dict)."""
    rope = engine_world("rope", engine)
    with open_world(rope, world_options, start=ROPE_START, seed=seed) as world:
        settle(world, 50)
        gaps = np.linalg.norm(np.diff(world.sense_points(), axis=0), axis=1)
        follow_k, strain = follow_rate(world, [0.0, 0.003, 0.0, 0.0, 0.0, 0.0], 33)
        return {
            "settled_gap": float(gaps.mean() / world.layout.segment - 1.0),
            "follow_k": follow_k,
            "drag_strain": strain,
        }


def cloth_probe(engine, n=15, seed=0, world_options=None):
    """The spreading experiments' 0.5 m cloth of n x n nodes, on `engine`, three ways:
    `hang_strain` and `hang_drop`, held in the air by its two far corners and left to settle
    for 100 commands, the mean strain of its grid's edges and how far its lowest node fell
    below the corners (how much it stretches under its own weight); `droop`, held along one
    whole edge, how far its free edge fell below it (how stiff it is to bending: a cloth
    without bending stiffness hangs straight down, 0.5 m); `follow_k`, lying on a table larger
    than itself, one corner dragged 5 cm sideways in 2 mm steps, the rate of `follow_rate`
    (how friction and shear spread a pull). `world_options` are the world's other keywords (a
    dict)."""
    make = engine_world("cloth", engine)
    edges = grid_edges(n)
    results = {}
    corners = [[n * (n - 1)], [n * n - 1]]
    laid = dict(n=n, size=0.5, seed=seed)
    with open_world(make, world_options, grasp=corners, height=0.8, **laid) as world:
        settle(world, 100)
        points = world.sense_points()
        rest = np.linalg.norm(np.subtract(*world.rest_points[edges.T]), axis=1)
        lengths = np.linalg.norm(np.subtract(*points[edges.T]), axis=1)
        results["hang_strain"] = float(np.mean(lengths / rest - 1.0))
        results["hang_drop"] = float(0.8 - points[:, 2].min())
    with open_world(make, world_options, grasp=[list(range(n))], height=0.8, **laid) as world:
        settle(world, 100)
        results["droop"] = float(0.8 - world.sense_points()[-n:, 2].mean())
    table = (0.25, 0.25, 0.4, 0.4, 0.3)  # under all of the cloth, 30 cm up
    with open_world(make, world_options, grasp=[[0]], table=table, height=0.31, **laid) as world:
        # 5 commands to fall the centimetre onto the table: after 50 still ones, pybullet has
        # put the resting cloth to sleep, and a pull then moves the held node alone
        settle(world, 5)
        results["follow_k"], _ = follow_rate(world, [0.0, 0.002, 0.0, 0.0, 0.0, 0.0], 25)
    return results
