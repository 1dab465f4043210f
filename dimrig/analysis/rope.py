"""The rope's runs measured (Section V.A, Figs. 2-4; chapter 6)."""

import numpy as np

from ..scenes import CYLINDER_CENTER, CYLINDER_HEIGHT, CYLINDER_RADIUS, GRIPPER_RADIUS


def cylinder_clearance(
    history,
    center=CYLINDER_CENTER,
    radius=CYLINDER_RADIUS,
    height=CYLINDER_HEIGHT,
    gripper_radius=GRIPPER_RADIUS,
):
    """(T,) the distance from the gripper's sphere to the cylinder at each iteration, from
    the geometry (History.clearance is to the nearest obstacle, which is often the table)."""
    centres = history.gripper_poses[:, 0, :3, 3]
    sideways = np.hypot(centres[:, 0] - center[0], centres[:, 1] - center[1]) - radius
    above = centres[:, 2] - height
    outside = np.hypot(np.maximum(sideways, 0.0), np.maximum(above, 0.0))
    inside = np.minimum(np.maximum(sideways, above), 0.0)  # negative when inside
    return outside + inside - gripper_radius


def _reached(errors, floor, share):
    """The first iteration at which rho has made `share` of the drop from its start down to
    `floor`, or None if it never does."""
    reached = np.flatnonzero(errors <= errors[0] - share * (errors[0] - floor))
    return int(reached[0]) if len(reached) else None


def winding_speed(curves, share):
    """For Fig. 3: {k: [iteration per seed (None: never)]} at which rho has made `share` of the
    drop from its start to the lowest median rho of any k: 0.5 for how fast it starts, 0.9 for
    how fast it converges (the paper's "converged to the minimum error the fastest")."""
    floor = min(np.median(values, axis=0).min() for values in curves.values())
    return {
        k: [_reached(errors, floor, share) for errors in values] for k, values in curves.items()
    }


def race(times):
    """Who wins a race run over seeds: `times` maps a contender to its iterations per seed
    (None: never got there). Returns (fastest, tied, every, some, never): the fastest by
    median among those that get there in every seed, those whose seed-to-seed range overlaps
    the fastest's (a tie), and who gets there in every seed, in some, in none."""
    every = [k for k, each in times.items() if all(n is not None for n in each)]
    some = [k for k, each in times.items() if k not in every and any(n is not None for n in each)]
    never = [k for k, each in times.items() if all(n is None for n in each)]
    if not every:
        return None, [], every, some, never
    fastest = min(every, key=lambda k: np.median(times[k]))
    tied = [k for k in every if k != fastest and min(times[k]) <= max(times[fastest])]
    return fastest, tied, every, some, never
