"""Paper-style snapshot strips, drawn with matplotlib 3D (no display, no GPU needed)."""

import matplotlib.pyplot as plt
import numpy as np


def snapshot_strip(
    history,
    frames,
    *,
    cylinders=(),
    targets=None,
    title=None,
    elevation=35,
    azimuth=-60,
    grid=None,
    gripper_colors=None,
    decorate=None,
):
    """A row of 3D views of a run at iterations `frames`: the object in green, the grippers
    in blue, cylinders in grey and targets from red (far from the object) to black (close),
    as in the paper's Fig. 2. A cloth of `grid` x `grid` nodes is drawn as a wireframe;
    `gripper_colors` colours each gripper; `decorate(ax, t, points)` adds to each view (the
    lines and planes of Figs. 5 and 6). Returns the matplotlib figure."""
    fig = plt.figure(figsize=(3.2 * len(frames), 3.4))
    everything = history.points[list(frames)].reshape(-1, 3)
    if targets is not None:
        everything = np.vstack([everything, targets])
    low, high = everything.min(axis=0) - 0.05, everything.max(axis=0) + 0.05
    for column, t in enumerate(frames):
        ax = fig.add_subplot(1, len(frames), column + 1, projection="3d")
        points = history.points[t]
        for x, y, radius, height in cylinders:
            angle = np.linspace(0, 2 * np.pi, 40)
            for z in (0.0, height):
                ax.plot(
                    x + radius * np.cos(angle), y + radius * np.sin(angle), z, color="0.6", lw=0.8
                )
        if targets is not None:
            distance = np.min(np.linalg.norm(targets[:, None] - points[None], axis=2), axis=1)
            shade = np.clip(distance / max(distance.max(), 1e-9), 0, 1)
            ax.scatter(
                *targets.T,
                c=np.c_[shade, np.zeros_like(shade), np.zeros_like(shade)],
                s=2,
                depthshade=False,
            )
        if grid is None:
            ax.plot(*points.T, "-", color="tab:green", lw=2.5)
        else:
            mesh = points.reshape(grid, grid, 3)
            ax.plot_wireframe(*np.moveaxis(mesh, -1, 0), color="tab:green", lw=0.6)
        if decorate is not None:
            decorate(ax, t, points)
        grippers = history.gripper_poses[t][:, :3, 3]
        ax.scatter(*grippers.T, color=gripper_colors or "tab:blue", s=40, depthshade=False)
        ax.set_xlim(low[0], high[0])
        ax.set_ylim(low[1], high[1])
        ax.set_zlim(0, max(high[2], 0.1))
        ax.set_box_aspect(high - np.r_[low[:2], 0])
        ax.view_init(elevation, azimuth)
        ax.set_title(f"iteration {t}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_zticks([])
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
