"""Tuning k online, the paper's future work (Section VI): two ways behind one interface.

The diminishing-rigidity Jacobian has one free number, the rate k of Eq. 4, which the paper
tuned by hand per task. A tuner picks k as the task runs. It has `k`, the value to use for
the next command, `observe(step, controller)`, told after each command what happened (a
`Step`), and `apply(controller)`, which hands the controller its choice.

- `FittedK` fits k to what the object just did: the motion of the points against the motion
  J(k) predicted for the last command, least squares on k, smoothed over iterations.
- `UCB1Normal` and `KalmanBandit` choose among a fixed set of k values as arms of a
  multi-armed bandit, rewarded by the drop in rho: UCB1-Normal (Auer, Cesa-Bianchi and
  Fischer, 2002) and a Kalman-filter bandit (KF-MANB, Granmo and Berg, 2010), the kind of
  bandit McConachie and Berenson later used to choose among deformable models. Their arms
  may also be Jacobian models (`dimrig.models`), as in McConachie and Berenson's WAFR 2016
  paper: then every model learns from every move, and the arm played drives the controller.

`dimrig.run(..., tuner=...)` feeds a tuner and lets it hand the controller its k or model.
"""

import numpy as np
from scipy.optimize import minimize_scalar

from . import _checks, models
from .controller import Controller
from .interfaces import JacobianModel
from .jacobian import closest_grasped, grasp_distances, jacobian_unchecked, rigidity_unchecked
from .loop import Step as Step  # what a tuner is told after each command; importable from here
from .loop import run

ARMS = (2.0, 4.0, 8.0, 16.0, 32.0, 64.0)  # per metre: the bandits' k values by default


def predicted_motion(controller, points, gripper_poses, twists, k):
    """(P, 3) the motion J(k) qdot that `controller`'s Jacobian, with rate k and its rotation
    columns unscaled, predicts."""
    rigid = _rigid_motions(controller, points, gripper_poses, twists)
    weights = rigidity_unchecked(controller.D, controller.grasped, k)
    return np.einsum("pg,gpc->pc", weights, rigid)


def _rigid_motions(controller, points, gripper_poses, twists):
    """(G, P, 3) the motion of every point under each gripper's twist, as if rigid (w = 1).

    The rotation columns are not scaled (`rotation_scale` is 1 here): the scale of Section
    V.B corrects the controller's choice of twist; the motion a twist makes is physics."""
    lever = (
        closest_grasped(controller.D, controller.grasped) if controller.lever == "grasp" else None
    )
    G = len(controller.grasped)
    J = jacobian_unchecked(
        points,
        gripper_poses,
        np.ones((len(points), G)),
        lever,
        controller.rotation,
        1.0,
    )
    twists = np.asarray(twists, dtype=float)
    return np.stack([(J[:, 6 * g : 6 * g + 6] @ twists[g]).reshape(-1, 3) for g in range(G)])


def fit_k(controller, step, bounds=(0.0, 100.0)):
    """The k in `bounds` whose J(k) qdot best matches the observed motion, in least squares.

    The motion of point i is sum_g exp(-k d_ig) u_ig (Eqs. 4-8), u_ig the rigid motion of the
    point under gripper g's twist: the rigid parts are computed once, and the one-dimensional
    fit is a bounded scalar minimisation.
    """
    rigid = _rigid_motions(controller, step.points_before, step.gripper_poses, step.twists)
    distance = grasp_distances(controller.D, controller.grasped)
    observed = step.points_after - step.points_before

    def misfit(k):
        predicted = np.einsum("pg,gpc->pc", np.exp(-k * distance), rigid)
        return float(np.sum((observed - predicted) ** 2))

    return float(minimize_scalar(misfit, bounds=bounds, method="bounded").x)


