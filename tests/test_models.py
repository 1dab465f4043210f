"""The Jacobian models of dimrig.models: the paper's, and the two that learn from the motion."""

import numpy as np
import pytest
from helpers import chain

import dimrig
from dimrig import models
from dimrig.experiments.control import model_from_spec, model_name
from dimrig.params import ControllerParams
from dimrig.tuning import KalmanBandit, UCB1Normal


def _state(rng, P=6, G=2):
    rest = chain(P)
    D = dimrig.geodesic_distances(rest)
    points = rest + rng.normal(0.0, 0.01, rest.shape)
    poses = np.stack([dimrig.pose_from(rng.normal(size=3), rng.normal(size=3)) for _ in range(G)])
    grasped = [[0], [P - 1]][:G]
    return D, grasped, points, poses


def test_one_rate_is_the_paper_s_jacobian_and_two_rates_split_the_columns():
    rng = np.random.default_rng(0)
    D, grasped, points, poses = _state(rng)
    for lever in ("grasp", "point"):
        paper = dimrig.jacobian(points, poses, grasped, D, 3.0, rotation_scale=2.0, lever=lever)
        model = models.DiminishingRigidity(D, grasped, 3.0, rotation_scale=2.0, lever=lever)
        np.testing.assert_array_equal(model.jacobian(points, poses), paper)
        two = models.DiminishingRigidity(
            D, grasped, 3.0, k_rotation=7.0, rotation_scale=2.0, lever=lever
        ).jacobian(points, poses)
        turning = dimrig.jacobian(points, poses, grasped, D, 7.0, rotation_scale=2.0, lever=lever)
        translation = np.r_[:3, 6:9]  # both grippers' translation columns
        rotation = np.r_[3:6, 9:12]
        np.testing.assert_array_equal(two[:, translation], paper[:, translation])
        np.testing.assert_array_equal(two[:, rotation], turning[:, rotation])
        assert not np.allclose(two[:, rotation], paper[:, rotation])


def test_a_controller_given_the_paper_s_model_steps_exactly_as_with_its_k():
    rng = np.random.default_rng(1)
    D, grasped, points, poses = _state(rng)
    desired = rng.normal(size=points.shape)
    params = ControllerParams(k=4.0, lam=0.01, beta=10.0, alpha=0.05)
    by_k = dimrig.Controller(D, grasped, params.varied(rotation_scale=5.0))
    model = models.DiminishingRigidity(D, grasped, 4.0, rotation_scale=5.0)
    by_model = dimrig.Controller(D, grasped, params, model=model)
    np.testing.assert_array_equal(
        by_model.step(points, poses, desired), by_k.step(points, poses, desired)
    )
    assert by_model.model is model and by_model.k == 4.0 and by_model.model.rotation_scale == 5.0
    with pytest.raises(ValueError, match="rotation_scale"):  # it would be ignored: refused
        dimrig.Controller(D, grasped, params.varied(rotation_scale=5.0), model=model)
    other = models.DiminishingRigidity(D, grasped[::-1], 4.0)
    with pytest.raises(ValueError, match="grasp"):
        dimrig.Controller(D, grasped, params, model=other)
    learned = models.AdaptiveJacobian(np.zeros((3 * len(D), 12)))
    with pytest.raises(ValueError, match="re-grasp"):  # a matrix start knows no grasp
        by_model.model = learned
        by_model.grasped = grasped[::-1]
    assert all(map(np.array_equal, by_model.grasped, grasped))  # left as it was


class _LinearObject:
    """A stand-in whose points move exactly by a fixed J_true: dP = J_true dq."""

    def __init__(self, rng, P=5, G=2):
        self.J = rng.normal(size=(3 * P, 6 * G))
        self.points = rng.normal(size=(P, 3))
        self.poses = np.stack([np.eye(4)] * G)

    def move(self, twists):
        before = self.points.copy()
        self.points = self.points + (self.J @ np.ravel(twists)).reshape(-1, 3)
        return before, self.points


