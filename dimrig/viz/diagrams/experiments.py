"""Pictures of the paper's experiments, chapters 6-9: rho from above, a gripper's patch, the
symmetry task, Eq. 10's two parts."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Rectangle

from ... import kinematics, scenes, solve, stretching, tasks
from ...jacobian import geodesic_distances, jacobian
from .drawing import CORRECTION, GRIPPER, OBJECT, QUIET, TASK, arrow, blank, frame


def winding_error(n_rope=30):
    """Chapter 6: the task's error rho from above, for a rope beside the cylinder: every
    target (on the cylinder's side) joined to its nearest rope point; rho is the sum of the
    lines' lengths (`tasks.Coverage`). One level of the targets is drawn.

    Returns the figure; its axes' `rho` attribute holds that level's rho."""
    targets = scenes.cylinder_targets(levels=1)
    rope = np.c_[np.linspace(-0.5, 0.75, n_rope), np.full(n_rope, 0.07), np.full(n_rope, 0.15)]
    task = tasks.Coverage(targets, covered=0.0)
    answer = task.evaluate(rope)
    nearest = np.argmin(np.linalg.norm(targets[:, None] - rope[None], axis=2), axis=1)
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    center, radius = scenes.CYLINDER_CENTER, scenes.CYLINDER_RADIUS
    ax.add_patch(Circle(center[:2], radius, color="0.82"))
    ax.text(center[0], center[1], "cylinder", ha="center", va="center")
    for t, i in zip(targets, nearest, strict=True):
        ax.plot([t[0], rope[i, 0]], [t[1], rope[i, 1]], "-", color=CORRECTION, lw=0.8)
    ax.plot(targets[:, 0], targets[:, 1], ".", color=TASK, ms=6, label="targets")
    ax.plot(rope[:, 0], rope[:, 1], "o-", color=OBJECT, ms=3, label="rope")
    ax.plot(*rope[-1, :2], "o", color=GRIPPER, ms=10, label="gripper")
    ax.legend(loc="upper left", fontsize=9)
    ax.set_title(
        f"rho: the targets' distances to the nearest rope point, here {answer.error:.2f} m"
    )
    blank(ax)
    ax.rho = answer.error
    return fig


def gripper_patch(spacing=0.036):
    """Chapter 7: why each gripper pinches 2 x 2 nodes. Holding one node, with the gripper on
    it, the lever arm r = c - v is zero and a turn moves no point in Eq. 6; holding the patch,
    each node is half a spacing away, and the turn's column moves every node of the cloth
    (each as its nearest grasped node, Eq. 6's lever).

    Returns the figure; its axes' `turns` attribute holds, for the one-node grasp and the
    patch, the largest |wz column| over the cloth's nodes (from `jacobian`)."""
    n = 5
    grid = scenes.flat_grid(n, spacing * (n - 1))
    D = geodesic_distances(grid, scenes.grid_edges(n))
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.4))
    turns = []
    for ax, grasped, title in [
        (axes[0], [0], "one node, the gripper on it: r = 0"),
        (axes[1], [0, 1, n, n + 1], "2 x 2 nodes, the gripper at their centre"),
    ]:
        v = grid[grasped].mean(axis=0)
        J = jacobian(grid, [kinematics.pose_from(translation=v)], [grasped], D, 14.0)
        turn = J[:, 5].reshape(-1, 3)
        turns.append(float(np.linalg.norm(turn, axis=1).max()))
        ax.plot(grid[:, 0], grid[:, 1], "o", color=OBJECT, ms=5)
        ax.plot(grid[grasped, 0], grid[grasped, 1], "o", color=OBJECT, ms=10)
        ax.add_patch(Rectangle(v[:2] - 0.01, 0.02, 0.02, color=GRIPPER, alpha=0.7))
        for point, motion in zip(grid, turn, strict=True):
            if np.linalg.norm(motion) > 1e-9:
                arrow(ax, point, motion, CORRECTION, scale=1.5, width=1.2)
        ax.set_title(title, fontsize=10)
        ax.set_xlim(-0.04, spacing * (n - 1) + 0.04)
        ax.set_ylim(-0.04, spacing * (n - 1) + 0.04)
        blank(ax)
    fig.suptitle("Eq. 6's turn column (purple, x 1.5 per rad/s): it needs a lever arm")
    axes[0].turns = turns
    return fig


