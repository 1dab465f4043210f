"""Top-down pictures and animations of a planar rope, with matplotlib."""

import matplotlib

matplotlib.use("Agg")  # no display needed; notebooks show figures inline all the same

import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation
from matplotlib.patches import Circle


def draw_rope(
    ax,
    points,
    gripper_poses=(),
    obstacles=(),
    targets=None,
    *,
    color="tab:green",
    label=None,
    alpha=1.0,
):
    """Draw a rope (P, 3) from above, its grippers as blue dots and obstacles as grey discs."""
    line = ax.plot(
        points[:, 0],
        points[:, 1],
        "-o",
        color=color,
        markersize=2.5,
        lw=1.5,
        label=label,
        alpha=alpha,
    )[0]
    grippers = ax.plot(
        [p[0, 3] for p in gripper_poses],
        [p[1, 3] for p in gripper_poses],
        "o",
        color="tab:blue",
        markersize=9,
    )[0]
    for x, y, radius in obstacles:
        ax.add_patch(Circle((x, y), radius, color="0.75", zorder=0))
    if targets is not None:
        ax.plot(targets[:, 0], targets[:, 1], ".", color="tab:red", markersize=3, zorder=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return line, grippers


def animate(history, obstacles=(), targets=None, *, every=1, interval=60, title=None):
    """An HTML animation (matplotlib's JavaScript player) of a History's rope and grippers.

    `every` keeps one frame in that many; the page it returns is self-contained, so a
    notebook shows it with IPython.display.HTML and it plays in any browser.
    """
    frames = range(0, len(history), every)
    fig, ax = plt.subplots(figsize=(5, 4))
    allpoints = history.points.reshape(-1, 3)
    margin = 0.1
    ax.set_xlim(allpoints[:, 0].min() - margin, allpoints[:, 0].max() + margin)
    ax.set_ylim(allpoints[:, 1].min() - margin, allpoints[:, 1].max() + margin)
    line, grippers = draw_rope(ax, history.points[0], history.gripper_poses[0], obstacles, targets)
    caption = ax.set_title(title or "")

    def show(t):
        line.set_data(history.points[t, :, 0], history.points[t, :, 1])
        grippers.set_data(history.gripper_poses[t, :, 0, 3], history.gripper_poses[t, :, 1, 3])
        caption.set_text(
            f"{title + ': ' if title else ''}iteration {t}, rho = {history.errors[t]:.3g}"
        )
        return line, grippers, caption

    player = FuncAnimation(fig, show, frames=frames, interval=interval, blit=False)
    page = player.to_jshtml(default_mode="once")
    plt.close(fig)
    return page
