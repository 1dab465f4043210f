"""The worlds that stand in for the real robot and object (the "simulator as a black box").

Each world meets `dimrig.interfaces.World`: rest_points, edges, grasped, dofs,
sense_points(), gripper_poses(), closest(g), move_grippers(qdot), grasp(g, indices),
release(g) and close(), in a `with` block too. `RigidWorld` needs no simulator: it is the
template a new world copies. `PlanarRope` runs on pymunk; the rope and the cloth run on two
engines, each a package here that registers itself (`engine.register`) and an optional extra:
pybullet (`bullet`: `BulletRope`, `BulletCloth`, and the arm's `ArmRope`) and MuJoCo
(`mujoco`: `MujocoRope`, `MujocoCloth`). A world is imported when it is first asked for, so
that nothing imports a simulator it does not use, and a world whose engine is missing says
which extra to install (`EngineMissing`).

The book's engine is chosen in one place, `book_engine()`: the environment variable
DIMRIG_ENGINE ("bullet" or "mujoco") when set (`use_engine` sets it from Python), else pybullet
where it is installed, else MuJoCo. `engine_world(kind)` is that engine's world of a kind.
"""

import inspect
import os
from importlib.util import find_spec

from ..interfaces import SimulationError
from . import bullet, mujoco  # noqa: F401  each engine's package registers it
from .engine import REGISTERED as ENGINES

ENVIRONMENT = "DIMRIG_ENGINE"  # the book's engine, for every chapter and experiment
KINDS = ("rope", "cloth", "arm")
# the world classes that need no engine of ENGINES: class name -> the package it needs
OTHER_WORLDS = {"PlanarRope": ("pymunk", "planar"), "RigidWorld": (None, None)}
ENGINE_WORLDS = [cls for e in ENGINES.values() for cls in e.worlds.values()]

__all__ = [
    "ENGINES",
    "EngineMissing",
    "SimulationError",
    "book_engine",
    "engine_line",
    "engine_world",
    "installed",
    "open_world",
    "world_keywords",
    "use_engine",
    *ENGINE_WORLDS,
    *OTHER_WORLDS,
]


class EngineMissing(ImportError):
    """A world asked of an engine (or a package) that is not installed here."""


def installed(engine):
    """Whether `engine`'s package imports here (looked up, not imported).

    >>> installed("no such engine")
    Traceback (most recent call last):
    ...
    ValueError: engine must be one of ['bullet', 'mujoco'], got 'no such engine'
    """
    return find_spec(_engine(engine).package) is not None


def _engine(name):
    if name not in ENGINES:
        raise ValueError(f"engine must be one of {list(ENGINES)}, got {name!r}")
    return ENGINES[name]


def book_engine():
    """The engine the book's 3D worlds run on: DIMRIG_ENGINE when it is set, else "bullet"
    where pybullet is installed, else "mujoco" (even if MuJoCo is missing too: a world then
    says what to install)."""
    chosen = os.environ.get(ENVIRONMENT, "").strip()
    if chosen:
        if chosen not in ENGINES:
            raise ValueError(
                f"{ENVIRONMENT} must be one of {list(ENGINES)} (or unset, for pybullet where it "
                f"is installed and MuJoCo otherwise), got {chosen!r}"
            )
        return chosen
    return "bullet" if installed("bullet") else "mujoco"


def use_engine(engine):
    """Run the book's 3D worlds on `engine` ("bullet" or "mujoco") from now on, in this process
    and the processes it starts: Python's way of setting DIMRIG_ENGINE. Returns the engine."""
    _engine(engine)
    os.environ[ENVIRONMENT] = engine
    return engine


def engine_line(engine=None):
    """One sentence for a chapter's first output: which engine its 3D worlds run on, and how
    to choose the other."""
    engine = _engine(engine or book_engine())
    others = [e for e in ENGINES.values() if e.name != engine.name]
    how = "; ".join(
        f"{ENVIRONMENT}={e.name} for {e.title}"
        + ("" if installed(e.name) else f" (not installed here: pip install 'dimrig[{e.extra}]')")
        for e in others
    )
    source = "chosen by " + ENVIRONMENT if os.environ.get(ENVIRONMENT) else "the default"
    state = "" if installed(engine.name) else f", not installed here: {engine.wheels}"
    return f"This chapter's 3D worlds run on {engine.title} ({source}{state}; {how})."


