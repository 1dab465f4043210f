"""Every public function names the argument it cannot use and says what it expected."""

import numpy as np
import pytest
from helpers import chain

import dimrig
from dimrig.params import ControllerParams
from dimrig.tasks import Coverage
from dimrig.worlds import PlanarRope, open_world

POINTS = chain(4)
D = dimrig.geodesic_distances(POINTS)
POSE = np.eye(4)
POSES = POSE[None]
NAN_POINTS = POINTS.copy()
NAN_POINTS[1, 2] = np.nan
SHEARED = np.eye(4)
SHEARED[0, 1] = 0.5
MIRRORED = np.diag([1.0, 1.0, -1.0, 1.0])
ASYMMETRIC = D.copy()
ASYMMETRIC[0, 1] += 1


def params(**changes):
    return ControllerParams(**(dict(k=1.0, lam=0.01, beta=10.0, alpha=0.01) | changes))


def controller(grasped=None, dofs=None, **changes):
    grasped = [[0]] if grasped is None else grasped
    return dimrig.Controller(D, grasped, params(**changes), dofs=dofs)


CASES = {
    # geodesic distances
    "rest_points wrong shape": (
        lambda: dimrig.geodesic_distances(np.zeros((4, 2))),
        "rest_points must have shape",
    ),
    "rest_points NaN": (
        lambda: dimrig.geodesic_distances(NAN_POINTS),
        "rest_points must be finite",
    ),
    "rest_points empty": (
        lambda: dimrig.geodesic_distances(np.zeros((0, 3))),
        "rest_points must hold at least one point",
    ),
    "edges out of range": (lambda: dimrig.geodesic_distances(POINTS, [[0, 9]]), "edges"),
    "edges not pairs": (lambda: dimrig.geodesic_distances(POINTS, [0, 1]), "edges must be"),
    "edges split the object": (
        lambda: dimrig.geodesic_distances(POINTS, [[0, 1], [2, 3]]),
        "edges must connect",
    ),
    # rigidity
    "k negative": (lambda: dimrig.rigidity(D, [[0]], -1.0), "k must be >= 0"),
    "k inf": (lambda: dimrig.rigidity(D, [[0]], np.inf), "k must be finite"),
    "k nan": (lambda: dimrig.rigidity(D, [[0]], np.nan), "k must be finite"),
    "grasped empty list": (lambda: dimrig.rigidity(D, [], 1.0), "grasped must name at least one"),
    "grasped set empty": (lambda: dimrig.rigidity(D, [[]], 1.0), r"grasped\[0\] is empty"),
    "grasped out of range": (lambda: dimrig.rigidity(D, [[4]], 1.0), r"grasped\[0\] holds indices"),
    "grasped negative": (lambda: dimrig.rigidity(D, [[0], [-1]], 1.0), r"grasped\[1\]"),
    "grasped floats": (lambda: dimrig.rigidity(D, [[0.5]], 1.0), "integer"),
    "grasped flat array": (lambda: dimrig.rigidity(D, np.array([0, 1]), 1.0), "one index array"),
    "D not square": (lambda: dimrig.rigidity(np.zeros((4, 3)), [[0]], 1.0), "D must be"),
    "D asymmetric": (lambda: dimrig.rigidity(ASYMMETRIC, [[0]], 1.0), "D must be symmetric"),
    "D negative": (lambda: dimrig.rigidity(-D, [[0]], 1.0), "D must hold distances >= 0"),
    "D inf": (lambda: dimrig.rigidity(np.full((4, 4), np.inf), [[0]], 1.0), "D must be finite"),
    # jacobian
    "points NaN": (
        lambda: dimrig.jacobian(NAN_POINTS, POSES, [[0]], D, 1.0),
        "points must be finite",
    ),
    "points do not match D": (
        lambda: dimrig.jacobian(POINTS[:3], POSES, [[0]], D, 1.0),
        "D must be",
    ),
    "poses wrong count": (
        lambda: dimrig.jacobian(POINTS, np.stack([POSE, POSE]), [[0]], D, 1.0),
        "gripper_poses must have shape",
    ),
    "pose sheared": (
        lambda: dimrig.jacobian(POINTS, SHEARED[None], [[0]], D, 1.0),
        "not a rotation",
    ),
    "pose mirrored": (
        lambda: dimrig.jacobian(POINTS, MIRRORED[None], [[0]], D, 1.0),
        "not a rotation",
    ),
    "unknown lever": (
        lambda: dimrig.jacobian(POINTS, POSES, [[0]], D, 1.0, lever="tip"),
        "lever must be",
    ),
    "rotation_scale negative": (
        lambda: dimrig.jacobian(POINTS, POSES, [[0]], D, 1.0, rotation_scale=-2),
        "rotation_scale",
    ),
    # stretching
    "lam negative": (lambda: dimrig.stretching_correction(POINTS, D, -0.1), "lam must be >= 0"),
    "lam nan": (lambda: dimrig.stretching_correction(POINTS, D, np.nan), "lam must be finite"),
    "stretch points mismatch": (
        lambda: dimrig.stretching_correction(POINTS[:2], D, 0.1),
        "points must have 4 rows",
    ),
    "strain points mismatch": (lambda: dimrig.strain(POINTS[:2], D), "points must have 4 rows"),
    # point jacobian, avoidance, clamp, twist
    "point wrong shape": (lambda: dimrig.point_jacobian(POSE, [1, 2]), "point must have shape"),
    "pose not 4x4": (lambda: dimrig.point_jacobian(np.eye(3), [1, 2, 3]), "gripper_pose must have"),
    "pose bottom row": (lambda: dimrig.point_jacobian(np.ones((4, 4)), [1, 2, 3]), "last row"),
    "qdot_g wrong shape": (
        lambda: dimrig.avoid_obstacle(np.zeros(5), POSE, [0, 0, 0], [1, 0, 0], 1.0),
        "qdot_g must have shape",
    ),
    "p_obstacle inf": (
        lambda: dimrig.avoid_obstacle(np.zeros(6), POSE, [0, 0, 0], [np.inf, 0, 0], 1.0),
        "p_obstacle",
    ),
    "beta negative": (
        lambda: dimrig.avoid_obstacle(np.zeros(6), POSE, [0, 0, 0], [1, 0, 0], -1.0),
        "beta must be >= 0",
    ),
    "dofs out of range": (
        lambda: dimrig.avoid_obstacle(np.zeros(6), POSE, [0, 0, 0], [1, 0, 0], 1.0, dofs=(0, 6)),
        "dofs",
    ),
    "alpha zero": (lambda: dimrig.clamp_step(np.ones(6), 0.0), "alpha must be > 0"),
    "qdot nan": (lambda: dimrig.clamp_step([np.nan], 1.0), "qdot must be finite"),
    "twist wrong shape": (lambda: dimrig.apply_twist(POSE, np.zeros(3)), "twist must have shape"),
    "twist nan": (lambda: dimrig.apply_twist(POSE, [np.nan] * 6), "twist must be finite"),
    "A not a matrix": (lambda: dimrig.pseudo_inverse(np.zeros(3)), "A must have shape"),
    "A empty": (lambda: dimrig.pseudo_inverse(np.zeros((0, 3))), "A must have at least one"),
    "rotation not a bool": (
        lambda: dimrig.jacobian(POINTS, POSES, [[0]], D, 1.0, rotation="False"),
        "rotation must be True or False",
    ),
    "params rotation": (lambda: params(rotation="no"), "rotation must be True or False"),
    "strain limits mismatch": (
        lambda: dimrig.stretching.StretchLimits(D, 0.1).strain(POINTS[:2]),
        "points must have 4 rows",
    ),
    "A text": (lambda: dimrig.pseudo_inverse("J"), "A must be an array of numbers"),
    # controller
    "params k": (lambda: params(k=-1), "k must be >= 0"),
    "params k text": (lambda: params(k="fit"), "k must be a number"),
    "params lam": (lambda: params(lam=np.inf), "lam must be finite"),
    "params lam negative": (lambda: params(lam=-0.01), "lam must be >= 0"),
    "params beta": (lambda: params(beta=-5), "beta must be >= 0"),
    "params alpha": (lambda: params(alpha=-0.1), "alpha must be > 0"),
    "params alpha zero": (lambda: params(alpha=0.0), "alpha must be > 0"),
    "params alpha nan": (lambda: params(alpha=np.nan), "alpha must be finite"),
    "params lever": (lambda: params(lever="tip"), "lever must be"),
    "params push": (lambda: params(push="far"), 'push must be "speed" or "unit"'),
    "params rotation_scale": (lambda: params(rotation_scale=-2.0), "rotation_scale must be >= 0"),
    "params radian_length": (lambda: params(radian_length=0.0), "radian_length must be > 0"),
    "params correction": (lambda: params(correction=1), "correction must be True or False"),
    "params unknown": (lambda: params().varied(kappa=4.0), "kappa: the controller's parameters"),
    "controller params a dict": (
        lambda: dimrig.Controller(D, [[0]], dict(k=1.0, lam=0.01, beta=10.0, alpha=0.01)),
        "params must be ControllerParams",
    ),
    "avoid push": (
        lambda: dimrig.avoid_obstacle(np.zeros(6), POSE, [0, 0, 0], [1, 0, 0], 1.0, push=1.0),
        "push must be",
    ),
    "controller dofs": (lambda: controller(dofs=(1, 1)), "dofs must hold distinct"),
    "controller dofs empty": (lambda: controller(dofs=()), "dofs must be a non-empty"),
    "controller dofs rotation off": (
        lambda: controller(dofs=(5,), rotation=False),
        "leave nothing to move",
    ),
    "controller grasp": (lambda: controller(grasped=[[7]]), r"grasped\[0\] holds indices"),
    "step points mismatch": (
        lambda: controller().step(POINTS[:3], POSES, POINTS[:3]),
        "points must have 4 rows",
    ),
    "step desired shape": (
        lambda: controller().step(POINTS, POSES, np.zeros((3, 3))),
        "desired must have shape",
    ),
    "step desired nan": (
        lambda: controller().step(POINTS, POSES, NAN_POINTS),
        "desired must be finite",
    ),
    "step poses rotation": (
        lambda: controller().step(POINTS, SHEARED[None], POINTS),
        "not a rotation",
    ),
    "step closest count": (
        lambda: controller().step(POINTS, POSES, POINTS, [None, None]),
        "closest must have one entry per gripper",
    ),
    "step closest shape": (
        lambda: controller().step(POINTS, POSES, POINTS, [([0, 0, 0],)]),
        r"closest\[0\] must have shape",
    ),
    # tasks and the loop
    "targets nan": (lambda: Coverage(NAN_POINTS), "targets must be finite"),
    "covered negative": (lambda: Coverage(POINTS, covered=-1), "covered must be >= 0"),
    "iterations float": (lambda: dimrig.run(None, None, controller(), 2.5), "iterations must be"),
    "iterations zero": (lambda: dimrig.run(None, None, controller(), 0), "iterations must be"),
    "task without the contract": (
        lambda: dimrig.run(None, object(), controller(), 3),
        "task must meet dimrig.interfaces.Task",
    ),
    "noise negative": (
        lambda: dimrig.run(None, None, controller(), 3, noise=-1.0),
        "noise must be >= 0",
    ),
    # a world's options, as every experiment takes them (world_options=)
    "world option unknown": (
        lambda: open_world(PlanarRope, {"stifness": 1.0}),
        r"world_options: stifness not among PlanarRope's keywords \(n, length, .*bending_stiffness",
    ),
    "world option the experiment sets": (
        lambda: open_world(PlanarRope, {"n": 5}, n=10),
        "world_options: n set by the experiment itself",
    ),
    "world options not a dict": (
        lambda: open_world(PlanarRope, [("n", 5)]),
        "world_options must be a dict",
    ),
}


@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_bad_input_raises_a_value_error_that_names_the_argument(case):
    call, message = CASES[case]
    with pytest.raises(ValueError, match=message):
        call()
