"""The paper's experiments, one function each, lengths in metres."""

from .planar import planar_winding, rigidity_profile, winding_targets
from .rope import cylinder_clearance, cylinder_targets, rope_winding

__all__ = [
    "cylinder_clearance",
    "cylinder_targets",
    "planar_winding",
    "rigidity_profile",
    "rope_winding",
    "winding_targets",
]
