"""The paper's experiments, one function each, lengths in metres."""

from .planar import planar_winding, rigidity_profile, winding_targets

__all__ = ["planar_winding", "rigidity_profile", "winding_targets"]
