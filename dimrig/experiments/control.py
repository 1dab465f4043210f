"""The one place that builds an experiment's controller, and the one way to name its Jacobian
model: as plain data (a string, a dict, a list), which the run cache can hash.

Every experiment that runs a Controller takes `model=`, and hands it here:

- None: the paper's diminishing rigidity at the preset's k (the default);
- "rigidity", or {"kind": "rigidity", "k": ..., "k_rotation": ...}: the paper's at other rates;
- {"kind": "adaptive", "learning_rate": ...}, {"kind": "least_squares", "window": ...}: the
  learning models of chapter 13, started from the paper's;
- "fit", or {"kind": "fit", "rate": ...}: `tuning.FittedK`, started at the preset's k;
- "ucb1", "kalman", or {"kind": "kalman", "arms": [...], "noise": ...}: a bandit over values
  of k (`tuning.over_k`; the Kalman bandit seeded by the experiment's seed);
- a list of specs: a Kalman bandit over those models;
- a Jacobian model, used as it is; a callable, called with the paper's model.
"""

from .. import tuning
from ..controller import Controller
from ..interfaces import JacobianModel
from ..models import AdaptiveJacobian, LeastSquaresJacobian

# Each kind of model an experiment can name, and the options it takes besides "kind"
OPTIONS = {
    "rigidity": {"k", "k_rotation"},
    "adaptive": {"learning_rate", "least"},
    "least_squares": {"window", "rcond", "least"},
    "fit": {"rate", "bounds", "least"},
    "ucb1": {"arms"},
    "kalman": {"arms", "noise", "drift", "prior"},
}


def experiment_controller(world, params, model=None, *, seed=0, user_grippers=0):
    """The controller of an experiment on `world`: `Controller.for_world` with `params` (the
    controller's parameters), driving with the model that `model` names (`model_from_spec`,
    None: the paper's), for the grippers after the first `user_grippers` (a user's)."""
    controller = Controller.for_world(world, params, user_grippers=user_grippers)
    if model is not None:
        controller.model = model_from_spec(model, controller.model, seed)
    return controller


def model_from_spec(spec, paper, seed=0):
    """The Jacobian model that `spec` names (the module's docstring lists them), built from
    the experiment's own `paper` model (a `models.DiminishingRigidity`): its D, grasp, rate
    and shape are the start and defaults of every kind. `seed` seeds a Kalman bandit.

    >>> import numpy as np
    >>> from dimrig import geodesic_distances, models
    >>> rest = np.c_[np.linspace(0, 1, 3), np.zeros(3), np.zeros(3)]
    >>> paper = models.DiminishingRigidity(geodesic_distances(rest), [[0]], k=10.0)
    >>> [model_from_spec(spec, paper).k for spec in ("rigidity", {"kind": "rigidity", "k": 4})]
    [10.0, 4.0]
    >>> bandit = model_from_spec("ucb1", paper)
    >>> [arm.k for arm in bandit.arms] == list(tuning.ARMS)
    True
    """
    if isinstance(spec, JacobianModel):
        return spec
    if isinstance(spec, (list, tuple)):
        return tuning.KalmanBandit([model_from_spec(m, paper, seed) for m in spec], seed=seed)
    if callable(spec):
        return spec(paper)
    options = (
        {"kind": spec} if isinstance(spec, str) else dict(spec) if isinstance(spec, dict) else None
    )
    if options is None or options.get("kind") not in OPTIONS:
        raise ValueError(
            f"model must be a model, a list of specs, one of {list(OPTIONS)} or a dict with "
            f"'kind' one of them, got {spec!r}"
        )
    kind = options.pop("kind")
    unknown = set(options) - OPTIONS[kind]
    if unknown:
        raise ValueError(
            f"model: a {kind!r} model takes {sorted(OPTIONS[kind])}, got {sorted(unknown)}"
        )
    if kind == "rigidity":
        return paper.varied(**options)
    if kind in ("adaptive", "least_squares"):
        start = paper.varied()
        return (AdaptiveJacobian if kind == "adaptive" else LeastSquaresJacobian)(start, **options)
    if kind == "fit":
        return tuning.FittedK.like(paper, **options)
    arms = tuning.over_k(paper, options.pop("arms", tuning.ARMS))
    if kind == "ucb1":
        return tuning.UCB1Normal(arms)
    return tuning.KalmanBandit(arms, seed=seed, **options)


def model_name(spec):
    """A short label for a model's spec, for legends and tables: "adaptive (learning_rate
    0.1)"; a list is a bandit over its models; a model object or a callable is named by its
    type.

    >>> model_name({"kind": "least_squares", "window": 20})
    'least squares (window 20)'
    """
    if isinstance(spec, str):
        return spec.replace("_", " ")
    if isinstance(spec, (list, tuple)):
        return "bandit over " + ", ".join(model_name(m) for m in spec)
    if not isinstance(spec, dict):
        return type(spec).__name__
    options = {key: value for key, value in spec.items() if key != "kind"}
    values = ", ".join(
        f"{key} {value:g}" if isinstance(value, (int, float)) else f"{key} {value}"
        for key, value in options.items()
    )
    return spec["kind"].replace("_", " ") + (f" ({values})" if values else "")


class Built:
    """An experiment's `model` that keeps the model it builds, to read what it learned after
    the run: `Built(spec)` builds what `spec` names (`model_from_spec`, a function of the
    paper's model included), and `.model` is then the model the experiment drove with. A
    Kalman bandit is seeded by `seed`.

    >>> from dimrig.experiments import planar_winding
    >>> fitted = Built({"kind": "fit", "rate": 0.5})
    >>> history = planar_winding(model=fitted, iterations=3)
    >>> float(history.k[0]), bool(fitted.model.k == history.k[-1])  # the preset's k, fitted
    (10.0, True)
    """

    def __init__(self, spec, seed=0):
        self.spec, self.seed = spec, seed
        self.model = None

    def __call__(self, paper):
        self.model = model_from_spec(self.spec, paper, self.seed)
        return self.model
