"""A run as one self-contained HTML page that plays it in any browser (`save_replay`).

meshcat's own animations move rigid transforms, not mesh vertices, so the page holds
meshcat's viewer bundle (three.js inside), the run's frames and a small player of our own
(`replay.js`) that moves the cloth's surface or the rope's tube vertex by vertex. No server
runs. `frame_camera` and the colours are shared with the live view (`dimrig.viz.scene`).
"""

import base64
import html
import json
from pathlib import Path

import matplotlib.colors
import meshcat
import numpy as np

from ..scenes import grid_triangles

OBJECT = 0x2E9E44  # green, as in the paper's figures
GRIPPER = 0x1F5FBF  # blue
OBSTACLE = 0xAAAAAA
TABLE_COLOR = 0xD9C9A3
MESHCAT_BUNDLE = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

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
  #replay-legend {{ color: #444; }}
</style></head>
<body>
<div id="meshcat-pane"></div>
<div id="replay-bar"><button id="replay-play">&#x25B6; play</button>
<input id="replay-slider" type="range" min="0" value="0" step="1">
<span id="replay-label"></span><small id="replay-legend">{legend}</small></div>
<script>{meshcat}</script>
<script type="application/json" id="replay-data">{data}</script>
<script>{player}</script>
</body></html>
"""


def frame_camera(
    points, *, cylinders=(), boxes=(), azimuth=-60.0, elevation=30.0, fov=40.0, room=1.05
):
    """A camera (position, target, fov in degrees) that looks at the box around `points`
    (any (..., 3) array) and the obstacles from the given direction, as close as it can while
    keeping that box's corners within the view (a 4:3 frame), then `room` times as far."""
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
        position=(target + room * distance * back).tolist(), target=target.tolist(), fov=fov
    )


def _camera_frame(camera):
    """(eye, right, up, back, half width, half height): the view of a `frame_camera` camera."""
    eye, target = np.asarray(camera["position"]), np.asarray(camera["target"])
    back = (eye - target) / np.linalg.norm(eye - target)
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    half_height = np.tan(np.radians(camera["fov"]) / 2)
    return eye, right, np.cross(back, right), back, half_height * 4 / 3, half_height


def in_view(points, camera, margin=0.0):
    """Whether every point of `points` (any (..., 3) array) is in front of a `frame_camera`
    camera and inside its 4:3 view, `margin` (a fraction of the view's half-size) in from its
    edges.

    >>> camera = frame_camera([[0, 0, 0], [1, 1, 1]])
    >>> in_view([[0.5, 0.5, 0.5]], camera, margin=0.5), in_view([[9.0, 0, 0]], camera)
    (True, False)
    """
    eye, right, up, back, half_width, half_height = _camera_frame(camera)
    relative = np.asarray(points, dtype=float).reshape(-1, 3) - eye
    depth = -(relative @ back)  # distance in front of the eye
    if np.any(depth <= 0):
        return False
    inside = 1.0 - margin
    return bool(
        np.all(np.abs(relative @ right) <= inside * half_width * depth)
        and np.all(np.abs(relative @ up) <= inside * half_height * depth)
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
    legend=None,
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
    default; `legend` says so under the view, beside the colours of the axes drawn at the
    origin. Returns the path.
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
        faces=None if grid is None else grid_triangles(grid).ravel().tolist(),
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
    key = "axes at the origin: x red, y green, z blue"
    page = PAGE.format(
        legend=html.escape(key if legend is None else f"{legend}; {key}"),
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
    from IPython.display import HTML

    page = Path(save_replay(path, history, **replay)).read_text()
    frame = f'<iframe srcdoc="{html.escape(page)}" width="100%" height="{height}"></iframe>'
    return HTML(f"<div>{frame}</div>")  # in a div: IPython warns about a bare iframe
