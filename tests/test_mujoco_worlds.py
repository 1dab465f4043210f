"""MuJoCo's rope and cloth (the second engine): their grasps, closest points, sensing, bad input
and blow-ups, by behaviour. The contract every world keeps is in test_interfaces.py."""

import numpy as np
import pytest
from helpers import needs_bullet

pytest.importorskip("mujoco")  # the optional extra, which `make` installs

from dimrig.interfaces import SimulationError
from dimrig.kinematics import apply_twist
from dimrig.worlds import MujocoCloth, MujocoRope


def _still(world):
    return np.zeros((len(world.grasped), 6))


def test_the_sensed_points_are_the_rest_shape_in_the_node_order():
    """Before anything moves, node j * n + i senses where the rest shape puts it: MuJoCo's
    own vertex order (along y first) is not the book's."""
    with MujocoCloth(n=4, size=0.3, corner=(0.1, -0.2), height=0.5) as cloth:
        np.testing.assert_allclose(cloth.sense_points(), cloth.rest_points, atol=1e-12)
        assert np.allclose(cloth.rest_points[1] - cloth.rest_points[0], [0.1, 0.0, 0.0])
    with MujocoRope(n=8, length=0.4, start=(0.2, 0.1)) as rope:
        np.testing.assert_allclose(rope.sense_points(), rope.rest_points, atol=1e-12)
        assert rope.edges.tolist() == [[i, i + 1] for i in range(7)]


@pytest.mark.parametrize("make", [lambda: MujocoRope(n=10, length=0.25), lambda: MujocoCloth(n=5)])
def test_a_held_point_follows_its_gripper_and_a_released_one_does_not(make):
    with make() as world:
        held = world.grasped[0][0]
        lift = _still(world)
        lift[0, 2] = 0.003  # 3 mm up a command
        for _ in range(20):
            world.move_grippers(lift)
        gripper = world.gripper_poses()[0, :3, 3]
        assert gripper[2] == pytest.approx(world.rest_points[held, 2] + 0.06, abs=1e-9)
        assert np.linalg.norm(world.sense_points()[held] - gripper) < 1e-3
        world.release(0)
        for _ in range(20):
            world.move_grippers(lift)
        left = world.sense_points()[held]
        assert world.gripper_poses()[0, 2, 3] - left[2] > 0.05  # the gripper went on without it


def test_a_turning_gripper_turns_the_patch_it_pinches():
    patch = [0, 1, 4, 5]  # a 2 x 2 pinch at the corner of a 4 x 4 cloth
    with MujocoCloth(n=4, size=0.3, grasp=[patch], height=0.6) as cloth:
        before = cloth.sense_points()[patch]
        pose = cloth.gripper_poses()[0]
        turn = np.zeros((1, 6))
        turn[0, 5] = 0.05  # about the gripper's own z
        for _ in range(10):
            cloth.move_grippers(turn)
        pose_after = cloth.gripper_poses()[0]
        expected = pose_after[:3, :3] @ pose[:3, :3].T @ (before - pose[:3, 3]).T
        np.testing.assert_allclose(
            cloth.sense_points()[patch], expected.T + pose_after[:3, 3], atol=2e-3
        )
        np.testing.assert_allclose(pose_after, apply_twist(pose, 10 * turn[0]), atol=1e-9)


def test_closest_points_come_from_the_distance_query_and_push_out_of_an_obstacle():
    table = (0.0, 0.0, 0.2, 0.2, 0.3)
    with MujocoCloth(n=3, size=0.2, table=table, corner=(-0.1, -0.1), height=0.5) as cloth:
        p_gripper, p_obstacle = cloth.closest(0)
        # above the table top, 0.2 m up: the nearest obstacle is the top, straight below
        np.testing.assert_allclose(p_obstacle, [-0.1, -0.1, 0.3], atol=1e-9)
        np.testing.assert_allclose(p_gripper, [-0.1, -0.1, 0.5 - cloth.gripper_radius], atol=1e-9)
        cloth.release(0)
        down = _still(cloth)
        down[0, 2] = -0.01
        for _ in range(25):  # 25 cm down: 5 cm into the table
            cloth.move_grippers(down)
        p_gripper, p_obstacle = cloth.closest(0)
        assert np.linalg.norm(p_gripper - p_obstacle) == pytest.approx(1e-9)
        assert (p_gripper - p_obstacle)[2] > 0  # the way out of the table is up
        up = _still(cloth)
        up[0, 2] = 150.0  # far above everything: no obstacle within reach, as in Bullet
        cloth.move_grippers(up)
        assert cloth.closest(0) is None
        with pytest.raises(RuntimeError, match="built with its model"):
            cloth.add_box([0, 0, 1], [0.1, 0.1, 0.1])


