"""What a physics engine tells `dimrig.worlds` about itself, and the register it tells it in.

An engine is a package of `dimrig.worlds` (`bullet`, `mujoco`) whose `__init__` imports no
simulator: it makes an `Engine` and `register`s it, and imports its worlds only when one is
asked for (`Engine.load`). `dimrig.worlds` imports each engine's package once, so that every
engine is registered before a world is asked for.
"""

from collections.abc import Callable
from dataclasses import dataclass

REGISTERED = {}  # engine name -> Engine, in the order the engines registered


@dataclass(frozen=True)
class Engine:
    """A physics engine the 3D worlds run on: `name` (in `engine=` and DIMRIG_ENGINE; its
    package's folder in dimrig/worlds/), `title` (what it is called), `package` (the module
    it needs), `extra` (dimrig's optional extra that installs it), `wheels` (where pip finds a
    wheel of it, for the message of a missing one), `worlds` (kind: "rope", "cloth", "arm" ->
    its world's class name) and `load`, which imports a world class by its name."""

    name: str
    title: str
    package: str
    extra: str
    wheels: str
    worlds: dict
    load: Callable


def register(engine):
    """Add `engine` to the register (a name registered twice is refused) and return it."""
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {type(engine).__name__}")
    if engine.name in REGISTERED:
        raise ValueError(f"engine {engine.name!r} is registered already")
    REGISTERED[engine.name] = engine
    return engine
