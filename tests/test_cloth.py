"""The symmetry task, the user in the loop, and the cloth experiments of Sections V.B-V.D,
with the paper's claims asserted from quick runs."""

import numpy as np
import pytest
from helpers import is_closed, needs_bullet

import dimrig
from dimrig import History
from dimrig.analysis import table_clearance
from dimrig.experiments import (
    cloth_spreading,
    collaborative_cloth,
    collaborative_folding,
    corner_patch,
    folding_plan,
    stretching_compensation,
)
from dimrig.scenes import flat_grid
from dimrig.tasks import Symmetry
from dimrig.users import ScriptedUser, regrasp
from tests.helpers import grid


@pytest.fixture(scope="module")
def sheet():
    points = grid(4, size=0.3)  # x in [0, 0.3]: the plane x = 0.15 is its middle
    return points, Symmetry(points, plane_point=[0.15, 0, 0], plane_normal=[1, 0, 0])


def test_the_match_is_the_mirror_image(sheet):
    points, task = sheet
    np.testing.assert_allclose(points[task.match, 0], 0.3 - points[task.user, 0])
    np.testing.assert_allclose(points[task.match, 1], points[task.user, 1])
    assert len(task.user) == len(task.match) == len(points) // 2


def test_desired_mirrors_the_user_and_leaves_the_user_alone(sheet):
    points, task = sheet
    moved = points.copy()
    moved[task.user, 2] += 0.05  # the user lifts its half
    desired = task.desired(moved, task.targets(moved))
    np.testing.assert_allclose(desired[task.user], 0.0, atol=1e-12)
    np.testing.assert_allclose(desired[task.match], [[0, 0, 0.05]] * len(task.match), atol=1e-12)
    assert task.error(moved, task.targets(moved)) == pytest.approx(0.05 * len(task.user))
    moved[task.match, 2] += 0.05  # the robot follows: symmetric again
    assert task.error(moved, task.targets(moved)) == pytest.approx(0.0, abs=1e-12)


def test_moving_toward_the_plane_is_mirrored_away_from_it(sheet):
    points, task = sheet
    moved = points.copy()
    moved[task.user, 0] += 0.02  # the user's half moves toward the robot (+x)
    desired = task.desired(moved, task.targets(moved))
    np.testing.assert_allclose(
        desired[task.match, 0], -0.02, atol=1e-12
    )  # so the robot's comes in, -x


