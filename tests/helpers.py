"""Random inputs and process helpers for the tests (the simulator-free world is the library's:
`dimrig.worlds.RigidWorld`)."""

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

import dimrig
import dimrig.worlds
from dimrig.worlds import ENGINES, installed

NO_PYBULLET = (
    "pybullet is not installed (the extra `bullet`: a wheel for Python 3.10 and 3.11 on Linux "
    "x86-64 only, which `make` installs where it exists)"
)
needs_bullet = pytest.mark.skipif(not installed("bullet"), reason=NO_PYBULLET)
needs_mujoco = pytest.mark.skipif(not installed("mujoco"), reason="MuJoCo is not installed")


def world_class(name):
    """dimrig.worlds' class `name`, the test skipped where its engine is not installed."""
    engine = next(e for e in ENGINES.values() if name in e.worlds.values())
    if not installed(engine.name):
        pytest.skip(NO_PYBULLET if engine.name == "bullet" else "MuJoCo is not installed")
    return getattr(dimrig.worlds, name)


def is_closed(world):
    """Whether `world` has been closed: a closed world refuses to be read (its contract)."""
    try:
        world.gripper_poses()
    except RuntimeError as error:
        return "closed" in str(error)
    return False


CHROMIUM = shutil.which("chromium")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("CI"),
    reason="Debian's chromium is not installed (.ci/run installs it)",
)


def processes(*words):
    """The ids of the processes running now whose command line holds one of `words`."""
    running = set()
    for folder in Path("/proc").glob("[0-9]*"):
        try:
            command = (folder / "cmdline").read_bytes()
        except OSError:  # the process ended meanwhile
            continue
        if any(word.encode() in command for word in words):
            running.add(folder.name)
    return running


def meshcat_servers():
    """The process ids of the meshcat servers running now (other runs' ones included)."""
    return processes("meshcat.servers", "dimrig.viz.meshcat_server")


def random_pose(rng, spread=1.0):
    return dimrig.pose_from(rng.normal(size=3) * np.pi / 2, rng.normal(size=3) * spread)


def grid(n, size=0.5):
    """An n x n cloth laid flat at z = 0, row by row."""
    x, y = np.meshgrid(np.linspace(0, size, n), np.linspace(0, size, n))
    return np.c_[x.ravel(), y.ravel(), np.zeros(n * n)]


def chain(n, length=1.0):
    """A rope of n points laid straight along +x."""
    return np.c_[np.linspace(0, length, n), np.zeros(n), np.zeros(n)]


CALLS = []  # what `square` was called with, for the sweep tests


def square(x, fail_if=None, error=False):
    """A cheap run for the sweep tests; interrupted (as by Ctrl-C) while `fail_if` exists, or
    failing with a RuntimeError then if `error`."""
    if fail_if is not None and os.path.exists(fail_if):
        if error:
            raise RuntimeError("this run fails")
        raise KeyboardInterrupt
    CALLS.append(x)
    return np.full(3, x * x)


def nap(seconds):
    """A run that only takes time: for the tests of processes that must not outlive others."""
    time.sleep(seconds)
