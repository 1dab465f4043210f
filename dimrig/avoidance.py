"""Obstacle avoidance by null-space projection (Section IV.C, Algorithm 2, Eqs. 11-13)."""

import numpy as np

from . import _checks
from .jacobian import point_jacobian_unchecked
from .solve import apply_pseudo_inverse

PUSHES = ("speed", "unit")


def avoid_obstacle(qdot_g, gripper_pose, p_gripper, p_obstacle, beta, *, dofs=None, push="speed"):
    """Eq. 13: gripper g's twist, blended with a repulsion from its nearest obstacle.

    With J_p the point Jacobian of p_gripper (the gripper's point nearest to the obstacle)
    and xdot a push away from the obstacle along v = p_gripper - p_obstacle (Algorithm 2),
    Eq. 11 is J_p+ xdot + (I - J_p+ J_p) qdot_g: the repulsion, plus what is left of the
    task's motion once every part that would move p_gripper is projected out. Eq. 13 blends
    it with the task's own qdot_g by gamma = exp(-beta d) (Eq. 12): 0 far away, 1 in contact.

    How long xdot is: `push="unit"` is Algorithm 2 line 7 as printed, xdot = v / |v|, one
    metre per step here (20 of the paper's Bullet units, whose unit push was 5 cm). The task's
    qdot_g is as long as the desired displacement makes it, and a coverage task sums hundreds
    of target vectors, metres long; so next to a unit push it is either far longer (the push
    is negligible and the gripper walks into the obstacle) or far shorter (the push swamps the
    task near the obstacle), depending on the task and on the units. `push="speed"`, the
    default and a departure from the paper, makes xdot as long as the speed |J_p qdot_g|
    that the task's command gives p_gripper, so the two terms of Eq. 13 are of one size in
    any units: heading straight at an obstacle, the gripper stops approaching where
    gamma = 1/2, at d = ln 2 / beta (the step clamp comes after, as in Algorithm 3).
    Chapter 4 runs both.

    `dofs` names the twist components the gripper can move; the projection is done in
    that subspace and the others stay zero. At d = 0 the direction away is undefined: the
    repulsion is then zero and only the null-space part is kept (the gripper stops moving
    its touching point, and moves no deeper).

    >>> avoid_obstacle([-1.0, 0, 0, 0, 0, 0], np.eye(4), [0, 0, 0], [-0.1, 0, 0], beta=0.0)
    array([1., 0., 0., 0., 0., 0.])
    >>> avoid_obstacle([-3.0, 0, 0, 0, 0, 0], np.eye(4), [0, 0, 0], [-0.1, 0, 0], beta=0.0,
    ...                push="unit")
    array([1., 0., 0., 0., 0., 0.])
    """
    qdot_g = _checks.finite_array(qdot_g, "qdot_g", (6,))
    T = _checks.pose(gripper_pose)
    p_gripper = _checks.finite_array(p_gripper, "p_gripper", (3,))
    p_obstacle = _checks.finite_array(p_obstacle, "p_obstacle", (3,))
    beta = _checks.nonnegative(beta, "beta")
    dofs = _checks.dofs(dofs)
    push = _checks.choice(push, "push", PUSHES)
    blended = np.zeros(6)
    blended[dofs] = avoid_obstacle_unchecked(
        qdot_g[dofs], T, p_gripper, p_obstacle, beta, dofs, push
    )
    return blended


def avoid_obstacle_unchecked(qdot_g, T, p_gripper, p_obstacle, beta, dofs, push="speed"):
    """Eqs. 11-13 on the `dofs` components of one gripper's twist, for checked arguments."""
    J_p = point_jacobian_unchecked(T, p_gripper)[:, dofs]
    return blend_avoidance(qdot_g, J_p, p_gripper - p_obstacle, beta, push)


def blend_avoidance(qdot_g, J_p, away, beta, push="speed"):
    """Eqs. 11-13 for any command qdot_g that J_p maps to the velocity of the gripper's point
    nearest the obstacle, `away` = p_gripper - p_obstacle: a gripper's twist, or an arm's
    joint velocities with J_p chained through the arm's Jacobian (chapter 12). `push` is
    "unit" (Algorithm 2 as printed) or "speed" (see `avoid_obstacle`)."""
    distance = np.linalg.norm(away)
    length = 1.0 if push == "unit" else np.linalg.norm(J_p @ qdot_g)
    xdot = away * (length / distance) if distance > 0 else np.zeros(3)
    # Eq. 11 rearranged: J+ x + (I - J+ J) q = q + J+ (x - J q), one solve instead of two.
    avoiding = qdot_g + apply_pseudo_inverse(J_p, xdot - J_p @ qdot_g)
    gamma = np.exp(-beta * distance)
    return gamma * avoiding + (1.0 - gamma) * qdot_g
