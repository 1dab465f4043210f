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
OPTIONAL = ("MujocoCloth", "MujocoRope")
# The worlds of each engine by what they hold: the experiments' `engine`
ENGINES = {
    "bullet": {"rope": "BulletRope", "cloth": "BulletCloth"},
    "mujoco": {"rope": "MujocoRope", "cloth": "MujocoCloth"},
}

__all__ = [
    "BulletCloth",
    "BulletRope",
    "PlanarRope",
    "RigidWorld",
    "SimulationError",
    "engine_world",
]


def engine_world(engine, kind):
    """The world class of `engine` ("bullet" or "mujoco") for `kind` ("rope" or "cloth"):
    the two engines' rope and cloth take the same arguments for the same scene.

    >>> engine_world("bullet", "rope").__name__
    'BulletRope'
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {list(ENGINES)}, got {engine!r}")
    if kind not in ENGINES[engine]:
        raise ValueError(f"kind must be one of {list(ENGINES[engine])}, got {kind!r}")
    return getattr(sys.modules[__name__], ENGINES[engine][kind])  # MuJoCo's: imported now


def __getattr__(name):
    if name not in OPTIONAL:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise ImportError(
            f"{name} needs MuJoCo, the optional extra: pip install '.[mujoco]'"
        ) from None
    # imported by name, so that a run's cache key, which follows import statements
    # (`dimrig.runs`), covers the MuJoCo worlds' code
    from . import mujoco_cloth, mujoco_rope

    return getattr(mujoco_cloth if name == "MujocoCloth" else mujoco_rope, name)
