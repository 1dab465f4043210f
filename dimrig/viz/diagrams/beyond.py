"""Pictures of what comes after the paper, chapters 10-14: a bandit's index, finite
differences, the chained arm Jacobian, Broyden's update, the world's interface."""

import matplotlib.pyplot as plt
import numpy as np

from ... import interfaces, tuning
from ...models import AdaptiveJacobian, DiminishingRigidity
from .drawing import CORRECTION, GRIPPER, OBJECT, QUIET, TASK, arrow, blank, box, link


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
    box(ax, (0.12, 0.5), "joint velocities\ntheta' (7)", width=0.2, height=0.36)
    box(ax, (0.5, 0.5), "gripper twist\nq' (6)", width=0.2, height=0.36)
    box(ax, (0.88, 0.5), "points' motion\nP' (3P)", width=0.2, height=0.36)
    link(ax, (0.23, 0.5), (0.39, 0.5))
    link(ax, (0.61, 0.5), (0.77, 0.5))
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
    blank(ax, equal=False)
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
    arrow(ax, (0, 0), before @ dq[:2], QUIET, "J dq: predicted", scale=10, text_offset=(4, 0))
    arrow(ax, (0, 0), observed[0], OBJECT, "dP: observed", scale=10, text_offset=(-80, 4))
    arrow(ax, (0, 0), after @ dq[:2], CORRECTION, scale=10, width=1.0)
    ax.annotate(
        "new J dq = dP",
        10 * after @ dq[:2],
        xytext=(6, -12),
        textcoords="offset points",
        color=CORRECTION,
    )
    arrow(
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
    blank(ax)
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
    box(ax, (0.13, 0.5), "controller,\ntask, loop\n(numpy only)", width=0.2, height=0.5)
    box(
        ax,
        (0.5, 0.5),
        "interfaces.World\n\n" + "\n".join(f"{m}()" for m in methods),
        width=0.24,
        height=0.86,
        color="#e8f0fb",
    )
    box(ax, (0.86, 0.72), "pybullet\nBulletRope, BulletCloth", width=0.25, height=0.26)
    box(ax, (0.86, 0.28), "MuJoCo\nMujocoRope, MujocoCloth", width=0.25, height=0.26)
    link(ax, (0.24, 0.6), (0.37, 0.6))
    ax.text(0.305, 0.63, "twists", ha="center", fontsize=8.5)
    link(ax, (0.37, 0.4), (0.24, 0.4))
    ax.text(0.305, 0.3, "points,\nposes", ha="center", fontsize=8.5)
    link(ax, (0.63, 0.55), (0.73, 0.7))
    link(ax, (0.63, 0.45), (0.73, 0.3))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_title("One interface, two engines behind it")
    blank(ax, equal=False)
    ax.methods = methods
    return fig
