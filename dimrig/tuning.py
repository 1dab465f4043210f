"""Tuning k online, the paper's future work (Section VI): Jacobian models that choose k.

The diminishing-rigidity Jacobian has one free number, the rate k of Eq. 4, which the paper
tuned by hand per task. Each way here of choosing it as the task runs is a Jacobian model
(`dimrig.interfaces.JacobianModel`), told by `dimrig.run` after every move what the move did
and the sensed rho before and after it (`observe(..., rho=(before, after))`):

- `FittedK`, a `models.DiminishingRigidity` whose k is fitted to what the object just did:
  the motion of the points against the motion J(k) predicted for the last command, least
  squares on k, smoothed over iterations.
- `UCB1Normal` and `KalmanBandit`, models over arms (two or more Jacobian models; `over_k`
  makes the paper's at several k), driving with the arm they play and rewarding it with the
  drop in rho: UCB1-Normal (Auer, Cesa-Bianchi and Fischer, 2002) and a Kalman-filter bandit
  (KF-MANB, Granmo and Berg, 2010), the kind of bandit McConachie and Berenson later used to
  choose among deformable models (WAFR 2016). Every arm learns from every move, played or not.

The experiments name them as their `model`: "fit", "ucb1", "kalman" (`experiments.control`).
"""

import numpy as np
from scipy.optimize import minimize_scalar

from . import _checks
from .interfaces import JacobianModel
from .jacobian import grasp_distances, jacobian_unchecked
from .models import DiminishingRigidity

ARMS = (2.0, 4.0, 8.0, 16.0, 32.0, 64.0)  # per metre: the bandits' k values by default


