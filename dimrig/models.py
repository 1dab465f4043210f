"""Jacobian models: the paper's diminishing rigidity and two that learn from the motion.

The controller needs J, the (3P, 6G) map from the grippers' twists to the points' motion
(dP = J dq, Section IV). The paper approximates it by diminishing rigidity; the authors' lab
later compared it with models that correct it from what the object did (McConachie and
Berenson, WAFR 2016). Each model meets `dimrig.interfaces.JacobianModel`; its two methods:

- `jacobian(points, gripper_poses)` -> (3P, 6G), its J for the sensed state;
- `observe(points_before, gripper_poses_before, twists, points_after, rho=None)`, told after
  each move what the (G, 6) twists did: dq = twists.ravel(), dP = (points_after -
  points_before).ravel(), and rho = (before, after), the sensed rho around the move.

`Controller(D, grasped, k=..., model=model)` drives with any of them (without `model`, the
paper's at rate k), and `dimrig.run` tells the controller's model every move. The models that
choose k as the run goes (a fitted k, bandits over values of k) are in `dimrig.tuning`; the
experiments name all of them by plain data (`experiments.control.model_from_spec`).
"""

import numpy as np

from . import _checks
from .interfaces import JacobianModel
from .jacobian import closest_grasped, jacobian_unchecked, rigidity_unchecked


class DiminishingRigidity(JacobianModel):
    """The paper's model, Eqs. 3-8, with one rate for translation and one for rotation.

    The translation columns of block (i, g) are w(i, g) I with w = exp(-k d(i, g)) (Eqs. 4-5);
    the rotation columns are exp(-k_rotation d(i, g)) J_rot (Eqs. 6-7): a cloth turns with its
    gripper less far out than it follows a pull (`k_rotation=None` is k, the paper's one rate).
    `rotation`, `rotation_scale` and `lever` are `dimrig.jacobian`'s. It learns nothing:
    `observe` does nothing.

    >>> from dimrig import geodesic_distances
    >>> rest = np.c_[np.linspace(0, 1, 3), np.zeros(3), np.zeros(3)]
    >>> model = DiminishingRigidity(geodesic_distances(rest), [[0]], k=2.0, k_rotation=4.0,
    ...                             lever="point")
    >>> J = model.jacobian(rest, np.eye(4)[None])
    >>> np.round([J[6, 0], J[7, 5]], 4).tolist()     # the far point: exp(-2), exp(-4) * 1 m
    [0.1353, 0.0183]
    """

    learns = False

    def __init__(
        self, D, grasped, k, *, k_rotation=None, rotation=True, rotation_scale=1.0, lever="grasp"
    ):
        self.D = _checks.distance_matrix(D)
        self._k = _checks.nonnegative(k, "k")
        self._k_rotation = (
            None if k_rotation is None else _checks.nonnegative(k_rotation, "k_rotation")
        )
        self.rotation = _checks.flag(rotation, "rotation")
        self.rotation_scale = _checks.nonnegative(rotation_scale, "rotation_scale")
        self.lever = _checks.lever(lever)
        self.grasped = grasped

    @property
    def grasped(self):
        """One index array per gripper; setting it (a re-grasp) recomputes the rigidity."""
        return self._grasped

    @grasped.setter
    def grasped(self, grasped):
        self._grasped = _checks.grasp_sets(grasped, len(self.D))
        # w and c(i, g) depend only on D, k and the grasp: computed once, used every step.
        self.lever_points = (
            closest_grasped(self.D, self._grasped) if self.lever == "grasp" else None
        )
        self._weigh()

    @property
    def k(self):
        """The translation rate of Eq. 4 (per metre); setting it recomputes the rigidity."""
        return self._k

    @k.setter
    def k(self, k):
        self._k = _checks.nonnegative(k, "k")
        self._weigh()

    @property
    def k_rotation(self):
        """The rotation columns' rate: k unless set apart."""
        return self._k if self._k_rotation is None else self._k_rotation

    def varied(self, **rates):
        """This model at other rates (`k`, `k_rotation`), its shape otherwise the same."""
        unknown = set(rates) - {"k", "k_rotation"}
        if unknown:
            raise ValueError(f"{sorted(unknown)}: a DiminishingRigidity varies k and k_rotation")
        shape = self.shape() | {key: value for key, value in rates.items() if key != "k"}
        return DiminishingRigidity(self.D, self.grasped, rates.get("k", self._k), **shape)

    def shape(self):
        """The keywords besides D, grasp and k that made this model: `k_rotation` (None: one
        rate), `rotation`, `rotation_scale` and `lever`; a model like it takes them."""
        return dict(
            k_rotation=self._k_rotation,
            rotation=self.rotation,
            rotation_scale=self.rotation_scale,
            lever=self.lever,
        )

    def _weigh(self):
        self.weights = rigidity_unchecked(self.D, self._grasped, self._k)
        self.rotation_weights = (
            self.weights
            if self._k_rotation is None
            else rigidity_unchecked(self.D, self._grasped, self._k_rotation)
        )

    @property
    def n_grippers(self):
        return len(self._grasped)

    @property
    def n_points(self):
        return len(self.D)

    def jacobian(self, points, gripper_poses):
        """J~(q) of Eqs. 5-8 for the sensed points and gripper poses: (3P, 6G)."""
        points, gripper_poses = _state(points, gripper_poses, len(self.D), self.n_grippers)
        return self.jacobian_unchecked(points, gripper_poses)

    def jacobian_unchecked(self, points, gripper_poses):
        return jacobian_unchecked(
            points,
            gripper_poses,
            self.weights,
            self.lever_points,
            self.rotation,
            self.rotation_scale,
            self.rotation_weights,
        )

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        """Diminishing rigidity is fixed by D, k and the grasp: a move changes nothing."""


