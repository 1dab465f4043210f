import numpy as np
from helpers import chain, grid, random_pose
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig
from dimrig import reference
from dimrig.params import ControllerParams
from dimrig.worlds import RigidWorld

seeds = st.integers(0, 2**32 - 1)


def _cloth_scene(rng, n=5):
    rest = grid(n, 0.4)
    D = dimrig.geodesic_distances(rest)
    points = rest * rng.uniform(0.9, 1.2) + rng.normal(scale=0.02, size=rest.shape)
    # three grasped points per gripper, not on one line: J has full column rank
    corners = [np.array([0, 1, n]), np.array([n * n - 1, n * n - 2, n * n - 1 - n])]
    poses = np.stack([dimrig.pose_from(rng.normal(size=3), points[c].mean(0)) for c in corners])
    desired = rng.normal(scale=0.05, size=rest.shape)
    closest = [(poses[0][:3, 3], poses[0][:3, 3] + rng.normal(scale=0.05, size=3)), None]
    return D, corners, points, poses, desired, closest


@settings(max_examples=25, deadline=None)
@given(
    seeds, st.sampled_from(["grasp", "point"]), st.booleans(), st.sampled_from(["speed", "unit"])
)
def test_fast_step_agrees_with_the_literal_algorithm_3(seed, lever, rotation, push):
    rng = np.random.default_rng(seed)
    D, grasped, points, poses, desired, closest = _cloth_scene(rng)
    params = dict(k=rng.uniform(0, 10), lam=0.005, beta=rng.uniform(0, 100), alpha=0.2)
    controller = dimrig.Controller(
        D,
        grasped,
        ControllerParams(**params, rotation=rotation, lever=lever, rotation_scale=2.0, push=push),
    )
    fast = controller.step(points, poses, desired, closest)
    literal = reference.controller_step(
        points,
        poses,
        desired,
        D,
        grasped,
        **params,
        closest=closest,
        rotation=rotation,
        rotation_scale=2.0,
        lever=lever,
        push=push,
    )
    np.testing.assert_allclose(fast, literal, atol=1e-9)


def test_a_rigid_object_is_moved_exactly_by_one_step():
    """With the exact Jacobian (k = 0, lever="point") the step recovers the twist that
    produces the desired displacement."""
    rng = np.random.default_rng(5)
    world = RigidWorld(rng.normal(size=(8, 3)) * 0.3, random_pose(rng))
    D = dimrig.geodesic_distances(world.rest_points)
    controller = dimrig.Controller(
        D, world.grasped, ControllerParams(k=0.0, lam=1.0, beta=0.0, alpha=1.0, lever="point")
    )
    twist = rng.normal(size=6) * 1e-3
    start = world.sense_points()
    target_pose = dimrig.apply_twist(world.pose, twist)
    target = world.held @ target_pose[:3, :3].T + target_pose[:3, 3]
    qdot = controller.step(start, world.gripper_poses(), target - start)
    np.testing.assert_allclose(qdot[0], twist, atol=1e-5)


def test_a_huge_k_gives_a_finite_clamped_command():
    rng = np.random.default_rng(6)
    D, _, points, poses, desired, closest = _cloth_scene(rng)
    controller = dimrig.Controller(
        D, [np.array([0])], ControllerParams(k=1e6, lam=0.005, beta=10.0, alpha=0.01)
    )  # one grasped point, w = 0 elsewhere: rank 3
    qdot = controller.step(points, poses[:1], desired, closest[:1])
    assert np.all(np.isfinite(qdot))
    assert np.linalg.norm(qdot) <= 0.01 + 1e-15


def test_the_step_is_clamped():
    rng = np.random.default_rng(7)
    D, grasped, points, poses, desired, closest = _cloth_scene(rng)
    controller = dimrig.Controller(
        D, grasped, ControllerParams(k=5.0, lam=0.005, beta=10.0, alpha=0.003)
    )
    qdot = controller.step(points, poses, 100 * desired, closest)
    assert np.linalg.norm(qdot) <= 0.003 + 1e-15
    assert np.linalg.norm(qdot) > 0.0029


def test_planar_dofs_solve_over_those_columns_only():
    rest = chain(10, 1.0)
    D = dimrig.geodesic_distances(rest)
    pose = dimrig.pose_from([0, 0, 0.1], rest[0])[None]
    desired = np.tile([0.0, 0.02, 0.01], (10, 1))  # the z part cannot be reached
    planar = dimrig.Controller(
        D,
        [[0]],
        ControllerParams(k=2.0, lam=0.01, beta=0.0, alpha=1.0, lever="point"),
        dofs=(0, 1, 5),
    )
    qdot = planar.step(rest, pose, desired)
    assert qdot[0, [2, 3, 4]].tolist() == [0, 0, 0]
    J = planar.jacobian(rest, pose)[:, [0, 1, 5]]
    np.testing.assert_allclose(qdot[0, [0, 1, 5]], np.linalg.pinv(J) @ desired.ravel())
    literal = reference.controller_step(
        rest,
        pose,
        desired,
        D,
        [[0]],
        2.0,
        0.01,
        0.0,
        1.0,
        lever="point",
        dofs=(0, 1, 5),
        push="speed",
    )
    np.testing.assert_allclose(qdot, literal, atol=1e-12)


def test_without_rotation_the_command_only_translates():
    rng = np.random.default_rng(8)
    D, grasped, points, poses, desired, closest = _cloth_scene(rng)
    controller = dimrig.Controller(
        D, grasped, ControllerParams(k=5.0, lam=0.005, beta=10.0, alpha=1.0, rotation=False)
    )
    qdot = controller.step(points, poses, desired, closest)
    assert not qdot[:, 3:].any() and np.abs(qdot[:, :3]).max() > 0


def test_a_regrasp_recomputes_the_rigidity():
    D = dimrig.geodesic_distances(chain(5))
    controller = dimrig.Controller(D, [[0]], ControllerParams(k=3.0, lam=0.01, beta=1.0, alpha=0.1))
    controller.grasped = [[4]]
    np.testing.assert_allclose(controller.model.weights, dimrig.rigidity(D, [[4]], 3.0))
    assert controller.model.weights[4, 0] == 1.0


def test_a_controller_for_a_world_takes_its_shape_grasp_and_dofs():
    from dimrig.worlds import PlanarRope

    world = PlanarRope(n=10, length=0.5, grasp=[0, 9])
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=3.0, lam=0.01, beta=1.0, alpha=0.1)
    )
    np.testing.assert_allclose(
        controller.D, dimrig.geodesic_distances(world.rest_points, world.edges)
    )
    assert [g.tolist() for g in controller.grasped] == [[0], [9]]
    assert controller.dofs.tolist() == [0, 1, 5]