class FittedK(DiminishingRigidity):
    """The paper's model (`models.DiminishingRigidity`, the same arguments) whose k is fitted
    to the observed motion after each command (`fit`) and smoothed: the new k is
    (1 - `rate`) k + `rate` k_fit, k_fit within `bounds`. Commands that barely move the
    grippers (under `least` metres, or radians) teach little alone: they are added up, one
    move from the first one's start to the last one's end, until together they reach `least`.
    (Skipping them froze the fit: a k that makes the commands small never changed again.)

    >>> from dimrig import geodesic_distances
    >>> rest = np.c_[np.linspace(0, 1, 5), np.zeros(5), np.zeros(5)]
    >>> model = FittedK(geodesic_distances(rest), [[0]], k=10.0, rotation=False, rate=1.0)
    >>> pull = np.array([[0.0, 0.01, 0, 0, 0, 0]])
    >>> moved = rest + np.exp(-3.0 * rest[:, :1]) * pull[0, :3]  # an object of k = 3 /m
    >>> model.observe(rest, np.eye(4)[None], pull, moved)
    >>> round(model.k, 3)
    3.0
    """

    learns = True

    def __init__(self, D, grasped, k, *, rate=0.2, bounds=(0.0, 100.0), least=1e-4, **shape):
        self.pending = None  # the small moves added up so far: (points, poses, twists)
        super().__init__(D, grasped, k, **shape)
        self.rate = _checks.positive(rate, "rate")
        if self.rate > 1:
            raise ValueError(f"rate must be in (0, 1], got {rate}")
        low, high = (_checks.nonnegative(b, "bounds") for b in bounds)
        if not low < high:
            raise ValueError(f"bounds must be (low, high) with low < high, got {bounds}")
        self.bounds = (low, high)
        self.least = _checks.nonnegative(least, "least")
        self.fits = []  # each fitted k, before smoothing

    @classmethod
    def like(cls, model, **options):
        """A FittedK started from `model` (a `models.DiminishingRigidity`): its D, grasp, k and
        shape; `options` are FittedK's own (rate, bounds, least)."""
        if not isinstance(model, DiminishingRigidity):
            raise ValueError(f"model must be a DiminishingRigidity, got {type(model).__name__}")
        return cls(model.D, model.grasped, model.k, **model.shape(), **options)

    @DiminishingRigidity.grasped.setter
    def grasped(self, grasped):
        """A re-grasp: the moves added up under the old grasp are dropped."""
        DiminishingRigidity.grasped.fset(self, grasped)
        self.pending = None

    def predicted_motion(self, points, gripper_poses, twists, k):
        """(P, 3) the motion J(k) qdot predicts for this model's shape at rate k (its rotation
        rate apart if it has one), the rotation columns unscaled: `rotation_scale` corrects
        the controller's choice of twist (Section V.B); the motion a twist makes is physics."""
        translation, rotation = self._rigid_motions(points, gripper_poses, twists)
        distance = grasp_distances(self.D, self.grasped)
        k_rotation = k if self._k_rotation is None else self._k_rotation
        return _weighed(
            np.exp(-k * distance), np.exp(-k_rotation * distance), translation, rotation
        )

    def fit(self, points_before, gripper_poses, twists, points_after):
        """The k in `bounds` whose J(k) qdot best matches the observed motion, in least squares.

        The motion of point i is sum_g exp(-k d_ig) u_ig (Eqs. 4-8), u_ig the rigid motion of
        the point under gripper g's twist: the rigid parts are computed once, and the
        one-dimensional fit is a bounded scalar minimisation."""
        translation, rotation = self._rigid_motions(points_before, gripper_poses, twists)
        distance = grasp_distances(self.D, self.grasped)
        rotation_weights = (
            None if self._k_rotation is None else np.exp(-self._k_rotation * distance)
        )
        observed = points_after - points_before

        def misfit(k):
            weights = np.exp(-k * distance)
            predicted = _weighed(
                weights,
                weights if rotation_weights is None else rotation_weights,
                translation,
                rotation,
            )
            return float(np.sum((observed - predicted) ** 2))

        return float(minimize_scalar(misfit, bounds=self.bounds, method="bounded").x)

    def _rigid_motions(self, points, gripper_poses, twists):
        """(G, P, 3) twice: the motion of every point under each gripper's translation and
        under its rotation, as if rigid (w = 1). With one rate for both, the first holds the
        whole twist's motion and the second is None."""
        G = self.n_grippers
        J = jacobian_unchecked(
            points, gripper_poses, np.ones((len(points), G)), self.lever_points, self.rotation, 1.0
        )
        twists = np.asarray(twists, dtype=float)
        blocks = [J[:, 6 * g : 6 * g + 6] for g in range(G)]
        if self._k_rotation is None:
            return np.stack([(b @ twists[g]).reshape(-1, 3) for g, b in enumerate(blocks)]), None
        translation = [(b[:, :3] @ twists[g, :3]).reshape(-1, 3) for g, b in enumerate(blocks)]
        rotation = [(b[:, 3:] @ twists[g, 3:]).reshape(-1, 3) for g, b in enumerate(blocks)]
        return np.stack(translation), np.stack(rotation)

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        """Fit k to this move (added to the small ones before it) and smooth it in."""
        points_before = _checks.finite_array(points_before, "points_before", (self.n_points, 3))
        points_after = _checks.finite_array(points_after, "points_after", (self.n_points, 3))
        gripper_poses_before = _checks.poses(gripper_poses_before, self.n_grippers)
        twists = _checks.finite_array(twists, "twists", (self.n_grippers, 6))
        if self.pending is not None:
            points_before, gripper_poses_before, earlier = self.pending
            twists = earlier + twists
        if np.abs(twists).max() < self.least:
            self.pending = (points_before, gripper_poses_before, twists)
            return
        self.pending = None
        fitted = self.fit(points_before, gripper_poses_before, twists, points_after)
        self.fits.append(fitted)
        self.k = (1.0 - self.rate) * self.k + self.rate * fitted


def _weighed(weights, rotation_weights, translation, rotation):
    """sum_g w_g u_g over the grippers: (P, 3), from (P, G) weights and (G, P, 3) motions."""
    moved = np.einsum("pg,gpc->pc", weights, translation)
    if rotation is None:
        return moved
    return moved + np.einsum("pg,gpc->pc", rotation_weights, rotation)


