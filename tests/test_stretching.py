import numpy as np
import pytest
from helpers import chain, grid, random_pose
from hypothesis import given, settings
from hypothesis import strategies as st

import dimrig
from dimrig import reference

seeds = st.integers(0, 2**32 - 1)


def test_a_stretched_pair_is_pulled_together():
    rest = chain(2, 1.0)
    D = dimrig.geodesic_distances(rest)
    stretched = np.array([[0, 0, 0], [0.9, 0.9, 0]])  # 1.273 apart, rest length 1
    correction = dimrig.stretching_correction(stretched, D, lam=0.05)
    excess = np.linalg.norm(stretched[1]) - 1.0
    np.testing.assert_allclose(correction[0], 0.5 * excess * stretched[1])
    np.testing.assert_allclose(correction[1], -correction[0])
    # Both move toward each other: the pair gets shorter.
    after = stretched + 0.1 * correction
    assert np.linalg.norm(after[1] - after[0]) < np.linalg.norm(stretched[1] - stretched[0])


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_an_unstretched_object_gets_no_correction(seed):
    rng = np.random.default_rng(seed)
    rest = grid(6, 0.5)
    D = dimrig.geodesic_distances(rest)
    pose = random_pose(rng)
    moved = rest @ pose[:3, :3].T + pose[:3, 3]  # a rigid motion keeps every length
    assert not dimrig.stretching_correction(moved, D, lam=1e-9).any()
    bunched = rest * 0.7  # shrunk: every pair closer than its rest length
    assert not dimrig.stretching_correction(bunched, D, lam=0.0).any()


def test_only_pairs_stretched_by_more_than_lambda_are_corrected():
    D = dimrig.geodesic_distances(chain(2, 1.0))
    lam = 0.01
    within = np.array([[0, 0, 0], [1.009, 0, 0]])
    beyond = np.array([[0, 0, 0], [1.011, 0, 0]])
    assert not dimrig.stretching_correction(within, D, lam).any()
    assert dimrig.stretching_correction(beyond, D, lam)[0, 0] > 0


@settings(max_examples=20, deadline=None)
@given(seeds, st.floats(0.0, 0.05))
def test_fast_correction_agrees_with_algorithm_1_as_transcribed(seed, lam):
    rng = np.random.default_rng(seed)
    rest = grid(5, 0.4)
    D = dimrig.geodesic_distances(rest)
    points = rest * rng.uniform(0.8, 1.3) + rng.normal(scale=0.03, size=rest.shape)
    E = reference.euclidean_distance_matrix(points)
    literal = reference.stretching_correction(E, D, lam, points)
    np.testing.assert_allclose(dimrig.stretching_correction(points, D, lam), literal, atol=1e-12)


def test_strain_is_the_largest_relative_stretch():
    D = dimrig.geodesic_distances(chain(3, 1.0))
    points = np.array([[0, 0, 0], [0.5, 0, 0], [1.2, 0, 0]])
    assert dimrig.strain(points, D) == pytest.approx(0.4)  # the second half is 0.7 for 0.5
    assert dimrig.strain(chain(3, 1.0), D) == pytest.approx(0.0, abs=1e-12)
    assert dimrig.strain(chain(3, 0.5), D) == pytest.approx(-0.5)
    assert dimrig.strain(np.zeros((3, 3)), D) == pytest.approx(-1.0)  # collapsed to a point


def test_the_most_stretched_pair_is_named_with_its_strain():
    rest = np.c_[[0.0, 0.1, 0.2, 0.3], np.zeros(4), np.zeros(4)]
    limits = dimrig.stretching.StretchLimits(dimrig.geodesic_distances(rest), 0.0)
    # the far pair (0, 3) stretched to 0.45 (50 %), the first link squeezed
    points = np.c_[[0.0, 0.05, 0.25, 0.45], np.zeros(4), np.zeros(4)]
    i, j, strain = limits.most_stretched(points)
    assert (i, j) == (2, 3) and strain == pytest.approx(1.0)  # 0.2 for a rest length of 0.1
    assert limits.strain(points) == strain


@settings(max_examples=15, deadline=None)
@given(seeds, st.sampled_from([1, 8 * 25 * 2, 8 * 25 * 7, 2**20]), st.sampled_from([0.0, 1e3]))
def test_any_block_size_agrees_with_algorithm_1_even_when_every_pair_is_stretched(
    seed, block_bytes, far
):
    """Blocks of 1, 2 or 7 rows (or one for all), the cloth stretched by half in every pair
    or only here and there, and laid 1 km from the origin, where rounding would show."""
    rng = np.random.default_rng(seed)
    rest = grid(5, 0.4)
    D = dimrig.geodesic_distances(rest)
    limits = dimrig.stretching.StretchLimits(D, 0.005, block_bytes=block_bytes)
    for points in (1.5 * rest, rest + rng.normal(scale=0.02, size=rest.shape)):
        points = points + far
        literal = reference.stretching_correction(
            reference.euclidean_distance_matrix(points), D, 0.005, points
        )
        np.testing.assert_allclose(limits.correction(points), literal, atol=1e-9)
        E = reference.euclidean_distance_matrix(points)
        with np.errstate(divide="ignore", invalid="ignore"):
            strains = np.where(D > 0, (E - D) / D, -np.inf)
        i, j, strain = limits.most_stretched(points)
        assert i < j and strain == pytest.approx(strains.max(), abs=1e-9)
        assert strains[i, j] == pytest.approx(strains.max(), abs=1e-9)