def test_bad_input_is_refused_with_the_argument_named():
    with MujocoCloth(n=4, hold_slots=2) as cloth:
        with pytest.raises(ValueError, match="qdot"):
            cloth.move_grippers(np.zeros((3, 6)))
        with pytest.raises(ValueError, match="qdot"):
            cloth.move_grippers(np.full((2, 6), np.nan))
        with pytest.raises(ValueError, match="hold_slots"):
            cloth.grasp(0, [0, 1, 2])
        with pytest.raises(ValueError, match="g must be a gripper index"):
            cloth.grasp(2, [5])  # its grippers are made with the world
    for make, name in [
        (lambda: MujocoCloth(n=1), "n"),
        (lambda: MujocoCloth(size=-1.0), "size"),
        (lambda: MujocoCloth(table=(0, 0, 0.2, -0.2, 0.3)), "table"),
        (lambda: MujocoCloth(edge_timeconst=0.0), "edge_timeconst"),
        (lambda: MujocoRope(n=10, length=0.1, radius=0.01), "radius"),
        (lambda: MujocoRope(grasp=(50,)), "grasp"),
        (lambda: MujocoRope(dt=0.0), "dt"),
    ]:
        with pytest.raises(ValueError, match=name):
            make()


def test_a_blow_up_raises_instead_of_returning_a_state():
    for world in (MujocoRope(n=10, length=0.25), MujocoCloth(n=4)):
        with world:
            world.data.qvel[:] = 1e30  # what a diverging solver does: MuJoCo resets, we raise
            with pytest.raises(SimulationError, match=f"{type(world).__name__} blew up"):
                with pytest.warns(RuntimeWarning, match="MuJoCo: Nan, Inf or huge value"):
                    world.move_grippers(_still(world))


def test_the_same_commands_give_the_same_points():
    def run():
        with MujocoCloth(n=5, seed=3, jitter=0.01) as cloth:
            pull = _still(cloth)
            pull[:, 1] = 0.002
            for _ in range(5):
                cloth.move_grippers(pull)
            return cloth.sense_points()

    np.testing.assert_array_equal(run(), run())


@needs_bullet
def test_an_experiment_runs_its_controller_unchanged_on_either_engine():
    """The rope lies where it lies on both engines, so the first state, the first rho and the
    first command are the same; from then on each engine's physics takes over."""
    from dimrig.experiments import cloth_spreading, rope_winding

    bullet, mujoco = (rope_winding(iterations=4, engine=e) for e in ("bullet", "mujoco"))
    np.testing.assert_allclose(mujoco.points[0], bullet.points[0], atol=1e-9)
    assert mujoco.errors[0] == pytest.approx(bullet.errors[0])
    np.testing.assert_allclose(mujoco.commands[0], bullet.commands[0], atol=1e-12)
    assert not np.allclose(mujoco.points[-1], bullet.points[-1])  # two engines, two ropes
    cloth = cloth_spreading(iterations=3, engine="mujoco", n=6)
    assert np.all(np.isfinite(cloth.errors)) and cloth.coverage[0] > 0
    with pytest.raises(ValueError, match="engine"):
        rope_winding(iterations=2, engine="flex")


def test_the_follow_rate_of_a_rigid_object_is_zero_and_of_a_rope_is_not():
    from dimrig.experiments.engines import follow_rate
    from dimrig.worlds import RigidWorld
    from tests.helpers import chain

    with RigidWorld(chain(6, 0.5), np.eye(4)) as rigid:
        k, strain = follow_rate(rigid, [0.0, 0.01, 0.0, 0.0, 0.0, 0.0], 5)
    assert k == pytest.approx(0.0, abs=1e-3) and strain == pytest.approx(0.0, abs=1e-9)
    with MujocoRope(n=20, length=0.5) as rope:
        k, _ = follow_rate(rope, [0.0, 0.003, 0.0, 0.0, 0.0, 0.0], 10)
    assert k > 1.0  # the far end lags: friction on the floor


def test_the_cloth_probe_sees_softer_edges_stretch_more():
    from dimrig.experiments.engines import cloth_probe

    stiff, soft = (
        cloth_probe("mujoco", n=6, world_options={"edge_timeconst": t}) for t in (0.006, 0.04)
    )
    assert soft["hang_strain"] > 2 * stiff["hang_strain"] > 0
    assert soft["hang_drop"] > stiff["hang_drop"]