def over_k(model, ks=ARMS):
    """A bandit's arms over values of k: `model` (a `models.DiminishingRigidity`) at each rate
    of `ks`, its shape otherwise the same."""
    if not isinstance(model, DiminishingRigidity):
        raise ValueError(f"model must be a DiminishingRigidity, got {type(model).__name__}")
    ks = _checks.finite_array(ks, "ks", (None,))
    if np.any(ks < 0):
        raise ValueError(f"ks must be rates >= 0 (per metre), got {ks.tolist()}")
    return [model.varied(k=float(k)) for k in ks]


class Bandit(JacobianModel):
    """What both bandits share: the arms (two or more Jacobian models for the same object and
    grasp), the arm played, the rewards seen. It drives with the arm it plays, tells every arm
    every move, and rewards the arm it played (`reward`) with `gain(before, after)`, the drop
    in rho; a subclass that overrides `gain` rewards another way."""

    learns = True

    def __init__(self, arms):
        arms = list(arms)
        if len(arms) < 2 or not all(isinstance(arm, JacobianModel) for arm in arms):
            raise ValueError(
                "arms must be two or more Jacobian models (tuning.over_k makes them from values "
                f"of k), got {[type(arm).__name__ for arm in arms]}"
            )
        sizes = {(arm.n_points, arm.n_grippers) for arm in arms}
        if len(sizes) > 1:
            raise ValueError(f"arms must all be for one object and grasp, got sizes {sizes}")
        self.arms = arms
        self._distinct = list({id(arm): arm for arm in arms}.values())  # an arm listed twice
        self.plays = np.zeros(len(arms), dtype=int)
        self.played = []  # the arm of each command
        self.arm = self._choose()

    @property
    def n_points(self):
        return self.arms[0].n_points

    @property
    def n_grippers(self):
        return self.arms[0].n_grippers

    @property
    def k(self):
        """The k of the arm to play (NaN for a model without one)."""
        return float(self.arms[self.arm].k)

    @property
    def grasped(self):
        return self.arms[self.arm].grasped

    @grasped.setter
    def grasped(self, grasped):
        """A re-grasp: every arm re-grasps."""
        for arm in self._distinct:
            arm.grasped = grasped

    def jacobian(self, points, gripper_poses):
        """The Jacobian of the arm being played."""
        return self.arms[self.arm].jacobian(points, gripper_poses)

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        """Every arm learns from the move; the arm played is rewarded with rho's drop."""
        if rho is None or np.shape(rho) != (2,):
            raise ValueError(
                f"rho must be (before, after), the sensed rho around the move: a bandit is "
                f"rewarded by its drop; got {rho!r}"
            )
        before, after = (_checks.finite_number(value, "rho") for value in rho)
        for arm in self._distinct:  # each learns once, however often it is listed
            arm.observe(points_before, gripper_poses_before, twists, points_after, rho=rho)
        self.reward(self.gain(before, after))

    def gain(self, before, after):
        """The reward of a move that took rho from `before` to `after`: the drop."""
        return before - after

    def reward(self, value):
        """Credit the arm just played with `value`, then choose the next one to play."""
        self.plays[self.arm] += 1
        self.played.append(self.arm)
        self._learn(self.arm, value)
        self.arm = self._choose()


class UCB1Normal(Bandit):
    """UCB1-Normal (Auer et al. 2002, Fig. 4), for rewards that are roughly Gaussian.

    An arm played fewer than ceil(8 ln n) times at round n is played first; otherwise the arm
    with the largest mean + sqrt(16 (q - n_j mean^2) / (n_j - 1) * ln(n - 1) / n_j), q the sum
    of its squared rewards.
    """

    def __init__(self, arms):
        arms = list(arms)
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


class KalmanBandit(Bandit):
    """KF-MANB (Granmo and Berg 2010): each arm's reward a Gaussian whose mean drifts.

    Each arm keeps a mean and a variance. Every round all variances grow by `drift` squared
    (the best k changes as the object does); the played arm's reward, with noise `noise`,
    updates its mean and variance as a Kalman filter does; the next arm is drawn by Thompson
    sampling, the largest of one draw per arm from its Gaussian. Seeded by `seed`.
    """

    def __init__(self, arms, noise=0.5, drift=0.05, prior=1.0, seed=0):
        arms = list(arms)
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
