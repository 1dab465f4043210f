"""What every picture of an idea draws with: the colours of its parts, arrows, boxes and
links, and an axes made a drawing (titled, framed, without ticks)."""

import numpy as np
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

TASK = "tab:red"
CORRECTION = "tab:purple"
GRIPPER = "tab:blue"
OBJECT = "tab:green"
QUIET = "0.55"


def arrow(ax, start, vector, color, label=None, *, width=2.0, scale=1.0, text_offset=(0, 0)):
    """An arrow from `start` along `vector` * `scale`, labelled at its head."""
    start = np.asarray(start, dtype=float)[:2]
    end = start + scale * np.asarray(vector, dtype=float)[:2]
    ax.add_patch(
        FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14, lw=width, color=color)
    )
    if label:
        ax.annotate(
            label, end, xytext=text_offset, textcoords="offset points", color=color, fontsize=10
        )
    return end


def box(ax, center, text, *, width=0.26, height=0.11, color="0.93"):
    x, y = center
    ax.add_patch(
        FancyBboxPatch(
            (x - width / 2, y - height / 2),
            width,
            height,
            boxstyle="round,pad=0.012",
            facecolor=color,
            edgecolor="0.3",
        )
    )
    ax.text(x, y, text, ha="center", va="center", fontsize=9.5)


def link(ax, start, end, text=None, color="0.25"):
    ax.add_patch(
        FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, lw=1.3, color=color)
    )
    if text:
        middle = (np.asarray(start) + np.asarray(end)) / 2
        ax.text(*middle, text, fontsize=8.5, color=color, ha="left", va="bottom")


def frame(ax, title, xlim, ylim, equal=True):
    """Title the picture, fix its extent and take away the axes: it is a drawing, not a plot."""
    ax.set_title(title)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    blank(ax, equal)


def blank(ax, equal=True):
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    if equal:
        ax.set_aspect("equal")
