"""Set before any test or notebook kernel starts: the chapters read it to run short. Modules
of an engine that is not installed are not collected for their doctests (the tests that need
an engine skip themselves, saying which)."""

import os
from importlib.util import find_spec

from dimrig.worlds import ENGINES

# each engine's worlds are the modules of its package, dimrig/worlds/<name>/, beside the
# __init__ that registers it (and imports no simulator)
collect_ignore_glob = [
    f"dimrig/worlds/{engine.name}/[!_]*.py"
    for engine in ENGINES.values()
    if find_spec(engine.package) is None
]


def pytest_configure(config):
    os.environ["DIMRIG_TEST"] = "1"
