"""The models that tune k: each, fed data made with a known k, finds it."""

import numpy as np
import pytest

import dimrig
from dimrig import models
from dimrig.experiments.control import model_from_spec
from dimrig.params import ControllerParams
from dimrig.tuning import ARMS, FittedK, KalmanBandit, UCB1Normal, over_k
from tests.helpers import chain, grid, random_pose


def _fitted(rest, grasped, k=10.0, rotation=True, **options):
    return FittedK(dimrig.geodesic_distances(rest), grasped, k, rotation=rotation, **options)


def _moved(model, rest, poses, twists, k_true, noise=0.0, rng=None):
    """Where the points go when a world with rate k_true takes these twists, made with the
    public Jacobian of Eqs. 5-8 (not with the model's own code)."""
    J = dimrig.jacobian(rest, poses, model.grasped, model.D, k_true, rotation=model.rotation)
    moved = rest + (J @ np.ravel(twists)).reshape(-1, 3)
    if noise:
        moved = moved + rng.normal(0.0, noise, moved.shape)
    return moved


@pytest.mark.parametrize("k_true", [2.0, 10.0, 37.0])
def test_the_fit_recovers_the_k_that_made_the_motion(k_true):
    rng = np.random.default_rng(1)
    rest = grid(8, 0.5)
    model = _fitted(rest, [[0], [7]])
    poses = np.stack([dimrig.pose_from(np.zeros(3), rest[i]) for i in (0, 7)])
    twists = rng.normal(0, 0.01, (2, 6))
    moved = _moved(model, rest, poses, twists, k_true)
    assert model.fit(rest, poses, twists, moved) == pytest.approx(k_true, rel=1e-3)


def test_the_fit_with_a_rotation_rate_apart_finds_the_translation_rate():
    """A model whose rotation columns have their own rate fits k with those columns held at
    it: motion made with k 6 and k_rotation 20 gives back 6. (Levers to each point: with the
    grasp's, a gripper on its one node would turn nothing.)"""
    rng = np.random.default_rng(3)
    rest = grid(6, 0.5)
    D = dimrig.geodesic_distances(rest)
    model = FittedK(D, [[0], [5]], 10.0, k_rotation=20.0, lever="point")
    poses = np.stack([dimrig.pose_from(rng.normal(size=3), rest[i]) for i in (0, 5)])
    twists = rng.normal(0, 0.01, (2, 6))
    truth = models.DiminishingRigidity(D, [[0], [5]], 6.0, k_rotation=20.0, lever="point")
    moved = rest + (truth.jacobian(rest, poses) @ twists.ravel()).reshape(-1, 3)
    assert model.fit(rest, poses, twists, moved) == pytest.approx(6.0, rel=1e-3)
    one_rate = _fitted(rest, [[0], [5]], lever="point")  # misreads the same motion
    assert abs(one_rate.fit(rest, poses, twists, moved) - 6.0) > 0.1


def test_the_fit_is_not_the_start_and_survives_noise():
    rng = np.random.default_rng(2)
    rest = chain(30, 1.0)
    model = _fitted(rest, [[0]], k=40.0, rotation=False, rate=0.3)
    for _ in range(30):
        twists = np.zeros((1, 6))
        twists[0, :3] = rng.normal(0, 0.01, 3)
        moved = _moved(model, rest, np.eye(4)[None], twists, 8.0, noise=2e-4, rng=rng)
        model.observe(rest, np.eye(4)[None], twists, moved)
    assert model.k == pytest.approx(8.0, rel=0.15)  # from 40 toward the true 8
    assert len(model.fits) == 30
    np.testing.assert_allclose(model.weights, dimrig.rigidity(model.D, model.grasped, model.k))


def test_a_still_command_teaches_nothing():
    rest = chain(5)
    model = _fitted(rest, [[0]], k=5.0)
    model.observe(rest, np.eye(4)[None], np.zeros((1, 6)), rest)
    assert model.k == 5.0 and model.fits == []


