"""Curves over seeds: the median line and the min-max band, as the figures draw them."""

import numpy as np


def spread(values):
    """(median, low, high) over the first axis: the curves drawn over seeds. The median, not
    the mean, so that one seed that sticks moves the line no more than any other."""
    values = np.asarray(values, dtype=float)
    return np.median(values, axis=0), values.min(axis=0), values.max(axis=0)


def median_band(ax, curves, label, colors=None, styles=None, x=None, alpha=0.25):
    """Draw on `ax`, for each entry of `curves` (a value -> a (seeds, T) array, one row a
    seed), the median over the seeds as a line and the range from the lowest to the highest
    seed as a band behind it, both in the entry's colour. The line is labelled `label(value)`
    for the legend (not drawn here).

    `colors`: one per entry, in order (default: viridis from dark to light); `styles`: a
    matplotlib line format per entry (default: solid lines, "--" dashed, "o-" with markers);
    `x`: the abscissae, T of them (default: 0, 1, ..., T - 1, the iterations); `alpha`: the
    band's opacity. Returns {value: the median line} for the numbers told beside the plot."""
    import matplotlib.pyplot as plt

    if colors is None:
        colors = plt.cm.viridis(np.linspace(0.0, 0.9, len(curves)))
    if styles is None:
        styles = ["-"] * len(curves)
    medians = {}
    for color, style, (value, values) in zip(colors, styles, curves.items(), strict=True):
        middle, low, high = spread(values)
        along = np.arange(len(middle)) if x is None else x
        ax.plot(along, middle, style, color=color, label=label(value))
        ax.fill_between(along, low, high, color=color, alpha=alpha, lw=0)
        medians[value] = middle
    return medians
