import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import dimrig
from dimrig.kinematics import (
    quaternion_from_rotation,
    rotation_from_quaternion,
    rotation_from_vector,
)

vectors = st.lists(st.floats(-3, 3), min_size=3, max_size=3).map(np.array)


@given(vectors)
def test_rotation_from_vector_matches_scipy(w):
    expected = Rotation.from_rotvec(w).as_matrix()
    np.testing.assert_allclose(rotation_from_vector(w), expected, atol=1e-12)


def test_translation_is_in_the_world_frame_and_rotation_in_the_gripper_frame():
    # A gripper turned a quarter about world z: its own x axis is world +y.
    pose = dimrig.pose_from([0, 0, np.pi / 2], [1.0, 2.0, 3.0])
    moved = dimrig.apply_twist(pose, [0.1, 0, 0, 0.3, 0, 0])
    np.testing.assert_allclose(moved[:3, 3], [1.1, 2.0, 3.0])
    # A rotation about the gripper's own x is a rotation about world +y.
    expected = rotation_from_vector([0, 0.3, 0]) @ pose[:3, :3]
    np.testing.assert_allclose(moved[:3, :3], expected, atol=1e-12)


@settings(max_examples=50)
@given(vectors, vectors, st.lists(st.floats(-1, 1), min_size=6, max_size=6))
def test_apply_twist_keeps_a_rotation(rotation, translation, twist):
    moved = dimrig.apply_twist(dimrig.pose_from(rotation, translation), twist)
    R = moved[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-10)
    assert np.linalg.det(R) > 0
    np.testing.assert_array_equal(moved[3], [0, 0, 0, 1])


def test_zero_twist_leaves_the_pose():
    pose = dimrig.pose_from([0.2, -0.4, 1.0], [1, 2, 3])
    np.testing.assert_allclose(dimrig.apply_twist(pose, np.zeros(6)), pose)


def test_quaternions_agree_with_scipy_in_either_order_and_round_trip():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(4)
    turns = [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    turns += [np.eye(3)] + list(Rotation.random(100, random_state=rng).as_matrix())
    for R in turns:
        q = np.array(quaternion_from_rotation(R))
        expected = Rotation.from_matrix(R).as_quat()
        # q and -q are one rotation: compare up to that sign
        np.testing.assert_allclose(q * np.sign(q @ expected), expected, atol=1e-12)
        np.testing.assert_allclose(quaternion_from_rotation(R, scalar_first=True), np.roll(q, 1))
        np.testing.assert_allclose(rotation_from_quaternion(q), R, atol=1e-12)
        np.testing.assert_allclose(
            rotation_from_quaternion(np.roll(q, 1), scalar_first=True), R, atol=1e-12
        )
    stack = Rotation.random(5, random_state=rng)
    np.testing.assert_allclose(
        rotation_from_quaternion(stack.as_quat()), stack.as_matrix(), atol=1e-12
    )