class FittedK:
    """k fitted to the observed motion after each command (`fit_k`), smoothed: the new k is
    (1 - `rate`) k + `rate` k_fit. Commands that barely move the grippers (under `least`
    metres, or radians) teach little alone: they are added up, one move from the first one's
    start to the last one's end, until together they reach `least`. (Skipping them froze
    the tuner: a k that makes the commands small never changed again.)

    The controller the tuner fits for is given at `observe` (`run` passes its own).
    """

    def __init__(self, k=10.0, rate=0.2, bounds=(0.0, 100.0), least=1e-4):
        self.k = _checks.nonnegative(k, "k")
        self.rate = _checks.positive(rate, "rate")
        if self.rate > 1:
            raise ValueError(f"rate must be in (0, 1], got {rate}")
        low, high = (_checks.nonnegative(b, "bounds") for b in bounds)
        if not low < high:
            raise ValueError(f"bounds must be (low, high) with low < high, got {bounds}")
        self.bounds = (low, high)
        self.least = _checks.nonnegative(least, "least")
        self.fits = []  # each fitted k, before smoothing
        self.pending = None  # the small moves added up so far, as one Step

    def apply(self, controller):
        controller.k = self.k

    def observe(self, step, controller):
        if self.pending is not None:
            step = Step(
                self.pending.points_before,
                self.pending.gripper_poses,
                self.pending.twists + step.twists,
                step.points_after,
                self.pending.error_before,
                step.error_after,
            )
        if np.abs(step.twists).max() < self.least:
            self.pending = step
            return
        self.pending = None
        fitted = fit_k(controller, step, self.bounds)
        self.fits.append(fitted)
        self.k = (1.0 - self.rate) * self.k + self.rate * fitted


class _Bandit:
    """What both bandits share: the arms (k values, or Jacobian models), the arm played, the
    rewards seen."""

    def __init__(self, arms=ARMS):
        arms = list(arms)
        self.models = len(arms) > 0 and all(isinstance(arm, JacobianModel) for arm in arms)
        if self.models:
            if len(arms) < 2:
                raise ValueError(f"arms must be two or more models, got {len(arms)}")
            self.arms = arms
        else:
            arms = np.asarray(arms, dtype=float) if all(map(_is_number, arms)) else None
            if arms is None or len(arms) < 2 or not np.all(np.isfinite(arms)) or arms.min() < 0:
                raise ValueError(
                    "arms must be two or more finite k values >= 0, or two or more models"
                )
            self.arms = arms
        self.plays = np.zeros(len(arms), dtype=int)
        self.played = []  # the arm of each command
        self.arm = self._choose()

    @property
    def k(self):
        """The k of the arm to play (NaN for a model without one)."""
        arm = self.arms[self.arm]
        return float(arm.k) if self.models else float(arm)

    def apply(self, controller):
        """The controller takes the arm to play: its k, or the model itself."""
        if self.models:
            controller.model = self.arms[self.arm]
        else:
            controller.k = self.k

    def observe(self, step, controller=None):
        """Reward the arm just played with the drop in rho, then choose the next one. Arms
        that are models all learn from the move, played or not."""
        reward = step.error_before - step.error_after
        self.plays[self.arm] += 1
        self.played.append(self.arm)
        self._learn(self.arm, reward)
        if self.models:
            for model in self.arms:
                model.observe(
                    step.points_before, step.gripper_poses, step.twists, step.points_after
                )
        self.arm = self._choose()


def _is_number(value):
    return isinstance(value, (int, float, np.number)) and not isinstance(value, bool)


class UCB1Normal(_Bandit):
    """UCB1-Normal (Auer et al. 2002, Fig. 4), for rewards that are roughly Gaussian.

    An arm played fewer than ceil(8 ln n) times at round n is played first; otherwise the arm
    with the largest mean + sqrt(16 (q - n_j mean^2) / (n_j - 1) * ln(n - 1) / n_j), q the sum
    of its squared rewards.
    """

    def __init__(self, arms=ARMS):
        self.sums = np.zeros(len(arms))
        self.squares = np.zeros(len(arms))
        super().__init__(arms)

    def _learn(self, arm, reward):
        self.sums[arm] += reward
        self.squares[arm] += reward**2

    def _choose(self):
        n = self.plays.sum() + 1  # this round
        starved = np.flatnonzero(self.plays < max(2, np.ceil(8 * np.log(n))))
        if len(starved):
            return int(starved[np.argmin(self.plays[starved])])
        return int(np.argmax(ucb1_normal_index(self.sums, self.squares, self.plays, n)))


