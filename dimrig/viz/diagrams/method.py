"""Pictures of the paper's method, chapters 1-5: rigidity along the object, a block of the
Jacobian and its lever arm, Algorithm 1, Eq. 13 near a wall, Algorithm 3 and its clamp."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Rectangle

from ... import kinematics, solve, stretching
from ...avoidance import avoid_obstacle
from ...jacobian import geodesic_distances, jacobian, rigidity
from .drawing import CORRECTION, GRIPPER, OBJECT, QUIET, TASK, arrow, blank, box, frame, link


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
    frame(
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
    arrow(ax, p, moved_by_x, TASK, "column vx: w e_x", scale=0.25, text_offset=(4, -4))
    arrow(
        ax, p, moved_by_turn, CORRECTION, "column wz: w (e_z x r)", scale=1.0, text_offset=(-4, 8)
    )
    arrow(
        ax,
        p,
        rigid_turn,
        QUIET,
        "a rigid body's turn: e_z x (p_i - v)",
        scale=1.0,
        width=1.2,
        text_offset=(-60, 6),
    )
    frame(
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
        arrow(ax, points[i], correction[i], CORRECTION, scale=5)
    excess = np.linalg.norm(points[3] - points[2]) - D[2, 3]
    ax.annotate(
        f"the last pair: E - D = {100 * excess:.1f} cm > lambda = {1000 * lam:.0f} mm;\n"
        "every stretched pair pulls its ends in",
        points[3, :2],
        xytext=(12, -6),
        textcoords="offset points",
        color=CORRECTION,
    )
    frame(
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
        arrow(ax, gripper, task, TASK, scale=3.0, width=1.2)
        arrow(ax, gripper, command, GRIPPER, scale=3.0)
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
    frame(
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
        box(loop, center, text, width=0.4, height=0.18)
    for (_, a), (_, b) in zip(steps, steps[1:] + steps[:1], strict=True):
        a, b = np.array(a), np.array(b)
        direction = (b - a) / np.linalg.norm(b - a)
        shrink = 0.21 if abs(direction[0]) > 0.5 else 0.1
        link(loop, a + shrink * direction, b - shrink * direction)
    loop.set_xlim(0, 0.94)
    loop.set_ylim(0.12, 0.98)
    loop.set_title("Algorithm 3: one iteration")
    blank(loop)
    clamp.add_patch(Circle((0, 0), alpha, fill=False, ls="--", color="0.4"))
    clamp.text(0.0, -alpha - 0.3, "|step| = alpha", ha="center", color="0.3")
    clamped = []
    for command, color in [([1.7, 0.9], TASK), ([-0.4, 0.5], OBJECT)]:
        command = np.array([*command, 0, 0, 0, 0])
        step = solve.clamp_step(command, alpha)
        clamped.append(step)
        arrow(clamp, (0, 0), command, color, width=1.0)
        arrow(clamp, (0, 0), step, color, width=3.0)
    clamp.text(0.9, 1.05, "too long: scaled\nback to alpha", color=TASK, fontsize=9)
    clamp.text(-1.4, 0.75, "short: kept", color=OBJECT, fontsize=9)
    clamp.set_xlim(-1.5, 2.0)
    clamp.set_ylim(-1.5, 1.5)
    clamp.set_title("the step clamp")
    blank(clamp)
    clamp.clamped = np.array(clamped)
    return fig
