import base64
import re

import numpy as np
import pytest

import dimrig
from dimrig.params import ControllerParams
from dimrig.tasks import Matching
from dimrig.viz import animate
from dimrig.worlds import PlanarRope, SimulationError


def test_the_default_rope_lies_straight_along_x_held_at_node_0():
    world = PlanarRope()
    points = world.sense_points()
    assert points.shape == (40, 3)
    np.testing.assert_allclose(points[:, 0], np.linspace(0, 1.0, 40), atol=1e-12)
    assert not points[:, 1:].any()
    assert [g.tolist() for g in world.grasped] == [[0]]
    assert world.gripper_poses().shape == (1, 4, 4)
    assert world.dofs == (0, 1, 5)
    assert world.edges.shape == (39, 2)
    assert world.closest(0) is None


def test_dragging_one_end_moves_near_nodes_more_than_far_ones():
    world = PlanarRope()
    start = world.sense_points()
    for _ in range(5):
        world.move_grippers([[0, 0.01, 0, 0, 0, 0]])
    sideways = (world.sense_points() - start)[:, 1]
    assert sideways[0] == pytest.approx(0.05, abs=1e-3)
    assert np.all(np.diff(sideways[:20]) <= 1e-6)  # diminishing along the rope
    assert sideways[-1] < 0.1 * sideways[0]


def test_the_grasp_holds_through_translation_and_rotation():
    world = PlanarRope(n=20, length=0.5, grasp=[0, 19])
    for _ in range(5):
        world.move_grippers([[0.01, 0.01, 0, 0, 0, 0.05], [0, 0.005, 0, 0, 0, -0.02]])
    points, poses = world.sense_points(), world.gripper_poses()
    for g, node in enumerate([0, 19]):
        np.testing.assert_allclose(points[node], poses[g][:3, 3], atol=1e-3)
    link_angle = world.links[0].angle
    assert link_angle == pytest.approx(0.25, abs=0.01)  # the node turned with the gripper


def test_release_lets_go_and_grasp_takes_hold_again():
    world = PlanarRope(n=20, length=0.5)
    world.release(0)
    assert world.grasped[0].size == 0
    before = world.sense_points()
    world.move_grippers([[0.0, 0.03, 0, 0, 0, 0]])
    np.testing.assert_allclose(world.sense_points(), before, atol=1e-6)
    world.grasp(0, [10])
    assert world.grasped[0].tolist() == [10]
    world.move_grippers([[0.0, 0.02, 0, 0, 0, 0]])
    assert world.sense_points()[10, 1] == pytest.approx(0.02, abs=1e-3)
    world.grasp(1, [19])  # a second gripper
    assert len(world.gripper_poses()) == 2


def test_twists_outside_the_plane_are_refused():
    world = PlanarRope(n=10)
    for component in (2, 3, 4):
        twist = np.zeros((1, 6))
        twist[0, component] = 0.01
        with pytest.raises(ValueError, match=r"components \(0, 1, 5\) only"):
            world.move_grippers(twist)
    with pytest.raises(ValueError, match="qdot must have shape"):
        world.move_grippers(np.zeros((2, 6)))


def test_closest_points_agree_with_the_geometry():
    world = PlanarRope(n=10, obstacles=[(0.3, 0.4, 0.1), (-0.5, 0.0, 0.05)])
    p_gripper, p_obstacle = world.closest(0)
    # gripper at the origin, radius 0.02: the nearer disc is the first (0.5 - 0.1 away)
    np.testing.assert_allclose(p_obstacle, [0.4 * 0.6, 0.4 * 0.8, 0], atol=1e-9)
    np.testing.assert_allclose(p_gripper, [0.02 * 0.6, 0.02 * 0.8, 0], atol=1e-9)
    assert np.linalg.norm(p_obstacle - p_gripper) == pytest.approx(0.5 - 0.1 - 0.02)


@pytest.mark.parametrize("centre_x", [0.09, 0.105])  # overlapping the disc; centre inside it
def test_a_gripper_in_an_obstacle_is_told_the_way_out(centre_x):
    """The disc at (0.2, 0) of radius 0.1: a gripper of radius 0.02 overlaps it at x = 0.09
    (its nearest point inside) or at 0.105 (its centre inside). The pair must say
    "in contact, out is -x", never "further in"."""
    world = PlanarRope(n=10, obstacles=[(0.2, 0.0, 0.1)])
    world._grippers[0]["body"].position = (centre_x, 0.0)
    p_gripper, p_obstacle = world.closest(0)
    out = p_gripper - p_obstacle
    assert np.linalg.norm(out) < 1e-8 and out[0] < 0 and abs(out[1]) < 1e-12
    np.testing.assert_allclose(p_obstacle, [0.1, 0.0, 0.0], atol=1e-9)


def test_the_same_seed_gives_the_same_world():
    runs = []
    for seed in (3, 3, 4):
        world = PlanarRope(n=15, seed=seed, jitter=0.002)
        for _ in range(3):
            world.move_grippers([[0.01, 0.01, 0, 0, 0, 0.02]])
        runs.append(world.sense_points())
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0], runs[2])


def test_a_blow_up_raises_instead_of_returning_nan():
    world = PlanarRope(n=10)
    world.links[5].position = (float("nan"), 0.0)
    with pytest.raises(SimulationError, match="blew up"):
        world.settle()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(n=1), "n must be an integer >= 2"),
        (dict(n=2.5), "n must be an integer"),
        (dict(length=-1.0), "length must be > 0"),
        (dict(grasp=[]), "grasp must name at least one"),
        (dict(grasp=[40]), "grasp must hold node indices"),
        (dict(obstacles=[(0, 0, -0.1)]), "obstacles must be finite"),
        (dict(obstacles=[(0, np.nan, 0.1)]), "obstacles must be finite"),
        (dict(friction=-1), "friction must be >= 0"),
        (dict(dt=0), "dt must be > 0"),
    ],
)
def test_bad_constructor_arguments_raise(kwargs, message):
    with pytest.raises(ValueError, match=message):
        PlanarRope(**kwargs)


def test_the_controller_drives_the_planar_rope_toward_targets():
    world = PlanarRope(n=20, length=0.5)
    targets = world.sense_points() - [0.1, 0.0, 0.0]  # towed along its length
    D = dimrig.geodesic_distances(world.rest_points)
    controller = dimrig.Controller(
        D,
        world.grasped,
        ControllerParams(k=5.0, lam=0.005, beta=50.0, alpha=0.01),
        dofs=world.dofs,
    )
    history = dimrig.run(world, Matching(targets), controller, 40)
    assert history.errors[-1] < 0.5 * history.errors[0]
    assert not history.commands[:, :, [2, 3, 4]].any()


def test_the_animation_holds_its_first_frame_at_its_size_and_needs_no_network():
    world = PlanarRope(n=10)
    points = [world.sense_points()]
    for _ in range(2):
        world.move_grippers([[0.0, 0.01, 0.0, 0.0, 0.0, 0.0]])
        points.append(world.sense_points())
    page = animate(np.array(points), np.tile(world.gripper_poses(), (3, 1, 1, 1)))
    (image,) = re.findall(r"<img [^>]*>", page)
    src = re.search(r'src="([^"]+)"', image).group(1)
    frames = [f.replace("\\\n", "") for f in re.findall(r'frames\[\d+\] = "([^"]+)"', page)]
    assert len(frames) == 3 and src == frames[0] != frames[1]
    png = base64.b64decode(src.split(",", 1)[1])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert f'width="{width}" height="{height}"' in image and width > 300 and height > 200
    assert "https://" not in page and 'class="fa' not in page