def engine_world(kind, engine=None):
    """The world class of `engine` for `kind` ("rope", "cloth" or "arm"); `engine` None is the
    book's (`book_engine`). The engines' worlds of one kind take the same arguments for the
    same scene, those of its layout (`worlds.layout`): a rope world `rope_layout`'s (n,
    length, radius, grasp, cylinder, seed, then by keyword start and jitter; the arm's adds
    its base), a cloth world `cloth_layout`'s (n, size, grasp, table, seed, then height,
    corner and jitter), each then its engine's own options by keyword (mass, friction, dt,
    ...: its world_options). tests/test_interfaces.py holds every engine to it.

    >>> engine_world("rope", "mujoco").__name__
    'MujocoRope'
    >>> engine_world("arm", "mujoco")
    Traceback (most recent call last):
    ...
    ValueError: the arm runs on pybullet only (its KUKA iiwa is pybullet's model), not on MuJoCo
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {list(KINDS)}, got {kind!r}")
    engine = _engine(engine or book_engine())
    if kind not in engine.worlds:
        has = [e.title for e in ENGINES.values() if kind in e.worlds]
        why = " (its KUKA iiwa is pybullet's model)" if kind == "arm" else ""
        raise ValueError(f"the {kind} runs on {' and '.join(has)} only{why}, not on {engine.title}")
    return _world_class(engine.worlds[kind])


def open_world(world_class, world_options, **settings):
    """A `world_class` built with an experiment's `settings` (its scene: the grasp, the
    obstacles, the seed) and the caller's `world_options` (a dict of the world's other
    keywords: its mass, stiffness, time step), which may not reset a setting."""
    world_options = {} if world_options is None else world_options
    if not isinstance(world_options, dict):
        raise ValueError(
            "world_options must be a dict of the world's keywords, got "
            f"{type(world_options).__name__}"
        )
    clash = sorted(set(world_options) & set(settings))
    if clash:
        raise ValueError(
            f"world_options: {', '.join(clash)} set by the experiment itself (its own arguments)"
        )
    taken = world_keywords(world_class)
    unknown = sorted(set(world_options) - set(taken))
    if unknown:
        raise ValueError(
            f"world_options: {', '.join(unknown)} not among {world_class.__name__}'s keywords "
            f"({', '.join(name for name in taken if name not in settings)})"
        )
    return world_class(**settings, **world_options)


def world_keywords(world_class):
    """The keywords `world_class` takes: its constructor's, and its bases' that it passes on
    through **options (a pybullet world's dt, gravity, ...), in that order.

    >>> from dimrig.worlds import RigidWorld
    >>> world_keywords(RigidWorld)
    ['local_points', 'pose', 'obstacles', 'dofs', 'grasp']
    """
    names = []
    for cls in world_class.__mro__:
        if "__init__" not in vars(cls):
            continue
        parameters = list(inspect.signature(cls.__init__).parameters.values())[1:]
        names += [p.name for p in parameters if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]
        if not any(p.kind is p.VAR_KEYWORD for p in parameters):
            break
    return list(dict.fromkeys(names))


def _missing(name, package, extra):
    """The error for world `name` when `package` is not installed."""
    engine = next((e for e in ENGINES.values() if e.package == package), None)
    what = f"{name} needs {package}, which is not installed here: pip install 'dimrig[{extra}]'"
    if engine is None:
        return EngineMissing(what + " (or '.[" + extra + "]' in a clone of the project)")
    others = [e for e in ENGINES.values() if e is not engine and installed(e.name)]
    kinds = [k for k, cls in engine.worlds.items() if cls == name]
    offer = ""
    for other in others:
        if kinds and kinds[0] in other.worlds:
            offer = (
                f". {other.title} is installed and runs the same {kinds[0]}: "
                f"engine={other.name!r}, or {ENVIRONMENT}={other.name} for the whole book"
            )
    if not others:
        offer = "".join(
            f". {e.title} has {e.wheels}: pip install 'dimrig[{e.extra}]'"
            for e in ENGINES.values()
            if e is not engine
        )
    return EngineMissing(f"{what} ({package} has {engine.wheels}){offer}")


def _requires(name):
    """(package, extra) that world class `name` needs."""
    if name in OTHER_WORLDS:
        return OTHER_WORLDS[name]
    engine = next(e for e in ENGINES.values() if name in e.worlds.values())
    return engine.package, engine.extra


def _world_class(name):
    """Import and return world class `name`, or raise EngineMissing. Each import is written
    out (here, and in each engine's `load`), so that a run's cache key (`dimrig.infra.runs`
    follows import statements) covers the code of every world an experiment may build."""
    package, extra = _requires(name)
    if package is not None and find_spec(package) is None:
        raise _missing(name, package, extra)
    if name == "PlanarRope":
        from .planar import PlanarRope as world
    elif name == "RigidWorld":
        from .rigid import RigidWorld as world
    else:
        world = next(e for e in ENGINES.values() if name in e.worlds.values()).load(name)
    return world


def __getattr__(name):
    if name not in ENGINE_WORLDS and name not in OTHER_WORLDS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return _world_class(name)
