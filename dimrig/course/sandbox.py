"""The sandbox a student's code runs in when it is graded: bubblewrap (`bwrap`, Debian's
`bubblewrap`, the sandbox Flatpak uses) where it is installed and works.

Inside, the submission sees no network (a network namespace of its own, with loopback only),
its own process ids (every process it starts ends with it), and a file system built from
read-only binds of what Python needs (the system's /usr, the interpreter, its packages and the
`dimrig` package) plus two writable folders: its scratch folder and a private /tmp. The
teacher's files (the gradebook, the other submissions, the home folder) are not there at all.
Where bwrap is missing or refused (a container without user namespaces), `command` returns the
command unconfined and `UNCONFINED` says what that leaves open.
"""

import os
import shutil
import site
import subprocess
import sys
import tempfile
from functools import cache
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]  # dimrig: bound alone, not the clone that holds it
UNCONFINED = (
    "not isolated: bwrap (Debian's bubblewrap) is not available here, so a submission runs "
    "with the grader's rights: it can use the network, read and write any path it names "
    "absolutely, and leave processes behind"
)


def _system_binds():
    """bwrap arguments for the system's folders: /usr and its merged-/usr links, the few /etc
    files the dynamic linker and Python read."""
    arguments = ["--ro-bind", "/usr", "/usr"]
    for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            arguments += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            arguments += ["--ro-bind", top, top]
    for name in ("ld.so.cache", "ld.so.conf", "ld.so.conf.d", "alternatives", "localtime"):
        arguments += ["--ro-bind-try", f"/etc/{name}", f"/etc/{name}"]
    return arguments


def _python_binds():
    """Read-only binds of the interpreter, its standard library and its packages (a virtual
    environment and its base installation), and of the dimrig package."""
    # not every entry of sys.path: the grader's working folder (which may hold the gradebook)
    # is one of them; nor the user's site folder, which `python -I` does not read
    folders = {
        Path(sys.prefix).resolve(),
        Path(sys.base_prefix).resolve(),
        Path(os.path.realpath(sys.executable)).parent.parent,
        *(Path(p).resolve() for p in site.getsitepackages() if Path(p).is_dir()),
    }
    kept = sorted(f for f in folders if not f.is_relative_to("/usr"))
    # a folder inside another bound one is bound already
    outer = [str(f) for f in kept if not any(f != o and f.is_relative_to(o) for o in kept)]
    arguments = []
    for folder in outer:
        arguments += ["--ro-bind", folder, folder]
    return [*arguments, "--ro-bind", str(PACKAGE), str(PACKAGE)]


def _bwrap(scratch, workdir):
    return [
        shutil.which("bwrap") or "bwrap",
        "--unshare-all",  # network, process ids, IPC, host name; a user namespace where it may
        "--die-with-parent",
        "--new-session",
        "--cap-drop",
        "ALL",
        "--tmpfs",  # first: the binds below may lie inside /tmp, and are kept
        "/tmp",
        *_system_binds(),
        *_python_binds(),
        "--proc",
        "/proc",
        "--dev",
        "/dev",
        "--bind",
        str(scratch),
        str(scratch),
        "--remount-ro",  # the root that holds the mount points, last: nothing else is writable
        "/",
        "--chdir",
        str(workdir),
        "--",
    ]


@cache
def available():
    """Whether bwrap is installed and confines a Python here (tried once per process)."""
    if shutil.which("bwrap") is None:
        return False
    with tempfile.TemporaryDirectory(prefix="dimrig-sandbox-") as scratch:
        try:
            done = subprocess.run(
                [*_bwrap(scratch, scratch), sys.executable, "-c", "import numpy"],
                capture_output=True,
                timeout=60,
            )
        except (OSError, subprocess.TimeoutExpired):
            return False
    return done.returncode == 0


def command(arguments, scratch, workdir):
    """`arguments` run confined to the folder `scratch` (writable; the process starts in
    `workdir` inside it) when the sandbox is available, else unchanged."""
    if not available():
        return list(arguments)
    return [*_bwrap(scratch, workdir), *arguments]
