"""Processes that end with the process that started them.

dimrig starts helper processes that must not outlive their owner: the meshcat server of a live
view (its kernel's), the process-pool workers of `make figures`, `grade` and the chapters'
sweeps, and each graded submission (Dask's workers are Dask's to manage). Python ends a
pool's workers when the pool's owner exits normally, but not when it is killed (SIGKILL, or a
kernel shut down hard): the workers, and a server started in a session of its own, are then
re-parented and go on. `die_with_parent` makes a process watch for that.
"""

import os
import threading
import time


def die_with_parent(parent=None, interval=0.5):
    """End this process within about `interval` seconds of its parent ending, however the
    parent ended (SIGKILL included). `parent` is the PID of the process that started this one
    (by default `os.getppid()` now); give it when the parent may be gone before this is
    called (a pool worker still starting up), so that a process re-parented already exits at
    once instead of watching its new parent. A daemon thread compares `os.getppid()` with
    `parent`: once they differ, the process has been re-parented (to init or a subreaper) and
    exits with status 1, without cleaning up (there is nobody left to report to). Costs one
    wake-up per `interval`. A thread: code that holds the interpreter's lock for long (a long
    call into C) delays it, and it watches this process only, not processes it starts. A
    pool's `initializer`, or the first call of a server's main."""
    parent = os.getppid() if parent is None else int(parent)

    def watch():
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)

    threading.Thread(target=watch, name="die-with-parent", daemon=True).start()


def child_environment(environment=None):
    """`environment` (default: this process's) with `PARENT` set to this process's PID, for a
    child that calls `die_with_parent(os.environ[PARENT])` once it has started."""
    return {**(os.environ if environment is None else environment), PARENT: str(os.getpid())}


PARENT = "DIMRIG_PARENT_PID"
