"""Small worlds and random inputs for the tests (the library has no toy world of its own)."""

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

import dimrig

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


class RigidWorld:
    """An object rigidly held by gripper 0: the one object whose Jacobian (k = 0,
    lever="point") is known exactly. Obstacles are spheres (centre, radius); the gripper's
    closest point is its origin."""

    def __init__(self, local_points, pose, obstacles=(), dofs=(0, 1, 2, 3, 4, 5)):
        self.local = np.asarray(local_points, float)
        self.pose = np.asarray(pose, float)
        self.rest_points = self.sense_points()
        self.edges = None
        self.grasped = [np.array([0])]
        self.obstacles = [(np.asarray(c, float), float(r)) for c, r in obstacles]
        self.dofs = tuple(dofs)

    def sense_points(self):
        return self.local @ self.pose[:3, :3].T + self.pose[:3, 3]

    def gripper_poses(self):
        return self.pose[None].copy()

    def closest(self, g):
        if not self.obstacles:
            return None
        t = self.pose[:3, 3]
        pairs = []
        for centre, radius in self.obstacles:
            away = (t - centre) / np.linalg.norm(t - centre)
            pairs.append((t.copy(), centre + radius * away))
        return min(pairs, key=lambda pair: np.linalg.norm(pair[0] - pair[1]))

    def move_grippers(self, qdot):
        qdot = np.asarray(qdot, float)
        others = np.setdiff1d(np.arange(6), self.dofs)
        if np.any(qdot[:, others] != 0):
            raise ValueError("qdot moves a twist component this world's gripper cannot")
        self.pose = dimrig.apply_twist(self.pose, qdot[0])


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
