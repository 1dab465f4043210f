"""The tuners of k: each, fed data made with a known k, finds it."""

import numpy as np
import pytest

import dimrig
from dimrig.tuning import (
    FittedK,
    KalmanBandit,
    Step,
    UCB1Normal,
    fit_k,
    predicted_motion,
    tuner,
)
from tests.helpers import chain, grid, random_pose


def _controller(rest, grasped, k=10.0, rotation=True):
    D = dimrig.geodesic_distances(rest)
    return dimrig.Controller(D, grasped, k=k, lam=0.01, beta=100.0, alpha=0.01, rotation=rotation)


def _step(controller, rest, poses, twists, k_true, noise=0.0, rng=None):
    """The motion a world with rate k_true would show for these twists, made with the public
    Jacobian of Eqs. 5-8 (not with the tuner's own code)."""
    J = dimrig.jacobian(
        rest, poses, controller.grasped, controller.D, k_true, rotation=controller.rotation
    )
    moved = rest + (J @ np.ravel(twists)).reshape(-1, 3)
    if noise:
        moved = moved + rng.normal(0.0, noise, moved.shape)
    return Step(rest, poses, twists, moved, 1.0, 0.5)


@pytest.mark.parametrize("k_true", [2.0, 10.0, 37.0])
def test_the_fit_recovers_the_k_that_made_the_motion(k_true):
    rng = np.random.default_rng(1)
    rest = grid(8, 0.5)
    controller = _controller(rest, [[0], [7]])
    poses = np.stack([dimrig.pose_from(np.zeros(3), rest[i]) for i in (0, 7)])
    twists = rng.normal(0, 0.01, (2, 6))
    assert fit_k(controller, _step(controller, rest, poses, twists, k_true)) == pytest.approx(
        k_true, rel=1e-3
    )


def test_the_fit_is_not_the_controllers_k_and_survives_noise():
    rng = np.random.default_rng(2)
    rest = chain(30, 1.0)
    controller = _controller(rest, [[0]], k=40.0, rotation=False)
    tuning = FittedK(k=40.0, rate=0.3)
    for _ in range(30):
        twists = np.zeros((1, 6))
        twists[0, :3] = rng.normal(0, 0.01, 3)
        step = _step(controller, rest, np.eye(4)[None], twists, 8.0, noise=2e-4, rng=rng)
        tuning.observe(step, controller)
    assert tuning.k == pytest.approx(8.0, rel=0.15)  # from 40 toward the true 8
    assert len(tuning.fits) == 30


def test_a_still_command_teaches_nothing():
    rest = chain(5)
    controller = _controller(rest, [[0]])
    tuning = FittedK(k=5.0)
    tuning.observe(Step(rest, np.eye(4)[None], np.zeros((1, 6)), rest, 1.0, 1.0), controller)
    assert tuning.k == 5.0 and tuning.fits == []


def test_small_moves_add_up_instead_of_freezing_the_fit():
    """Commands under `least` alone are fitted together once they reach it: a k that makes
    the commands small (k = 40 here) no longer stays for ever."""
    rest = chain(30, 1.0)
    controller = _controller(rest, [[0]], k=40.0, rotation=False)
    tuning = FittedK(k=40.0, rate=1.0, least=1e-3)
    twists = np.array([[4e-4, -3e-4, 1e-4, 0, 0, 0]])
    points = rest
    for _ in range(3):
        step = _step(controller, points, np.eye(4)[None], twists, 8.0)
        tuning.observe(step, controller)
        points = step.points_after
    assert len(tuning.fits) == 1 and tuning.k == pytest.approx(8.0, rel=1e-3)
    assert tuning.pending is None


def _pull(bandit, means, rounds, seed=0):
    """Play a bandit whose arm j pays N(means[j], 0.3): the reward is the drop in rho."""
    rng = np.random.default_rng(seed)
    for _ in range(rounds):
        reward = rng.normal(means[bandit.arm], 0.3)
        bandit.observe(Step(None, None, None, None, 10.0, 10.0 - reward))
    return np.array(bandit.played)


