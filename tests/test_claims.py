"""What Section V claims, asserted from quick runs (our runs' own numbers are in figures/)."""

import numpy as np
import pytest

from dimrig.analysis import cylinder_clearance
from dimrig.experiments import planar_winding, rope_winding
from dimrig.scenes import (  # the defaults
    CYLINDER_CENTER,
    CYLINDER_HEIGHT,
    CYLINDER_RADIUS,
    GRIPPER_RADIUS,
)


@pytest.fixture(scope="module")
def winding():
    return rope_winding(iterations=120)


def test_rope_winding_lowers_rho(winding):
    assert winding.errors[-1] < 0.85 * winding.errors[0]
    assert winding.coverage[-1] > winding.coverage[0]


def test_the_gripper_never_touches_the_cylinder_or_the_table(winding):
    centres = winding.gripper_poses[:, 0, :3, 3]
    assert np.all(winding.clearance > 0)
    beside = np.hypot(centres[:, 0] - CYLINDER_CENTER[0], centres[:, 1] - CYLINDER_CENTER[1])
    below_top = centres[:, 2] < CYLINDER_HEIGHT + GRIPPER_RADIUS
    assert np.all(beside[below_top] > CYLINDER_RADIUS + GRIPPER_RADIUS)
    assert np.all(centres[:, 2] > GRIPPER_RADIUS)
    assert np.all(cylinder_clearance(winding) > 0)


def test_the_rope_is_not_torn(winding):
    assert winding.stretch.max() < 0.25  # at most a quarter longer than at rest, anywhere


def test_lower_k_winds_faster_early():
    """Fig. 3: a stiff assumption (low k) moves the middle of the rope, which the targets
    pull on, sooner; with k = 40 /m the middle has almost no weight in J."""
    low, high = (rope_winding(params={"k": k}, iterations=40) for k in (4.0, 40.0))
    assert low.errors[-1] < high.errors[-1] - 5.0
    assert high.errors[-1] > 0.97 * high.errors[0]  # k = 40 /m: the rope has barely moved


def test_lower_k_winds_faster_early_in_the_plane():
    """The same ordering in chapter 5's planar winding."""
    low, high = (planar_winding(params={"k": k}, iterations=60) for k in (4.0, 40.0))
    assert low.errors[40] < 0.5 * high.errors[40]
