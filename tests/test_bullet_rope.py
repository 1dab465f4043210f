import pytest

pytest.importorskip("pybullet", reason="pybullet is not installed (the extra `bullet`)")
import numpy as np
import pybullet
import pytest

import dimrig
from dimrig.kinematics import quaternion_from_rotation
from dimrig.scenes import CYLINDER, CYLINDER_CENTER, CYLINDER_RADIUS
from dimrig.worlds import BulletRope, SimulationError


@pytest.fixture
def rope():
    with BulletRope(cylinder=CYLINDER) as world:
        yield world


def test_the_rope_lies_on_the_table_held_at_its_end(rope):
    points = rope.sense_points()
    assert points.shape == (50, 3)
    np.testing.assert_allclose(points[:, 0], 0.0125 + 0.025 * np.arange(50), atol=1e-3)
    np.testing.assert_allclose(points[:, 2], 0.01, atol=1e-3)  # resting on the table
    np.testing.assert_allclose(rope.gripper_poses()[0][:3, 3], points[0], atol=1e-6)
    assert rope.dofs == (0, 1, 2, 3, 4, 5)
    np.testing.assert_allclose(
        dimrig.geodesic_distances(rope.rest_points, rope.edges)[0, 49], 49 * 0.025
    )


def test_the_grasp_holds_and_rigidity_diminishes(rope):
    start = rope.sense_points()
    for _ in range(10):
        rope.move_grippers([[0.0, 0.005, 0.002, 0, 0, 0]])
    points = rope.sense_points()
    np.testing.assert_allclose(points[0], rope.gripper_poses()[0][:3, 3], atol=2e-3)
    moved = np.linalg.norm(points - start, axis=1)
    assert moved[0] > 0.05
    # Beyond the held capsule's neighbour, which swings out, farther capsules move less, never
    # more (the pull's geometry draws the far half a little along the rope: 17 mm against the
    # held end's 53 mm, measured).
    assert np.all(np.diff(moved[1:]) < 1e-4), moved
    assert moved[10] < 0.6 * moved[0] and moved[-1] < 0.4 * moved[0]


def test_release_lets_go(rope):
    rope.release(0)
    assert rope.grasped[0].size == 0
    for _ in range(5):
        rope.move_grippers([[0.0, 0.0, 0.01, 0, 0, 0]])
    assert rope.sense_points()[0, 2] < 0.02  # the end stays on the table
    rope.grasp(0, [0])
    for _ in range(5):
        rope.move_grippers([[0.0, 0.0, 0.01, 0, 0, 0]])
    assert rope.sense_points()[0, 2] > 0.04  # lifted with the gripper again


def test_closest_points_agree_with_the_geometry(rope):
    p_gripper, p_obstacle = rope.closest(0)  # the table, 5 mm below the gripper's sphere
    np.testing.assert_allclose(p_obstacle[2], 0.0, atol=1e-6)
    assert np.linalg.norm(p_gripper - p_obstacle) == pytest.approx(0.005, abs=1e-4)
    for _ in range(12):
        rope.move_grippers([[0.0, 0.0, 0.01, 0, 0, 0]])  # up, away from the table
    p_gripper, p_obstacle = rope.closest(0)  # now the cylinder, at (0, 0.25), r = 0.15
    (x, y), radius = CYLINDER_CENTER, CYLINDER_RADIUS
    np.testing.assert_allclose(np.hypot(p_obstacle[0] - x, p_obstacle[1] - y), radius, atol=1e-4)
    centre = rope.gripper_poses()[0][:3, 3]
    expected = np.hypot(centre[0] - x, centre[1] - y) - radius - 0.005
    assert np.linalg.norm(p_gripper - p_obstacle) == pytest.approx(expected, abs=1e-4)


def test_the_same_seed_gives_the_same_run():
    runs = []
    for _ in range(2):
        with BulletRope(n=20, length=0.5) as world:
            for _ in range(5):
                world.move_grippers([[0.003, 0.004, 0.001, 0, 0, 0]])
            runs.append(world.sense_points())
    np.testing.assert_array_equal(runs[0], runs[1])


def test_a_blow_up_raises():
    import pybullet

    with BulletRope(n=10, length=0.25) as world:
        # what an unstable integration does: a capsule flung far away
        pybullet.resetBasePositionAndOrientation(
            world.capsules[5], [500.0, 0, 0], [0, 0, 0, 1], physicsClientId=world.client
        )
        with pytest.raises(SimulationError, match="blew up"):
            world.move_grippers([[0.0, 0.0, 0.0, 0, 0, 0]])


def test_the_blow_up_bound_is_scaled_to_the_object():
    import pybullet

    # A 25 cm rope: one capsule flung 1.5 m off is a blow-up (it was not, under the old
    # bound of 100 m); 30 cm off, within three times the rope's size, it is left for the
    # History to record as a tear.
    for offset, blows_up in ((1.5, True), (0.3, False)):
        with BulletRope(n=10, length=0.25) as world:
            where = world.sense_points()[5] + [0.0, offset, 0.0]
            pybullet.resetBasePositionAndOrientation(
                world.capsules[5], where.tolist(), [0, 0, 0, 1], physicsClientId=world.client
            )
            if blows_up:
                with pytest.raises(SimulationError, match="times its natural size"):
                    world._check_sane()
            else:
                world._check_sane()


def test_fifty_worlds_in_a_row_leave_nothing_behind():
    import pybullet

    for _ in range(50):
        with BulletRope(n=10, length=0.25) as world:
            world.move_grippers([[0.0, 0.001, 0.0, 0, 0, 0]])
            client = world.client
        assert not pybullet.isConnected(client)
    probe = pybullet.connect(pybullet.DIRECT)
    assert probe < 5  # client ids are reused: nothing stayed connected
    pybullet.disconnect(probe)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(n=1), "n must be an integer >= 2"),
        (dict(radius=0.02), "radius must be below half a segment"),
        (dict(grasp=[50]), "grasp must hold capsule indices"),
        (dict(cylinder=(0, 0, -1, 0.3)), "cylinder must be"),
        (dict(cylinder=(0, 0, 0.1)), "cylinder must have shape"),
        (dict(dt=-1), "dt must be > 0"),
    ],
)
def test_bad_constructor_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        BulletRope(**kwargs)


def test_a_half_turn_of_the_gripper_is_kept_exactly():
    axis = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    with BulletRope(n=10, length=0.25) as world:
        start = world.gripper_poses()[0]
        world.move_grippers([np.r_[0.0, 0.0, 0.0, np.pi * axis]])
        expected = dimrig.apply_twist(start, np.r_[0.0, 0.0, 0.0, np.pi * axis])
        np.testing.assert_allclose(world.gripper_poses()[0], expected, atol=1e-6)


def test_the_quaternion_of_a_rotation_gives_pybullet_the_same_rotation():
    rng = np.random.default_rng(3)
    turns = [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    turns += [np.eye(3)] + [np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(200)]
    for R in turns:
        R = R * np.linalg.det(R)  # a rotation, not a reflection
        q = quaternion_from_rotation(R)
        assert np.linalg.norm(q) == pytest.approx(1.0)
        back = np.reshape(pybullet.getMatrixFromQuaternion(q), (3, 3))
        np.testing.assert_allclose(back, R, atol=1e-12)