def ucb1_normal_index(sums, squares, plays, n):
    """UCB1-Normal's index of each arm at round n (Auer et al. 2002, Fig. 4):
    mean + sqrt(16 (q - n_j mean^2) / (n_j - 1) * ln(n - 1) / n_j), from each arm's sum of
    rewards, sum of squared rewards q and number of plays n_j (each at least 2).

    >>> ucb1_normal_index(np.array([2.0, 1.0]), np.array([2.5, 0.5]), np.array([4, 2]), 7)
    array([2.39301847, 0.5       ])
    """
    mean = sums / plays
    spread = np.maximum(squares - plays * mean**2, 0.0) / (plays - 1)
    return mean + np.sqrt(16 * spread * np.log(n - 1) / plays)


class KalmanBandit(_Bandit):
    """KF-MANB (Granmo and Berg 2010): each arm's reward a Gaussian whose mean drifts.

    Each arm keeps a mean and a variance. Every round all variances grow by `drift` squared
    (the best k changes as the object does); the played arm's reward, with noise `noise`,
    updates its mean and variance as a Kalman filter does; the next arm is drawn by Thompson
    sampling, the largest of one draw per arm from its Gaussian. Seeded by `seed`.
    """

    def __init__(self, arms=ARMS, noise=0.5, drift=0.05, prior=1.0, seed=0):
        self.noise = _checks.positive(noise, "noise")
        self.drift = _checks.nonnegative(drift, "drift")
        self.means = np.zeros(len(arms))
        self.variances = np.full(len(arms), _checks.positive(prior, "prior") ** 2)
        self.rng = np.random.default_rng(seed)
        super().__init__(arms)

    def _learn(self, arm, reward):
        self.variances += self.drift**2
        gain = self.variances[arm] / (self.variances[arm] + self.noise**2)
        self.means[arm] += gain * (reward - self.means[arm])
        self.variances[arm] *= 1.0 - gain

    def _choose(self):
        return int(np.argmax(self.rng.normal(self.means, np.sqrt(self.variances))))


TUNERS = {"fit": FittedK, "ucb1": UCB1Normal, "kalman": KalmanBandit}


def tuner(k, seed=0):
    """A tuner for an experiment's `k`: a number is a fixed k (None comes back); "fit",
    "ucb1" and "kalman" are the tuners above with their defaults; "auto" is `AUTO`; a tuner
    object is used as it is."""
    if isinstance(k, str):
        name = AUTO if k == "auto" else k
        if name not in TUNERS:
            raise ValueError(
                f"k must be a number, a tuner or one of {[*TUNERS, 'auto']}, got {k!r}"
            )
        return TUNERS[name](seed=seed) if name == "kalman" else TUNERS[name]()
    if hasattr(k, "observe"):
        return k
    return None


# The better default, measured in chapter 10 (figures/ext1-k-tuning.csv, which the chapter
# prints): of the three tuners, the Kalman bandit's largest shortfall against the best fixed
# k over both tasks is the smallest; the fit lets rho climb back on the rope.
AUTO = "kalman"


def with_models(controller, model, tuning=None, seed=0):
    """The tuner for `run`, from an experiment's `model` argument and the tuner of its `k`
    (`tuner(k)`): `model=None` keeps `tuning` and the controller's own model, the paper's;
    a model's spec (`models.from_spec`) becomes the controller's model, started from the
    paper's at the controller's k; a list of specs is a `KalmanBandit` over those models
    (seeded by `seed`), returned as the tuner."""
    if model is None:
        return tuning
    if tuning is not None:
        raise ValueError("k must be a number when a model is given (the rate the model starts at)")
    if isinstance(model, (list, tuple)):
        bandit = KalmanBandit([models.from_spec(m, controller.model) for m in model], seed=seed)
        bandit.apply(controller)
        return bandit
    controller.model = models.from_spec(model, controller.model)
    return None


def run_experiment(
    world,
    task,
    iterations,
    *,
    k,
    model=None,
    noise=0.0,
    seed=0,
    progress=None,
    stop=None,
    **options,
):
    """The experiments' main loop: a Controller for `world` (`options` are its keywords: lam,
    beta, alpha, rotation, ...), driven as the experiment's `k` and `model` ask (`tuner`,
    `with_models`), run for `iterations` (or until the rule `stop`, `loop.Converged`) with
    sensor `noise`. Returns the History."""
    tuning = tuner(k, seed)
    controller = Controller.for_world(world, k=tuning.k if tuning else k, **options)
    tuning = with_models(controller, model, tuning, seed)
    return run(
        world,
        task,
        controller,
        iterations,
        noise=noise,
        seed=seed,
        tuner=tuning,
        progress=progress,
        stop=stop,
    )
