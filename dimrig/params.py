"""The controller's parameters as one frozen dataclass, and a preset for each of the paper's
experiments (Section V), converted to metres: the one place their values are typed. A
chapter or a test that varies one says so, `ROPE_WINDING.varied(k=4.0)`.

The paper's values are in Bullet units of 1/20 m: lambda 0.1 -> 0.005 m, beta 10 -> 200 /m,
k 0.5 (rope) and 0.7 (cloth) per unit -> 10 and 14 /m. Its step alpha is not printed: in 3D
ours keep alpha * beta < 1 (chapter 6), so that the last approach to an obstacle shrinks
geometrically instead of stepping through it (chapter 5's plane, before that rule, has 2).

>>> ROPE_WINDING.varied(k=4.0).k, ROPE_WINDING.k
(4.0, 10.0)
>>> ROPE_WINDING.varied(kappa=4.0)
Traceback (most recent call last):
...
ValueError: kappa: the controller's parameters are k, lam, beta, alpha, rotation, ...
"""

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from numbers import Real

from . import _checks
from .avoidance import PUSHES
from .scenes import BULLET_UNIT


@dataclass(frozen=True)
class ControllerParams:
    """What `dimrig.Controller` is told besides the object's D and grasp, each field checked
    when the parameters are made:

    - k, the rigidity rate of Eq. 4 (per metre): the paper's Jacobian's (a Controller given a
      `model` drives with that model's instead);
    - lam, Algorithm 1's stretching tolerance (metres);
    - beta, Eq. 12's avoidance rate (per metre);
    - alpha, the largest step (Algorithm 3, line 16), in metres (and radians);
    - rotation, whether J has rotation columns (Eqs. 6-7); without them Eq. 9 is solved over
      the translations alone;
    - rotation_scale, a factor on J's rotation columns (Section V.B scales them by 50), and
      lever, Eq. 6's lever arm: "grasp" (c(i, g) - v^g as printed, from the grasped point
      nearest to i, the default) or "point" (p_i - v^g, exact for a rigid body): both
      shape the paper's Jacobian only;
    - correction, whether Algorithm 1 is on (Eq. 10; False solves Eq. 9, for Section V.D);
    - push, how long Algorithm 2's repulsion is: "speed" (scale-free, the default) or "unit"
      (as printed; `avoidance.avoid_obstacle` says why);
    - radian_length, the metres a radian of rotation counts as in the step clamp
      (`solve.clamp_step`): 1 takes one norm over metres and radians, as printed; the paper's
      clamp, in Bullet units, counted a radian as one unit (`scenes.BULLET_UNIT`).
    """

    k: float
    lam: float
    beta: float
    alpha: float
    rotation: bool = True
    rotation_scale: float = 1.0
    lever: str = "grasp"
    correction: bool = True
    push: str = "speed"
    radian_length: float = 1.0

    def __post_init__(self):
        if isinstance(self.k, bool) or not isinstance(self.k, Real):
            raise ValueError(
                f"k must be a number (per metre), got {self.k!r}: a model that chooses k is "
                "the experiment's model= ('fit', 'ucb1', 'kalman'; experiments.control)"
            )
        checked = {
            "k": _checks.nonnegative(self.k, "k"),
            "lam": _checks.nonnegative(self.lam, "lam"),
            "beta": _checks.nonnegative(self.beta, "beta"),
            "alpha": _checks.positive(self.alpha, "alpha"),
            "rotation": _checks.flag(self.rotation, "rotation"),
            "rotation_scale": _checks.nonnegative(self.rotation_scale, "rotation_scale"),
            "lever": _checks.lever(self.lever),
            "correction": _checks.flag(self.correction, "correction"),
            "push": _checks.choice(self.push, "push", PUSHES),
            "radian_length": _checks.positive(self.radian_length, "radian_length"),
        }
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    def varied(self, **changes):
        """These parameters with `changes` (dataclasses.replace, unknown names refused)."""
        names = [f.name for f in fields(self)]
        for name in changes:
            if name not in names:
                raise ValueError(f"{name}: the controller's parameters are {', '.join(names)}")
        return replace(self, **changes)

    def options(self):
        """The fields as a plain dict: what a Run's keywords hold (`as_params` reads it back)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def as_params(params, preset, name="params"):
    """An experiment's `params` as ControllerParams: the parameters themselves, or a mapping of
    fields that vary the experiment's `preset` (a Run's keywords hold them as a dict).

    >>> as_params({"k": 4.0}, ROPE_WINDING) == ROPE_WINDING.varied(k=4.0)
    True
    """
    if isinstance(params, ControllerParams):
        return params
    if isinstance(params, Mapping):
        return preset.varied(**params)
    raise ValueError(
        f"{name} must be ControllerParams (dimrig.params) or a dict of its fields, "
        f"got {type(params).__name__}"
    )


# Section V.A in the plane (chapter 5): steps of 1 cm, translation only
PLANAR_WINDING = ControllerParams(k=10.0, lam=0.005, beta=200.0, alpha=0.01, rotation=False)
# Section V.A (chapter 6): the paper's rope, translation only, steps of 3 mm
ROPE_WINDING = PLANAR_WINDING.varied(alpha=0.003)
# Section V.B (chapter 7): the cloth with rotation, its columns scaled by 50 as the paper did,
# steps of 2 mm with beta 400 /m (the paper's 2000 /m makes the grippers oscillate: chapter 7),
# and the clamp counting a radian as a Bullet unit, as the paper's did
CLOTH_SPREADING = ControllerParams(
    k=14.0, lam=0.005, beta=400.0, alpha=0.002, rotation_scale=50.0, radian_length=BULLET_UNIT
)
# Sections V.C and V.D (chapters 8 and 9): the hanging cloth with a user, translation only
# (experiments.collaborative_cloth says why), steps of 1 cm
COLLABORATIVE = ControllerParams(k=14.0, lam=0.005, beta=200.0, alpha=0.01, rotation=False)
