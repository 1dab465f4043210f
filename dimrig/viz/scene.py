"""3D views with meshcat: a live view of a world, and a replay as one self-contained page.

The live view (`MeshcatView`) talks to a meshcat server. A replay needs no server: meshcat's
animations move rigid transforms, not mesh vertices, so `save_replay` writes a page of its
own, with meshcat's viewer bundle (three.js inside), the run's frames and a small player
(`replay.js`) that moves the cloth's surface or the rope's tube vertex by vertex.
"""

import base64
import contextlib
import importlib.util
import io
import json
import os
import subprocess
import sys
import time
import types
from pathlib import Path

import matplotlib.colors
import meshcat
import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np

OBJECT = 0x2E9E44  # green, as in the paper's figures
GRIPPER = 0x1F5FBF  # blue
OBSTACLE = 0xAAAAAA
TABLE_COLOR = 0xD9C9A3
MESHCAT_BUNDLE = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"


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
    ):
        if name in _OPEN_VIEWS:
            _OPEN_VIEWS[name].close()
        self.process, zmq_url = _start_server()
        self.name = name
        _OPEN_VIEWS[name] = self
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # its "You can open the visualizer"
                self.vis = meshcat.Visualizer(zmq_url=zmq_url)
            self._build(n_points, n_grippers, cylinders, table, targets, point_radius)
            for k, (center, size) in enumerate(boxes):  # such as a table top at its height
                node = self.vis["obstacles"][f"box{k}"]
                node.set_object(g.Box(list(size)), g.MeshLambertMaterial(color=TABLE_COLOR))
                node.set_transform(tf.translation_matrix(list(center)))
        except Exception:
            self.close()  # never leave a server behind
            raise
        framed = [np.zeros((0, 3))] if points is None else [np.asarray(points, dtype=float)]
        if targets is not None:
            framed.append(np.asarray(targets, dtype=float).reshape(-1, 3))
        self.camera = None
        if any(len(f) for f in framed) or cylinders or boxes:
            self.camera = frame_camera(np.concatenate(framed), cylinders=cylinders, boxes=boxes)
        self.scene = dict(cylinders=list(cylinders), grid=grid, targets=self.targets)
        self.picture = None

    def _build(self, n_points, n_grippers, cylinders, table, targets, point_radius):
        self.n_points, self.n_grippers = int(n_points), int(n_grippers)
        self.vis.delete()
        self.vis["/Axes"].set_property("visible", False)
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
        (the default on a hosted Jupyter without the proxy, such as Colab)."""
        from IPython.display import IFrame

        via = via or _default_route()
        if via not in ("proxy", "direct", "picture"):
            raise ValueError(f"via must be 'proxy', 'direct' or 'picture', got {via!r}")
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
        """Move the object's points and the grippers; recolour the targets by distance."""
        for i, point in enumerate(points):
            self.vis["object"][str(i)].set_transform(tf.translation_matrix(point))
        for k, pose in enumerate(gripper_poses):
            self.vis["grippers"][str(k)].set_transform(pose)
        if self.targets is not None:
            self.vis["targets"].set_object(
                g.PointCloud(self.targets.T, _target_colors(self.targets, points), size=0.01)
            )
        if self.picture is not None and time.monotonic() - self._last_picture > 0.3:
            self._last_picture = time.monotonic()
            self.picture.value = _picture(points, gripper_poses, self.scene)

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


PLAYER = Path(__file__).with_name("replay.js")
PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{title}</title>
<style>
  body {{ margin: 0; overflow: hidden; font: 14px sans-serif; }}
  #meshcat-pane {{ width: 100vw; height: 100vh; }}
  #replay-bar {{ position: absolute; left: 0; right: 0; bottom: 0; display: flex; gap: 8px;
    align-items: center; padding: 6px 10px; background: rgba(255, 255, 255, 0.85); }}
  #replay-slider {{ flex: 1; }}
  #replay-label {{ min-width: 16em; }}
</style></head>
<body>
<div id="meshcat-pane"></div>
<div id="replay-bar"><button id="replay-play">&#x25B6; play</button>
<input id="replay-slider" type="range" min="0" value="0" step="1">
<span id="replay-label"></span></div>
<script>{meshcat}</script>
<script type="application/json" id="replay-data">{data}</script>
<script>{player}</script>
</body></html>
"""


def grid_faces(n):
    """The triangles (2 (n - 1)^2, 3) of an n x n grid of points laid row by row, such as
    the cloth's nodes."""
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    corner = (i * n + j).ravel()
    lower = np.c_[corner, corner + 1, corner + n + 1]
    upper = np.c_[corner, corner + n + 1, corner + n]
    return np.concatenate([lower, upper])


