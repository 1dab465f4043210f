"""Set before any test or notebook kernel starts: the chapters read it to run short. Modules
of an engine that is not installed are not collected for their doctests (the tests that need
an engine skip themselves, saying which)."""

import os
from importlib.util import find_spec

WORLDS = "dimrig/worlds"
ENGINE_MODULES = {
    "pybullet": ["bullet.py", "rope.py", "cloth.py", "arm.py"],
    "mujoco": ["mujoco_world.py", "mujoco_rope.py", "mujoco_cloth.py"],
}
collect_ignore = [
    f"{WORLDS}/{module}"
    for package, modules in ENGINE_MODULES.items()
    if find_spec(package) is None
    for module in modules
]


def pytest_configure(config):
    os.environ["DIMRIG_TEST"] = "1"
