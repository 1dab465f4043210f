import pytest

pytest.importorskip("pybullet", reason="pybullet is not installed (the extra `bullet`)")
import numpy as np
import pybullet
import pytest

import dimrig
from dimrig.params import ControllerParams
from dimrig.worlds import BulletCloth


def test_the_cloth_is_laid_flat_row_by_row_and_held_at_two_corners():
    with BulletCloth(n=8, size=0.35) as cloth:
        np.testing.assert_allclose(cloth.sense_points(), cloth.rest_points, atol=1e-6)
        assert cloth.rest_points[7, 0] == pytest.approx(0.35)  # node 7 ends the first row
        assert [g.tolist() for g in cloth.grasped] == [[0], [7]]
        assert cloth.edges is None  # flat and convex: geodesic distances are Euclidean
        D = dimrig.geodesic_distances(cloth.rest_points, cloth.edges)
        assert D[0, 63] == pytest.approx(0.35 * np.sqrt(2))  # corner to corner
        np.testing.assert_allclose(cloth.gripper_poses()[:, :3, 3], cloth.rest_points[[0, 7]])


def test_the_grasp_holds_and_release_lets_the_cloth_fall():
    with BulletCloth(n=8, size=0.35) as cloth:
        for _ in range(10):
            cloth.move_grippers([[0, 0, 0.005, 0, 0, 0], [0, 0, 0.005, 0, 0, 0]])
        points, poses = cloth.sense_points(), cloth.gripper_poses()
        np.testing.assert_allclose(points[[0, 7]], poses[:, :3, 3], atol=2e-3)
        assert points[63, 2] < points[0, 2] - 0.1  # the far edge hangs down
        highest = points[:, 2].max()
        cloth.release(0)
        cloth.release(1)
        for _ in range(30):
            cloth.move_grippers(np.zeros((2, 6)))
        assert cloth.grasped[0].size == 0
        assert cloth.sense_points()[:, 2].max() < highest - 0.15  # let go, it falls


def test_closest_points_agree_with_the_table_box():
    with BulletCloth(n=6, size=0.25, table=(0.0, 0.0, 0.1, 0.1, 0.2)) as cloth:
        p_gripper, p_obstacle = cloth.closest(0)  # the table top, 10 cm below the gripper
        assert p_obstacle[2] == pytest.approx(0.2, abs=1e-4)
        assert np.linalg.norm(p_gripper - p_obstacle) == pytest.approx(0.1 - 0.005, abs=1e-4)


def test_the_same_cloth_does_the_same_thing():
    runs = []
    for _ in range(2):
        with BulletCloth(n=6, size=0.25) as cloth:
            for _ in range(5):
                cloth.move_grippers([[0.004, 0, 0.002, 0, 0, 0.02], [0, 0.003, 0, 0, 0, 0]])
            runs.append(cloth.sense_points())
    np.testing.assert_array_equal(runs[0], runs[1])


def test_twenty_cloths_in_a_row_leave_no_client_connected():
    clients = []
    for _ in range(20):
        with BulletCloth(n=5, size=0.2) as cloth:
            cloth.move_grippers(np.zeros((2, 6)))
            clients.append(cloth.client)
    assert not any(pybullet.isConnected(client) for client in clients)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(n=1), "n must be an integer >= 2"),
        (dict(size=0), "size must be > 0"),
        (dict(grasp=[[0], [100]]), r"grasp\[1\] holds indices"),
        (dict(grasp=[[]]), r"grasp\[0\] is empty"),
        (dict(table=(0, 0, 0.1, 0.1)), "table must have shape"),
        (dict(table=(0, 0, 0.1, -0.1, 0.2)), "table must be"),
        (dict(mass=-1), "mass must be > 0"),
    ],
)
def test_bad_constructor_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        BulletCloth(**{"n": 5, **kwargs})


def test_the_controller_drives_the_cloth():
    from dimrig.tasks import Matching

    with BulletCloth(n=8, size=0.35) as cloth:
        for _ in range(10):  # let it hang first
            cloth.move_grippers(np.zeros((2, 6)))
        task = Matching(cloth.sense_points() + [0.05, 0.0, 0.0])
        D = dimrig.geodesic_distances(cloth.rest_points, cloth.edges)
        params = ControllerParams(k=14.0, lam=0.005, beta=2000.0, alpha=0.005, rotation_scale=50.0)
        controller = dimrig.Controller(D, cloth.grasped, params)
        history = dimrig.run(cloth, task, controller, 20)
    assert history.errors[-1] < 0.6 * history.errors[0]
