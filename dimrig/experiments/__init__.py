"""The paper's experiments, one function each, lengths in metres."""

from .cloth import (
    ScriptedUser,
    cloth_spreading,
    collaborative_cloth,
    collaborative_folding,
    folding_plan,
    stretching_compensation,
    stretching_plan,
    table_clearance,
    table_targets,
)
from .planar import planar_winding, rigidity_profile, winding_targets
from .rope import cylinder_clearance, cylinder_targets, rope_winding

__all__ = [
    "ScriptedUser",
    "cloth_spreading",
    "collaborative_cloth",
    "collaborative_folding",
    "cylinder_clearance",
    "cylinder_targets",
    "folding_plan",
    "planar_winding",
    "rigidity_profile",
    "rope_winding",
    "stretching_compensation",
    "stretching_plan",
    "table_clearance",
    "table_targets",
    "winding_targets",
]
