import numpy as np
from helpers import random_pose
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig

seeds = st.integers(0, 2**32 - 1)


def _scene(rng):
    pose = random_pose(rng)
    p_gripper = pose[:3, 3] + rng.normal(scale=0.05, size=3)
    direction = rng.normal(size=3)
    p_obstacle = p_gripper + 0.01 * direction / np.linalg.norm(direction)
    return pose, p_gripper, p_obstacle


@settings(max_examples=60, deadline=None)
@given(seeds)
def test_near_contact_the_command_does_not_move_the_closest_point_toward_the_obstacle(seed):
    rng = np.random.default_rng(seed)
    pose, p_gripper, p_obstacle = _scene(rng)
    away = (p_gripper - p_obstacle) / np.linalg.norm(p_gripper - p_obstacle)
    qdot = rng.normal(size=6)
    qdot[:3] -= 5 * away  # the task pushes the gripper into the obstacle
    blended = dimrig.avoid_obstacle(qdot, pose, p_gripper, p_obstacle, beta=1e-3)  # gamma ~ 1
    J_p = dimrig.point_jacobian(pose, p_gripper)
    velocity = J_p @ blended
    # away from the obstacle, as fast as the task would have moved the point
    np.testing.assert_allclose(velocity, np.linalg.norm(J_p @ qdot) * away, atol=1e-3)
    # and the gripper really moves away: its closest point after a small step, as clamped
    step = dimrig.clamp_step(blended, 1e-3)
    moved = dimrig.apply_twist(pose, step)
    local = np.linalg.solve(pose[:3, :3], p_gripper - pose[:3, 3])
    after = moved[:3, :3] @ local + moved[:3, 3]
    assert np.linalg.norm(after - p_obstacle) > np.linalg.norm(p_gripper - p_obstacle)


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_in_contact_the_task_keeps_only_motion_that_leaves_the_point_still(seed):
    rng = np.random.default_rng(seed)
    pose, p_gripper, _ = _scene(rng)
    qdot = rng.normal(size=6)
    blended = dimrig.avoid_obstacle(qdot, pose, p_gripper, p_gripper, beta=10.0)  # d = 0
    J_p = dimrig.point_jacobian(pose, p_gripper)
    np.testing.assert_allclose(J_p @ blended, 0, atol=1e-9)
    # what is left is the projection of the task's command onto the null space of J_p
    residual = blended - qdot
    np.testing.assert_allclose(residual, np.linalg.pinv(J_p) @ (J_p @ residual), atol=1e-9)


def test_far_from_obstacles_the_command_is_unchanged_and_blends_linearly():
    rng = np.random.default_rng(3)
    pose, p_gripper, p_obstacle = _scene(rng)
    qdot = rng.normal(size=6)
    far = dimrig.avoid_obstacle(qdot, pose, p_gripper, p_obstacle, beta=1e6)  # gamma ~ 0
    np.testing.assert_allclose(far, qdot)
    d = np.linalg.norm(p_gripper - p_obstacle)
    beta = np.log(2) / d  # gamma = 1/2
    half = dimrig.avoid_obstacle(qdot, pose, p_gripper, p_obstacle, beta)
    full = dimrig.avoid_obstacle(qdot, pose, p_gripper, p_obstacle, 0.0)
    np.testing.assert_allclose(half, 0.5 * full + 0.5 * qdot, atol=1e-12)


def test_avoidance_in_a_planar_subspace_keeps_the_other_components_zero():
    pose = dimrig.pose_from([0, 0, 0.3], [0.1, 0.2, 0])
    qdot = np.array([-1.0, 0.2, 0, 0, 0, 0.5])
    blended = dimrig.avoid_obstacle(
        qdot, pose, [0.1, 0.2, 0], [0.0, 0.2, 0], beta=0.0, dofs=(0, 1, 5)
    )
    assert blended[[2, 3, 4]].tolist() == [0, 0, 0]
    assert blended[0] > 0  # pushed back along +x, away from the obstacle at -x


def test_the_printed_unit_push_is_one_metre_long_whatever_the_task_asks():
    """push="unit" is Algorithm 2 as printed: in contact (gamma = 1) the gripper's closest
    point moves away at 1 m per step, however fast or slow the task's command is; the
    default push scales with the task, so the blend is homogeneous in qdot."""
    rng = np.random.default_rng(4)
    pose, p_gripper, p_obstacle = _scene(rng)
    away = (p_gripper - p_obstacle) / np.linalg.norm(p_gripper - p_obstacle)
    J_p = dimrig.point_jacobian(pose, p_gripper)
    qdot = rng.normal(size=6)
    for size in (1e-3, 1.0, 1e3):
        unit = dimrig.avoid_obstacle(size * qdot, pose, p_gripper, p_obstacle, 0.0, push="unit")
        np.testing.assert_allclose(J_p @ unit, away, atol=1e-9)
        speed = dimrig.avoid_obstacle(size * qdot, pose, p_gripper, p_obstacle, 0.0)
        np.testing.assert_allclose(J_p @ speed, np.linalg.norm(J_p @ (size * qdot)) * away)
    half = np.log(2) / np.linalg.norm(p_gripper - p_obstacle)
    big, small = (
        dimrig.avoid_obstacle(s * qdot, pose, p_gripper, p_obstacle, half, push="unit")
        for s in (1e3, 1e-3)
    )
    assert not np.allclose(big / 1e3, small / 1e-3)  # the printed rule depends on the scale