def test_small_moves_add_up_instead_of_freezing_the_fit():
    """Commands under `least` alone are fitted together once they reach it: a k that makes
    the commands small (k = 40 here) no longer stays for ever; a re-grasp drops them."""
    rest = chain(30, 1.0)
    model = _fitted(rest, [[0]], k=40.0, rotation=False, rate=1.0, least=1e-3)
    twists = np.array([[4e-4, -3e-4, 1e-4, 0, 0, 0]])
    points = rest
    for _ in range(3):
        moved = _moved(model, points, np.eye(4)[None], twists, 8.0)
        model.observe(points, np.eye(4)[None], twists, moved)
        points = moved
    assert len(model.fits) == 1 and model.k == pytest.approx(8.0, rel=1e-3)
    assert model.pending is None
    model.observe(points, np.eye(4)[None], twists, points)
    assert model.pending is not None
    model.grasped = [[1]]
    assert model.pending is None


def test_the_fitted_model_drives_the_controller_as_the_paper_s_at_its_k():
    rng = np.random.default_rng(4)
    rest = grid(5, 0.4)
    D = dimrig.geodesic_distances(rest)
    fitted = FittedK(D, [[0], [4]], 7.0)
    poses = np.stack([dimrig.pose_from(rng.normal(size=3), rest[i]) for i in (0, 4)])
    twists = rng.normal(0, 0.01, (2, 6))
    J = dimrig.jacobian(rest, poses, fitted.grasped, D, 7.0)
    np.testing.assert_allclose(fitted.jacobian(rest, poses), J)
    np.testing.assert_allclose(
        fitted.predicted_motion(rest, poses, twists, 7.0), (J @ twists.ravel()).reshape(-1, 3)
    )


def _pull(bandit, means, rounds, seed=0):
    """Play a bandit whose arm j pays N(means[j], 0.3)."""
    rng = np.random.default_rng(seed)
    for _ in range(rounds):
        bandit.reward(rng.normal(means[bandit.arm], 0.3))
    return np.array(bandit.played)


def _arms(ks):
    rest = chain(6)
    return over_k(models.DiminishingRigidity(dimrig.geodesic_distances(rest), [[0]], 10.0), ks)


@pytest.mark.parametrize("make", [UCB1Normal, lambda arms: KalmanBandit(arms, seed=3)])
def test_a_bandit_learns_the_k_that_lowers_rho_most(make):
    ks = [2.0, 4.0, 8.0, 16.0, 32.0]
    means = np.array([0.1, 0.2, 0.6, 0.3, 0.0])  # k = 8 lowers rho most
    bandit = make(_arms(ks))
    played = _pull(bandit, means, 600)
    late = np.bincount(played[300:], minlength=len(ks))
    assert np.argmax(late) == 2, late
    assert late[2] > 0.5 * late.sum()
    assert bandit.k == ks[bandit.arm]


def test_the_kalman_bandit_follows_a_change_of_best_arm():
    bandit = KalmanBandit(_arms([4.0, 16.0]), noise=0.3, drift=0.1, seed=0)
    _pull(bandit, np.array([0.5, 0.0]), 200)
    played = _pull(bandit, np.array([0.0, 0.5]), 300, seed=1)[200:]
    assert np.mean(played[-100:] == 1) > 0.7  # it moved to the new best k


def test_a_bandit_is_rewarded_by_the_drop_in_rho_it_is_told():
    bandit = UCB1Normal(_arms([4.0, 16.0]))
    rest = chain(6)
    first = bandit.arm
    bandit.observe(rest, np.eye(4)[None], np.zeros((1, 6)), rest, rho=(3.0, 2.5))
    assert bandit.sums[first] == 0.5 and bandit.squares[first] == 0.25  # before - after
    with pytest.raises(ValueError, match="rho"):
        bandit.observe(rest, np.eye(4)[None], np.zeros((1, 6)), rest)
    with pytest.raises(ValueError, match="rho"):
        bandit.observe(rest, np.eye(4)[None], np.zeros((1, 6)), rest, rho=(1.0, 0.5, 0.2))
    with pytest.raises(ValueError, match="ks"):
        _arms([4.0, -1.0])


