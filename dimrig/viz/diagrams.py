"""Pictures of the book's ideas, one for each chapter, drawn before the chapter codes the idea.

Each function returns a matplotlib Figure. What a picture shows is computed with the
library's own functions (the rigidity, the Jacobian's blocks, Algorithm 1's correction,
Eq. 13, the clamp, the reflection, the bandit's index, Broyden's update), so a picture cannot
say something the library does not do.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, FancyArrowPatch, FancyBboxPatch, Rectangle

from .. import interfaces, kinematics, scenes, solve, stretching, tasks, tuning
from ..avoidance import avoid_obstacle
from ..jacobian import geodesic_distances, jacobian, rigidity
from ..models import AdaptiveJacobian, DiminishingRigidity

TASK = "tab:red"
CORRECTION = "tab:purple"
GRIPPER = "tab:blue"
OBJECT = "tab:green"
QUIET = "0.55"


def _arrow(ax, start, vector, color, label=None, *, width=2.0, scale=1.0, text_offset=(0, 0)):
    """An arrow from `start` along `vector` * `scale`, labelled at its head."""
    start = np.asarray(start, dtype=float)[:2]
    end = start + scale * np.asarray(vector, dtype=float)[:2]
    ax.add_patch(
        FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14, lw=width, color=color)
    )
    if label:
        ax.annotate(
            label, end, xytext=text_offset, textcoords="offset points", color=color, fontsize=10
        )
    return end


def _box(ax, center, text, *, width=0.26, height=0.11, color="0.93"):
    x, y = center
    ax.add_patch(
        FancyBboxPatch(
            (x - width / 2, y - height / 2),
            width,
            height,
            boxstyle="round,pad=0.012",
            facecolor=color,
            edgecolor="0.3",
        )
    )
    ax.text(x, y, text, ha="center", va="center", fontsize=9.5)


def _link(ax, start, end, text=None, color="0.25"):
    ax.add_patch(
        FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, lw=1.3, color=color)
    )
    if text:
        middle = (np.asarray(start) + np.asarray(end)) / 2
        ax.text(*middle, text, fontsize=8.5, color=color, ha="left", va="bottom")


def _frame(ax, title, xlim, ylim, equal=True):
    """Title the picture, fix its extent and take away the axes: it is a drawing, not a plot."""
    ax.set_title(title)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    _blank(ax, equal)


def _blank(ax, equal=True):
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    if equal:
        ax.set_aspect("equal")


def rigidity_along_the_object(k=10.0, n=40):
    """Chapter 1: Eqs. 3-4 on a rope bent into a U, held at one end. The rigidity of a point
    falls with its distance *along the rope* (geodesic), not through the air: the far arm's
    tip is near the gripper in space and far from it along the rope.

    Returns the figure; its axes' `rigidity` attribute holds the drawn w (rigidity's)."""
    s = np.linspace(0.0, 1.0, n)  # arc length: 0.4 m straight, a half turn, 0.4 m back
    bend = 0.2 / np.pi  # the half turn's radius: its length is 0.2 m
    points = np.zeros((n, 3))
    for i, length in enumerate(s):
        if length <= 0.4:
            points[i, :2] = [length, 0.0]
        elif length <= 0.6:
            angle = (length - 0.4) / bend - np.pi / 2
            points[i, :2] = [0.4 + bend * np.cos(angle), bend + bend * np.sin(angle)]
        else:
            points[i, :2] = [0.4 - (length - 0.6), 2 * bend]
    D = geodesic_distances(points, np.c_[np.arange(n - 1), np.arange(1, n)])
    w = rigidity(D, [[0]], k)[:, 0]
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    dots = ax.scatter(points[:, 0], points[:, 1], c=w, cmap="viridis", vmin=0, vmax=1, s=46)
    ax.plot(points[:, 0], points[:, 1], "-", color=QUIET, lw=1, zorder=0)
    ax.add_patch(Rectangle(points[0, :2] - 0.012, 0.024, 0.024, color=GRIPPER, zorder=3))
    ax.annotate(
        "gripper holds node 0",
        points[0, :2],
        xytext=(-10, -26),
        textcoords="offset points",
        color=GRIPPER,
    )
    tip = n - 1
    ax.plot(*zip(points[0, :2], points[tip, :2], strict=True), "--", color=TASK, lw=1.2)
    ax.annotate(
        f"{np.linalg.norm(points[tip] - points[0]):.2f} m through the air, "
        f"{D[0, tip]:.2f} m along the rope: w = {w[tip]:.1e}",
        points[tip, :2],
        xytext=(-8, 12),
        textcoords="offset points",
        color=TASK,
    )
    fig.colorbar(dots, ax=ax, label=f"rigidity w = exp(-k d), k = {k:g} /m", shrink=0.85)
    _frame(
        ax,
        "Eqs. 3-4: rigidity falls with the distance along the object",
        (-0.08, 0.55),
        (-0.08, 0.2),
    )
    ax.rigidity = w
    return fig


def lever_arm(k=10.0):
    """Chapter 2: block (i, g) of Eqs. 5-7 in the plane. The gripper at v holds a grasped
    point c at lever arm r = c - v; point i, farther along, moves with weight w(i, g). A turn
    about z (rotation column 5) moves point i by w (e_z x r), as if it sat at c, not by the
    rigid body's e_z x (p_i - v): Eq. 6's lever is the grasped point's.

    Returns the figure; its axes' `columns` attribute holds the two drawn velocities of point
    i: {"translation": J[i, vx], "rotation": J[i, wz]} (from `jacobian`)."""
    v = np.array([0.0, 0.0, 0.0])
    c = np.array([0.05, 0.03, 0.0])
    p = np.array([0.15, 0.06, 0.0])
    points = np.array([c, p])
    D = geodesic_distances(points)
    J = jacobian(points, [kinematics.pose_from(translation=v)], [[0]], D, k)
    moved_by_x, moved_by_turn = J[3:6, 0], J[3:6, 5]
    rigid_turn = np.cross([0, 0, 1.0], p - v)
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    ax.add_patch(Rectangle(v[:2] - 0.008, 0.016, 0.016, color=GRIPPER))
    ax.annotate("gripper v", v[:2], xytext=(-14, -22), textcoords="offset points", color=GRIPPER)
    ax.plot(*zip(v[:2], c[:2], strict=True), "-", color=GRIPPER, lw=2)
    ax.annotate(
        "r = c - v", (v[:2] + c[:2]) / 2, xytext=(4, -14), textcoords="offset points", color=GRIPPER
    )
    ax.plot(*zip(c[:2], p[:2], strict=True), "-", color=OBJECT, lw=3, alpha=0.4)
    ax.plot(*c[:2], "o", color=OBJECT, ms=8)
    ax.annotate(
        "grasped point c", c[:2], xytext=(-40, 10), textcoords="offset points", color=OBJECT
    )
    ax.plot(*p[:2], "o", color=OBJECT, ms=8)
    ax.annotate(
        f"point i: d = {D[0, 1]:.2f} m, w = {np.exp(-k * D[0, 1]):.2f}",
        p[:2],
        xytext=(6, -22),
        textcoords="offset points",
        color=OBJECT,
    )
    _arrow(ax, p, moved_by_x, TASK, "column vx: w e_x", scale=0.25, text_offset=(4, -4))
    _arrow(
        ax, p, moved_by_turn, CORRECTION, "column wz: w (e_z x r)", scale=1.0, text_offset=(-4, 8)
    )
    _arrow(
        ax,
        p,
        rigid_turn,
        QUIET,
        "a rigid body's turn: e_z x (p_i - v)",
        scale=1.0,
        width=1.2,
        text_offset=(-60, 6),
    )
    _frame(
        ax,
        "Eqs. 5-7: block (i, g) = w [I, J_rot], its lever arm the grasped point's\n"
        "(arrows: per 0.25 m/s along x, per rad/s about z)",
        (-0.05, 0.32),
        (-0.03, 0.24),
    )
    ax.columns = {"translation": moved_by_x, "rotation": moved_by_turn}
    return fig


def stretched_pair(lam=0.005):
    """Chapter 3: Algorithm 1 on a rope of four points whose end has been pulled away: every
    pair longer than its rest distance by more than lambda pulls its two points toward each
    other, each by half of (E - D) (p_j - p_i), not normalised. (The arrows are drawn five
    times longer than Algorithm 1's displacements.)

    Returns the figure; its axes' `correction` attribute holds Algorithm 1's displacements."""
    rest = np.c_[np.arange(4) * 0.1, np.zeros(4), np.zeros(4)]
    D = geodesic_distances(rest, [[0, 1], [1, 2], [2, 3]])
    points = rest.copy()
    points[3, :2] += [0.05, 0.03]  # the end pulled 5.8 cm out of place
    correction = stretching.stretching_correction(points, D, lam)
    fig, ax = plt.subplots(figsize=(7.5, 2.8))
    ax.plot(rest[:, 0], rest[:, 1] - 0.06, "o-", color=QUIET, ms=6)
    ax.annotate(
        "at rest: distances D",
        (0, -0.06),
        xytext=(-4, -16),
        textcoords="offset points",
        color=QUIET,
    )
    ax.plot(points[:, 0], points[:, 1], "o-", color=OBJECT, ms=7)
    ax.annotate("now: E", (0, 0), xytext=(-4, 8), textcoords="offset points", color=OBJECT)
    for i in np.flatnonzero(np.linalg.norm(correction, axis=1) > 0):
        _arrow(ax, points[i], correction[i], CORRECTION, scale=5)
    excess = np.linalg.norm(points[3] - points[2]) - D[2, 3]
    ax.annotate(
        f"the last pair: E - D = {100 * excess:.1f} cm > lambda = {1000 * lam:.0f} mm;\n"
        "every stretched pair pulls its ends in",
        points[3, :2],
        xytext=(12, -6),
        textcoords="offset points",
        color=CORRECTION,
    )
    _frame(
        ax,
        "Algorithm 1: pairs stretched past lambda, and the correction (x 5)",
        (-0.05, 0.75),
        (-0.09, 0.07),
    )
    ax.correction = correction
    return fig


def null_space_blend(beta=200.0):
    """Chapter 4: Eq. 13 for a gripper heading into a wall at an angle, at three distances.
    Far away (gamma ~ 0) it keeps the task's command; nearer, it is blended with Eq. 11's,
    the push away plus what is left of the task's motion once every part that moves the
    gripper's nearest point is projected out. A gripper that only translates has nothing
    left there (every motion moves that point), so near contact it is almost all push.
    Computed with `avoid_obstacle` (the push as fast as the task: "speed").

    Returns the figure; its axes' `commands` attribute holds the blended twists drawn."""
    task = np.array([0.012, -0.02, 0.0, 0.0, 0.0, 0.0])  # into the wall, and along it
    fig, ax = plt.subplots(figsize=(8, 3.3))
    ax.add_patch(Rectangle((-0.05, -0.012), 0.4, 0.012, color="0.8"))
    ax.text(0.3, -0.006, "wall", ha="center", va="center")
    commands = []
    for gap, x in [(0.03, 0.0), (np.log(2) / beta, 0.11), (0.0005, 0.22)]:
        gripper = np.array([x, gap, 0.0])
        command = avoid_obstacle(
            task,
            kinematics.pose_from(translation=gripper),
            gripper,
            [x, 0.0, 0.0],
            beta,
            dofs=(0, 1),
        )
        commands.append(command)
        ax.plot(*gripper[:2], "s", color=GRIPPER, ms=6, zorder=3)
        _arrow(ax, gripper, task, TASK, scale=3.0, width=1.2)
        _arrow(ax, gripper, command, GRIPPER, scale=3.0)
        ax.annotate(
            f"d = {1000 * gap:.1f} mm\ngamma = {np.exp(-beta * gap):.2f}",
            gripper[:2],
            xytext=(-24, 30),
            textcoords="offset points",
            fontsize=9,
        )
    ax.plot([], [], "-", color=TASK, label="the task's command")
    ax.plot([], [], "-", color=GRIPPER, label="Eq. 13: blended by gamma = exp(-beta d)")
    ax.legend(loc="upper right", fontsize=9)
    _frame(
        ax,
        "Eq. 13: the task's command, and a push away as the wall nears",
        (-0.04, 0.34),
        (-0.07, 0.11),
    )
    ax.commands = np.array(commands)
    return fig


def the_loop(alpha=1.0):
    """Chapter 5: Algorithm 3, one iteration, as boxes, and the step clamp beside it: a
    command longer than alpha is scaled back to length alpha, one shorter is kept
    (`clamp_step`).

    Returns the figure; its second axes' `clamped` attribute holds the clamped commands."""
    fig, (loop, clamp) = plt.subplots(1, 2, figsize=(10, 4.2), width_ratios=[1.7, 1])
    steps = [
        ("sense the points P\n(with noise)", (0.22, 0.85)),
        ("the task: targets,\nrho, desired dP", (0.72, 0.85)),
        ("J~ by diminishing\nrigidity, Eqs. 3-8", (0.72, 0.55)),
        ("q' = J~+ (dP + dP_s)\nEq. 10, Alg. 1", (0.72, 0.25)),
        ("avoid obstacles,\nEq. 13", (0.22, 0.25)),
        ("clamp to alpha,\nmove the grippers", (0.22, 0.55)),
    ]
    for text, center in steps:
        _box(loop, center, text, width=0.4, height=0.18)
    for (_, a), (_, b) in zip(steps, steps[1:] + steps[:1], strict=True):
        a, b = np.array(a), np.array(b)
        direction = (b - a) / np.linalg.norm(b - a)
        shrink = 0.21 if abs(direction[0]) > 0.5 else 0.1
        _link(loop, a + shrink * direction, b - shrink * direction)
    loop.set_xlim(0, 0.94)
    loop.set_ylim(0.12, 0.98)
    loop.set_title("Algorithm 3: one iteration")
    _blank(loop)
    clamp.add_patch(Circle((0, 0), alpha, fill=False, ls="--", color="0.4"))
    clamp.text(0.0, -alpha - 0.3, "|step| = alpha", ha="center", color="0.3")
    clamped = []
    for command, color in [([1.7, 0.9], TASK), ([-0.4, 0.5], OBJECT)]:
        command = np.array([*command, 0, 0, 0, 0])
        step = solve.clamp_step(command, alpha)
        clamped.append(step)
        _arrow(clamp, (0, 0), command, color, width=1.0)
        _arrow(clamp, (0, 0), step, color, width=3.0)
    clamp.text(0.9, 1.05, "too long: scaled\nback to alpha", color=TASK, fontsize=9)
    clamp.text(-1.4, 0.75, "short: kept", color=OBJECT, fontsize=9)
    clamp.set_xlim(-1.5, 2.0)
    clamp.set_ylim(-1.5, 1.5)
    clamp.set_title("the step clamp")
    _blank(clamp)
    clamp.clamped = np.array(clamped)
    return fig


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
    _blank(ax)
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
                _arrow(ax, point, motion, CORRECTION, scale=1.5, width=1.2)
        ax.set_title(title, fontsize=10)
        ax.set_xlim(-0.04, spacing * (n - 1) + 0.04)
        ax.set_ylim(-0.04, spacing * (n - 1) + 0.04)
        _blank(ax)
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
    _frame(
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
    _arrow(ax, points[-1], [pull, 0], "0.4", scale=1.5)
    _arrow(
        ax,
        points[0] + [0, -0.012, 0],
        [parts["task"], 0],
        TASK,
        "task: mirror the user",
        scale=3.0,
        text_offset=(-130, -14),
    )
    _arrow(
        ax,
        points[0] + [0, 0.012, 0],
        [parts["correction"], 0],
        CORRECTION,
        "Algorithm 1: move in",
        scale=3.0,
        text_offset=(4, 4),
    )
    _frame(
        ax,
        "Eq. 10's two parts at the robot's gripper, when the user pulls",
        (-0.42, 0.38),
        (-0.08, 0.06),
    )
    ax.parts = parts
    return fig


def bandit_index(seed=0, plays=40):
    """Chapter 10: UCB1-Normal's choice among values of k. Each arm's index is its mean
    reward plus a bonus that shrinks as the arm is played; the bandit plays the highest
    index (`tuning.ucb1_normal_index`). The rewards are drawn for the picture from normal
    distributions with a seeded generator.

    Returns the figure; its axes' `index` attribute holds the drawn indices."""
    rng = np.random.default_rng(seed)
    arms = np.array(tuning.ARMS)
    true_means = np.array([0.3, 0.55, 0.6, 0.5, 0.35, 0.2])[: len(arms)]
    counts = np.array([12, 6, 9, 5, 4, 4])[: len(arms)]
    rewards = [rng.normal(m, 0.2, c) for m, c in zip(true_means, counts, strict=True)]
    sums = np.array([r.sum() for r in rewards])
    squares = np.array([(r**2).sum() for r in rewards])
    index = tuning.ucb1_normal_index(sums, squares, counts, plays)
    means = sums / counts
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    x = np.arange(len(arms))
    ax.bar(x, means, color=OBJECT, alpha=0.7, label="mean reward so far")
    ax.bar(x, index - means, bottom=means, color=TASK, alpha=0.35, label="exploration bonus")
    chosen = int(np.argmax(index))
    ax.annotate(
        "played next",
        (chosen, index[chosen]),
        xytext=(0, 8),
        textcoords="offset points",
        ha="center",
        color=TASK,
    )
    for i, c in enumerate(counts):
        ax.text(i, 0.02, f"{c} plays", ha="center", fontsize=8, color="white")
    ax.set_xticks(x, [f"k = {k:g}" for k in arms])
    ax.set_ylim(0, 1.25 * index.max())
    ax.set_ylabel("reward (drop in rho)")
    ax.legend(loc="upper right", fontsize=9)
    ax.set_title("A bandit's arms: the mean plus a bonus for the little-played")
    ax.index = index
    return fig


def finite_differences(h=0.6):
    """Chapter 11: a Jacobian column by finite differences on one coordinate: the forward
    difference (f(q + h) - f(q)) / h and the central one (f(q + h) - f(q - h)) / 2h, against
    the tangent. The central one errs by O(h^2), the forward one by O(h).

    Returns the figure; its axes' `slopes` attribute holds the tangent's and the two
    differences' slopes."""
    q0 = 0.6
    q = np.linspace(-0.3, 1.6, 200)
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    ax.plot(q, np.sin(2 * q), color=OBJECT, lw=2, label="a point's motion f(q)")
    tangent = 2 * np.cos(2 * q0)
    forward = (np.sin(2 * (q0 + h)) - np.sin(2 * q0)) / h
    central = (np.sin(2 * (q0 + h)) - np.sin(2 * (q0 - h))) / (2 * h)
    for slope, color, label in [
        (tangent, "0.2", f"tangent: {tangent:.2f}"),
        (forward, TASK, f"forward difference: {forward:.2f}"),
        (central, CORRECTION, f"central difference: {central:.2f}"),
    ]:
        ax.plot(q, np.sin(2 * q0) + slope * (q - q0), "--", color=color, lw=1.3, label=label)
    for x in (q0 - h, q0, q0 + h):
        ax.plot(x, np.sin(2 * x), "o", color="0.2")
    ax.set_ylim(-1.5, 1.8)
    ax.set_xlabel("one twist coordinate q")
    ax.set_ylabel("f(q)")
    ax.legend(loc="lower left", fontsize=9)
    ax.set_title(f"A column by finite differences, step h = {h}")
    ax.slopes = {"tangent": tangent, "forward": forward, "central": central}
    return fig


def chained_jacobian():
    """Chapter 12: an arm's joints drive its gripper, which drives the object: the object's
    Jacobian with respect to the joints is the product J~ J_arm, and Eq. 13's projection is
    made in the joints' space.

    Returns the figure."""
    fig, ax = plt.subplots(figsize=(8.5, 2.6))
    _box(ax, (0.12, 0.5), "joint velocities\ntheta' (7)", width=0.2, height=0.36)
    _box(ax, (0.5, 0.5), "gripper twist\nq' (6)", width=0.2, height=0.36)
    _box(ax, (0.88, 0.5), "points' motion\nP' (3P)", width=0.2, height=0.36)
    _link(ax, (0.23, 0.5), (0.39, 0.5))
    _link(ax, (0.61, 0.5), (0.77, 0.5))
    ax.text(0.31, 0.58, "J_arm (6 x 7)", ha="center", fontsize=9.5)
    ax.text(0.69, 0.58, "J~ (3P x 6)", ha="center", fontsize=9.5)
    ax.text(
        0.5,
        0.1,
        "the object's Jacobian in the joints: J~ J_arm (3P x 7); theta' = (J~ J_arm)+ P'",
        ha="center",
        fontsize=10,
    )
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 0.85)
    ax.set_title("Chaining the arm's Jacobian with the object's")
    _blank(ax, equal=False)
    return fig


def broyden_update():
    """Chapter 13: Broyden's rank-one update (`AdaptiveJacobian`, learning rate 1) in the
    plane. Before the move, J predicts J dq; the object moved dP. The update changes J only
    along dq, so that the new J predicts dP for dq and the same as before for a move at
    right angles to it.

    Returns the figure; its axes' `jacobians` attribute holds J before and after (the 2 x 2
    block of the point's x, y against the gripper's vx, vy)."""
    D = np.zeros((1, 1))
    start = DiminishingRigidity(D, [[0]], k=0.0, rotation=False)
    model = AdaptiveJacobian(start, learning_rate=1.0)
    here, pose = np.zeros((1, 3)), np.eye(4)[None]
    dq = np.array([0.01, 0.004, 0, 0, 0, 0])
    observed = np.array([[0.004, 0.006, 0.0]])  # the point followed less, and slid sideways
    before = model.jacobian(here, pose)[:2, :2]
    model.observe(here, pose, [dq], here + observed)
    after = model.jacobian(here, pose)[:2, :2]
    across = np.array([-dq[1], dq[0]])
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    _arrow(ax, (0, 0), before @ dq[:2], QUIET, "J dq: predicted", scale=10, text_offset=(4, 0))
    _arrow(ax, (0, 0), observed[0], OBJECT, "dP: observed", scale=10, text_offset=(-80, 4))
    _arrow(ax, (0, 0), after @ dq[:2], CORRECTION, scale=10, width=1.0)
    ax.annotate(
        "new J dq = dP",
        10 * after @ dq[:2],
        xytext=(6, -12),
        textcoords="offset points",
        color=CORRECTION,
    )
    _arrow(
        ax,
        (0, 0),
        after @ across,
        GRIPPER,
        "new J at right angles = old J",
        scale=10,
        text_offset=(-60, 6),
    )
    ax.set_xlim(-0.08, 0.14)
    ax.set_ylim(-0.02, 0.12)
    ax.set_title("Broyden's update: J corrected along the move it has seen")
    _blank(ax)
    ax.jacobians = (before, after)
    return fig


def one_interface():
    """Chapter 14: the controller meets a simulator only through `interfaces.World`: the
    methods listed are read from that class; either engine implements them.

    Returns the figure; its axes' `methods` attribute holds the names drawn."""
    methods = [
        name
        for name, value in vars(interfaces.World).items()
        if callable(value) and not name.startswith("_")
    ]
    fig, ax = plt.subplots(figsize=(8.5, 3.4))
    _box(ax, (0.13, 0.5), "controller,\ntask, loop\n(numpy only)", width=0.2, height=0.5)
    _box(
        ax,
        (0.5, 0.5),
        "interfaces.World\n\n" + "\n".join(f"{m}()" for m in methods),
        width=0.24,
        height=0.86,
        color="#e8f0fb",
    )
    _box(ax, (0.86, 0.72), "pybullet\nBulletRope, BulletCloth", width=0.25, height=0.26)
    _box(ax, (0.86, 0.28), "MuJoCo\nMujocoRope, MujocoCloth", width=0.25, height=0.26)
    _link(ax, (0.24, 0.6), (0.37, 0.6))
    ax.text(0.305, 0.63, "twists", ha="center", fontsize=8.5)
    _link(ax, (0.37, 0.4), (0.24, 0.4))
    ax.text(0.305, 0.3, "points,\nposes", ha="center", fontsize=8.5)
    _link(ax, (0.63, 0.55), (0.73, 0.7))
    _link(ax, (0.63, 0.45), (0.73, 0.3))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_title("One interface, two engines behind it")
    _blank(ax, equal=False)
    ax.methods = methods
    return fig


CHAPTERS = {
    1: rigidity_along_the_object,
    2: lever_arm,
    3: stretched_pair,
    4: null_space_blend,
    5: the_loop,
    6: winding_error,
    7: gripper_patch,
    8: plane_of_symmetry,
    9: two_parts_of_the_command,
    10: bandit_index,
    11: finite_differences,
    12: chained_jacobian,
    13: broyden_update,
    14: one_interface,
}
