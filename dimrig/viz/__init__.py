"""Seeing what the worlds do: matplotlib for the planar chapters (meshcat comes with 3D)."""

from .planar import animate, draw_rope

__all__ = ["animate", "draw_rope"]