def test_symmetry_bad_input(sheet):
    points, _ = sheet
    with pytest.raises(ValueError, match="plane_normal"):
        Symmetry(points, [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="both sides"):
        Symmetry(points, [1.0, 0, 0], [1, 0, 0])


class _Recorder:
    """Just enough of a world for a ScriptedUser: two grippers that record grasps."""

    def __init__(self):
        self.poses = np.tile(np.eye(4), (2, 1, 1))
        self.calls = []

    def gripper_poses(self):
        return self.poses

    def grasp(self, g, indices):
        self.calls.append(("grasp", g, list(indices)))

    def release(self, g):
        self.calls.append(("release", g))


def test_the_scripted_user_moves_at_its_speed_waits_and_grasps():
    world = _Recorder()
    goal = np.array([[0.01, 0.0, 0.0], [0.0, 0.0, 0.0]])
    user = ScriptedUser(
        [("move", goal), ("wait", 2), ("grasp", {0: [3]}), ("release", [1])], speed=0.004
    )
    moves = []
    while not user.done:
        twists = user.twists(world)
        world.poses[:, :3, 3] += twists[:, :3]
        moves.append(twists[0, 0])
    np.testing.assert_allclose(moves, [0.004, 0.004, 0.002, 0.0, 0.0, 0.0])
    assert world.calls == [("grasp", 0, [3]), ("release", 1)]
    np.testing.assert_allclose(world.poses[0, :3, 3], goal[0])


def test_a_bad_plan_is_refused():
    with pytest.raises(ValueError, match="kinds"):
        ScriptedUser([("jump", 3)])
    with pytest.raises(ValueError, match="pairs"):
        ScriptedUser(["move"])


def test_histories_concatenate():
    rows = {
        "errors": np.ones(2),
        "gripper_poses": np.zeros((2, 1, 4, 4)),
        "points": np.zeros((2, 3, 3)),
        "clearance": np.zeros((2, 1)),
        "stretch": np.zeros(2),
        "coverage": np.zeros(2),
        "commands": np.zeros((2, 1, 6)),
        "k": np.full(2, 14.0),
    }
    joined = History.concatenate([History(**rows), History(**rows)])
    assert len(joined) == 4 and joined.points.shape == (4, 3, 3)
    with pytest.raises(ValueError, match="histories"):
        History.concatenate([])


# -- claims from quick runs ---------------------------------------------------------------


@pytest.fixture(scope="module")
def spreading():
    return cloth_spreading(iterations=120)


def test_the_cloth_covers_more_of_the_table_over_time(spreading):
    assert spreading.coverage[-1] > spreading.coverage[0] + 0.1
    assert spreading.errors[-1] < 0.8 * spreading.errors[0]


def test_the_grippers_never_touch_the_table(spreading):
    clearance = table_clearance(spreading)
    assert clearance.min() > 0.0, clearance.min()
    assert np.all(spreading.clearance > 0)  # Bullet's closest points agree


def _rotation_columns(history, pinch, rotation_scale=50.0):
    """The largest entry of the rotation columns of J over a spreading run, recomputed from
    its sensed state with the controller's own settings."""
    n = round(np.sqrt(history.points.shape[1]))
    grid = flat_grid(n, 0.5)  # the rest shape
    D = dimrig.geodesic_distances(grid)
    grasped = [corner_patch(n, corner, pinch) for corner in (n * (n - 1), n * n - 1)]
    largest = 0.0
    for points, poses in zip(history.points[::10], history.gripper_poses[::10], strict=True):
        J = dimrig.jacobian(points, poses, grasped, D, 14.0, rotation_scale=rotation_scale)
        largest = max(largest, np.abs(J.reshape(-1, 2, 6)[:, :, 3:]).max())
    return largest


def test_the_grippers_pinch_a_patch_so_rotation_takes_part(spreading):
    """Section V.B uses rotation: with each gripper on a 2 x 2 patch the lever arms of Eq. 6
    are not zero, so neither are J's rotation columns, and the commands turn the grippers."""
    assert _rotation_columns(spreading, pinch=2) > 0.1  # ~0.9 with the scaling by 50
    assert np.abs(spreading.commands[:, :, 3:]).max() > 1e-4  # radians a step


def test_turning_rotation_off_changes_the_spreading(spreading):
    translating = cloth_spreading(iterations=120, params={"rotation": False})
    assert np.abs(translating.commands[:, :, 3:]).max() == 0
    gap = np.abs(translating.errors - spreading.errors).max()
    assert gap > 0.5, gap  # metres of rho: the turns moved the cloth


def test_corner_patch_is_the_pinch_at_each_corner():
    n = 5
    assert corner_patch(n, 0).tolist() == [0, 1, 5, 6]
    assert corner_patch(n, 24, pinch=3).tolist() == [12, 13, 14, 17, 18, 19, 22, 23, 24]
    assert corner_patch(n, 20, pinch=1).tolist() == [20]
    with pytest.raises(ValueError, match="corner"):
        corner_patch(n, 7)
    with pytest.raises(ValueError, match="pinch"):
        corner_patch(n, 0, pinch=6)


@pytest.fixture(scope="module")
def folding():
    user = ScriptedUser(folding_plan(14, pause=20), speed=0.006)
    return user, collaborative_folding(user=user)


def test_the_robot_follows_the_user_through_both_folds(folding):
    user, history = folding
    assert user.done  # through to the hand-off
    waits = [i for i, step in user.log if user.plan[step][0] == "wait"]
    starts = [0] + [i for i, step in user.log if user.plan[step][0] == "grasp"]
    assert len(waits) == 3
    for end in waits:  # after each pause the halves are close to mirror images again
        assert history.errors[end - 1] < 0.02 * len(history.points[0]), history.errors[end - 1]
    peak = history.errors[: waits[0]].max()
    assert history.errors[waits[0] - 1] < peak  # rho came back down as the robot caught up
    user_far, robot_far = history.gripper_poses[waits[0] - 1, [1, 3], :3, 3]
    np.testing.assert_allclose(robot_far, user_far * [-1, 1, 1], atol=0.03)  # mirrored
    assert len(starts) == 3


def test_the_hand_off_gives_the_user_the_robots_points():
    world, _, _ = collaborative_cloth(n=6)
    with world:
        plan = folding_plan(6)
        for kind, argument in plan[-2:]:
            regrasp(world, kind, argument)
        assert world.grasped[2].size == 0 and world.grasped[3].size == 0
        assert set(world.grasped[0]) == {0, 5, 30, 35}


@pytest.fixture(scope="module")
def stretching():
    return {flag: stretching_compensation(params={"correction": flag}) for flag in (True, False)}


def test_the_correction_keeps_the_strain_well_below(stretching):
    with_it, without = stretching[True].stretch.max(), stretching[False].stretch.max()
    assert with_it < 0.5 * without, (with_it, without)


def test_the_robot_gives_way_toward_the_centre(stretching):
    pulled = int(np.argmax(stretching[False].stretch))
    corrected = stretching[True].gripper_poses[pulled, 3, 0, 3]
    mirrored = stretching[False].gripper_poses[pulled, 3, 0, 3]
    assert corrected < mirrored - 0.1  # x of the robot's far gripper: toward the centre
    assert stretching[True].errors[-1] < 0.2 * stretching[True].errors.max()  # symmetry returns


def test_the_widget_user_moves_its_gripper_and_the_robot_answers():
    from ipywidgets import Button

    from dimrig.users import WidgetUser

    world, task, controller = collaborative_cloth(n=6)
    with world:
        user = WidgetUser(world, task, controller, folding_plan(6), repeats=4)
        assert len(user.regrasps) == 2  # after the first fold, and the hand-off
        before = world.gripper_poses()[:, :3, 3]
        for _ in range(5):
            user.press(1, [0.0, 0.0, 0.01, 0, 0, 0])  # the user lifts its far corner
        after = world.gripper_poses()[:, :3, 3]
        np.testing.assert_allclose(after[1] - before[1], [0, 0, 0.05], atol=1e-9)
        assert after[3, 2] - before[3, 2] > 0.02  # the robot's far gripper lifts too
        assert len(user.history) == 20 and user.history.gripper_poses.shape[1] == 4
        user.wait(3)  # the robot catches up, the user's grippers still
        np.testing.assert_allclose(world.gripper_poses()[:2, :3, 3], after[:2], atol=1e-12)
        assert len(user.history) == 23

        panel = user.widget()
        buttons = {b.description: b for row in panel.children for b in getattr(row, "children", ())}
        status = panel.children[-1]
        assert "rho" in status.value and "nan" not in status.value  # before any press too
        rows = [r for r in panel.children[:2] if r.children[0].value == "user gripper 1"]
        plus_z = next(b for b in rows[0].children[1:] if b.description == "+z")
        height = world.gripper_poses()[1, 2, 3]
        plus_z.click()  # the default step, 1 cm
        assert np.isclose(world.gripper_poses()[1, 2, 3] - height, 0.01)
        buttons["re-grasp"].click()
        buttons["re-grasp"].click()
        assert user.done and world.grasped[2].size == 0
        assert "handed off" in status.value
        assert (
            plus_z.disabled and buttons["re-grasp"].disabled and buttons["robot: catch up"].disabled
        )
        with pytest.raises(ValueError, match="over"):
            user.press(0, np.zeros(6))
        user.done = False  # as if the fold went on: the robot let go, and the failure is shown
        plus_z.click()
        assert "ValueError: grasped[0] is empty" in status.value and "closed" in status.value
        assert user.closed and is_closed(world)  # a failure closes the panel ...
        assert all(b.disabled for b in buttons.values() if isinstance(b, Button))  # ... all


def test_the_widget_panel_closes_and_acts_no_more():
    from ipywidgets import Button

    from dimrig.users import WidgetUser

    world, task, controller = collaborative_cloth(n=6)
    user = WidgetUser(world, task, controller, folding_plan(6), repeats=2)
    panel = user.widget()
    buttons = {b.description: b for row in panel.children for b in getattr(row, "children", ())}
    status = panel.children[-1]
    buttons["robot: catch up"].click()
    assert len(user.history) == 20 and "rho" in status.value
    buttons["close"].click()
    assert is_closed(world) and "closed" in status.value and "rho" not in status.value
    assert all(b.disabled for b in buttons.values() if isinstance(b, Button))
    left = len(user.regrasps)
    for action in (user.regrasp, user.wait, lambda: user.press(0, np.zeros(6))):
        with pytest.raises(ValueError, match="closed"):
            action()
    assert len(user.regrasps) == left  # no step of the plan used up
    with pytest.raises(RuntimeError, match="closed"):
        world.sense_points()
    user.close()  # twice is harmless


@needs_bullet
def test_the_cloth_options_reach_the_world():
    """cloth_spreading passes the cloth's and the world's options on (PAPER_SCALE is built
    of them): a stiffer cloth sags less over the same few iterations, and a wrong option is
    refused by the world, not ignored."""
    from dimrig.experiments.cloth import PAPER_SCALE

    assert PAPER_SCALE["n"] == 45 and PAPER_SCALE["covered"] == 0.01
    assert PAPER_SCALE["world_options"]["stiffness"] == 120.0  # the world's options, apart
    soft = cloth_spreading(n=6, iterations=2, world_options=dict(stiffness=5.0), engine="bullet")
    stiff = cloth_spreading(n=6, iterations=2, world_options=dict(stiffness=200.0), engine="bullet")
    assert stiff.stretch[-1] < soft.stretch[-1]
    with pytest.raises(ValueError, match="dt"):
        cloth_spreading(n=6, iterations=1, world_options=dict(dt=-1.0), engine="bullet")
    with pytest.raises(ValueError, match="stiffness: the controller's parameters are"):
        # a world's option, not the controller's
        cloth_spreading(n=6, iterations=1, params={"stiffness": 5.0})