class _Learned(JacobianModel):
    """What the learning models share: the model or matrix they start from, and the check of
    what they are told after a move. A move of less than `least` (the length of dq, metres
    and radians) is skipped: over a tiny dq, the sensor's noise in dP would make a huge step."""

    learns = True
    k = float("nan")  # a learned J has no rigidity rate

    def __init__(self, start, least):
        self.least = _checks.nonnegative(least, "least")
        if isinstance(start, JacobianModel):
            self.start = start
        else:
            self.start = _checks.finite_array(start, "start", (None, None))
            rows, columns = self.start.shape
            if rows % 3 or columns % 6 or not rows or not columns:
                raise ValueError(
                    f"start must be a model or a (3P, 6G) matrix, got {self.start.shape}"
                )

    @property
    def n_grippers(self):
        start = self.start
        return start.shape[1] // 6 if isinstance(start, np.ndarray) else start.n_grippers

    @property
    def n_points(self):
        start = self.start
        return start.shape[0] // 3 if isinstance(start, np.ndarray) else start.n_points

    @property
    def grasped(self):
        if isinstance(self.start, np.ndarray):
            raise ValueError("start: a matrix knows no grasp; start from a model to re-grasp")
        return self.start.grasped

    @grasped.setter
    def grasped(self, grasped):
        """A re-grasp: what was learned of the old grasp is forgotten, the start re-grasps."""
        if isinstance(self.start, np.ndarray):
            raise ValueError("start: a matrix knows no grasp; start from a model to re-grasp")
        self.start.grasped = grasped
        self.forget()

    def start_jacobian(self, points, gripper_poses):
        """`start`'s J at the sensed state (a matrix start is that matrix)."""
        points, gripper_poses = _state(points, gripper_poses, self.n_points, self.n_grippers)
        if isinstance(self.start, np.ndarray):
            return self.start.copy()
        return self.start.jacobian(points, gripper_poses)

    def _move(self, points_before, gripper_poses_before, twists, points_after):
        """(dq, dP) of a move, checked and copied: dq (6G,), dP (3P,); None for a move of
        less than `least`."""
        points_before = _checks.finite_array(points_before, "points_before", (self.n_points, 3))
        points_after = _checks.finite_array(points_after, "points_after", (self.n_points, 3))
        _checks.poses(gripper_poses_before, self.n_grippers, "gripper_poses_before")
        dq = np.array(_checks.finite_array(twists, "twists", (self.n_grippers, 6))).ravel()
        if np.linalg.norm(dq) < max(self.least, TINY_MOVE):
            return None
        return dq, (points_after - points_before).ravel()


class AdaptiveJacobian(_Learned):
    """A Jacobian corrected after every move by Broyden's rank-one update:

        J <- J + learning_rate (dP - J dq) dq^T / (dq^T dq)

    so that J dq moves `learning_rate` of the way to the motion observed (1: all of it). J
    starts as `start`'s Jacobian at the first state it is asked about (`start` a model, the
    paper's by default in the experiments, or a (3P, 6G) matrix), and from then on is the
    learned matrix, whatever the state. Moves shorter than `least` are skipped.

    >>> model = AdaptiveJacobian(np.zeros((3, 6)), learning_rate=1.0)
    >>> here = np.zeros((1, 3))
    >>> model.observe(here, np.eye(4)[None], [[0.01, 0, 0, 0, 0, 0]], [[0.005, 0, 0]])
    >>> model.jacobian(here, np.eye(4)[None])[0, 0]    # half of a pull along x reached the point
    np.float64(0.5)
    """

    def __init__(self, start, learning_rate=0.1, least=1e-4):
        super().__init__(start, least)
        self.learning_rate = _checks.positive(learning_rate, "learning_rate")
        if self.learning_rate > 1:
            raise ValueError(f"learning_rate must be in (0, 1], got {learning_rate}")
        self.J = None

    def forget(self):
        self.J = None

    def jacobian(self, points, gripper_poses):
        _state(points, gripper_poses, self.n_points, self.n_grippers)
        if self.J is None:
            self.J = self.start_jacobian(points, gripper_poses)
        return self.J.copy()

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        move = self._move(points_before, gripper_poses_before, twists, points_after)
        if self.J is None:
            self.J = self.start_jacobian(points_before, gripper_poses_before)
        if move is None:
            return
        dq, dP = move
        self.J += (self.learning_rate / (dq @ dq)) * np.outer(dP - self.J @ dq, dq)


