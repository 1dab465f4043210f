"""Nothing dimrig starts outlives its owner: kill the owner with SIGKILL, and within a few
seconds the meshcat server of a live view and the workers of a sweep's pool are gone."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is dead but not yet reaped by its (new) parent
    status = Path(f"/proc/{pid}/stat")
    return not (status.exists() and status.read_text().split(") ")[1].startswith("Z"))


def _owner(script):
    """A parent process running `script`, which prints the PIDs of its children on its last
    line of output and then waits to be killed; returns (parent, [child PIDs])."""
    parent = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(script)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": f"{ROOT}:{ROOT / 'tests'}"},
    )
    line = parent.stdout.readline()
    children = [int(pid) for pid in line.split()]
    assert children and all(_alive(pid) for pid in children), line
    return parent, children


def _gone_after_sigkill(parent, children, within=5.0):
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + within
    while time.monotonic() < deadline and any(_alive(pid) for pid in children):
        time.sleep(0.1)
    return [pid for pid in children if _alive(pid)]


@pytest.mark.skipif(not Path("/proc").exists(), reason="reads /proc")
def test_a_live_views_server_dies_with_its_kernel():
    parent, children = _owner(
        """
        import time
        from dimrig.viz.scene import _start_server
        process, url = _start_server()
        print(process.pid, flush=True)
        time.sleep(600)
        """
    )
    left = _gone_after_sigkill(parent, children)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, "the meshcat server outlived its kernel"


def test_a_run_pools_workers_die_with_their_owner():
    parent, children = _owner(
        """
        import time
        from dimrig.infra import executors, runs as dimrig_runs
        executor = executors.make_executor("process", 2)
        naps = [dimrig_runs.Run("helpers:nap", {"seconds": 600}) for _ in range(2)]
        futures = [executor.submit(dimrig_runs._call, nap) for nap in naps]
        time.sleep(1.0)  # the workers have started and are busy
        print(*executor._processes, flush=True)
        time.sleep(600)
        """
    )
    left = _gone_after_sigkill(parent, children)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, f"{len(left)} of {len(children)} pool workers outlived their owner"


def _command(pid):
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:  # gone already
        return b""


def _descendants(pid):
    """Every process below `pid`, from /proc."""
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(") ", 1)[1].split()
        except (OSError, IndexError):
            continue
        parents[int(stat.parent.name)] = int(fields[1])
    found, frontier = [], [pid]
    while frontier:
        children = [child for child, parent in parents.items() if parent in frontier]
        found += children
        frontier = children
    return found


@pytest.mark.skipif(not Path("/proc").exists(), reason="reads /proc")
def test_a_killed_grader_leaves_no_worker_and_no_submission_running(tmp_path):
    from test_grading import notebook_with

    endless = "def rigidity(D, grasped, k):\n    while True:\n        pass\n"
    for name in ("01-a", "01-b"):
        (tmp_path / f"{name}.ipynb").write_text(notebook_with(endless))
    grader = subprocess.Popen(
        [sys.executable, "-m", "dimrig", "grade", "--out", str(tmp_path / "grades.csv")]
        + ["--timeout", "120", "--jobs", "2", str(tmp_path / "01-a.ipynb")]
        + [str(tmp_path / "01-b.ipynb")],
        cwd=ROOT,
    )
    deadline = time.monotonic() + 60
    below = []
    while time.monotonic() < deadline:  # until both submissions run their endless loop
        below = _descendants(grader.pid)
        if sum(b"dimrig.course.answers import serve" in _command(pid) for pid in below) >= 2:
            break
        time.sleep(0.2)
    assert below, "the grader started nothing"
    left = _gone_after_sigkill(grader, below, within=8.0)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, f"{len(left)} of {len(below)} of the grader's processes outlived it"
