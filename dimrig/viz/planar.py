"""Top-down pictures and animations of a planar rope, with matplotlib."""

import base64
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
    everything = points.reshape(-1, 3)
    margin = 0.1
    low, high = everything[:, :2].min(axis=0) - margin, everything[:, :2].max(axis=0) + margin
    wide, tall = high - low
    fig, ax = plt.subplots(figsize=(5, float(np.clip(1.2 + 4 * tall / wide, 2.2, 5))))
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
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


# matplotlib's player draws its buttons with Font Awesome from a CDN; offline they are blank.
# These glyphs are in the fonts every system has (DejaVu, Segoe UI, Helvetica).
ICONS = {
    "fa-minus": "&minus;",
    "fa-fast-backward": "|&#x25C2;",
    "fa-step-backward": "&#x25C2;",
    "fa-play fa-flip-horizontal": "&#x25C0;",
    "fa-pause": "||",
    "fa-play": "&#x25B6;",
    "fa-step-forward": "&#x25B8;",
    "fa-fast-forward": "&#x25B8;|",
    "fa-plus": "+",
}
FIRST_FRAME = re.compile(r'frames\[0\] = "(data:image/png;base64,[^"]+)"')


def offline_player(page):
    """matplotlib's JavaScript player with its buttons as text, no link to a CDN, and its
    first frame in the page: the picture has its size before any script runs (JupyterLab
    lays out a cell when its output arrives; a frame set later by the script would leave it
    no room until something forced a re-layout) and shows where scripts do not run."""
    page = re.sub(r'<link rel="stylesheet"\s+href="https://[^"]*font-awesome[^"]*">', "", page)
    page = re.sub(r'<i class="fa (fa-[\w -]+?)"></i>', lambda m: ICONS.get(m.group(1), "?"), page)
    first = FIRST_FRAME.search(page).group(1).replace("\\\n", "")  # JavaScript's line breaks
    width, height = png_size(first)
    return re.sub(
        r'<img id="(_anim_img\w+)">',
        lambda m: f'<img id="{m.group(1)}" src="{first}" width="{width}" height="{height}">',
        page,
    )


def png_size(data_url):
    """(width, height) in pixels of a PNG given as a base64 data URL, from its IHDR chunk."""
    header = base64.b64decode(data_url.split(",", 1)[1][:32])
    return int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