def _prediction_error(model, world, twists):
    """|J dq - dP| / |dP| for one move of `world`, which the model is then told about."""
    predicted = model.jacobian(world.points, world.poses) @ np.ravel(twists)
    before, after = world.move(twists)
    error = np.linalg.norm(predicted - (after - before).ravel()) / np.linalg.norm(after - before)
    model.observe(before, world.poses, twists, after)
    return error


class _WrongSign(models.AdaptiveJacobian):
    """Broyden's update with its sign flipped: J moves away from the motion it saw."""

    def observe(self, points_before, gripper_poses_before, twists, points_after, rho=None):
        self.learning_rate = -abs(self.learning_rate)
        super().observe(points_before, gripper_poses_before, twists, points_after)


def test_the_adaptive_jacobian_closes_on_the_motion_and_the_wrong_sign_runs_away():
    rng = np.random.default_rng(2)
    errors = {}
    for make in (models.AdaptiveJacobian, _WrongSign):
        world = _LinearObject(np.random.default_rng(3))
        model = make(np.zeros_like(world.J), learning_rate=0.5)
        errors[make] = [
            _prediction_error(model, world, rng.normal(0.0, 0.01, (2, 6))) for _ in range(300)
        ]
    right, wrong = (np.array(errors[m]) for m in (models.AdaptiveJacobian, _WrongSign))
    assert right[-20:].max() < 0.1 * right[:5].min()  # the secant updates learn J
    assert wrong[-20:].min() > 10 * wrong[:5].max()  # the flipped update diverges


def test_a_full_step_of_broyden_matches_the_move_it_saw_exactly():
    world = _LinearObject(np.random.default_rng(4))
    model = models.AdaptiveJacobian(np.zeros_like(world.J), learning_rate=1.0)
    twists = np.random.default_rng(5).normal(0.0, 0.01, (2, 6))
    before, after = world.move(twists)
    model.observe(before, world.poses, twists, after)
    np.testing.assert_allclose(
        model.jacobian(after, world.poses) @ twists.ravel(), (after - before).ravel(), atol=1e-12
    )


def test_least_squares_recovers_j_from_a_full_window_and_keeps_its_start_until_then():
    rng = np.random.default_rng(6)
    world = _LinearObject(rng)
    start = rng.normal(size=world.J.shape)
    model = models.LeastSquaresJacobian(start, window=15)
    for _ in range(14):
        _prediction_error(model, world, rng.normal(0.0, 0.01, (2, 6)))
        np.testing.assert_array_equal(model.jacobian(world.points, world.poses), start)
    _prediction_error(model, world, rng.normal(0.0, 0.01, (2, 6)))
    np.testing.assert_allclose(model.jacobian(world.points, world.poses), world.J, atol=1e-9)


def test_a_rank_deficient_window_stays_finite_and_keeps_the_start_where_it_saw_nothing():
    world = _LinearObject(np.random.default_rng(7))
    start = np.random.default_rng(8).normal(size=world.J.shape)
    model = models.LeastSquaresJacobian(start, window=10)
    pull = np.zeros((2, 6))
    pull[0, 0] = 0.01  # ten moves all along gripper 0's x
    for _ in range(10):
        before, after = world.move(pull)
        model.observe(before, world.poses, pull, after)
    J = model.jacobian(world.points, world.poses)
    assert np.isfinite(J).all()
    np.testing.assert_allclose(J[:, 0], world.J[:, 0], atol=1e-9)  # the direction it saw
    np.testing.assert_allclose(J[:, 1:], start[:, 1:], atol=1e-9)  # the rest, its start
    still = models.LeastSquaresJacobian(start, window=2)
    for _ in range(3):  # moves of nothing, or under `least`, teach nothing
        still.observe(world.points, world.poses, np.zeros((2, 6)), world.points)
        still.observe(world.points, world.poses, np.full((2, 6), 1e-5), world.points + 0.01)
    assert still.moves == []


