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

from dataclasses import dataclass, fields, replace
from numbers import Real

from .scenes import BULLET_UNIT


@dataclass(frozen=True)
class ControllerParams:
    """The keywords of `dimrig.Controller`: k, the rigidity rate of Eq. 4 (per metre); lam,
    Algorithm 1's stretching tolerance (metres); beta, Eq. 12's avoidance rate (per metre);
    alpha, the largest step (Algorithm 3, line 16); rotation, whether J has rotation columns,
    scaled by rotation_scale (Section V.B), with Eq. 6's lever arm `lever`; correction,
    whether Algorithm 1 is on (Eq. 10, not Eq. 9); push, the length of Algorithm 2's
    repulsion; radian_length, the metres a radian counts as in the step clamp."""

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

    def varied(self, **changes):
        """These parameters with `changes` (dataclasses.replace, unknown names refused)."""
        names = [f.name for f in fields(self)]
        for name in changes:
            if name not in names:
                raise ValueError(f"{name}: the controller's parameters are {', '.join(names)}")
        return replace(self, **changes)

    def options(self):
        """The Controller's keywords, as a dict."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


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