class LeastSquaresJacobian(_Learned):
    """The Jacobian that best explains the last `window` moves, in least squares:

        J = J0 + (dP - J0 dQ) dQ^+

    dQ (6G, W) and dP (3P, W) the window's moves side by side, J0 `start`'s Jacobian at the
    sensed state. When the moves span every twist direction this is dP dQ^+, the plain fit;
    in directions they do not span (a window of fewer than 6G moves, or moves all alike) J
    keeps J0 instead of the fit's zeros, so a rank-deficient window stays finite and sane. The
    pseudo-inverse drops singular values below `rcond` times the largest. Until `window`
    moves have been seen, J is J0; moves shorter than `least` are skipped.

    >>> model = LeastSquaresJacobian(np.zeros((3, 6)), window=1)
    >>> here = np.zeros((1, 3))
    >>> model.observe(here, np.eye(4)[None], [[0.01, 0, 0, 0, 0, 0]], [[0.005, 0, 0]])
    >>> np.round(model.jacobian(here, np.eye(4)[None])[0, :2], 6).tolist()  # x fitted, y kept
    [0.5, 0.0]
    """

    def __init__(self, start, window=20, rcond=1e-3, least=1e-4):
        super().__init__(start, least)
        self.window = _checks.count(window, "window")
        self.rcond = _checks.positive(rcond, "rcond")
        if self.rcond >= 1:
            raise ValueError(f"rcond must be below 1 (a share of the largest), got {rcond}")
        self.forget()

    def forget(self):
        self.moves = []  # (dq, dP) of the last `window` moves

    def jacobian(self, points, gripper_poses):
        J0 = self.start_jacobian(points, gripper_poses)
        if len(self.moves) < self.window:
            return J0
        dQ = np.stack([dq for dq, _ in self.moves], axis=1)
        dP = np.stack([dp for _, dp in self.moves], axis=1)
        return J0 + (dP - J0 @ dQ) @ np.linalg.pinv(dQ, rcond=self.rcond)

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        move = self._move(points_before, gripper_poses_before, twists, points_after)
        if move is not None:
            self.moves = [*self.moves, move][-self.window :]


TINY_MOVE = 1e-9  # metres (or radians): a move this small is rounding, not motion


class PredictionRecorder(JacobianModel):
    """Drives with `driver`'s Jacobian and, after each move, records how well each model of
    `models` predicted it before telling them of it: the relative error |J dq - dP| / |dP|,
    1 for a model that predicts no motion (`errors`, one list per model). Put the driver
    among `models` to record its own error too. A move of no motion is not scored.

    >>> nothing = LeastSquaresJacobian(np.zeros((3, 6)), window=9)   # its start, zeros, for 9 moves
    >>> recorder = PredictionRecorder(nothing, [nothing, AdaptiveJacobian(np.ones((3, 6)))])
    >>> recorder.observe(np.zeros((1, 3)), np.eye(4)[None], [[0.01, 0, 0, 0, 0, 0]], [[0.01, 0, 0]])
    >>> [round(e[0], 3) for e in recorder.errors]   # no motion predicted; 0.01 on each axis
    [1.0, 1.414]
    """

    def __init__(self, driver, models):
        self.driver = driver
        self.models = list(models)
        self.errors = [[] for _ in self.models]
        # it learns if any model does: a run then refuses a user, whose moves it would misread
        self.learns = any(m.learns for m in [driver, *self.models])

    @property
    def n_grippers(self):
        return self.driver.n_grippers

    @property
    def n_points(self):
        return self.driver.n_points

    @property
    def k(self):
        """The driver's rate."""
        return self.driver.k

    @property
    def grasped(self):
        return self.driver.grasped

    @grasped.setter
    def grasped(self, grasped):
        """A re-grasp: the driver and every model re-grasp."""
        for model in {id(m): m for m in [self.driver, *self.models]}.values():
            model.grasped = grasped

    def jacobian(self, points, gripper_poses):
        return self.driver.jacobian(points, gripper_poses)

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        dq = np.ravel(twists)
        dP = (np.asarray(points_after) - np.asarray(points_before)).ravel()
        moved = np.linalg.norm(dP)
        for model, errors in zip(self.models, self.errors, strict=True):
            if moved > TINY_MOVE:
                predicted = model.jacobian(points_before, gripper_poses_before) @ dq
                errors.append(float(np.linalg.norm(predicted - dP) / moved))
            model.observe(points_before, gripper_poses_before, twists, points_after, rho=rho)
        if all(model is not self.driver for model in self.models):
            self.driver.observe(points_before, gripper_poses_before, twists, points_after, rho=rho)


def _state(points, gripper_poses, n_points, n_grippers):
    points = _checks.points(points)
    if len(points) != n_points:
        raise ValueError(f"points must have {n_points} rows to match D, got {len(points)}")
    return points, _checks.poses(gripper_poses, n_grippers)
