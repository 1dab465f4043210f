"""The paper's experiments, one function each, lengths in metres."""

from .planar import planar_winding, winding_targets

__all__ = ["planar_winding", "winding_targets"]
