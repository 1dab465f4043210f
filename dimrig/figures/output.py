"""What the figures write: pictures, curves over seeds with their data, and the numbers of
the index's sentences (medians over seeds, with their range)."""

import numpy as np


def engine_title():
    """The name of the engine the book's runs are on ("pybullet", "MuJoCo"), for the index's
    sentences: a figure is drawn from the runs of the engine that made them."""
    from ..worlds import ENGINES, book_engine

    return ENGINES[book_engine()].title


def save(fig, path, dpi=110):
    """Write the matplotlib figure `fig` to `path` and close it; returns `path`."""
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def median_range(values, digits=1, scale=1.0):
    """ "m (a-b)": the median over seeds and their range, for the index's sentences."""
    values = scale * np.asarray(values, dtype=float)
    return f"{np.median(values):.{digits}f} ({values.min():.{digits}f}-{values.max():.{digits}f})"


def listed(values):
    """ "4, 8, 12": numbers for a sentence, or "none"."""
    return ", ".join(f"{value:g}" for value in values) or "none"


def bands(out, name, curves, label, ylabel="rho (m)", extra=None, saved=None):
    """Median and range over seeds of each curve: `curves` maps a value to (seeds, T); a
    second panel for `extra`, (curves, its axis label). Writes <name>.png and <name>.npz
    (with the arrays of `saved` too, a dict) into `out` and returns their paths."""
    import matplotlib.pyplot as plt

    from ..viz.curves import median_band

    panels = [(curves, ylabel)] + ([extra] if extra else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 3.5), squeeze=False)
    for ax, (series, axis_label) in zip(axes[0], panels, strict=True):
        median_band(ax, series, label)
        ax.set_xlabel("iteration")
        ax.set_ylabel(axis_label)
        ax.legend(fontsize=7, ncol=2)
    seeds = len(next(iter(curves.values())))
    fig.suptitle(f"median (line) and range (band) over {seeds} seeds", fontsize=9)
    fig.tight_layout()
    png = save(fig, out / f"{name}.png", dpi=120)
    data = out / f"{name}.npz"
    arrays = {"values": np.array(list(curves)), "errors": np.stack(list(curves.values()))}
    if extra:
        arrays["extra"] = np.stack(list(extra[0].values()))
    np.savez_compressed(data, **arrays, **(saved or {}))
    return png, data


def histories_in(results):
    """The Histories among a figure's results (which may also hold tuples, lists or dicts)."""
    from ..loop import History

    if isinstance(results, History):
        return [results]
    if isinstance(results, dict):
        results = list(results.values())
    if isinstance(results, (list, tuple)):
        return [h for item in results for h in histories_in(item)]
    return []


def torn(results):
    """The index's sentence on whether the simulator tore the object in any of a figure's
    runs (`History.torn`: a pair more than twice its natural distance apart), so that no figure
    is drawn from a torn run without saying so; "" for a figure without runs of the loop."""
    histories = histories_in(results)
    if not histories:
        return ""
    counts = [len(h.torn) for h in histories]
    if not any(counts):
        return f"the simulated object tore in none of its {len(histories)} runs"
    return (
        f"the SIMULATOR TORE the object (a pair past twice its natural distance) in "
        f"{sum(c > 0 for c in counts)} of its {len(histories)} runs, {sum(counts)} iterations "
        f"in all"
    )
