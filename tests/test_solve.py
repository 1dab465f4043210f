import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig
from dimrig.params import ControllerParams

seeds = st.integers(0, 2**32 - 1)


@settings(max_examples=40)
@given(seeds, st.integers(6, 40), st.integers(1, 6))
def test_full_column_rank_gives_the_papers_formula(seed, rows, columns):
    A = np.random.default_rng(seed).normal(size=(rows, columns))
    expected = np.linalg.inv(A.T @ A) @ A.T  # footnote 2
    np.testing.assert_allclose(dimrig.pseudo_inverse(A), expected, atol=1e-9)


@settings(max_examples=40)
@given(seeds, st.integers(1, 5))
def test_full_row_rank_gives_the_moore_penrose_inverse(seed, rows):
    A = np.random.default_rng(seed).normal(size=(rows, 6))
    np.testing.assert_allclose(dimrig.pseudo_inverse(A), np.linalg.pinv(A), atol=1e-9)
    np.testing.assert_allclose(A @ dimrig.pseudo_inverse(A), np.eye(rows), atol=1e-9)


def test_rank_deficient_gives_a_finite_damped_least_squares_inverse():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(30, 4)) @ rng.normal(size=(4, 12))  # rank 4 of 12 columns
    inverse = dimrig.pseudo_inverse(A)
    assert np.all(np.isfinite(inverse))
    np.testing.assert_allclose(inverse, np.linalg.pinv(A), atol=1e-5)
    assert not dimrig.pseudo_inverse(np.zeros((9, 6))).any()


def test_clamp_holds_the_step_length_and_keeps_its_direction():
    qdot = np.array([3.0, 0, 4.0, 0, 0, 12.0])
    clamped = dimrig.clamp_step(qdot, 0.5)
    assert np.linalg.norm(clamped) == np.float64(0.5)
    np.testing.assert_allclose(clamped / 0.5, qdot / 13.0)
    small = np.array([0.1, 0.0, 0.0])
    np.testing.assert_array_equal(dimrig.clamp_step(small, 0.5), small)


def test_tiny_and_huge_matrices_are_inverted_not_zeroed():
    np.testing.assert_allclose(dimrig.pseudo_inverse([[1e-170]]), [[1e170]])
    np.testing.assert_allclose(dimrig.pseudo_inverse([[1e160], [0.0]]), [[1e-160, 0.0]])


def test_the_clamp_counts_each_component_by_its_weight():
    # A gripper translating 3 mm and turning 0.08 rad: counted as metres, the turn makes the
    # step 0.0801 long and the clamp cuts the translation to 0.075 mm; counted at the paper's
    # 5 cm a radian it is 0.005 long, and the clamp keeps 1.2 mm of the translation.
    qdot = np.array([0.003, 0.0, 0.0, 0.0, 0.0, 0.08])
    plain = dimrig.clamp_step(qdot, 0.002)
    weights = np.array([1.0, 1.0, 1.0, 0.05, 0.05, 0.05])
    paper = dimrig.clamp_step(qdot, 0.002, weights=weights)
    assert plain[0] == pytest.approx(0.002 * 0.003 / np.hypot(0.003, 0.08))
    assert paper[0] == pytest.approx(0.002 * 0.003 / 0.005)
    assert np.linalg.norm(paper * weights) == pytest.approx(0.002)
    np.testing.assert_allclose(paper / paper[0], qdot / qdot[0])  # the direction is kept
    with pytest.raises(ValueError, match="weights"):
        dimrig.clamp_step(qdot, 0.002, weights=[1.0, -1.0, 1, 1, 1, 1])
    with pytest.raises(ValueError, match="broadcast"):
        dimrig.clamp_step(qdot, 0.002, weights=[1.0, 1.0])


def test_the_controllers_radian_length_weighs_rotation_in_its_clamp():
    rest = np.c_[np.linspace(0, 0.5, 6), np.zeros(6), np.zeros(6)]
    D = dimrig.geodesic_distances(rest)
    pose = np.eye(4)
    desired = np.c_[np.zeros(6), np.linspace(0, 0.5, 6), np.zeros(6)]  # a turn about z
    steps = {}
    for length in (1.0, 0.05):
        params = ControllerParams(k=5.0, lam=0.01, beta=0.0, alpha=0.002, radian_length=length)
        controller = dimrig.Controller(D, [[0, 1]], params)
        steps[length] = controller.step(rest, pose[None], desired)[0]
        weighted = steps[length] * np.r_[np.ones(3), np.full(3, length)]
        assert np.linalg.norm(weighted) == pytest.approx(0.002)
    # the same direction, but the paper's units let the gripper turn farther a step
    np.testing.assert_allclose(
        steps[0.05] / np.abs(steps[0.05]).max(), steps[1.0] / np.abs(steps[1.0]).max()
    )
    assert abs(steps[0.05][5]) > 10 * abs(steps[1.0][5])
