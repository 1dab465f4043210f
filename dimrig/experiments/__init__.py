"""The paper's experiments, one function each, lengths in metres, at the paper's full lengths
by default. Their scenes and targets are in `dimrig.scenes`, their users in `dimrig.users`.
Each that runs the main loop passes its `progress` (a progress bar, or None) to `dimrig.run`.
What is measured of their runs is in `dimrig.analysis`, which none of them imports."""

from .arm import arm_winding
from .cloth import (
    cloth_spreading,
    collaborative_cloth,
    collaborative_folding,
    corner_patch,
    folding_plan,
    stretching_compensation,
    stretching_plan,
)
from .finite_difference import finite_difference_jacobian, finite_difference_study
from .models import prediction_study
from .planar import planar_winding, rigidity_profile
from .rope import rope_winding

__all__ = [
    "arm_winding",
    "cloth_spreading",
    "collaborative_cloth",
    "collaborative_folding",
    "corner_patch",
    "finite_difference_jacobian",
    "finite_difference_study",
    "folding_plan",
    "planar_winding",
    "prediction_study",
    "rigidity_profile",
    "rope_winding",
    "stretching_compensation",
    "stretching_plan",
]
