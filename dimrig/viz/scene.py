"""The live 3D view of a world with meshcat (`MeshcatView`), wherever the notebook runs.

It talks to a meshcat server of its own (`meshcat_server`: loopback only), framed like the
replays (`dimrig.viz.replay`), which need no server.
"""

import contextlib
import html
import importlib.util
import io
import os
import subprocess
import sys
import time
import types

import matplotlib.colors
import meshcat
import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np

from ..infra.lifetime import child_environment
from .replay import GRIPPER, OBJECT, OBSTACLE, TABLE_COLOR, frame_camera, in_view

MARGIN = 0.1  # the view is framed anew when a point comes within a tenth of its edge
ROOM = 1.4  # and then framed from 1.4 times as far as tight, so that it is not framed at once


def _target_colors(targets, points):
    """Red for targets far from the object, black for close ones (the paper's Fig. 2)."""
    distance = np.min(np.linalg.norm(targets[:, None] - points[None], axis=2), axis=1)
    shade = np.clip(distance / max(distance.max(), 1e-9), 0.0, 1.0)
    return np.c_[shade, np.zeros_like(shade), np.zeros_like(shade)].T


def _start_server():
    """dimrig's meshcat server (`meshcat_server`: loopback only) as (process, zmq_url)."""
    process = subprocess.Popen(
        [sys.executable, "-u", "-m", "dimrig.viz.meshcat_server"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,  # an interrupted cell does not take the server down with it
        env=child_environment(),  # but the kernel's end does (lifetime.die_with_parent)
    )
    for line in process.stdout:
        text = line.decode().strip()
        if text.startswith("zmq_url="):
            return process, text.removeprefix("zmq_url=")
    error = process.stderr.read().decode().strip().splitlines()
    raise RuntimeError(f"the meshcat server did not start: {error[-1] if error else '?'}")


_OPEN_VIEWS = {}  # name -> the MeshcatView of that name still open in this process


class MeshcatView:
    """A meshcat scene of an object's points, its grippers, cylinders, boxes and targets.

    `table` is a floor rectangle ((x0, y0), (x1, y1)); `boxes` are (center, size) pairs;
    `points`, the object's first points, frame the camera with the obstacles (as the replays
    do), and `grid` = n says they are an n x n cloth (for the picture `show` may fall back on).

    `update(points, gripper_poses)` moves everything; in a notebook, `view.show()` displays
    the viewer inline. `close()` (or leaving a `with` block) stops the server process, which
    listens on 127.0.0.1 only. A new view closes the open one of the same `name` first, so a
    notebook cell that makes a view can run again and start clean.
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
        points=None,
        grid=None,
        name="live view",
        gripper_colors=None,
        legend=None,
    ):
        if name in _OPEN_VIEWS:
            _OPEN_VIEWS[name].close()
        self.process, zmq_url = _start_server()
        self.name = name
        _OPEN_VIEWS[name] = self
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # its "You can open the visualizer"
                self.vis = meshcat.Visualizer(zmq_url=zmq_url)
            self._build(
                n_points, n_grippers, cylinders, table, targets, point_radius, gripper_colors
            )
            for k, (center, size) in enumerate(boxes):  # such as a table top at its height
                node = self.vis["obstacles"][f"box{k}"]
                node.set_object(g.Box(list(size)), g.MeshLambertMaterial(color=TABLE_COLOR))
                node.set_transform(tf.translation_matrix(list(center)))
        except Exception:
            self.close()  # never leave a server behind
            raise
        framed = [np.zeros((0, 3))] if points is None else [np.asarray(points, dtype=float)]
        self._fixed = np.zeros((0, 3))  # framed with the object each time: the targets
        if targets is not None:
            self._fixed = np.asarray(targets, dtype=float).reshape(-1, 3)
            framed.append(self._fixed)
        self.camera = None
        self._framing = dict(cylinders=list(cylinders), boxes=list(boxes), room=ROOM)
        if any(len(f) for f in framed) or cylinders or boxes:
            self.camera = frame_camera(np.concatenate(framed), **self._framing)
        self.scene = dict(
            cylinders=list(cylinders),
            grid=grid,
            targets=self.targets,
            gripper_colors=gripper_colors,
        )
        self.legend = legend
        self.picture = None

    def _build(self, n_points, n_grippers, cylinders, table, targets, point_radius, colors):
        self.n_points, self.n_grippers = int(n_points), int(n_grippers)
        self.vis.delete()
        # meshcat's axes at the origin: x red, y green, z blue (the legend says so)
        self.vis["/Axes"].set_property("visible", True)
        for i in range(self.n_points):
            self.vis["object"][str(i)].set_object(
                g.Sphere(point_radius), g.MeshLambertMaterial(color=OBJECT)
            )
        colors = [None] * self.n_grippers if colors is None else list(colors)
        if len(colors) != self.n_grippers:
            raise ValueError(f"gripper_colors must name {self.n_grippers} colours, got {colors}")
        for k, color in enumerate(colors):
            rgb = GRIPPER if color is None else int(matplotlib.colors.to_hex(color)[1:], 16)
            self.vis["grippers"][str(k)].set_object(
                g.Box([0.02, 0.02, 0.02]), g.MeshLambertMaterial(color=rgb)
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
                g.Box([x1 - x0, y1 - y0, 0.002]), g.MeshLambertMaterial(color=TABLE_COLOR)
            )
            self.vis["obstacles"]["table"].set_transform(
                tf.translation_matrix([(x0 + x1) / 2, (y0 + y1) / 2, -0.001])
            )
        self.targets = None if targets is None else np.asarray(targets, dtype=float)

    def url(self):
        """The viewer's own page on this machine (127.0.0.1), the camera framed."""
        return self._page(self.vis.url().split("/static/")[0] + "/dimrig/")

    def _page(self, base):
        if self.camera is None:
            return base
        eye, at = self.camera["position"], self.camera["target"]
        numbers = ",".join(f"{v:.4f}" for v in [*eye, *at, self.camera["fov"]])
        return f"{base}#camera={numbers}"

    def show(self, height=400, via=None):
        """The viewer as a notebook cell output, wherever the notebook runs. `via`:
        "proxy", the viewer under the Jupyter server's own URL (jupyter-server-proxy, the
        default when the server has it: JupyterHub, a remote server or a local JupyterLab);
        "direct", an iframe at 127.0.0.1 (the browser on the kernel's machine: the default
        without the proxy); "picture", a picture of the scene that each `update` redraws
        (the default on a hosted Jupyter without the proxy, such as Colab). With a `legend`
        (which gripper is which), it is shown above the view with the axes' colours."""
        via = via or _default_route()
        if via not in ("proxy", "direct", "picture"):
            raise ValueError(f"via must be 'proxy', 'direct' or 'picture', got {via!r}")
        view = self._show(height, via)
        if self.legend is None:
            return view
        import ipywidgets
        from IPython.display import display

        key = ipywidgets.HTML(
            f"<small>{html.escape(self.legend)}; axes at the origin: x red, y green, z blue</small>"
        )
        if not isinstance(view, ipywidgets.Widget):
            shown = ipywidgets.Output()
            with shown:
                display(view)
            view = shown
        return ipywidgets.VBox([key, view])

    def _show(self, height, via):
        from IPython.display import IFrame

        if via == "picture":
            import ipywidgets

            self.picture = ipywidgets.Image(format="png", layout=dict(max_width="100%"))
            self._last_picture = 0.0
            return self.picture
        if via == "proxy":
            port = self.vis.url().split("/static/")[0].rsplit(":", 1)[1]
            prefix = os.environ.get("JUPYTERHUB_SERVICE_PREFIX", "/")
            return IFrame(self._page(f"{prefix.rstrip('/')}/proxy/{port}/dimrig/"), "100%", height)
        return IFrame(self.url(), width="100%", height=height)

    def update(self, points, gripper_poses):
        """Move the object's points and the grippers; recolour the targets by distance; and
        frame the camera anew (`refit`) when a point has left the middle of the view."""
        for i, point in enumerate(points):
            self.vis["object"][str(i)].set_transform(tf.translation_matrix(point))
        for k, pose in enumerate(gripper_poses):
            self.vis["grippers"][str(k)].set_transform(pose)
        if self.targets is not None:
            self.vis["targets"].set_object(
                g.PointCloud(self.targets.T, _target_colors(self.targets, points), size=0.01)
            )
        points = np.asarray(points, dtype=float)
        if self.camera is not None and not in_view(points, self.camera, margin=MARGIN):
            self.refit(points)
        if self.picture is not None and time.monotonic() - self._last_picture > 0.3:
            self._last_picture = time.monotonic()
            self.picture.value = _picture(points, gripper_poses, self.scene)

    def refit(self, points):
        """Frame the camera on `points`, the targets and the obstacles, as at the start, and
        send it to the page (`meshcat_server` moves the view to it; a reader's own turning of
        the view stays until the next refit)."""
        self.camera = frame_camera(np.concatenate([points, self._fixed]), **self._framing)
        for name in ("eye", "target"):
            where = self.camera["position"] if name == "eye" else self.camera["target"]
            self.vis["dimrig_camera"][name].set_transform(tf.translation_matrix(where))

    def close(self):
        """Stop the meshcat server. Closing twice is harmless."""
        if _OPEN_VIEWS.get(self.name) is self:
            del _OPEN_VIEWS[self.name]
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()
        for stream in (self.process.stdout, self.process.stderr):
            stream.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _default_route():
    """How `show` reaches the viewer when the reader does not say (see MeshcatView.show)."""
    if importlib.util.find_spec("jupyter_server_proxy") is not None:
        return "proxy"
    hosted = "JUPYTERHUB_SERVICE_PREFIX" in os.environ or "google.colab" in sys.modules
    return "picture" if hosted else "direct"


def _picture(points, gripper_poses, scene):
    """A PNG of one moment of the scene, drawn with matplotlib (the picture `show` offers)."""
    import matplotlib.pyplot as plt

    from .snapshots import snapshot_strip

    moment = types.SimpleNamespace(
        points=np.asarray(points)[None], gripper_poses=np.asarray(gripper_poses)[None]
    )
    fig = snapshot_strip(moment, [0], **scene)
    fig.axes[0].set_title("")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()
