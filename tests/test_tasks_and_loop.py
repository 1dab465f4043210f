import numpy as np
import pytest

import dimrig
from dimrig import reference
from dimrig.params import ControllerParams
from dimrig.tasks import Coverage, Matching
from dimrig.worlds import RigidWorld


def test_coverage_sums_the_pulls_of_each_points_uncovered_targets():
    points = np.array([[0, 0, 0], [1, 0, 0]], float)
    targets = np.array([[0, 1, 0], [0, -2, 0], [1.005, 0, 0], [3, 0, 0]], float)
    task = Coverage(targets, covered=0.01)
    desired = task.desired(points, task.targets(points))
    np.testing.assert_allclose(desired[0], [0, 1, 0] + np.array([0, -2, 0]))
    np.testing.assert_allclose(desired[1], [2, 0, 0])  # the covered target adds nothing
    assert task.error(points, targets) == pytest.approx(1 + 2 + 0.005 + 2)
    assert task.coverage(points, targets) == pytest.approx(0.25)


def _rigid_setup(obstacles=(), seed=0):
    rng = np.random.default_rng(seed)
    local = rng.normal(size=(10, 3)) * 0.2
    world = RigidWorld(local, np.eye(4), obstacles=obstacles)
    goal = dimrig.pose_from([0.3, -0.2, 0.5], [0.3, 0.1, -0.1])
    task = Matching(local @ goal[:3, :3].T + goal[:3, 3])
    D = dimrig.geodesic_distances(world.rest_points)
    controller = dimrig.Controller(
        D, world.grasped, ControllerParams(k=0.0, lam=0.01, beta=50.0, alpha=0.01, lever="point")
    )
    return world, task, controller


def test_coverage_answers_for_the_points_it_is_given_not_the_last_ones():
    task = Coverage([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], covered=0.01)
    points = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    targets = task.targets(points)
    assert task.error(points, targets) == pytest.approx(1.0)
    assert task.coverage(points, targets) == 0.5
    points[0] = [0.0, 0.0, 1.0]  # moved in place: the answers are for the points as they are now
    assert task.error(points, targets) == pytest.approx(1.0 + np.sqrt(2.0))
    assert task.coverage(points, targets) == 0.0
    np.testing.assert_allclose(task.desired(points, targets)[0], [1.0, 0.0, -2.0])


def test_run_drives_a_rigid_object_onto_its_targets():
    world, task, controller = _rigid_setup()
    history = dimrig.run(world, task, controller, iterations=150)
    assert len(history) == 150
    assert history.points.shape == (150, 10, 3)
    assert history.gripper_poses.shape == (150, 1, 4, 4)
    assert history.commands.shape == (150, 1, 6)
    assert history.errors[-1] < 0.02 * history.errors[0]
    assert np.all(np.isinf(history.clearance))
    assert np.all(np.isnan(history.coverage))  # not a coverage task
    np.testing.assert_allclose(history.stretch, 0, atol=1e-9)  # rigid: no pair stretches
    assert np.all(np.linalg.norm(history.commands, axis=(1, 2)) <= 0.01 + 1e-12)


def test_run_keeps_the_gripper_off_an_obstacle_in_its_way():
    obstacle = [((0.15, 0.05, -0.05), 0.05)]  # on the straight path of the gripper
    world, task, controller = _rigid_setup(obstacle)
    history = dimrig.run(world, task, controller, iterations=200)
    assert history.clearance.min() > 0.0
    free_world, free_task, free_controller = _rigid_setup()
    free = dimrig.run(free_world, free_task, free_controller, iterations=200)
    distances = np.linalg.norm(free.gripper_poses[:, 0, :3, 3] - obstacle[0][0], axis=1)
    assert distances.min() < 0.05  # unguarded, the same gripper would pass through it


