"""The controller: one pass of the body of Algorithm 3 (lines 7-18)."""

import numpy as np

from . import _checks
from .avoidance import avoid_obstacle_unchecked
from .interfaces import JOINTS, Controlling, JacobianModel
from .jacobian import geodesic_distances
from .models import DiminishingRigidity
from .params import ControllerParams
from .solve import apply_pseudo_inverse, clamp_step_unchecked
from .stretching import StretchLimits


class Controller(Controlling):
    """Algorithm 3's body: the gripper twists that move the points along `desired`.

    D is the (P, P) matrix of natural-state geodesic distances, `grasped` one index array per
    gripper, `params` the controller's parameters (`params.ControllerParams`, which says what
    each is; `params.ROPE_WINDING` and the other presets are the paper's experiments'). The
    Jacobian is the paper's at rate params.k (Eqs. 5-8), unless `model` is given: a Jacobian
    model (`dimrig.models`, `dimrig.tuning`: its `jacobian` is J~, and `dimrig.run` tells it
    every move) that drives in its place. `dofs` names the twist components the grippers can
    move (a planar world's (0, 1, 5)): Eq. 9 is solved over those columns of J alone and the
    other components of the command are zero.

    >>> from dimrig import geodesic_distances
    >>> from dimrig.params import ControllerParams
    >>> rest = np.c_[np.linspace(0, 1, 5), np.zeros(5), np.zeros(5)]
    >>> params = ControllerParams(k=1.0, lam=0.01, beta=10.0, alpha=0.01, rotation=False)
    >>> controller = Controller(geodesic_distances(rest), [[0]], params)
    >>> pose = np.eye(4)
    >>> qdot = controller.step(rest, pose[None], desired=np.tile([0, 1.0, 0], (5, 1)))
    >>> np.round(qdot, 6)[0].tolist()         # the whole rope asked to go +y: so does the gripper
    [0.0, 0.01, 0.0, 0.0, 0.0, 0.0]
    """

    def __init__(self, D, grasped, params, *, model=None, dofs=None):
        if not isinstance(params, ControllerParams):
            raise ValueError(
                f"params must be ControllerParams (dimrig.params; a preset such as "
                f"ROPE_WINDING), got {type(params).__name__}"
            )
        self.params = params
        self.D = _checks.distance_matrix(D)
        self.stretch_limits = StretchLimits(self.D, params.lam)
        self.dofs = _checks.dofs(dofs)
        # Without rotation the rotation columns of J are zero: leave them out of the solve
        # (and of the avoidance) instead of asking the damped fallback to find that out.
        self.moving = self.dofs if params.rotation else self.dofs[self.dofs < 3]
        if len(self.moving) == 0:
            raise ValueError(f"dofs {self.dofs.tolist()} with rotation=False leave nothing to move")
        self._clamp_weights = (
            None
            if params.radian_length == 1.0
            else np.where(self.moving < 3, 1.0, params.radian_length)
        )
        self._grasped = _checks.grasp_sets(grasped, len(self.D))
        if model is not None:
            if params.rotation_scale != 1.0 or params.lever != "grasp":
                raise ValueError(
                    "rotation_scale and lever shape the paper's Jacobian, built from k; a model "
                    "has its own (models.DiminishingRigidity takes them)"
                )
            self.model = model
            return
        self.model = DiminishingRigidity(
            self.D,
            self._grasped,
            params.k,
            rotation=params.rotation,
            rotation_scale=params.rotation_scale,
            lever=params.lever,
        )

    @classmethod
    def for_world(cls, world, params, user_grippers=0):
        """A Controller for what a world tells the controller: D from its natural shape
        (along its edges, if it has any), its grasp, and the twist components its grippers
        can move, with the parameters `params` (`params.ControllerParams`, such as the preset
        `params.ROPE_WINDING`). In a collaborative task the first `user_grippers` belong to
        the user and the controller moves the rest. A world moved by joint steps (`JOINTS`, an
        arm) gets a controller of its gripper's whole twist, for `arm.ArmController` to map
        onto the joints."""
        D = geodesic_distances(world.rest_points, world.edges)
        dofs = None if tuple(world.dofs) == JOINTS else world.dofs
        return cls(D, world.grasped[user_grippers:], params, dofs=dofs)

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
        correction = self.stretch_limits.correction(points) if self.params.correction else 0.0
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
                    self.params.beta,
                    self.moving,
                    self.params.push,
                )

        twists = np.zeros((self.n_grippers, 6))
        twists[:, self.moving] = clamp_step_unchecked(qdot, self.params.alpha, self._clamp_weights)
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
