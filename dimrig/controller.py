"""The controller: one pass of the body of Algorithm 3 (lines 7-18)."""

import numpy as np

from . import _checks
from .avoidance import PUSHES, avoid_obstacle_unchecked
from .interfaces import Controlling, JacobianModel
from .jacobian import geodesic_distances
from .models import DiminishingRigidity
from .solve import apply_pseudo_inverse, clamp_step_unchecked
from .stretching import StretchLimits


class Controller(Controlling):
    """Algorithm 3's body: the gripper twists that move the points along `desired`.

    D is the (P, P) matrix of natural-state geodesic distances, `grasped` one index array per
    gripper. k is the rigidity rate (Eq. 4, per metre) of the paper's Jacobian; `model`, a
    Jacobian model (`dimrig.models`, `dimrig.tuning`: its `jacobian` is J~, and `dimrig.run`
    tells it every move), drives in its place if given (k is then not needed, and unused). lam
    is the stretching tolerance (Algorithm 1, metres), beta the avoidance rate (Eq. 12, per
    metre), alpha the largest step (Algorithm 3, line 16). `rotation`, `rotation_scale` and
    `lever` are passed to the Jacobian (Eqs. 5-8). `dofs` names the twist components the
    grippers can move (a planar world's (0, 1, 5)): Eq. 9 is solved over those columns of J
    alone and the other components of the command are zero. `push` is how long Algorithm 2's
    repulsion is: "speed" (the default, scale-free) or "unit" (as printed; see
    `avoid_obstacle`). `correction=False` leaves Algorithm 1 out (Eq. 9 instead of Eq. 10), for
    the comparison of Section V.D. `radian_length` is the length, in metres, that a radian of
    rotation counts as in the step clamp (`clamp_step`): 1 takes the norm over metres and
    radians as printed; the paper's clamp, in its Bullet units of 5 cm, counted a radian as 0.05
    m (`scenes.BULLET_UNIT`).

    >>> from dimrig import geodesic_distances
    >>> rest = np.c_[np.linspace(0, 1, 5), np.zeros(5), np.zeros(5)]
    >>> controller = Controller(geodesic_distances(rest), [[0]], k=1.0, lam=0.01,
    ...                         beta=10.0, alpha=0.01, rotation=False)
    >>> pose = np.eye(4)
    >>> qdot = controller.step(rest, pose[None], desired=np.tile([0, 1.0, 0], (5, 1)))
    >>> np.round(qdot, 6)[0].tolist()         # the whole rope asked to go +y: so does the gripper
    [0.0, 0.01, 0.0, 0.0, 0.0, 0.0]
    """

    def __init__(
        self,
        D,
        grasped,
        *,
        k=None,
        lam,
        beta,
        alpha,
        rotation=True,
        rotation_scale=1.0,
        lever="grasp",
        dofs=None,
        correction=True,
        push="speed",
        radian_length=1.0,
        model=None,
    ):
        self.D = _checks.distance_matrix(D)
        self.stretch_limits = StretchLimits(self.D, lam)
        self.lam = self.stretch_limits.lam
        self.beta = _checks.nonnegative(beta, "beta")
        self.alpha = _checks.positive(alpha, "alpha")
        self.rotation = _checks.flag(rotation, "rotation")
        self.rotation_scale = _checks.nonnegative(rotation_scale, "rotation_scale")
        self.lever = _checks.lever(lever)
        self.dofs = _checks.dofs(dofs)
        self.correction = _checks.flag(correction, "correction")
        self.push = _checks.choice(push, "push", PUSHES)
        self.radian_length = _checks.positive(radian_length, "radian_length")
        # Without rotation the rotation columns of J are zero: leave them out of the solve
        # (and of the avoidance) instead of asking the damped fallback to find that out.
        self.moving = self.dofs if self.rotation else self.dofs[self.dofs < 3]
        if len(self.moving) == 0:
            raise ValueError(f"dofs {self.dofs.tolist()} with rotation=False leave nothing to move")
        self._clamp_weights = (
            None if self.radian_length == 1.0 else np.where(self.moving < 3, 1.0, radian_length)
        )
        self._grasped = _checks.grasp_sets(grasped, len(self.D))
        if model is not None:
            if k is not None:
                _checks.nonnegative(k, "k")  # unused beside a model, but not wrong
            if self.rotation_scale != 1.0 or self.lever != "grasp":
                raise ValueError(
                    "rotation_scale and lever shape the paper's Jacobian, built from k; a model "
                    "has its own (models.DiminishingRigidity takes them)"
                )
            if isinstance(model, DiminishingRigidity):
                self.rotation_scale, self.lever = model.rotation_scale, model.lever
            self.model = model
            return
        if k is None or isinstance(k, (str, JacobianModel)):
            raise ValueError(
                f"k must be a number (per metre), got {k!r}: a model that chooses k is the "
                "Controller's `model` (the experiments' model='fit', 'ucb1', 'kalman')"
            )
        self.model = DiminishingRigidity(
            self.D,
            self._grasped,
            k,
            rotation=self.rotation,
            rotation_scale=self.rotation_scale,
            lever=self.lever,
        )

    @classmethod
    def for_world(cls, world, params=None, user_grippers=0, **options):
        """A Controller for what a world tells the controller: D from its natural shape
        (along its edges, if it has any), its grasp, and the twist components its grippers
        can move. In a collaborative task the first `user_grippers` belong to the user and
        the controller moves the rest. `params` (a `params.ControllerParams`, such as the
        preset `params.ROPE_WINDING`) gives the constructor's keywords; `options` give them
        too, or override them (k, lam, beta, alpha, ...)."""
        D = geodesic_distances(world.rest_points, world.edges)
        keywords = ({} if params is None else params.options()) | options
        return cls(D, world.grasped[user_grippers:], dofs=world.dofs, **keywords)

    @property
    def grasped(self):
        """One index array per gripper; setting it (a re-grasp) re-grasps the model too."""
        return self._grasped

    @grasped.setter
    def grasped(self, grasped):
        grasped = _checks.grasp_sets(grasped, len(self.D))
        self.model.grasped = grasped  # first: a model that cannot re-grasp leaves both as they were
        self._grasped = grasped

    @property
    def model(self):
        """The Jacobian model: the paper's (`models.DiminishingRigidity`) when k is a number."""
        return self._model

    @model.setter
    def model(self, model):
        if not isinstance(model, JacobianModel):
            raise ValueError(
                f"model must be a Jacobian model (dimrig.interfaces.JacobianModel: jacobian, "
                f"observe, n_points, n_grippers, grasped, k, learns), got {type(model).__name__}"
            )
        if model.n_grippers != self.n_grippers or model.n_points != len(self.D):
            raise ValueError(
                f"model must be for {len(self.D)} points and {self.n_grippers} grippers, got "
                f"one for {model.n_points} and {model.n_grippers}"
            )
        if isinstance(model, DiminishingRigidity) and model.D.shape != self.D.shape:
            raise ValueError("model must have the controller's D (its J is trusted)")
        grasp = _grasp_of(model)
        if grasp is not None and not all(map(np.array_equal, grasp, self._grasped)):
            raise ValueError(f"model must hold the controller's grasp, got {_listed(grasp)}")
        self._model = model
        # The paper's model is ours, checked at construction: asked unchecked, every step.
        self._trusted = isinstance(model, DiminishingRigidity)

    @property
    def k(self):
        """The rigidity rate of Eq. 4 (NaN for a model without one); setting it recomputes the
        rigidity."""
        return float(self._model.k)

    @k.setter
    def k(self, k):
        if not isinstance(self._model, DiminishingRigidity):
            raise ValueError(f"k: the controller's model, {type(self._model).__name__}, has none")
        self._model.k = k

    @property
    def n_grippers(self):
        return len(self._grasped)

    def jacobian(self, points, gripper_poses):
        """J~(q), the controller's model's Jacobian (Eqs. 5-8 for the paper's): (3P, 6G)."""
        points, gripper_poses = self.check_state(points, gripper_poses)
        return self.jacobian_unchecked(points, gripper_poses)

    def step(self, points, gripper_poses, desired, closest=None):
        """One pass of Algorithm 3, lines 7-18: the (G, 6) twists to apply this iteration.

        Line 7, the Jacobian J~ (Eqs. 5-8); lines 8-9, the stretching correction Pdot_s
        (Algorithm 1); line 10, qdot = J~+ (Pdot + Pdot_s) (Eq. 10); lines 11-15, for each
        gripper with an obstacle, the blend of Eq. 13 with `closest[g]` =
        (p_gripper, p_obstacle) from the world's collision detector (None: no obstacle);
        lines 16-18, the step clamp to alpha. The result is what MoveToConfiguration adds
        to q_t (not subtracts: see `apply_twist`).
        """
        points, gripper_poses = self.check_state(points, gripper_poses)
        desired = _checks.finite_array(desired, "desired", points.shape)
        closest = self._check_closest(closest)

        J = self.jacobian_unchecked(points, gripper_poses)
        correction = self.stretch_limits.correction(points) if self.correction else 0.0
        if len(self.moving) < 6:
            J = J[:, (6 * np.arange(self.n_grippers)[:, None] + self.moving).ravel()]
        solved = apply_pseudo_inverse(J, (desired + correction).ravel())
        qdot = solved.reshape(self.n_grippers, len(self.moving))

        for g, pair in enumerate(closest):
            if pair is not None:
                p_gripper, p_obstacle = pair
                qdot[g] = avoid_obstacle_unchecked(
                    qdot[g],
                    gripper_poses[g],
                    p_gripper,
                    p_obstacle,
                    self.beta,
                    self.moving,
                    self.push,
                )

        twists = np.zeros((self.n_grippers, 6))
        twists[:, self.moving] = clamp_step_unchecked(qdot, self.alpha, self._clamp_weights)
        return twists

    def jacobian_unchecked(self, points, gripper_poses):
        """`jacobian` for points and poses already checked (the arm's controller, per step)."""
        if self._trusted:
            return self._model.jacobian_unchecked(points, gripper_poses)
        shape = (3 * len(points), 6 * self.n_grippers)
        return _checks.finite_array(self._model.jacobian(points, gripper_poses), "model's J", shape)

    def check_state(self, points, gripper_poses):
        """`points` and `gripper_poses` checked against this controller's D and grasp."""
        points = _checks.points(points)
        if len(points) != len(self.D):
            raise ValueError(f"points must have {len(self.D)} rows to match D, got {len(points)}")
        return points, _checks.poses(gripper_poses, self.n_grippers)

    def _check_closest(self, closest):
        if closest is None:
            return [None] * self.n_grippers
        closest = list(closest)
        if len(closest) != self.n_grippers:
            raise ValueError(
                f"closest must have one entry per gripper ({self.n_grippers}), got {len(closest)}"
            )
        checked = []
        for g, pair in enumerate(closest):
            if pair is None:
                checked.append(None)
                continue
            pair = _checks.finite_array(pair, f"closest[{g}]", (2, 3))
            checked.append((pair[0], pair[1]))
        return checked


def _grasp_of(model):
    """A model's grasp, or None for one that knows none (a learned J started from a matrix,
    whose `grasped` raises ValueError, as `interfaces.JacobianModel` allows)."""
    try:
        return model.grasped
    except ValueError:
        return None


def _listed(grasp):
    return [np.asarray(held).tolist() for held in grasp]
