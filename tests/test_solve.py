import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig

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
