"""A replay opens in a real headless browser, draws the scene, and moves."""

import os
import shutil
import subprocess
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from dimrig.experiments import rope_winding
from dimrig.scenes import CYLINDER, FLOOR, cylinder_targets
from dimrig.viz.scene import MeshcatView, save_replay

CHROMIUM = shutil.which("chromium")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("CI"),
    reason="Debian's chromium is not installed (.ci/run installs it)",
)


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


def meshcat_servers():
    """The process ids of the meshcat servers running now (other runs' ones included)."""
    running = set()
    for folder in Path("/proc").glob("[0-9]*"):
        try:
            command = (folder / "cmdline").read_bytes()
        except OSError:  # the process ended meanwhile
            continue
        if b"meshcat.servers" in command:
            running.add(folder.name)
    return running


@needs_chromium
def test_a_replay_draws_the_scene_and_changes_over_time(tmp_path):
    history = rope_winding(iterations=30)
    before = meshcat_servers()
    page = save_replay(
        tmp_path / "replay.html",
        history,
        cylinders=[CYLINDER],
        table=FLOOR,
        targets=cylinder_targets(),
    )
    assert meshcat_servers() <= before, "the meshcat server was left running"
    early = screenshot(page, tmp_path / "early.png", 200, tmp_path / "profile-early")
    late = screenshot(page, tmp_path / "late.png", 3000, tmp_path / "profile-late")
    assert early.std() > 0.05  # not a blank page
    green = (late[:, :, 1] > late[:, :, 0] + 0.1) & (late[:, :, 1] > late[:, :, 2] + 0.1)
    assert green.sum() > 20, "the rope is not drawn"
    moved = np.abs(early - late).sum(axis=2) > 0.1
    assert moved.sum() > 50, "the replay does not change over time"


def test_the_live_view_runs_without_a_browser_and_leaves_no_server():
    before = meshcat_servers()
    with MeshcatView(5, 1, cylinders=[CYLINDER], targets=cylinder_targets()) as view:
        assert view.url().startswith("http://127.0.0.1:")
        view.update(np.zeros((5, 3)), np.eye(4)[None])
        assert meshcat_servers() - before  # its own server was running
    assert meshcat_servers() <= before
