"""The paper's experiments, one function each, lengths in metres, at the paper's full lengths
by default. Their scenes and targets are in `dimrig.scenes`, their users in `dimrig.users`.
Each that runs the main loop passes its `progress` (a progress bar, or None) to `dimrig.run`."""

from .cloth import (
    cloth_spreading,
    collaborative_cloth,
    collaborative_folding,
    corner_patch,
    folding_plan,
    stretching_compensation,
    stretching_plan,
    symmetry_recovery,
    table_clearance,
)
from .finite_difference import finite_difference_jacobian, finite_difference_study
from .models import prediction_study
from .planar import planar_winding, rigidity_profile
from .rope import arm_winding, cylinder_clearance, rope_winding

__all__ = [
    "arm_winding",
    "cloth_spreading",
    "collaborative_cloth",
    "collaborative_folding",
    "corner_patch",
    "cylinder_clearance",
    "finite_difference_jacobian",
    "finite_difference_study",
    "folding_plan",
    "planar_winding",
    "prediction_study",
    "rigidity_profile",
    "rope_winding",
    "stretching_compensation",
    "stretching_plan",
    "symmetry_recovery",
    "table_clearance",
]
