"""The presets are the paper's parameters converted from its Bullet units (1/20 m), and the
experiments run with them."""

import numpy as np
import pytest

from dimrig.experiments import planar_winding
from dimrig.params import (
    CLOTH_SPREADING,
    COLLABORATIVE,
    PLANAR_WINDING,
    ROPE_WINDING,
    ControllerParams,
)
from dimrig.scenes import BULLET_UNIT


def test_the_presets_are_the_papers_values_in_metres():
    for rope in (PLANAR_WINDING, ROPE_WINDING):  # Section V.A: k 0.5, lambda 0.1, beta 10
        assert rope.k == pytest.approx(0.5 / BULLET_UNIT) and not rope.rotation
        assert rope.lam == pytest.approx(0.1 * BULLET_UNIT)
        assert rope.beta == pytest.approx(10 / BULLET_UNIT)
    for cloth in (CLOTH_SPREADING, COLLABORATIVE):  # Sections V.B-D: k 0.7, lambda 0.1
        assert cloth.k == pytest.approx(0.7 / BULLET_UNIT)
        assert cloth.lam == pytest.approx(0.1 * BULLET_UNIT)
    assert CLOTH_SPREADING.rotation_scale == 50.0  # Section V.B's scaling of rotation
    assert CLOTH_SPREADING.radian_length == BULLET_UNIT  # the paper's clamp, in its units
    for preset in (ROPE_WINDING, CLOTH_SPREADING):  # chapter 6's rule (the plane's is 2)
        assert preset.alpha * preset.beta < 1


def test_an_experiment_runs_with_its_preset_and_varies_one_value():
    default, smaller = (planar_winding(iterations=3, params=a) for a in ({}, {"alpha": 0.004}))
    assert np.linalg.norm(default.commands, axis=(1, 2)).max() == pytest.approx(
        PLANAR_WINDING.alpha
    )
    assert np.linalg.norm(smaller.commands, axis=(1, 2)).max() == pytest.approx(0.004)
    assert isinstance(PLANAR_WINDING, ControllerParams)
    with pytest.raises(ValueError, match="stiffness: the controller's parameters"):
        planar_winding(iterations=1, params={"stiffness": 3.0})
