"""A replay opens in a real headless browser, draws the scene, and moves."""

import re
import subprocess

import matplotlib.image
import numpy as np
import pytest
from helpers import CHROMIUM, meshcat_servers, needs_chromium

from dimrig.experiments import cloth_spreading, rope_winding
from dimrig.scenes import (
    CYLINDER,
    FLOOR,
    TABLE_BOX,
    cylinder_targets,
    grid_triangles,
    table_targets,
)
from dimrig.viz.replay import frame_camera, save_replay
from dimrig.viz.scene import MeshcatView


def screenshot(page, path, milliseconds, profile, attempts=3):
    """A headless chromium screenshot after `milliseconds` of virtual time. Headless chromium
    now and then hangs on a virtual-time budget under load: such a try is killed and the
    screenshot taken again, with a fresh profile."""
    for attempt in range(attempts):
        try:
            return _screenshot(page, path, milliseconds, f"{profile}-{attempt}")
        except subprocess.TimeoutExpired:
            if attempt == attempts - 1:
                raise


def _screenshot(page, path, milliseconds, profile):
    subprocess.run(
        [
            CHROMIUM or "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--use-gl=swiftshader",
            "--enable-unsafe-swiftshader",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={profile}",
            "--window-size=640,480",
            f"--virtual-time-budget={milliseconds}",
            f"--screenshot={path}",
            f"file://{page}",
        ],
        check=True,
        capture_output=True,
        timeout=60,
    )
    return matplotlib.image.imread(path)[:, :, :3]


def green_share(image):
    """The share of the frame in the object's green (shaded: green well above red and blue)."""
    green = (image[:, :, 1] > image[:, :, 0] + 0.1) & (image[:, :, 1] > image[:, :, 2] + 0.1)
    return green.mean()


@pytest.fixture(scope="module")
def cloth_history():
    return cloth_spreading(iterations=12)


@needs_chromium
@pytest.mark.parametrize("kind", ["rope", "cloth"])
def test_a_replay_frames_the_object_and_changes_over_time(tmp_path, kind, cloth_history):
    if kind == "rope":
        history = rope_winding(iterations=30)
        scene = dict(cylinders=[CYLINDER], table=FLOOR, targets=cylinder_targets())
    else:
        history = cloth_history
        scene = dict(grid=15, boxes=[TABLE_BOX], targets=table_targets())
    before = meshcat_servers()
    page = save_replay(tmp_path / "replay.html", history, fps=10, **scene)
    assert meshcat_servers() <= before, "a meshcat server was started or left running"
    assert page.stat().st_size < 4 * 2**20
    assert not re.search(r'(?:src|href)="https?:', page.read_text())  # loads nothing
    early = screenshot(page, tmp_path / "early.png", 150, tmp_path / "profile-early")
    late = screenshot(page, tmp_path / "late.png", 5000, tmp_path / "profile-late")
    # framed: at the end the rope, 1 cm thick, is over 0.5 % of the frame, the cloth over 5 %
    assert green_share(late) > (0.005 if kind == "rope" else 0.05), green_share(late)
    moved = np.abs(early - late).sum(axis=2) > 0.1
    assert moved.sum() > 200, "the replay does not change over time"


def test_a_replay_refuses_a_grid_that_is_not_the_cloth(tmp_path, cloth_history):
    with pytest.raises(ValueError, match="grid must be n with n \\* n = 225"):
        save_replay(tmp_path / "x.html", cloth_history, grid=14)


def test_the_cloth_triangles_cover_every_cell_once_mirrored_about_both_midlines():
    n = 5
    faces = grid_triangles(n)
    assert faces.shape == (2 * (n - 1) ** 2, 3) and faces.max() == n * n - 1
    cells = {tuple(sorted(set(a) | set(b))) for a, b in zip(faces[::2], faces[1::2], strict=True)}
    corners = {
        (j * n + i, j * n + i + 1, j * n + i + n, j * n + i + n + 1)
        for j in range(4)
        for i in range(4)
    }
    assert cells == corners
    # counter-clockwise seen from above: every triangle's normal points up
    points = np.c_[np.tile(np.arange(n), n), np.repeat(np.arange(n), n), np.zeros(n * n)]
    a, b, c = (points[faces[:, k]] for k in range(3))
    assert (np.cross(b - a, c - a)[:, 2] > 0).all()
    # mirrored in x (node j n + i to j n + n - 1 - i) the mesh is itself
    mirror = (np.arange(n * n) // n) * n + n - 1 - np.arange(n * n) % n
    as_sets = {frozenset(t) for t in faces.tolist()}
    assert {frozenset(mirror[t]) for t in faces.tolist()} == as_sets


def test_the_camera_keeps_every_corner_in_view():
    rng = np.random.default_rng(0)
    points = rng.normal(size=(50, 3))
    camera = frame_camera(points, azimuth=-60, elevation=30)
    eye, target = np.array(camera["position"]), np.array(camera["target"])
    forward = (target - eye) / np.linalg.norm(target - eye)
    relative = points - eye
    angle = np.degrees(np.arccos(relative @ forward / np.linalg.norm(relative, axis=1)))
    assert angle.max() < camera["fov"] / 2 * 4 / 3  # every point in the 4:3 view
    assert angle.max() > camera["fov"] / 2 * 0.6  # and the view not much wider than them


def test_the_live_view_runs_without_a_browser_and_leaves_no_server():
    before = meshcat_servers()
    with MeshcatView(5, 1, cylinders=[CYLINDER], targets=cylinder_targets()) as view:
        assert view.url().startswith("http://127.0.0.1:")
        view.update(np.zeros((5, 3)), np.eye(4)[None])
        assert meshcat_servers() - before  # its own server was running
    assert meshcat_servers() <= before
