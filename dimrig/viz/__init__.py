"""Seeing what the worlds do: matplotlib for the planar chapters and the paper's figures,
meshcat for live 3D views and replays (dimrig.viz.scene)."""

from .planar import animate, draw_rope

__all__ = ["animate", "draw_rope"]