def test_the_spec_names_and_bad_input():
    rest = chain(6)
    paper = models.DiminishingRigidity(dimrig.geodesic_distances(rest), [[0]], 12.0)
    fitted = model_from_spec("fit", paper)
    assert isinstance(fitted, FittedK) and fitted.k == 12.0  # it starts at the paper's k
    assert isinstance(model_from_spec({"kind": "fit", "rate": 0.5}, paper), FittedK)
    ucb1 = model_from_spec("ucb1", paper)
    assert isinstance(ucb1, UCB1Normal) and [arm.k for arm in ucb1.arms] == list(ARMS)
    kalman = model_from_spec({"kind": "kalman", "arms": [3.0, 9.0]}, paper, seed=4)
    assert isinstance(kalman, KalmanBandit) and [arm.k for arm in kalman.arms] == [3.0, 9.0]
    with pytest.raises(ValueError, match="'kind'"):
        model_from_spec("auto", paper)
    with pytest.raises(ValueError, match="arms"):
        UCB1Normal(_arms([4.0]))
    with pytest.raises(ValueError, match="arms"):
        KalmanBandit([4.0, 8.0])  # values of k are not models: over_k makes them
    with pytest.raises(ValueError, match="rate"):
        _fitted(rest, [[0]], rate=2.0)
    with pytest.raises(ValueError, match="bounds"):
        _fitted(rest, [[0]], bounds=(5.0, 1.0))
    with pytest.raises(ValueError, match="k must be a number"):
        dimrig.params.ROPE_WINDING.varied(k="fit")
    with pytest.raises(ValueError, match="k must be a number"):
        ControllerParams(k=paper, lam=0.01, beta=1.0, alpha=0.01)  # a model is not a k


def test_run_tells_the_fitted_model_and_records_k():
    from dimrig.worlds import RigidWorld

    rng = np.random.default_rng(0)
    world = RigidWorld(chain(10), random_pose(rng, 0.1))
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=30.0, lam=0.01, beta=10.0, alpha=0.01, lever="point")
    )
    controller.model = FittedK(controller.D, controller.grasped, 30.0, lever="point", rate=0.5)
    task = dimrig.tasks.Matching(world.sense_points() + [0.05, 0.0, 0.0])
    history = dimrig.run(world, task, controller, 12)
    assert history.k[0] == 30.0 and history.k[-1] < 5.0  # a rigid body: k goes toward 0
    assert controller.k == controller.model.k


def test_a_model_that_tunes_k_with_a_user_is_refused():
    from dimrig.worlds import RigidWorld

    world = RigidWorld(chain(4), np.eye(4))
    controller = dimrig.Controller.for_world(
        world, ControllerParams(k=3.0, lam=0.01, beta=1.0, alpha=0.01)
    )
    controller.model = model_from_spec("kalman", controller.model)
    task = dimrig.tasks.Matching(world.sense_points())
    with pytest.raises(ValueError, match="user"):
        dimrig.run(world, task, controller, 2, user=object())


def test_a_model_given_to_an_experiment_is_the_one_that_learns():
    """The experiment drives with the caller's own model, so that what it learned can be read
    afterwards, as chapter 10's exercises do; every experiment takes `model`, the planar
    ones too."""
    from dimrig.experiments import planar_winding, rope_winding

    made = []

    def bandit(paper):
        made.append(KalmanBandit(over_k(paper), seed=0))
        return made[-1]

    history = rope_winding(model=bandit, iterations=5)
    assert len(made[0].played) == 4  # told of every command but the last
    assert history.k[0] == made[0].arms[made[0].played[0]].k
    planar = planar_winding(iterations=6, model="fit")
    assert planar.k[0] == dimrig.params.PLANAR_WINDING.k and planar.k[-1] != planar.k[0]
    with pytest.raises(ValueError, match="points"):  # a 6-point chain's arms: not the rope's
        rope_winding(model=KalmanBandit(_arms(ARMS)), iterations=2)
