"""MuJoCo's worlds, a second engine behind the same world interface: `MujocoRope` and
`MujocoCloth` on `base.MujocoWorld`. Registers the engine with `dimrig.worlds`; MuJoCo is
imported when a world is first asked for (`world_class`)."""

from ..engine import Engine, register


def world_class(name):
    """Import and return this engine's world class `name` (each import written out, for the
    runs' cache keys, as in `dimrig.worlds.bullet`)."""
    if name == "MujocoRope":
        from .rope import MujocoRope as world
    elif name == "MujocoCloth":
        from .cloth import MujocoCloth as world
    else:
        raise ValueError(f"name must be one of {sorted(ENGINE.worlds.values())}, got {name!r}")
    return world


# What MuJoCo's wheels cover (asked of the registry for MuJoCo 4.2; README.md has the matrix)
ENGINE = register(
    Engine(
        name="mujoco",
        title="MuJoCo",
        package="mujoco",
        extra="mujoco",
        wheels="wheels for Linux, macOS and Windows",
        worlds={"rope": "MujocoRope", "cloth": "MujocoCloth"},
        load=world_class,
    )
)
