"""The finite-difference Jacobian of Section IV.A, by restarting the world for each column."""

import pytest

pytest.importorskip("pybullet", reason="pybullet is not installed (the extra `bullet`)")

import numpy as np

from dimrig import Controller
from dimrig.experiments.finite_difference import finite_difference_jacobian, prediction_errors
from dimrig.params import PLANAR_WINDING
from dimrig.worlds import BulletRope


def small_rope():
    return BulletRope(n=10, length=0.25)


def test_the_held_point_moves_with_the_gripper_and_the_cost_is_counted():
    commands = [np.array([[0.0, 0.004, 0.002, 0, 0, 0]])] * 3
    J, cost = finite_difference_jacobian(small_rope, commands, 0.003, dofs=[0, 1, 2])
    held = J[0:3, 0:3]  # the held capsule follows its gripper, pinned by a soft constraint
    assert np.all(np.diag(held) > 0.8) and np.abs(held - np.eye(3)).max() < 0.3, held
    far = np.linalg.norm(J[-3:, 0:3], axis=0)
    assert np.all(far < 0.9)  # the far end follows less
    assert np.all(J[:, 3:] == 0)  # columns not asked for stay zero
    per_command = 4 + 6  # sub-steps and settling steps of a BulletWorld command
    assert cost["steps"] == (1 + 3) * (3 + 1) * per_command  # the still run and 3 columns
    assert cost["seconds"] > 0


def test_prediction_errors_are_relative_and_deterministic():
    commands = [np.array([[0.0, 0.004, 0.002, 0, 0, 0]])] * 2
    command = np.array([[0.003, 0.003, 0.001, 0, 0, 0]])
    with small_rope() as world:
        controller = Controller.for_world(world, PLANAR_WINDING)
    first = prediction_errors(small_rope, commands, command, [0.003], controller)
    again = prediction_errors(small_rope, commands, command, [0.003], controller)
    assert first["fd"] == again["fd"]  # pybullet replays exactly
    assert 0 <= first["fd"][0] < 1 and 0 <= first["rigidity"] < 2
    assert np.linalg.norm(first["motion"][0]) > 0.003  # the held end moved with the command
