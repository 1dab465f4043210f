"""Seeing what the worlds do: matplotlib for the planar chapters and the paper's figures,
meshcat for live 3D views (dimrig.viz.scene) and replay pages (dimrig.viz.replay)."""

from .planar import animate, draw_rope

__all__ = ["animate", "draw_rope"]