def test_a_run_tells_the_model_every_move():
    from dimrig.tasks import Coverage
    from dimrig.worlds import PlanarRope

    world = PlanarRope(n=12, length=0.6, grasp=(0,))
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=5.0, lam=0.01, beta=1.0, alpha=0.01)
    )
    start = controller.model
    learning = models.AdaptiveJacobian(start, learning_rate=0.5)
    controller.model = learning
    seen = []
    observe = learning.observe
    learning.observe = lambda *move, rho: (seen.append((*move, rho)), observe(*move, rho=rho))
    task = Coverage(world.rest_points + [0.0, 0.2, 0.0], covered=0.01)
    history = dimrig.run(world, task, controller, 6)
    assert len(seen) == 5  # after each move but the last, once the next state is sensed
    np.testing.assert_array_equal(seen[1][0], seen[0][3])  # one move's after, the next's before
    for t, (before, poses, twists, _, rho) in enumerate(seen):  # the move the History recorded
        np.testing.assert_array_equal(twists, history.commands[t])
        assert rho == (history.errors[t], history.errors[t + 1])  # no noise: sensed is true
        np.testing.assert_array_equal(before, history.points[t])
        np.testing.assert_array_equal(poses, history.gripper_poses[t])
    assert not np.allclose(learning.J, start.jacobian(seen[0][0], seen[0][1]))


def test_a_learning_model_with_a_user_is_refused():
    from dimrig.experiments import collaborative_cloth

    world, task, controller = collaborative_cloth(n=6)
    with world:
        controller.model = models.AdaptiveJacobian(controller.model)
        with pytest.raises(ValueError, match="user"):
            dimrig.run(world, task, controller, 2, user=object())


@pytest.mark.parametrize("bandit", [UCB1Normal, KalmanBandit])
def test_a_bandit_over_models_drives_with_its_arm_and_teaches_every_model(bandit):
    rng = np.random.default_rng(9)
    D, grasped, points, poses = _state(rng)
    paper = models.DiminishingRigidity(D, grasped, 4.0)
    arms = [model_from_spec(spec, paper) for spec in ("adaptive", "least_squares", "rigidity")]
    over_models = bandit(arms)
    params = ControllerParams(k=4.0, lam=0.01, beta=1.0, alpha=0.05)  # k unused: the model's
    controller = dimrig.Controller(D, grasped, params, model=over_models)
    played = arms[over_models.arm].jacobian(points, poses)
    np.testing.assert_array_equal(controller.jacobian(points, poses), played)
    twists = rng.normal(0.0, 0.01, (2, 6))
    after = points + rng.normal(0.0, 0.001, points.shape)
    over_models.observe(points, poses, twists, after, rho=(2.0, 1.5))
    assert arms[0].J is not None and len(arms[1].moves) == 1  # both learned, played or not
    assert over_models.plays.sum() == 1


def test_specs_name_the_models_and_bad_ones_say_what_is_expected():
    rng = np.random.default_rng(10)
    D, grasped, _, _ = _state(rng)
    paper = models.DiminishingRigidity(D, grasped, 4.0, rotation_scale=50.0)
    two = model_from_spec({"kind": "rigidity", "k_rotation": 9.0}, paper)
    assert (two.k, two.k_rotation, two.rotation_scale) == (4.0, 9.0, 50.0)
    adaptive = model_from_spec({"kind": "adaptive", "learning_rate": 0.3}, paper)
    assert adaptive.learning_rate == 0.3 and adaptive.start is not paper
    assert model_name({"kind": "least_squares", "window": 20}) == "least squares (window 20)"
    with pytest.raises(ValueError, match="'kind'"):
        model_from_spec("broyden", paper)
    with pytest.raises(ValueError, match="window"):
        model_from_spec({"kind": "adaptive", "window": 3}, paper)
    with pytest.raises(ValueError, match="learning_rate"):
        models.AdaptiveJacobian(paper, learning_rate=0.0)
    with pytest.raises(ValueError, match="learning_rate"):
        models.AdaptiveJacobian(paper, learning_rate=1.5)
    with pytest.raises(ValueError, match="window"):
        models.LeastSquaresJacobian(paper, window=0)
    with pytest.raises(ValueError, match="start"):
        models.AdaptiveJacobian(np.zeros((4, 6)))
    with pytest.raises(ValueError, match="twists"):
        models.AdaptiveJacobian(paper).observe(
            np.zeros((6, 3)), np.stack([np.eye(4)] * 2), np.zeros((1, 6)), np.zeros((6, 3))
        )
    with pytest.raises(ValueError, match="model"):
        params = ControllerParams(k=4.0, lam=0.01, beta=1.0, alpha=0.05)
        dimrig.Controller(D, grasped, params).model = "adaptive"