class BufferWorld(RigidWorld):
    """Hands out its own arrays and updates them in place, as a simulator binding may."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.buffer = self.pose[None].copy()

    def gripper_poses(self):
        return self.buffer

    def move_grippers(self, qdot):
        super().move_grippers(qdot)
        self.buffer[0] = self.pose


def test_history_keeps_each_iterations_state_not_a_reference_to_the_worlds():
    _, task, controller = _rigid_setup()
    world = BufferWorld(np.zeros((10, 3)) + [0.1, 0, 0], np.eye(4))
    history = dimrig.run(world, task, controller, 3)
    origins = history.gripper_poses[:, 0, :3, 3]
    assert not np.allclose(origins[0], origins[-1])
    np.testing.assert_array_equal(origins[0], [0, 0, 0])


def test_run_is_the_literal_algorithm_3():
    for noise in (0.0, 0.01):
        world, task, controller = _rigid_setup([((0.15, 0.05, -0.05), 0.05)], seed=1)
        history = dimrig.run(world, task, controller, iterations=40, noise=noise, seed=3)
        world, task, _ = _rigid_setup([((0.15, 0.05, -0.05), 0.05)], seed=1)
        errors = reference.run(
            world,
            task,
            controller.D,
            k=0.0,
            lam=0.01,
            beta=50.0,
            alpha=0.01,
            iterations=40,
            lever="point",
            noise=noise,
            seed=3,
            push="speed",
        )
        np.testing.assert_allclose(history.errors, errors, rtol=1e-9)


def test_noise_is_seeded():
    runs = []
    for seed in (1, 1, 2):
        world, task, controller = _rigid_setup()
        runs.append(dimrig.run(world, task, controller, 20, noise=0.02, seed=seed).errors)
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0], runs[2])


def test_run_refuses_a_controller_that_moves_what_the_world_cannot():
    world, task, controller = _rigid_setup()
    world.dofs = (0, 1, 5)
    with pytest.raises(ValueError, match="dofs"):
        dimrig.run(world, task, controller, 5)


def test_run_records_coverage_for_a_coverage_task():
    world, _, controller = _rigid_setup()
    targets = world.sense_points() + [0.05, 0.0, 0.0]
    history = dimrig.run(world, Coverage(targets, covered=0.005), controller, 60)
    assert history.coverage[0] == 0.0 and history.coverage[-1] == 1.0
    assert history.errors[-1] < 0.1 * history.errors[0]


def test_coverage_names_the_targets_it_does_not_cover():
    task = Coverage([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], covered=0.1)
    points = np.array([[0.05, 0.0, 0.0], [1.0, 0.5, 0.0]])
    uncovered = task.uncovered(points, task.targets(points))
    assert uncovered.tolist() == [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]]
    assert task.coverage(points, task.targets(points)) == pytest.approx(1 / 3)


def test_run_reports_its_progress_after_each_iteration():
    from dimrig.experiments import planar_winding

    calls = []
    history = planar_winding(iterations=5, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5)] and len(history) == 5


def test_converged_stops_when_the_best_coverage_stops_rising():
    rule = dimrig.loop.Converged(window=3, gain=0.01)
    rising = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    assert rule.at(rising) is None  # still gaining 10 points every iteration
    # a plateau with a dip (a torn iteration) and no new best for three iterations
    plateau = [0.1, 0.5, 0.8, 0.805, 0.2, 0.809, 0.81]
    assert rule.at(plateau) == 6  # the best of 0.805, 0.2, 0.809 is 0.9 point above 0.8
    assert not rule.done(plateau[:5]) and rule.done(plateau[:6])
    # a late rise counts: the best of the window is what matters, not its last value
    assert rule.at([0.1, 0.5, 0.5, 0.5, 0.7, 0.2]) is None
    with pytest.raises(ValueError, match="window"):
        dimrig.loop.Converged(window=0)


def test_run_with_a_stop_rule_ends_where_the_rule_says():
    """The run with the rule is the run without it, cut where `Converged.at` says."""

    def covering():
        world, matching, controller = _rigid_setup()
        # the goal's points as targets, covered within 20 cm: coverage rises in steps of 0.1
        return world, Coverage(matching.targets(world.sense_points()), covered=0.2), controller

    rule = dimrig.Converged(window=10, gain=0.01)
    full = dimrig.run(*covering(), iterations=150)
    stops = rule.at(full.coverage)
    assert stops is not None and stops < 150
    calls = []
    history = dimrig.run(
        *covering(),
        iterations=150,
        stop=rule,
        progress=lambda done, total: calls.append((done, total)),
    )
    assert len(history) == stops
    np.testing.assert_array_equal(history.errors, full.errors[:stops])
    assert max(history.coverage[-10:]) - max(history.coverage[:-10]) < 0.01
    assert calls[-1] == (stops, stops)  # a bar told the run is complete, not stops of 150
    world, matching, controller = _rigid_setup()
    with pytest.raises(ValueError, match="coverage"):
        dimrig.run(world, matching, controller, 5, stop=rule)
    # never better than its start: the rule never stops it
    assert rule.at([0.5, 0.4, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3]) is None


def test_history_torn_lists_the_iterations_past_twice_the_natural_distance():
    world, task, controller = _rigid_setup()
    history = dimrig.run(world, task, controller, iterations=5)
    assert len(history.torn) == 0
    history.stretch[[1, 3]] = [1.5, 1.0]  # 1.0 is twice the distance exactly: not yet torn
    np.testing.assert_array_equal(history.torn, [1])


class _Counting(Coverage):
    """A Coverage that counts what the loop asks of it."""

    asked = 0

    def evaluate(self, points):
        self.asked += 1
        return super().evaluate(points)


@pytest.mark.parametrize("noise, per_iteration", [(0.0, 1), (0.01, 2)])
def test_the_loop_asks_the_task_once_per_set_of_points(noise, per_iteration):
    # without noise the sensed points are the true ones: one question an iteration; with it,
    # one for the sensed points (the controller's) and one for the true ones (the History's)
    world, _, controller = _rigid_setup()
    task = _Counting(world.rest_points + [0.1, 0.0, 0.0], covered=0.01)
    history = dimrig.run(world, task, controller, 5, noise=noise, seed=0)
    assert len(history) == 5 and task.asked == 5 * per_iteration


def test_coverage_evaluates_as_its_four_answers_and_keeps_nothing():
    rng = np.random.default_rng(2)
    points, targets = rng.normal(size=(30, 3)), rng.normal(size=(50, 3))
    task = Coverage(targets, covered=0.3)
    state = dict(vars(task))
    answer = task.evaluate(points)
    assert vars(task).keys() == state.keys()
    assert all(vars(task)[key] is state[key] for key in state)  # nothing kept from the points
    np.testing.assert_array_equal(answer.targets, task.targets(points))
    np.testing.assert_allclose(answer.desired, task.desired(points, targets))
    assert answer.error == pytest.approx(task.error(points, targets))
    assert answer.coverage == pytest.approx(task.coverage(points, targets))