def plane_of_symmetry(n=6, size=0.5):
    """Chapter 8: the symmetry task. The user moves the grippers at x < 0; each point on the
    robot's side is asked to be the mirror image (`tasks.reflect`) of its matched point on the
    user's side, across the plane x = 0.

    Returns the figure; its axes' `mirrored` attribute holds the drawn targets."""
    cloth = scenes.flat_grid(n, size, corner=(-size / 2, -size / 2))
    user = cloth[cloth[:, 0] < 0]
    corner = np.array([-size / 2, size / 2, 0.0])
    pull = np.exp(-np.linalg.norm(user - corner, axis=1) / 0.15)[:, None]
    user_moved = user + pull * [0.06, -0.12, 0.0]  # the far corner brought toward the user
    targets = tasks.reflect(user_moved, [0, 0, 0], [1.0, 0, 0])
    robot = cloth[cloth[:, 0] > 0]
    fig, ax = plt.subplots(figsize=(8, 4.6))
    ax.axvline(0, color="0.3", ls="--")
    ax.text(0.005, size / 2 + 0.03, "plane of symmetry", fontsize=9)
    ax.plot(user_moved[:, 0], user_moved[:, 1], "o", color=OBJECT, ms=5, label="the user's side")
    ax.plot(robot[:, 0], robot[:, 1], "o", color=QUIET, ms=5, label="the robot's side, now")
    ax.plot(targets[:, 0], targets[:, 1], "x", color=TASK, ms=7, label="its targets: mirrored")
    for a, b in zip(user_moved[pull[:, 0] > 0.3], targets[pull[:, 0] > 0.3], strict=True):
        ax.plot([a[0], b[0]], [a[1], b[1]], ":", color=CORRECTION, lw=1)
    held = [np.argmin(np.linalg.norm(user - corner, axis=1)), np.argmin(user[:, 0] + user[:, 1])]
    ax.plot(user_moved[held, 0], user_moved[held, 1], "s", color="0.4", ms=10)
    ax.legend(loc="center left", fontsize=9, bbox_to_anchor=(1.0, 0.5))
    frame(
        ax,
        "The symmetry task: the robot's side made the mirror of the user's",
        (-size / 2 - 0.06, size / 2 + 0.06),
        (-size / 2 - 0.04, size / 2 + 0.09),
    )
    ax.mirrored = targets
    return fig


def two_parts_of_the_command(pull=0.03, lam=0.005):
    """Chapter 9: the robot's command split in two on a rope held at both ends, when the
    user pulls their end away: the task (mirror the user) asks the robot's gripper to move
    away too; Algorithm 1's correction asks it to move in. Both are J~+ of their part of
    Eq. 10 (`jacobian`, `stretching_correction`, `pseudo_inverse`).

    Returns the figure; its axes' `parts` attribute holds the robot gripper's x velocity from
    the task and from the correction."""
    n = 11
    rest = np.c_[np.linspace(-0.25, 0.25, n), np.zeros(n), np.zeros(n)]
    D = geodesic_distances(rest)
    points = rest * [1 + pull / 0.25, 1, 1]  # the user's pull, shared along the rope
    points[0, 0] = rest[0, 0]  # the robot's end has not moved yet
    robot_pose = kinematics.pose_from(translation=points[0])
    J = jacobian(points[:1], [robot_pose], [[0]], D[:1, :1], 10.0, rotation=False)
    mirrored_target = tasks.reflect(points[-1:], [0, 0, 0], [1.0, 0, 0])[0]
    task_motion = mirrored_target - points[0]
    correction = stretching.stretching_correction(points, D, lam)[0]
    inverse = solve.pseudo_inverse(J)
    parts = {"task": (inverse @ task_motion)[0], "correction": (inverse @ correction)[0]}
    fig, ax = plt.subplots(figsize=(7.5, 2.8))
    ax.plot(rest[:, 0], rest[:, 1] - 0.05, "o-", color=QUIET, ms=4)
    ax.annotate(
        "at rest",
        rest[0, :2] - [0, 0.05],
        xytext=(-48, -3),
        textcoords="offset points",
        color=QUIET,
    )
    ax.plot(points[:, 0], points[:, 1], "o-", color=OBJECT, ms=4)
    ax.plot(*points[0, :2], "s", color=GRIPPER, ms=11)
    ax.plot(*points[-1, :2], "s", color="0.5", ms=11)
    ax.annotate("robot", points[0, :2], xytext=(-10, 12), textcoords="offset points", color=GRIPPER)
    ax.annotate("user pulls", points[-1, :2], xytext=(-20, 12), textcoords="offset points")
    arrow(ax, points[-1], [pull, 0], "0.4", scale=1.5)
    arrow(
        ax,
        points[0] + [0, -0.012, 0],
        [parts["task"], 0],
        TASK,
        "task: mirror the user",
        scale=3.0,
        text_offset=(-130, -14),
    )
    arrow(
        ax,
        points[0] + [0, 0.012, 0],
        [parts["correction"], 0],
        CORRECTION,
        "Algorithm 1: move in",
        scale=3.0,
        text_offset=(4, 4),
    )
    frame(
        ax,
        "Eq. 10's two parts at the robot's gripper, when the user pulls",
        (-0.42, 0.38),
        (-0.08, 0.06),
    )
    ax.parts = parts
    return fig