def test_the_experiments_take_a_model_or_a_set_of_them():
    from dimrig.experiments import prediction_study, rope_winding

    paper = rope_winding(iterations=4)
    same = rope_winding(iterations=4, model="rigidity")
    np.testing.assert_array_equal(same.errors, paper.errors)  # the paper's model, by its spec
    learned = rope_winding(iterations=4, model={"kind": "adaptive", "learning_rate": 1.0})
    assert np.isnan(learned.k).all() and learned.errors[-1] != paper.errors[-1]
    bandit = rope_winding(iterations=4, model=["rigidity", {"kind": "least_squares", "window": 2}])
    assert len(bandit) == 4
    with pytest.raises(ValueError, match="k must be a number"):
        rope_winding(iterations=2, params={"k": "fit"})
    study = prediction_study("rope", ["rigidity", "adaptive"], iterations=5)
    assert study["names"] == ["rigidity", "adaptive"] and study["errors"].shape == (2, 4)
    assert np.all((study["errors"] > 0) & np.isfinite(study["errors"]))


def test_on_a_simulated_rope_broyden_predicts_better_and_the_wrong_sign_worse():
    """The paper's controller drags a pymunk rope; the recorder asks each model about every
    move before it learns from it (the measured motion, not a made-up linear one)."""
    from dimrig.tasks import Coverage
    from dimrig.worlds import PlanarRope

    world = PlanarRope(n=12, length=0.6, grasp=(0,))
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=5.0, lam=0.01, beta=1.0, alpha=0.01)
    )
    paper = controller.model
    right = models.AdaptiveJacobian(paper, learning_rate=0.5)
    wrong = _WrongSign(models.DiminishingRigidity(paper.D, paper.grasped, 5.0), 0.5)
    recorder = models.PredictionRecorder(paper, [paper, right, wrong])
    controller.model = recorder
    task = Coverage(world.rest_points + [0.1, 0.25, 0.0], covered=0.01)
    dimrig.run(world, task, controller, 30)
    paper_error, right_error, wrong_error = (np.median(e[10:]) for e in recorder.errors)
    assert right_error < paper_error < wrong_error
    assert wrong_error > 2 * paper_error


def test_the_recorder_scores_a_move_before_the_model_learns_it_and_passes_a_regrasp_on():
    learning = models.AdaptiveJacobian(np.zeros((3, 6)), learning_rate=1.0)
    recorder = models.PredictionRecorder(learning, [learning])
    here, pose = np.zeros((1, 3)), np.eye(4)[None]
    recorder.observe(here, pose, [[0.01, 0, 0, 0, 0, 0]], [[0.005, 0, 0]])
    recorder.observe(here, pose, [[0.01, 0, 0, 0, 0, 0]], [[0.005, 0, 0]])
    assert recorder.errors[0] == [1.0, 0.0]  # scored blind, then with what the first taught
    assert recorder.learns  # so a run refuses it a user
    D = dimrig.geodesic_distances(chain(4))
    paper = models.DiminishingRigidity(D, [[0]], 3.0)
    watched = models.DiminishingRigidity(D, [[0]], 9.0)
    recorder = models.PredictionRecorder(paper, [watched])
    recorder.grasped = [[3]]
    assert paper.grasped[0].tolist() == [3] and watched.grasped[0].tolist() == [3]
    assert not recorder.learns
