"""Paper-style snapshot strips, drawn with matplotlib 3D (no display, no GPU needed)."""

import matplotlib.pyplot as plt
import numpy as np

# The grippers of Figs. 6 and 8, for `gripper_colors`: the user's two grey, the robot's two blue.
USER_AND_ROBOT = ["0.5", "0.5", "tab:blue", "tab:blue"]
USER_AND_ROBOT_LEGEND = "grey: the user's grippers (0 near, 1 far); blue: the robot's (2, 3)"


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
        ax.set_zlim(low[2], high[2])
        ax.set_box_aspect(high - low)
        ax.view_init(elevation, azimuth)
        ax.set_title(f"iteration {t}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_zticks([])
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


CORNERS = [(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)]  # a frame around a rectangle, closed


def coverage_lines(targets, every=37, table=None):
    """A `decorate` for Fig. 5: purple lines from every `every`-th target to the nearest point
    of the object (their lengths add up to rho); `table` = (half width, height) outlines a
    square table top centred on the origin."""
    shown = np.asarray(targets, dtype=float)[::every]

    def decorate(ax, t, points):
        distances = np.linalg.norm(shown[:, None] - points[None], axis=2)
        nearest = points[np.argmin(distances, axis=1)]
        for a, b in zip(shown, nearest, strict=True):
            ax.plot(*np.c_[a, b], color="purple", lw=0.6)
        if table is not None:
            half, top = table
            square = half * np.array(CORNERS)
            ax.plot(square[:, 0], square[:, 1], top, color="0.4", lw=1)

    return decorate


def symmetry_marks(task, far=0.05):
    """A `decorate` for Figs. 6 and 8, for a `tasks.Symmetry` task: the robot's matched
    points from red (`far` metres or more from their targets) to black (on them), and the
    plane of symmetry as a red frame around the object."""
    normal = task.plane_normal
    across = np.cross(normal, [0.0, 0.0, 1.0])
    across = across / np.linalg.norm(across) if np.linalg.norm(across) > 1e-9 else [1, 0, 0]
    up = np.cross(normal, across)

    def decorate(ax, t, points):
        distance = task.distances(points, task.targets(points))
        shade = np.clip(distance / far, 0, 1)
        colors = np.c_[shade, np.zeros_like(shade), np.zeros_like(shade)]
        ax.scatter(*points[task.match].T, c=colors, s=5, depthshade=False)
        centre = points.mean(axis=0)
        centre = centre - ((centre - task.plane_point) @ normal) * normal  # onto the plane
        a = np.ptp((points - centre) @ across) / 2 + 0.02
        b = np.ptp((points - centre) @ up) / 2 + 0.02
        corners = [centre + sa * a * across + sb * b * up for sa, sb in CORNERS]
        ax.plot(*np.array(corners).T, color="red", lw=1.2)

    return decorate
