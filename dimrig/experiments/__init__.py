"""The paper's experiments, one function each, lengths in metres."""

from .cloth import (
    ScriptedUser,
    cloth_spreading,
    collaborative_cloth,
    collaborative_folding,
    corner_patch,
    folding_plan,
    regrasp,
    stretching_compensation,
    stretching_plan,
    symmetry_recovery,
    table_clearance,
    table_targets,
)
from .finite_difference import finite_difference_jacobian, finite_difference_study
from .planar import planar_winding, rigidity_profile, winding_targets
from .rope import arm_winding, cylinder_clearance, cylinder_targets, rope_winding

__all__ = [
    "ScriptedUser",
    "arm_winding",
    "cloth_spreading",
    "collaborative_cloth",
    "collaborative_folding",
    "corner_patch",
    "cylinder_clearance",
    "cylinder_targets",
    "finite_difference_jacobian",
    "finite_difference_study",
    "folding_plan",
    "planar_winding",
    "regrasp",
    "rigidity_profile",
    "rope_winding",
    "stretching_compensation",
    "stretching_plan",
    "symmetry_recovery",
    "table_clearance",
    "table_targets",
    "winding_targets",
]
