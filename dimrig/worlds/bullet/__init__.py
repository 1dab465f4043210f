"""pybullet's worlds, the engine of the paper's experiments: `BulletRope` and `BulletCloth`
on `base.BulletWorld`, and the arm's `ArmRope`. Registers the engine with `dimrig.worlds`;
pybullet is imported when a world is first asked for (`world_class`)."""

import ctypes
import os
import sys

from ..engine import Engine, register


def world_class(name):
    """Import and return this engine's world class `name`. Each import is written out, so that
    a run's cache key (`dimrig.infra.runs` follows import statements) covers the code of every
    world an experiment may build."""
    _import_pybullet_quietly()
    if name == "BulletRope":
        from .rope import BulletRope as world
    elif name == "BulletCloth":
        from .cloth import BulletCloth as world
    elif name == "ArmRope":
        from .arm import ArmRope as world
    else:
        raise ValueError(f"name must be one of {sorted(ENGINE.worlds.values())}, got {name!r}")
    return world


def _import_pybullet_quietly():
    """pybullet prints its build time to standard error from C when imported: keep that
    line out of the chapters' outputs (C's buffers are flushed while it still goes nowhere)."""
    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved, nowhere = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(nowhere, 2)
        import pybullet  # noqa: F401

        ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(nowhere)


# What pybullet's wheels cover (asked of the registry for pybullet 3.2.7; README.md has the
# whole matrix)
ENGINE = register(
    Engine(
        name="bullet",
        title="pybullet",
        package="pybullet",
        extra="bullet",
        wheels="wheels for Python 3.10 and 3.11 on Linux x86-64 only; elsewhere pip compiles "
        "it, which needs a C++ compiler",
        worlds={"rope": "BulletRope", "cloth": "BulletCloth", "arm": "ArmRope"},
        load=world_class,
    )
)
