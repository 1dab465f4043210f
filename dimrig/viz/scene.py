"""3D views with meshcat: a live view of a world, and a replay as one self-contained page.

meshcat's animations move rigid transforms, not mesh vertices, so a replay draws every point
of the object as a small sphere and animates the spheres' positions: that deforms a rope or
a cloth alike, in any browser, with no server. The meshcat server needed to build the page
runs on 127.0.0.1 only, and is stopped as soon as the page is built.
"""

from pathlib import Path

import meshcat
import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np
from meshcat.animation import Animation

OBJECT = 0x2E9E44  # green, as in the paper's figures
GRIPPER = 0x1F5FBF  # blue
OBSTACLE = 0xAAAAAA


def _target_colors(targets, points):
    """Red for targets far from the object, black for close ones (the paper's Fig. 2)."""
    distance = np.min(np.linalg.norm(targets[:, None] - points[None], axis=2), axis=1)
    shade = np.clip(distance / max(distance.max(), 1e-9), 0.0, 1.0)
    return np.c_[shade, np.zeros_like(shade), np.zeros_like(shade)].T


class MeshcatView:
    """A meshcat scene of an object's points, its grippers, cylinders, boxes and targets.

    `table` is a floor rectangle ((x0, y0), (x1, y1)); `boxes` are (center, size) pairs.

    `update(points, gripper_poses)` moves everything; in a notebook, `view.show()` displays
    the viewer inline. `close()` (or leaving a `with` block) stops the server process.
    """

    def __init__(
        self,
        n_points,
        n_grippers,
        *,
        cylinders=(),
        table=None,
        boxes=(),
        targets=None,
        point_radius=0.01,
    ):
        self.vis = meshcat.Visualizer()
        try:
            self._build(n_points, n_grippers, cylinders, table, targets, point_radius)
            for k, (center, size) in enumerate(boxes):  # such as a table top at its height
                node = self.vis["obstacles"][f"box{k}"]
                node.set_object(g.Box(list(size)), g.MeshLambertMaterial(color=0xD9C9A3))
                node.set_transform(tf.translation_matrix(list(center)))
        except Exception:
            self.close()  # never leave a server behind
            raise

    def _build(self, n_points, n_grippers, cylinders, table, targets, point_radius):
        self.n_points, self.n_grippers = int(n_points), int(n_grippers)
        self.vis.delete()
        for i in range(self.n_points):
            self.vis["object"][str(i)].set_object(
                g.Sphere(point_radius), g.MeshLambertMaterial(color=OBJECT)
            )
        for k in range(self.n_grippers):
            self.vis["grippers"][str(k)].set_object(
                g.Box([0.02, 0.02, 0.02]), g.MeshLambertMaterial(color=GRIPPER)
            )
        for k, (x, y, radius, height) in enumerate(cylinders):
            node = self.vis["obstacles"][f"cylinder{k}"]
            node.set_object(
                g.Cylinder(height, radius),
                g.MeshLambertMaterial(color=OBSTACLE, opacity=0.6, transparent=True),
            )
            # meshcat's cylinders stand along y; turn them upright
            node.set_transform(
                tf.translation_matrix([x, y, height / 2]) @ tf.rotation_matrix(np.pi / 2, [1, 0, 0])
            )
        if table is not None:
            (x0, y0), (x1, y1) = table
            self.vis["obstacles"]["table"].set_object(
                g.Box([x1 - x0, y1 - y0, 0.002]), g.MeshLambertMaterial(color=0xD9C9A3)
            )
            self.vis["obstacles"]["table"].set_transform(
                tf.translation_matrix([(x0 + x1) / 2, (y0 + y1) / 2, -0.001])
            )
        self.targets = None if targets is None else np.asarray(targets, dtype=float)

    def url(self):
        return self.vis.url()

    def show(self, height=400):
        """The viewer as a notebook cell output."""
        from IPython.display import IFrame

        return IFrame(self.url(), width="100%", height=height)

    def update(self, points, gripper_poses):
        """Move the object's points and the grippers; recolour the targets by distance."""
        for i, point in enumerate(points):
            self.vis["object"][str(i)].set_transform(tf.translation_matrix(point))
        for k, pose in enumerate(gripper_poses):
            self.vis["grippers"][str(k)].set_transform(pose)
        if self.targets is not None:
            self.vis["targets"].set_object(
                g.PointCloud(self.targets.T, _target_colors(self.targets, points), size=0.01)
            )

    def replay(self, points, gripper_poses, *, fps=20):
        """Animate a run's (T, P, 3) points and (T, G, 4, 4) poses and return one HTML page."""
        self.update(points[-1], gripper_poses[-1])  # targets coloured as the run ended
        animation = Animation(default_framerate=fps)
        for t in range(len(points)):
            with animation.at_frame(self.vis, t) as frame:
                for i, point in enumerate(points[t]):
                    frame["object"][str(i)].set_transform(tf.translation_matrix(point))
                for k, pose in enumerate(gripper_poses[t]):
                    frame["grippers"][str(k)].set_transform(pose)
        self.vis.set_animation(animation, play=True, repetitions=1)
        return self.vis.static_html()

    def close(self):
        """Stop the meshcat server (meshcat 0.3.2's own close() is broken)."""
        process = self.vis.window.server_proc
        if process is not None and process.poll() is None:
            process.kill()
            process.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def save_replay(path, history, *, every=1, fps=20, **scene):
    """Write a History as one self-contained HTML page that plays the run in a browser.

    `scene` takes MeshcatView's cylinders, table and targets. Returns the path.
    """
    points = history.points[::every]
    poses = history.gripper_poses[::every]
    with MeshcatView(points.shape[1], poses.shape[1], **scene) as view:
        page = view.replay(points, poses, fps=fps)
    with open(path, "w") as file:
        file.write(page)
    return path


def show_replay(path, history, *, height=420, **replay):
    """`save_replay` to `path`, then the page as an IPython HTML object for a notebook cell: an
    iframe that holds the whole page (so it plays without the file, and offline). `replay`
    takes save_replay's every, fps and scene options."""
    import html

    from IPython.display import HTML

    page = Path(save_replay(path, history, **replay)).read_text()
    return HTML(f'<iframe srcdoc="{html.escape(page)}" width="100%" height="{height}"></iframe>')