def frame_camera(points, *, cylinders=(), boxes=(), azimuth=-60.0, elevation=30.0, fov=40.0):
    """A camera (position, target, fov in degrees) that looks at the box around `points`
    (any (..., 3) array) and the obstacles from the given direction, as close as it can while
    keeping that box's corners within the view (a 4:3 frame)."""
    corners = [np.asarray(points, dtype=float).reshape(-1, 3)]
    for x, y, radius, height in cylinders:
        corners.append([[x - radius, y - radius, 0.0], [x + radius, y + radius, height]])
    for center, size in boxes:
        corners.append(
            [np.subtract(center, np.divide(size, 2)), np.add(center, np.divide(size, 2))]
        )
    everything = np.concatenate([np.asarray(c, dtype=float) for c in corners])
    low, high = everything.min(axis=0), everything.max(axis=0)
    box = np.array(
        [[a, b, c] for a in (low[0], high[0]) for b in (low[1], high[1]) for c in (low[2], high[2])]
    )
    target = (low + high) / 2
    a, e = np.radians(azimuth), np.radians(elevation)
    back = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # toward the eye
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    half_height = np.tan(np.radians(fov) / 2)
    half_width = half_height * 4 / 3
    relative = box - target
    lateral, vertical, depth = relative @ right, relative @ up, relative @ back
    # each corner is inside the view when its offsets over its distance from the eye fit
    distance = max(
        np.max(np.abs(lateral) / half_width + depth),
        np.max(np.abs(vertical) / half_height + depth),
    )
    return dict(
        position=(target + 1.05 * distance * back).tolist(), target=target.tolist(), fov=fov
    )


def _base64(array):
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def save_replay(
    path,
    history,
    *,
    every=1,
    fps=20,
    grid=None,
    cylinders=(),
    boxes=(),
    table=None,
    targets=None,
    covered=0.01,
    radius=0.01,
    azimuth=-60.0,
    elevation=30.0,
    gripper_colors=None,
    autoplay=True,
    title="dimrig replay",
):
    """Write a History as one self-contained HTML page that plays the run in a browser.

    The object is drawn in the paper's green: a cloth (`grid` = n for an n x n cloth laid row
    by row) as a shaded surface, a rope as a tube of `radius` through its points. Obstacles
    are `cylinders` (x, y, radius, height), `boxes` (centre, size) and a floor `table`
    ((x0, y0), (x1, y1)); `targets` are coloured from red (far) to black (within `covered`
    of the object) frame by frame. The camera frames the object and its obstacles, seen from
    `azimuth` and `elevation` in degrees. Under the view: play, pause and a time slider, with
    the iteration and rho. One frame in `every`, played at `fps`. `gripper_colors` (any
    matplotlib colours, one per gripper) tell the user's grippers from the robot's; blue by
    default. Returns the path.
    """
    points = np.asarray(history.points[::every], dtype=float)
    poses = np.asarray(history.gripper_poses[::every], dtype=float)
    if not np.isfinite(points).all() or not np.isfinite(poses).all():
        raise ValueError("history holds NaN or inf points or poses: nothing to replay")
    iterations = np.arange(len(history))[::every]
    if grid is not None and grid * grid != points.shape[1]:
        raise ValueError(f"grid must be n with n * n = {points.shape[1]} points, got {grid!r}")
    boxes = [tuple(map(list, box)) for box in boxes]
    if table is not None:
        (x0, y0), (x1, y1) = table
        boxes.append(([(x0 + x1) / 2, (y0 + y1) / 2, -0.001], [x1 - x0, y1 - y0, 0.002]))
    low = points.reshape(-1, 3).min(axis=0)
    span = np.maximum(points.reshape(-1, 3).max(axis=0) - low, 1e-9)
    quantized = np.round((points - low) / span * 65535).astype("<u2")
    targets = None if targets is None else np.asarray(targets, dtype=float).reshape(-1, 3)
    extent = float(np.linalg.norm(span))
    data = dict(
        frames=len(points),
        n_points=points.shape[1],
        n_grippers=poses.shape[1],
        points=_base64(quantized),
        low=low.tolist(),
        span=span.tolist(),
        poses=_base64(np.transpose(poses, (0, 1, 3, 2)).astype("<f4")),  # column-major
        faces=None if grid is None else grid_faces(grid).ravel().tolist(),
        radius=radius,
        gripper_size=0.03,
        cylinders=[list(map(float, c)) for c in cylinders],
        boxes=boxes,
        targets=None if targets is None else targets.ravel().round(5).tolist(),
        covered=covered,
        far=max(0.2 * extent, 1e-6),
        target_size=max(0.01 * extent, 0.005),
        camera=frame_camera(
            points,
            cylinders=cylinders,
            boxes=boxes[: len(boxes) - (table is not None)],
            azimuth=azimuth,
            elevation=elevation,
        ),
        errors=np.asarray(history.errors[::every], dtype=float).tolist(),
        iterations=iterations.tolist(),
        last_iteration=len(history) - 1,
        colors=dict(object=OBJECT, obstacle=OBSTACLE, table=TABLE_COLOR),
        gripper_colors=[
            GRIPPER if c is None else int(matplotlib.colors.to_hex(c)[1:], 16)
            for c in (gripper_colors or [None] * poses.shape[1])
        ],
        fps=fps,
        autoplay=autoplay,
    )
    page = PAGE.format(
        title=title,
        meshcat=MESHCAT_BUNDLE.read_text(),
        data=json.dumps(data).replace("</", "<\\/"),
        player=PLAYER.read_text(),
    )
    Path(path).write_text(page)
    return path


def show_replay(path, history, *, height=420, **replay):
    """`save_replay` to `path`, then the page as an IPython HTML object for a notebook cell: an
    iframe that holds the whole page (so it plays without the file, and offline). `replay`
    takes save_replay's every, fps and scene options."""
    import html

    from IPython.display import HTML

    page = Path(save_replay(path, history, **replay)).read_text()
    frame = f'<iframe srcdoc="{html.escape(page)}" width="100%" height="{height}"></iframe>'
    return HTML(f"<div>{frame}</div>")  # in a div: IPython warns about a bare iframe
