"""The worlds that stand in for the real robot and object (the "simulator as a black box").

Each world meets `dimrig.interfaces.World`: rest_points, edges, grasped, dofs,
sense_points(), gripper_poses(), closest(g), move_grippers(qdot), grasp(g, indices),
release(g) and close(), in a `with` block too. `RigidWorld` needs no simulator: it is the
template a new world copies. The rope and the cloth run on two engines: pybullet
(`BulletRope`, `BulletCloth`) and, with the `mujoco` extra, MuJoCo (`MujocoRope`,
`MujocoCloth`). Only this package and the visualisation import a simulator or a
viewer.
"""

import ctypes
import os
import sys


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


_import_pybullet_quietly()

from ..interfaces import SimulationError  # noqa: E402
from .cloth import BulletCloth  # noqa: E402
from .planar import PlanarRope  # noqa: E402
from .rigid import RigidWorld  # noqa: E402
from .rope import BulletRope  # noqa: E402

# MuJoCo's worlds are the optional extra `mujoco`: imported when asked for
OPTIONAL = {"MujocoCloth": ".mujoco_cloth", "MujocoRope": ".mujoco_rope"}

__all__ = ["BulletCloth", "BulletRope", "PlanarRope", "RigidWorld", "SimulationError", *OPTIONAL]


def __getattr__(name):
    if name not in OPTIONAL:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise ImportError(
            f"{name} needs MuJoCo, the optional extra: pip install '.[mujoco]'"
        ) from None
    import importlib

    return getattr(importlib.import_module(OPTIONAL[name], __name__), name)
