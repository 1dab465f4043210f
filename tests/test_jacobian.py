import numpy as np
import pytest
from helpers import chain, grid, random_pose
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig
from dimrig import reference

seeds = st.integers(0, 2**32 - 1)


@settings(max_examples=60, deadline=None)
@given(seeds, st.floats(1e-5, 1e-3))
def test_k0_point_lever_is_the_exact_rigid_body_jacobian(seed, size):
    """J @ twist is the first-order motion of points rigidly attached to the gripper."""
    rng = np.random.default_rng(seed)
    pose = random_pose(rng)
    local = rng.normal(size=(6, 3)) * 0.5
    points = local @ pose[:3, :3].T + pose[:3, 3]
    twist = rng.normal(size=6)
    twist *= size / np.linalg.norm(twist)
    moved_pose = dimrig.apply_twist(pose, twist)
    moved = local @ moved_pose[:3, :3].T + moved_pose[:3, 3]
    J = dimrig.jacobian(points, pose[None], [[0]], np.zeros((6, 6)), 0.0, lever="point")
    predicted = (J @ twist).reshape(-1, 3)
    actual = moved - points
    scale = 1.0 + np.abs(local).max()
    # First order exact: what is left is second order in the twist; a flipped sign or a
    # transposed block leaves an error of first order, |twist| itself.
    assert np.abs(predicted - actual).max() <= 2 * scale**2 * size**2
    assert np.abs(actual).max() > 1e-3 * size


def test_each_block_is_the_rigidity_times_the_point_jacobian():
    rng = np.random.default_rng(1)
    rest = grid(4, 0.3)
    D = dimrig.geodesic_distances(rest)
    points = rest + rng.normal(scale=0.01, size=rest.shape)
    poses = np.stack([random_pose(rng), random_pose(rng)])
    grasped = [np.array([0, 1]), np.array([15])]
    k = 3.0
    for lever in ("point", "grasp"):
        J = dimrig.jacobian(points, poses, grasped, D, k, lever=lever)
        w = dimrig.rigidity(D, grasped, k)
        for i in range(len(points)):
            for g, indices in enumerate(grasped):
                c = indices[np.argmin(D[i, indices])]
                lever_point = points[i] if lever == "point" else points[c]
                block = J[3 * i : 3 * i + 3, 6 * g : 6 * g + 6]
                expected = w[i, g] * dimrig.point_jacobian(poses[g], lever_point)
                np.testing.assert_allclose(block, expected, atol=1e-12)


def test_rotation_switch_and_scale_act_on_the_rotation_columns_only():
    rng = np.random.default_rng(2)
    points = chain(5)
    D = dimrig.geodesic_distances(points)
    pose = random_pose(rng)[None]
    J = dimrig.jacobian(points, pose, [[0]], D, 2.0, lever="point")
    scaled = dimrig.jacobian(points, pose, [[0]], D, 2.0, lever="point", rotation_scale=50)
    off = dimrig.jacobian(points, pose, [[0]], D, 2.0, lever="point", rotation=False)
    np.testing.assert_allclose(scaled[:, :3], J[:, :3])
    np.testing.assert_allclose(scaled[:, 3:], 50 * J[:, 3:])
    np.testing.assert_allclose(off[:, :3], J[:, :3])
    assert not off[:, 3:].any() and np.abs(J[:, 3:]).max() > 0.1


def test_grasp_lever_uses_the_nearest_grasped_point():
    points = chain(4)
    D = dimrig.geodesic_distances(points)
    pose = np.eye(4)
    spin = np.array([0, 0, 0, 0, 0, 1.0])
    grasp = dimrig.jacobian(points, pose[None], [[0]], D, 0.0, lever="grasp")
    # The only grasped point sits at the gripper's origin: no lever arm, no rotation.
    assert np.allclose(grasp @ spin, 0)
    point = dimrig.jacobian(points, pose[None], [[0]], D, 0.0, lever="point")
    np.testing.assert_allclose((point @ spin).reshape(-1, 3)[:, 1], points[:, 0])


def test_grasped_points_are_fully_rigid_and_rigidity_falls_with_distance():
    rest = chain(30, 1.0)
    D = dimrig.geodesic_distances(rest)
    w = dimrig.rigidity(D, [[0, 1], [29]], k=4.0)
    assert w[0, 0] == w[1, 0] == w[29, 1] == 1.0
    assert np.all(np.diff(w[1:, 0]) < 0)  # farther from the held end: less rigid
    assert np.all(np.diff(w[:, 1]) > 0)
    np.testing.assert_allclose(w[10, 0], np.exp(-4.0 * D[10, 1]))
    assert np.all((w > 0) & (w <= 1))
    np.testing.assert_array_equal(dimrig.rigidity(D, [[3]], k=0.0), 1.0)


def test_geodesic_distances_follow_the_edges():
    # A rope folded back on itself: its ends are close in space, far along the rope.
    rest = np.array([[0, 0, 0], [1, 0, 0], [1, 0.1, 0], [0, 0.1, 0]], float)
    edges = np.array([[0, 1], [1, 2], [2, 3]])
    D = dimrig.geodesic_distances(rest, edges)
    assert D[0, 3] == pytest.approx(2.1)
    assert dimrig.geodesic_distances(rest)[0, 3] == pytest.approx(0.1)
    np.testing.assert_allclose(D, D.T)


def test_an_edge_listed_twice_counts_once():
    rest = chain(3, 2.0)
    once = dimrig.geodesic_distances(rest, [[0, 1], [1, 2]])
    twice = dimrig.geodesic_distances(rest, [[0, 1], [1, 0], [0, 1], [1, 2]])
    np.testing.assert_allclose(twice, once)
    assert once[0, 2] == pytest.approx(2.0)


def test_geodesic_distances_of_a_straight_chain_are_euclidean():
    rest = chain(10)
    edges = np.c_[np.arange(9), np.arange(1, 10)]
    np.testing.assert_allclose(
        dimrig.geodesic_distances(rest, edges), dimrig.geodesic_distances(rest), atol=1e-12
    )


@settings(max_examples=25, deadline=None)
@given(seeds, st.sampled_from(["grasp", "point"]), st.booleans(), st.floats(0.0, 60.0))
def test_fast_jacobian_agrees_with_the_literal_transcription(seed, lever, rotation, scale):
    rng = np.random.default_rng(seed)
    rest = grid(5, 0.5)
    D = dimrig.geodesic_distances(rest)
    points = rest + rng.normal(scale=0.05, size=rest.shape)
    poses = np.stack([random_pose(rng), random_pose(rng)])
    grasped = [rng.choice(25, size=3, replace=False), rng.choice(25, size=1)]
    k = rng.uniform(0, 20)
    fast = dimrig.jacobian(
        points, poses, grasped, D, k, rotation=rotation, rotation_scale=scale, lever=lever
    )
    literal = reference.jacobian(points, poses, grasped, D, k, rotation, scale, lever)
    np.testing.assert_allclose(fast, literal, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_point_jacobian_predicts_the_motion_of_a_point_on_the_gripper(seed):
    rng = np.random.default_rng(seed)
    pose = random_pose(rng)
    point = pose[:3, 3] + rng.normal(size=3)
    local = np.linalg.solve(pose[:3, :3], point - pose[:3, 3])
    twist = rng.normal(size=6) * 1e-5
    moved = dimrig.apply_twist(pose, twist)
    actual = moved[:3, :3] @ local + moved[:3, 3] - point
    predicted = dimrig.point_jacobian(pose, point) @ twist
    np.testing.assert_allclose(predicted, actual, rtol=0, atol=1e-8)  # first order: ~1e-5
