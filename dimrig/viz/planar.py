"""Top-down pictures and animations of a planar rope, with matplotlib."""

import re

import matplotlib.pyplot as plt
import numpy as np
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


def animate(
    points,
    gripper_poses,
    *,
    obstacles=(),
    targets=None,
    errors=None,
    every=1,
    interval=60,
    title=None,
):
    """An HTML animation (matplotlib's JavaScript player) of a rope and its grippers.

    `points` (T, P, 3) and `gripper_poses` (T, G, 4, 4), as a History holds them; `every`
    keeps one frame in that many. The page is self-contained: a notebook shows it with
    IPython.display.HTML and it plays in any browser.
    """
    points, gripper_poses = np.asarray(points), np.asarray(gripper_poses)
    fig, ax = plt.subplots(figsize=(5, 4))
    everything = points.reshape(-1, 3)
    margin = 0.1
    ax.set_xlim(everything[:, 0].min() - margin, everything[:, 0].max() + margin)
    ax.set_ylim(everything[:, 1].min() - margin, everything[:, 1].max() + margin)
    line, grippers = draw_rope(ax, points[0], gripper_poses[0], obstacles, targets)
    caption = ax.set_title(title or "")

    def show(t):
        line.set_data(points[t, :, 0], points[t, :, 1])
        grippers.set_data(gripper_poses[t, :, 0, 3], gripper_poses[t, :, 1, 3])
        text = f"{title}: " if title else ""
        text += f"frame {t}" + (f", rho = {errors[t]:.3g}" if errors is not None else "")
        caption.set_text(text)
        return line, grippers, caption

    player = FuncAnimation(fig, show, frames=range(0, len(points), every), interval=interval)
    page = player.to_jshtml(default_mode="once")
    plt.close(fig)
    return offline_player(page)


# matplotlib's player draws its buttons with Font Awesome from a CDN; offline they are blank
ICONS = {
    "fa-minus": "&minus;",
    "fa-fast-backward": "&#x23EE;",
    "fa-step-backward": "&#x25C2;",
    "fa-play fa-flip-horizontal": "&#x25C0;",
    "fa-pause": "&#x23F8;",
    "fa-play": "&#x25B6;",
    "fa-step-forward": "&#x25B8;",
    "fa-fast-forward": "&#x23ED;",
    "fa-plus": "+",
}


def offline_player(page):
    """matplotlib's JavaScript player with its buttons as text and no link to a CDN."""
    page = re.sub(r'<link rel="stylesheet"\s+href="https://[^"]*font-awesome[^"]*">', "", page)
    return re.sub(r'<i class="fa (fa-[\w -]+?)"></i>', lambda m: ICONS.get(m.group(1), "?"), page)