@pytest.mark.parametrize("make", [UCB1Normal, lambda arms: KalmanBandit(arms, seed=3)])
def test_a_bandit_learns_the_k_that_lowers_rho_most(make):
    arms = [2.0, 4.0, 8.0, 16.0, 32.0]
    means = np.array([0.1, 0.2, 0.6, 0.3, 0.0])  # k = 8 lowers rho most
    played = _pull(make(arms), means, 600)
    late = np.bincount(played[300:], minlength=len(arms))
    assert np.argmax(late) == 2, late
    assert late[2] > 0.5 * late.sum()


def test_the_kalman_bandit_follows_a_change_of_best_arm():
    bandit = KalmanBandit([4.0, 16.0], noise=0.3, drift=0.1, seed=0)
    _pull(bandit, np.array([0.5, 0.0]), 200)
    played = _pull(bandit, np.array([0.0, 0.5]), 300, seed=1)[200:]
    assert np.mean(played[-100:] == 1) > 0.7  # it moved to the new best k


def test_tuner_names_and_bad_input():
    assert isinstance(tuner("fit"), FittedK) and isinstance(tuner("ucb1"), UCB1Normal)
    assert isinstance(tuner("kalman", seed=4), KalmanBandit)
    assert isinstance(tuner("auto"), (FittedK, UCB1Normal, KalmanBandit))
    assert tuner(14.0) is None
    with pytest.raises(ValueError, match="k must be"):
        tuner("best")
    with pytest.raises(ValueError, match="arms"):
        UCB1Normal([4.0])
    with pytest.raises(ValueError, match="rate"):
        FittedK(rate=2.0)
    with pytest.raises(ValueError, match="bounds"):
        FittedK(bounds=(5.0, 1.0))


def test_run_feeds_the_tuner_and_records_k():
    from dimrig.worlds import RigidWorld

    rng = np.random.default_rng(0)
    world = RigidWorld(chain(10), random_pose(rng, 0.1))
    controller = dimrig.Controller.for_world(
        world, k=30.0, lam=0.01, beta=10.0, alpha=0.01, lever="point"
    )
    task = dimrig.tasks.Matching(world.sense_points() + [0.05, 0.0, 0.0])
    tuning = FittedK(k=30.0, rate=0.5)
    history = dimrig.run(world, task, controller, 12, tuner=tuning)
    assert history.k[0] == 30.0 and history.k[-1] < 5.0  # a rigid body: k goes toward 0
    assert controller.k == tuning.k


def test_predicted_motion_is_the_jacobian_times_the_twists():
    rng = np.random.default_rng(5)
    rest = grid(5, 0.4)
    controller = _controller(rest, [[0], [4]])
    poses = np.stack([dimrig.pose_from(rng.normal(size=3), rest[i]) for i in (0, 4)])
    twists = rng.normal(0, 0.01, (2, 6))
    J = dimrig.jacobian(rest, poses, controller.grasped, controller.D, 7.0)
    np.testing.assert_allclose(
        predicted_motion(controller, rest, poses, twists, 7.0), (J @ twists.ravel()).reshape(-1, 3)
    )


def test_a_tuner_with_a_user_is_refused():
    from dimrig.worlds import RigidWorld

    world = RigidWorld(chain(4), np.eye(4))
    controller = dimrig.Controller.for_world(world, k=3.0, lam=0.01, beta=1.0, alpha=0.01)
    task = dimrig.tasks.Matching(world.sense_points())
    with pytest.raises(ValueError, match="tuner"):
        dimrig.run(world, task, controller, 2, user=object(), tuner=FittedK())


def test_a_tuner_given_to_an_experiment_is_the_one_that_learns():
    """The experiment hands the caller's own tuner to the run (the presets copy nothing), so
    that what it learned can be read afterwards, as chapter 10's exercises do."""
    from dimrig.experiments import rope_winding

    bandit = KalmanBandit(seed=0)
    history = rope_winding(k=bandit, iterations=5)
    assert len(bandit.played) == 4  # told of every command but the last
    assert history.k[0] == bandit.arms[bandit.played[0]]
